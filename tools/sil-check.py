#!/usr/bin/env python3
"""Figures of one adcs-sil run: frame counts against the DBC cycle times, and the measured field
against the plant's truth (what the magnetometer's error model must explain).

    build/host/bin/adcs-sil sim/scenarios/cubesat-3u.scn --orbits 3 --out sil-out
    .venv/bin/python tools/sil-check.py sil-out
"""
import collections
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "sil-out"
    db = icd.db()
    counts = collections.Counter()
    t_last = 0.0
    n = 0
    with open(os.path.join(out, "bus.log")) as f:
        for line in f:
            ts, _, fr = line.split()
            fid, data = fr.split("#")
            db.decode_message(int(fid, 16), bytes.fromhex(data))
            counts[int(fid, 16)] += 1
            t_last = float(ts.strip("()"))
            n += 1
    print(f"frames {n}, all decoded with the DBC; last at t = {t_last:.3f} s")
    print("| message | id | cycle [ms] | frames | expected |")
    print("|---|---|---|---|---|")
    span_ms = np.ceil(t_last * 10) * 100  # whole 100 ms cycles begun
    for m in sorted(db.messages, key=lambda m: m.frame_id):
        exp = f"{span_ms / m.cycle_time:.0f}" if m.cycle_time else "event"
        print(f"| {m.name} | 0x{m.frame_id:03X} | {m.cycle_time or '-'} | {counts[m.frame_id]} | {exp} |")
    d = np.genfromtxt(os.path.join(out, "plant.csv"), delimiter=",", names=True)
    d = d[d["mag_fresh"] == 1]
    true = np.stack([d[f"b_true_s_{a}_nT"] for a in "xyz"], axis=1)
    meas = np.stack([d[f"b_meas_{a}_nT"] for a in "xyz"], axis=1)
    err = meas - true
    print(f"field samples {len(d)}, |B| {np.linalg.norm(true, axis=1).min():.0f}.."
          f"{np.linalg.norm(true, axis=1).max():.0f} nT")
    for i, a in enumerate("xyz"):
        # fit meas = (1 + s) true + b: what the board's scale factor and bias are seen as
        s, b = np.polyfit(true[:, i], meas[:, i], 1)
        r = meas[:, i] - (s * true[:, i] + b)
        print(f"axis {a}: meas - true mean {err[:, i].mean():8.1f} nT, fitted scale {s - 1:+.5f}, "
              f"bias {b:+7.1f} nT, residual rms {r.std():5.1f} nT, max |meas - true| "
              f"{np.abs(err[:, i]).max():6.1f} nT")


if __name__ == "__main__":
    main()
