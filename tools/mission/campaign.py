#!/usr/bin/env python3
"""Mission campaigns through the emulated boards: adcs-sil --law adcs|adcs-float (fsw/adcs).

Usage: tools/mission/campaign.py detumble|gain|duty|point|pointgain|updown|numbers|faults [--jobs 2]
       [--seeds 8] [--orbits N]
Each table is printed as Markdown. At most 2 processes (the build machines have 2 cores). A run
that exits non-zero is named on stderr and makes the command exit 1.
Dispersed Monte Carlo campaigns (the former `mission`) are tools/campaign (Dask, Parquet, reports).
"""
import argparse
import concurrent.futures as cf
import csv
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from upright import signed_tilt_deg  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from adcs_consts import orbit_period_s  # noqa: E402
from argtypes import integer, real  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build/host/bin/adcs-sil")
SCN = os.path.join(ROOT, "sim/scenarios")
ORBIT_S = orbit_period_s(6878137.0)
W10 = 10 * math.pi / 180


def run(scn, *args):
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([SIL, os.path.join(SCN, scn), "--quiet", "--out", d] + [str(a) for a in args],
                             capture_output=True, text=True, check=False)
        res = tilt_stats(os.path.join(d, "plant.csv"))
        if scn == "mission-point-3u-ideal.scn" and out.returncode == 0:
            res["signed_tilt_end_deg"] = f"{signed_tilt_deg(os.path.join(SCN, scn), os.path.join(d, 'plant.csv'))[-1][1]:.2f}"
    for line in out.stdout.splitlines():
        k, _, v = line.partition(" ")
        res[k] = v
    res["rc"] = out.returncode
    if out.returncode != 0:
        FAILED.append(f"{scn} {' '.join(str(a) for a in args)}: exit status {out.returncode}: "
                      f"{(out.stderr.strip().splitlines() or [''])[-1]}")
    return res


FAILED = []


