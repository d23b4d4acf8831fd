"""B-dot detumbling through the emulated boards: adcs-sil --law bdot|bdot-float.

The flight core (fsw/core) runs the B-dot law of fsw/ctrl behind its law hook (adcs/ctrl_law.h)
on the magnetometer board's frames (2 nT counts, 14 nT noise, misalignment, bias, the coils'
field flagged), the torquer board applies the 70 ms pulse of each 100 ms cycle (R-L coils,
quantised PWM), and the plant integrates (IGRF-14, gravity gradient, J2). Scenarios
sim/scenarios/ctrl-detumble-{1u,3u}.scn: 500 km sun-synchronous, 10 deg/s about x, 0.2 A m^2.

- 1U below 1 deg/s within half an orbit, 3U below 0.5 deg/s within 6 orbits, and staying below
  to the end of the run (the detumbled time is when |W| last crossed the threshold);
- the fixed-point and float builds' detumble times within 0.2 % of each other (10x the
  README's 0.02 %; measured: equal to the plant.csv row);
- no lock-step miss, no core error, every cycle after the first commanded.
About 5 s.
"""
import csv
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from adcs_consts import orbit_period_s  # noqa: E402  (fsw/od/adcs_od.toml [constants])
ORBIT_S = orbit_period_s(6878137.0)


def run(tmp_path, preset, law):
    out = tmp_path / f"{preset}-{law}"
    scn = os.path.join(ROOT, "sim", "scenarios", f"ctrl-detumble-{preset}.scn")
    r = subprocess.run([SIL, scn, "--law", law, "--out", str(out), "--quiet"], check=True,
                       capture_output=True, text=True)
    summary = dict(line.split(" ", 1) for line in r.stdout.strip().splitlines())
    rows = list(csv.DictReader(open(out / "plant.csv")))
    return summary, rows


def below_from(rows, thresh_deg_s):
    """Time from which |W_bi| stays below the threshold to the end, None if it does not."""
    t_below = None
    for row in rows:
        w = math.sqrt(sum(float(row[f"w_bi_b_{a}_rad_s"]) ** 2 for a in "xyz"))
        if math.degrees(w) >= thresh_deg_s:
            t_below = None
        elif t_below is None:
            t_below = float(row["t_s"])
    return t_below


@pytest.mark.parametrize("preset,thresh,orbits", [("1u", 1.0, 0.5), ("3u", 0.5, 6.0)])
def test_detumble_through_the_boards(tmp_path, preset, thresh, orbits):
    t = {}
    for law in ("bdot", "bdot-float"):
        summary, rows = run(tmp_path, preset, law)
        assert int(summary["lockstep_misses"]) == 0
        assert int(summary["core_errors"]) == 0
        cycles = int(summary["cycles"])
        assert int(summary["law_commanded"]) == cycles - 1  # the first sample has no derivative
        assert float(rows[-1]["t_s"]) >= orbits * ORBIT_S - 2.0
        t[law] = below_from(rows, thresh)
        print(f"{preset} {law}: below {thresh} deg/s from {t[law]} s "
              f"({t[law] / ORBIT_S:.3f} orbits), end {summary['w_end_deg_s']} deg/s")
        assert t[law] is not None and t[law] <= orbits * ORBIT_S
    assert abs(t["bdot"] - t["bdot-float"]) <= 0.002 * t["bdot-float"]  # README 0.02 %, 10x
