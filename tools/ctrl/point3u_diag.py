#!/usr/bin/env python3
"""Why the 3U without a boom does not hold the vertical: one factor at a time.

Usage: tools/ctrl/point3u_diag.py [--jobs 2] [--orbits 10] [--only NAME,...] [--law adcs]
                                  [--set NAME=VALUE]...
       tools/ctrl/point3u_diag.py --campaign DIR [--campaign DIR ...]

Each case is the 3U preset (sim/scenarios/cubesat-3u.scn) with one scenario key changed, flown by
adcs-sil with MEKF knowledge and the residual dipole estimated and subtracted (est.rdip_on=1);
the flight keeps the nominal inertia and pointing gain (pinned with --set, as the campaigns'
flight = "nominal" does), whatever the plant's. Printed per case: the exact command and key
changes, then over orbits 6-10 (plant.csv, 10 s rows) the tilt of the minimum axis from the
vertical (median, 95th percentile, max), the median |yaw| (the intermediate axis from the
flight direction, about the vertical), the share of rows with the minimum axis nearer the
zenith than the nadir, the mean horizontal aerodynamic torque (principal x, y) and the share of
POINTING cycles whose command was clipped to the coils' limits.

--campaign DIR reads a campaign's output instead (tools/campaign, timeseries.parquet: plant.csv of
every run, 10 s rows) and prints per run, over orbits 6-10: the tilt (median, p95), the solar
activity drawn, the median |W_po,z| (the spin about the minimum axis), the median |W_po| about the
horizontal axes, the median and 95th percentile of the residual-dipole estimate's error (the
estimate against the run's drawn dipole, [mA m^2]), the knowledge error's p95 [deg], the mean
horizontal aerodynamic torque and the median of the coils' dipole |m| (its largest component,
[A m^2], against the coils' 0.2 limit: the authority the law used). Nothing is re-run.
"""
import argparse
import concurrent.futures as cf
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from argtypes import integer  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build/host/bin/adcs-sil")
SCN = os.path.join(ROOT, "sim/scenarios/cubesat-3u.scn")
ORBIT_S = 2 * math.pi * math.sqrt(6878137.0 ** 3 / 3.986004418e14)
NOMINAL_FLIGHT = ["point.inertia_x_kgm2=0.0415", "point.inertia_y_kgm2=0.0425",
                  "point.inertia_z_kgm2=0.0068", "point.k=5e-05"]

# name, scenario keys replaced, extra adcs-sil arguments
CASES = [
    ("nominal", {}, []),
    ("x/y swapped (0.0425 0.0415)", {"inertia_p_kgm2": "0.0425 0.0415 0.0068"}, []),
    ("x/y gap 10x (0.0395 0.0445)", {"inertia_p_kgm2": "0.0395 0.0445 0.0068"}, []),
    ("x/y equal (0.0420 0.0420)", {"inertia_p_kgm2": "0.0420 0.0420 0.0068"}, []),
    ("inertia +10 % all", {"inertia_p_kgm2": "0.04565 0.04675 0.00748"}, []),
    ("residual dipole x2 (0.004 -0.002 0.010)", {"residual_dipole_b_Am2": "0.004 -0.002 0.010"}, []),
    ("residual dipole other (-0.002 0.003 0.003)", {"residual_dipole_b_Am2": "-0.002 0.003 0.003"}, []),
    ("drag: F10.7 250, Kp 6", {"env_f107_sfu": "250", "env_f107a_sfu": "250", "env_kp": "6"}, []),
    ("drag: F10.7 70, Kp 0", {"env_f107_sfu": "70", "env_f107a_sfu": "70", "env_kp": "0"}, []),
    ("tumble 5 deg/s", {}, ["--tumble", "5"]),
    ("epoch +90 d", {"epoch_utc": "2026-06-18T12:00:00Z"}, []),
    ("epoch +180 d", {"epoch_utc": "2026-09-16T12:00:00Z"}, []),
    ("seed 2", {"seed": "2"}, []),
]


def scenario_text(changes):
    out = []
    for line in open(SCN):
        key = line.split("=", 1)[0].strip()
        if "=" in line and key in changes and not line.lstrip().startswith("#"):
            line = f"{key} = {changes[key]}\n"
        out.append(line)
    return "".join(out)


def mat(q):
    """A(q) of Wisniewski eq. (3.32), scalar first: v_p = A v_o."""
    q0, q1, q2, q3 = q
    return [[q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)],
            [2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 + q0 * q1)],
            [2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3]]


def yaw_deg(r):
    """|angle| about the vertical of the intermediate axis x_p from the LVLH x_o (mod 180)."""
    a = mat([float(r[f"q_po_{i}"]) for i in range(4)])
    y = math.degrees(math.atan2(a[0][1], a[0][0]))
    y = abs(y)
    return 180.0 - y if y > 90.0 else y


def one(case, a):
    name, changes, extra = case
    with tempfile.TemporaryDirectory() as d:
        scn = os.path.join(d, "case.scn")
        with open(scn, "w") as f:
            f.write(scenario_text(changes))
        cmd = [SIL, scn, "--quiet", "--out", d, "--orbits", str(a.orbits), "--law", a.law,
               "--knowledge", "mekf", "--set", "est.rdip_on=1"] + extra
        for s in NOMINAL_FLIGHT + a.set:
            cmd += ["--set", s]
        r = subprocess.run(cmd, capture_output=True, text=True)
        rows = list(csv.DictReader(open(os.path.join(d, "plant.csv")))) if r.returncode in (0, 1) else []
    t0 = 5 * ORBIT_S if a.orbits >= 10 else a.orbits / 2 * ORBIT_S
    last = [x for x in rows if float(x["t_s"]) >= t0]
    if not last:
        return name, changes, cmd, r.returncode, None
    tl = sorted(float(x["tilt_deg"]) for x in last)
    yw = statistics.median(yaw_deg(x) for x in last)
    up = sum(1 for x in last if mat([float(x[f"q_po_{i}"]) for i in range(4)])[2][2] < 0) / len(last)
    aero = statistics.mean(math.sqrt(sum(float(x[f"n_aero_p_{c}_Nm"]) ** 2 for c in "xy")) for x in last)
    summ = dict(line.split(" ", 1) for line in r.stdout.splitlines() if " " in line)
    sat = float(summ.get("cmd_saturated", "nan")) / max(1.0, float(summ.get("app_pointing_steps", "0")))
    return name, changes, cmd, r.returncode, (statistics.median(tl), tl[int(0.95 * len(tl))], tl[-1], yw, up,
                                              aero, sat)