def tilt_stats(path):
    """Tilt of the minimum axis from the LVLH z axis over the second half of the run."""
    try:
        rows = list(csv.DictReader(open(path)))
    except OSError:
        return {}
    if not rows or "tilt_deg" not in rows[0]:
        return {}
    half = sorted(float(r["tilt_deg"]) for r in rows[len(rows) // 2:])
    return {"tilt2_median_deg": f"{half[len(half)//2]:.3f}", "tilt2_max_deg": f"{half[-1]:.3f}"}


def f(r, k):
    return float(r.get(k, "nan").split()[0])


def pmap(jobs, calls):
    with cf.ThreadPoolExecutor(max_workers=jobs) as ex:
        return list(ex.map(lambda c: run(*c), calls))


def detumble(a):
    axes = {"x": (W10, 0, 0), "y": (0, W10, 0), "z": (0, 0, W10)}
    calls = []
    for preset, orbits in (("1u", 0.5), ("3u", 6)):
        for ax, w in axes.items():
            for law in ("adcs", "adcs-float"):
                calls.append((f"ctrl-detumble-{preset}.scn", "--law", law, "--orbits", orbits, "--w-po", *w))
    res = pmap(a.jobs, calls)
    print("| preset | axis | fixed: < 1 deg/s [s] | float: < 1 deg/s [s] | fixed: < 0.5 deg/s [s] | float: < 0.5 deg/s [s] | fixed/float |")
    print("|---|---|---:|---:|---:|---:|---:|")
    i = 0
    for preset in ("1u", "3u"):
        for ax in axes:
            rx, rf = res[i], res[i + 1]
            i += 2
            key = "t_below_1deg_s" if preset == "1u" else "t_below_0.5deg_s"
            ratio = f(rx, key) / f(rf, key) if f(rf, key) > 0 else float("nan")
            print(f"| {preset.upper()} | {ax} | {f(rx,'t_below_1deg_s'):.0f} | {f(rf,'t_below_1deg_s'):.0f} | "
                  f"{f(rx,'t_below_0.5deg_s'):.0f} | {f(rf,'t_below_0.5deg_s'):.0f} | {ratio:.4f} |")
    print(f"\norbit period {ORBIT_S:.0f} s; 1U: 0.5 orbit = {0.5*ORBIT_S:.0f} s; 3U: 6 orbits = {6*ORBIT_S:.0f} s; -1: never (or not to the end)")


def gain(a):
    gains = [0.1, 0.3, 1, 3, 10, 30]
    calls = []
    for preset, orbits in (("1u", 1), ("3u", 6)):
        for g in gains:
            calls.append((f"ctrl-detumble-{preset}.scn", "--law", "adcs", "--orbits", orbits, "--gain", g))
    res = pmap(a.jobs, calls)
    for p, (preset, key) in enumerate((("1U", "t_below_1deg_s"), ("3U", "t_below_0.5deg_s"))):
        print(f"\n{preset}, 10 deg/s about x, fixed build, time below {'1' if preset=='1U' else '0.5'} deg/s [s]:\n")
        print("| gain x A-G | " + " | ".join(str(g) for g in gains) + " |")
        print("|---|" + "---:|" * len(gains))
        row = [res[p * len(gains) + j] for j in range(len(gains))]
        ts = [f(r, key) for r in row]
        print("| t [s] | " + " | ".join(f"{t:.0f}" for t in ts) + " |")
        ok = [(t, g) for t, g in zip(ts, gains) if t > 0]
        if ok:
            print(f"\noptimum: {min(ok)[1]} x A-G ({min(ok)[0]:.0f} s)")


def duty(a):
    duties = [10, 30, 50, 70, 80]
    calls = [("ctrl-detumble-3u.scn", "--law", "adcs", "--orbits", 6, "--duty-ms", d) for d in duties]
    res = pmap(a.jobs, calls)
    base = f(res[3], "t_below_1deg_s")
    print("3U from 10 deg/s about x (ctrl-detumble-3u.scn), fixed build, B-dot at the A-G gain; the core")
    print("ends every pulse 15 ms before the next SYNC, so 80 ms is cut to about 74 ms.\n")
    print("| coils on per 100 ms cycle [ms] | below 1 deg/s from [s] | relative to 70 ms | POINTING from [s] |")
    print("|---:|---:|---:|---:|")
    for d, r in zip(duties, res):
        t = f(r, "t_below_1deg_s")
        print(f"| {d} | {t:.0f} | {t/base if base>0 and t>0 else float('nan'):.2f} | {f(r,'t_first_pointing_s'):.0f} |")


def point(a):
    calls = [("mission-point-3u-ideal.scn", "--law", "adcs", "--ideal-boards"),
             ("mission-point-3u-ideal.scn", "--law", "adcs-float", "--ideal-boards"),
             ("mission-point-3u-ideal.scn", "--law", "adcs"),
             ("orsted-boom.scn", "--law", "adcs"),
             ("orsted-boom.scn", "--law", "adcs-float"),
             ("cubesat-3u.scn", "--law", "adcs", "--orbits", 10),
             ("cubesat-3u.scn", "--law", "adcs-float", "--orbits", 10)]
    names = ["3U, disturbances off, ideal boards, fixed", "same, float", "3U, disturbances off, emulated boards, fixed",
             "Orsted-like boom, full environment, fixed", "same, float", "3U, full environment, fixed", "same, float"]
    res = pmap(a.jobs, calls)
    print("| run | steps in POINTING | H rises | rises above bound | worst rise / bound | tilt end [deg] | tilt, 2nd half: median / max [deg] | settled < 10 deg from [s] | knowledge error end [deg] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n, r in zip(names, res):
        print(f"| {n} | {r.get('h_pointing_steps')} | {r.get('h_rises')} | {r.get('h_over_tol')} | "
              f"{f(r,'h_max_rise_over_tol'):.2f} | {f(r,'tilt_end_deg'):.2f} | "
              f"{f(r,'tilt2_median_deg'):.1f} / {f(r,'tilt2_max_deg'):.1f} | {f(r,'t_settle_10deg_s'):.0f} | "
              f"{f(r,'know_err_end_deg'):.3f} |")


def numbers(a):
    runs = [("Orsted-like boom, full environment, 10 orbits", ("orsted-boom.scn",)),
            ("3U, disturbances off, ideal boards, 6 orbits", ("mission-point-3u-ideal.scn", "--ideal-boards")),
            ("3U, disturbances off, emulated boards, 6 orbits", ("mission-point-3u-ideal.scn",))]
    runs += [(f"3U, full environment, tumble seed {s}, {a.orbits:g} orbits",
              ("cubesat-3u.scn", "--seed", s, "--tumble", 10, "--orbits", a.orbits)) for s in (1, 2, 3)]
    calls = []
    for _, args in runs:
        for law in ("adcs", "adcs-float"):
            calls.append((args[0], "--law", law) + tuple(args[1:]))
    res = pmap(a.jobs, calls)
    print("| run | fixed: POINTING from [s] | float [s] | fixed tilt end [deg] | float [deg] | difference [deg] |")
    print("|---|---:|---:|---:|---:|---:|")
    for i, (name, _) in enumerate(runs):
        rx, rf = res[2 * i], res[2 * i + 1]
        print(f"| {name} | {f(rx,'t_first_pointing_s'):.1f} | {f(rf,'t_first_pointing_s'):.1f} | "
              f"{f(rx,'tilt_end_deg'):.2f} | {f(rf,'tilt_end_deg'):.2f} | {abs(f(rx,'tilt_end_deg')-f(rf,'tilt_end_deg')):.2f} |")


def pointgain(a):
    """The pointing gain: settling time and tilt against k, and where the H bound stops holding."""
    gains = [1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 2e-3]
    calls = [("mission-point-3u-ideal.scn", "--law", "adcs", "--ideal-boards", "--kpoint", k) for k in gains]
    res = pmap(a.jobs, calls)
    print("3U, disturbances off, ideal boards (mission-point-3u-ideal.scn), 6 orbits, fixed build:\n")
    print("| k [A m^2/(rad/s nT)] | settled < 10 deg from [s] | tilt, 2nd half: median / max [deg] | H rises above bound |")
    print("|---:|---:|---:|---:|")
    for k, r in zip(gains, res):
        print(f"| {k:g} | {f(r,'t_settle_10deg_s'):.0f} | {f(r,'tilt2_median_deg'):.1f} / {f(r,'tilt2_max_deg'):.1f} | "
              f"{r.get('h_over_tol')} |")


def updown(a):
    """Energy-based pointing does not choose between upright and inverted (adcs/pointing.h)."""
    seeds = list(range(1, a.seeds + 1))
    calls = [("mission-point-3u-ideal.scn", "--law", "adcs", "--ideal-boards", "--tumble", 0.5, "--seed", s)
             for s in seeds]
    res = pmap(a.jobs, calls)
    print("3U, disturbances off, ideal boards (mission-point-3u-ideal.scn), random attitude and tumble up to")
    print("0.5 deg/s from the seed, 6 orbits, fixed build; signed tilt of z_p from nadir (tools/mission/upright.py):\n")
    print("| seed | POINTING from [s] | settled < 10 deg from [s] | signed tilt end [deg] | |")
    print("|---:|---:|---:|---:|---|")
    up = 0
    for s, r in zip(seeds, res):
        t = f(r, "signed_tilt_end_deg")
        up += t < 90
        print(f"| {s} | {f(r,'t_first_pointing_s'):.1f} | {f(r,'t_settle_10deg_s'):.0f} | {t:.2f} | "
              f"{'upright' if t < 90 else 'inverted'} |")
    print(f"\n{up} upright, {len(seeds) - up} inverted")


FAULTS = [
    ("mag-silent", "SAFE (coils off) 10 cycles after the last sample; DETUMBLE again 2 s after it returns"),
    ("mag-stuck", "SAFE after 10 identical samples + 10 cycles"),
    ("mag-coils-on", "every sample flagged COILS_ACTIVE: none is used, SAFE after 10 cycles; DETUMBLE again when the flags clear"),
    ("asb-silent", "POINTING -> DETUMBLE after 100 cycles without attitude; back to POINTING when it returns"),
    ("coil-dead-x", "stays in its mode; the two coils left keep detumbling / pointing"),
]


def faults(a):
    calls = [("mission-point-3u-ideal.scn", "--law", "adcs", "--duration-s", 3500, "--fault", n, "--fault-at", 1500,
              "--fault-end", 2500) for n, _ in FAULTS]
    res = pmap(a.jobs, calls)
    print("3U (mission-point-3u-ideal.scn: POINTING from 62 s), emulated boards, fault from 1500 s to 2500 s of a 3500 s run, fixed build:\n")
    print("| fault | documented | transitions | fallbacks | mode at the end | OBC_TLM frames / cycles | lock-step misses |")
    print("|---|---|---|---:|---|---:|---:|")
    for (n, doc), r in zip(FAULTS, res):
        tr = ", ".join(k[len("transitions_"):].replace("_", "->") + " " + v for k, v in r.items()
                       if k.startswith("transitions_") and v != "0")
        print(f"| {n} | {doc} | {tr} | {r.get('fallbacks')} | {r.get('mode_end')} | {r.get('tlm_frames')}/{r.get('cycles')} | {r.get('lockstep_misses')} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["detumble", "gain", "duty", "point", "pointgain", "updown", "numbers",
                                     "faults"])
    ap.add_argument("--jobs", type=integer(1, 2), default=2)
    ap.add_argument("--seeds", type=integer(1, 10000), default=8)
    ap.add_argument("--orbits", type=real(0.01, 100.0), default=3)
    a = ap.parse_args()
    a.jobs = max(1, min(a.jobs, 2))
    if not os.path.exists(SIL):
        sys.exit("build first: make")
    globals()[a.what](a)
    for f in FAILED:
        print(f"campaign: run failed: {f}", file=sys.stderr)
    sys.exit(1 if FAILED else 0)


if __name__ == "__main__":
    main()