def campaign_rows(d, from_orbit=5.0):
    """Per run of the campaign in d: the figures the --campaign table prints (a dict), or None for
    a run that is not ok."""
    import json
    import numpy as np
    import pyarrow.parquet as pq
    meta = json.load(open(os.path.join(d, "campaign.json")))
    res = pq.read_table(os.path.join(d, "results.parquet")).to_pandas()
    ts = pq.read_table(os.path.join(d, "timeseries.parquet")).to_pandas()
    out = {}
    for _, r in res.iterrows():
        rid = int(r["run_id"])
        x = ts[(ts["run_id"] == rid) & (ts["t_s"] >= from_orbit * meta["orbit_s"])]
        if r["status"] != "ok" or len(x) == 0:
            out[rid] = None
            continue
        tilt = x["tilt_deg"].to_numpy()
        truth = np.array([r[f"in_residual_dipole_Am2_{c}"] for c in "xyz"])
        est = x[[f"m_res_est_{c}_Am2" for c in "xyz"]].to_numpy()
        rerr = np.linalg.norm(est - truth, axis=1) * 1e3
        m = np.abs(x[[f"m_mean_{c}_Am2" for c in "xyz"]].to_numpy()).max(axis=1)
        aero = np.hypot(x["n_aero_p_x_Nm"], x["n_aero_p_y_Nm"])
        out[rid] = {"tilt_med": float(np.median(tilt)), "tilt_p95": float(np.percentile(tilt, 95)),
                    "f107": float(r["in_f107_sfu"]),
                    "wz": float(np.median(np.abs(x["w_po_p_z_rad_s"]))),
                    "wh": float(np.median(np.hypot(x["w_po_p_x_rad_s"], x["w_po_p_y_rad_s"]))),
                    "rdip_med": float(np.median(rerr)), "rdip_p95": float(np.percentile(rerr, 95)),
                    "know_p95": float(np.percentile(x["know_err_deg"], 95)),
                    "aero": float(np.mean(aero)), "m_med": float(np.median(m))}
    return out


def campaign_main(dirs):
    for d in dirs:
        print(f"\n{d}: orbits 6-10\n")
        print("| run | tilt median / p95 [deg] | F10.7 | median \\|W_po,z\\| [rad/s] | median \\|W_po,xy\\| | "
              "r. dipole error median / p95 [mA m^2] | knowledge p95 [deg] | mean horizontal aero [N m] | "
              "median max\\|m_i\\| [A m^2] |")
        print("|---:|---|---:|---:|---:|---|---:|---:|---:|")
        for rid, f in sorted(campaign_rows(d).items()):
            if f is None:
                print(f"| {rid} | not ok | | | | | | | |")
                continue
            good = " *" if f["tilt_med"] <= 5.0 and f["tilt_p95"] <= 10.0 else ""
            print(f"| {rid} | {f['tilt_med']:.2f} / {f['tilt_p95']:.2f}{good} | {f['f107']:.0f} | {f['wz']:.4f} | "
                  f"{f['wh']:.4f} | {f['rdip_med']:.2f} / {f['rdip_p95']:.2f} | {f['know_p95']:.2f} | "
                  f"{f['aero']:.2e} | {f['m_med']:.3f} |")


def main():
    if "--campaign" in sys.argv[1:]:
        ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
        ap.add_argument("--campaign", action="append", required=True, help="a campaign's output folder")
        campaign_main(ap.parse_args().campaign)
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=integer(1, 2), default=2)
    ap.add_argument("--orbits", type=integer(1, 100), default=10)
    ap.add_argument("--law", default="adcs")
    ap.add_argument("--only", default="", help="comma-separated case numbers (0 = nominal)")
    ap.add_argument("--set", action="append", default=[], help="a flight parameter for every case")
    a = ap.parse_args()
    cases = CASES if not a.only else [CASES[int(i)] for i in a.only.split(",")]
    print(f"3U preset, MEKF, residual dipole subtracted, flight inertia nominal, {a.orbits} orbits, "
          f"law {a.law} {' '.join(a.set)}; figures over orbits 6-10 (or the second half)\n")
    print("| case | tilt median [deg] | p95 | max | median \\|yaw\\| [deg] | min axis up [share] | "
          "mean horizontal aero torque [N m] | POINTING cycles saturated | rc |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        for name, changes, cmd, rc, f in ex.map(lambda c: one(c, a), cases):
            print(f"# {' '.join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd)}"
                  f"   (scenario keys: {changes or 'none'})", file=sys.stderr)
            if f is None:
                print(f"| {name} | - | - | - | - | - | - | - | {rc} |", flush=True)
            else:
                print(f"| {name} | {f[0]:.2f} | {f[1]:.2f} | {f[2]:.2f} | {f[3]:.1f} | {f[4]:.2f} | {f[5]:.2e} | "
                      f"{f[6]:.3f} | {rc} |", flush=True)


if __name__ == "__main__":
    main()
