#!/usr/bin/env python3
"""Estimation campaigns in the loop (adcs-sil through the emulated boards, fsw/adcs/README.md):
the MEKF of the magnetometer, sun sensors and gyro as the knowledge source, the residual dipole
estimated and subtracted, the 3U holding the vertical.

Usage: tools/mission/estimation.py accuracy|rdip|point [--jobs 2] [--seeds N] [--orbits N]
                                    [--record NAME]

  accuracy  3U preset, full environment, attitude uniform on SO(3) and a tumble up to 10 deg/s
            from each seed: TRIAD start, CONVERGED, the time from which the true knowledge error
            stays below 2 deg, RMS error sunlit / in eclipse over the second orbit (fixed),
            without albedo, with the preset's CERES albedo and the onboard prediction, with the
            prediction off (est.alb = 0), and with the nominal (uncalibrated) layout, and float
            against fixed on the same data (tools/est/replay: the fixed run's bus log fed to a
            float flight node)
  goal DIR  the knowledge goal over a campaign's results (tools/campaign, campaigns/
            knowledge-albedo-3u.toml): sunlit RMS <= 2 deg, eclipse RMS <= 5 deg over the
            second orbit in at least 95 % of the runs (exit status 1 when not)
  rdip      the residual-dipole estimate against the plant's (scenario + torquer remanence),
            per axis, three orbits after POINTING began, star tracker and MEKF knowledge
  point     3U, full environment, 10 orbits: tilt over orbits 6-10 without and with the
            subtraction (and with four times the pointing gain), and the torque budget of the last five orbits (the plant's torques in
            the principal frame, the gravity-gradient stiffness and the static tilt the mean
            disturbance holds against it)

Figures come from plant.csv (the truth, 10 s rows) and the bus telemetry (OBC_ATT, OBC_EST);
at most 2 processes (the build machines have 2 cores).
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from adcs_consts import orbit_period_s  # noqa: E402
from argtypes import integer  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build/host/bin/adcs-sil")
REPLAY = os.path.join(ROOT, "build/host/bin/adcs-est-replay")
SCN = os.path.join(ROOT, "sim/scenarios/cubesat-3u.scn")
ORBIT_S = orbit_period_s(6878137.0)
W_O = 2 * math.pi / ORBIT_S
I_P = (0.0415, 0.0425, 0.0068)  # cubesat-3u.scn inertia_p_kgm2


def summary(text):
    out = {}
    for line in text.splitlines():
        k, _, v = line.partition(" ")
        out.setdefault(k, v)
    return out


def run(args, replay=None):
    """One adcs-sil run; returns its summary, plant.csv rows and (replay: the other number
    system on its bus log) the replay's summary."""
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([SIL, SCN, "--quiet", "--out", d] + [str(a) for a in args],
                           capture_output=True, text=True)
        s = summary(r.stdout)
        s["rc"] = r.returncode
        rows = list(csv.DictReader(open(os.path.join(d, "plant.csv"))))
        rep = {}
        if replay:
            rr = subprocess.run([REPLAY, os.path.join(d, "bus.log"), replay], capture_output=True, text=True)
            rep = summary(rr.stdout)
    return s, rows, rep


def pmap(jobs, calls):
    with cf.ThreadPoolExecutor(max_workers=jobs) as ex:
        return list(ex.map(lambda c: run(*c), calls))


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def knowledge_figures(rows):
    """TRIAD/CONVERGED times, error below 2 deg for good from, second-orbit RMS sunlit/eclipse."""
    t = [float(r["t_s"]) for r in rows]
    err = [float(r["know_err_deg"]) for r in rows]
    filt = [r["est_filter"] for r in rows]
    t_start = next((tt for tt, f in zip(t, filt) if f != "0"), -1.0)
    t_conv = next((tt for tt, f in zip(t, filt) if f == "2"), -1.0)
    good = -1.0
    for tt, e in zip(t, err):
        if e < 0.0 or e > 2.0:
            good = -1.0
        elif good < 0.0:
            good = tt
    o2 = [(float(r["sun_frac"]), e) for tt, r, e in zip(t, rows, err) if ORBIT_S <= tt < 2 * ORBIT_S and e >= 0.0]
    return {"start": t_start, "conv": t_conv, "good": good,
            "lit": rms([e for s, e in o2 if s >= 1.0]), "ecl": rms([e for s, e in o2 if s <= 0.0]),
            "max2": max([e for _, e in o2], default=float("nan"))}


# the first variant is the estimator without albedo at all: the plant's off and the onboard
# prediction off with it (est.alb = 0), so that the prediction does not subtract an albedo the
# plant does not make (README fig:est-loop and tests/py/test_est_sil.py's seed-1 figures)
VARIANTS = [("calibrated sun sensors, no albedo (plant and prediction)", ["--no-css-albedo", "--set", "est.alb=0"],
             "float"),
            ("CERES albedo, onboard prediction (the preset)", [], "float"),
            ("CERES albedo, prediction off", ["--set", "est.alb=0"], None),
            ("nominal sun sensor layout", ["--css-cal", "nominal"], None)]


def accuracy_call(seed, extra=(), rep="float"):
    """The arguments of one accuracy run (two orbits from seed's attitude and tumble)."""
    return (["--knowledge", "mekf", "--seed", seed, "--tumble", 10, "--orbits", 2] + list(extra), rep)


def accuracy_figures(res):
    """One run's figures: knowledge_figures and the float-vs-fixed replay's maximum."""
    summ, rows, rp = res
    k = knowledge_figures(rows)
    k["ff"] = float(rp.get("angle_max_deg", "nan")) if rp else float("nan")
    k["rc"] = summ["rc"]
    return k


def accuracy(a):
    seeds = list(range(1, a.seeds + 1))
    variants = VARIANTS
    calls = []
    for _, extra, rep in variants:
        for s in seeds:
            calls.append(accuracy_call(s, extra, rep))
    res = pmap(a.jobs, calls)
    if a.record:
        record_accuracy(a.record, seeds, [accuracy_figures(r) for r in res])
    print(f"3U preset, full environment, MEKF knowledge, fixed build; attitude uniform on SO(3) and a tumble "
          f"up to 10 deg/s from the seed; orbit {ORBIT_S:.0f} s; errors from OBC_ATT against the plant:\n")
    print("| sun sensors | seed | TRIAD [s] | CONVERGED [s] | error < 2 deg from [s] | 2nd orbit: sunlit RMS [deg] | "
          "eclipse RMS [deg] | max [deg] | float vs fixed, same data: max [deg] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    i = 0
    for name, _, rep in variants:
        agg = {"lit": [], "ecl": [], "good": [], "ff": []}
        for s in seeds:
            summ, rows, rp = res[i]
            i += 1
            k = knowledge_figures(rows)
            ff = float(rp.get("angle_max_deg", "nan")) if rep else float("nan")
            agg["lit"].append(k["lit"])
            agg["ecl"].append(k["ecl"])
            agg["good"].append(k["good"])
            agg["ff"].append(ff)
            print(f"| {name} | {s} | {k['start']:.0f} | {k['conv']:.0f} | {k['good']:.0f} | {k['lit']:.3f} | "
                  f"{k['ecl']:.3f} | {k['max2']:.2f} | {'' if math.isnan(ff) else f'{ff:.4f}'} |")
        within = sum(1 for g in agg["good"] if 0.0 <= g <= ORBIT_S)
        ffs = [x for x in agg["ff"] if not math.isnan(x)]
        print(f"| {name}: all | | | | {within}/{len(seeds)} within one orbit | worst {max(agg['lit']):.3f} | "
              f"worst {max(agg['ecl']):.3f} | | {('worst %.4f' % max(ffs)) if ffs else ''} |")


def record_accuracy(name, seeds, figs):
    """The README's figures (fig:est-loop) into build/results/NAME.json: the calibrated
    variant's worst over the seeds, the albedo variant's worst sunlit RMS, and the first seed's
    own figures (which tests/py/test_est_sil.py reruns and holds at their value)."""
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import figures  # noqa: E402
    n = len(seeds)
    cal, alb = figs[:n], figs[n:2 * n]
    assert all(f["rc"] == 0 for f in figs), [f["rc"] for f in figs]
    v = {"seeds": n, "orbit_s": round(ORBIT_S), "conv_max_s": max(f["conv"] for f in cal),
         "good_within_orbit": sum(1 for f in cal if 0.0 <= f["good"] <= ORBIT_S),
         "lit_worst_deg": max(f["lit"] for f in cal), "ecl_worst_deg": max(f["ecl"] for f in cal),
         "ff_worst_deg": max(f["ff"] for f in cal), "albedo_lit_worst_deg": max(f["lit"] for f in alb)}
    for key in ("start", "conv", "good", "lit", "ecl", "max2", "ff"):
        v[f"s1_{key}"] = cal[0][key]
    print(f"estimation: figures recorded in {figures.record(name, v)}")


def rdip(a):
    calls = [(["--knowledge", k, "--set", "est.rdip_on=1", "--orbits", a.orbits], None) for k in ("tracker", "mekf")]
    res = pmap(a.jobs, calls)
    print("3U preset, full environment, the residual dipole estimated in POINTING and subtracted; the truth is the")
    print("scenario's residual plus the torquer board's remanence; error per axis three orbits after POINTING "
          "began and at the end:\n")
    print("| knowledge | POINTING from [s] | truth [A m^2] | estimate at +3 orbits | error [%] | at the end | error [%] |")
    print("|---|---:|---|---|---|---|---|")
    for k, (s, rows, _) in zip(("star tracker", "MEKF"), res):
        tp = float(s["t_first_pointing_s"])
        truth = [float(s[f"m_res_true_{x}_Am2"]) for x in "xyz"]
        at = next((r for r in rows if float(r["t_s"]) >= tp + 3 * ORBIT_S), rows[-1])
        e3 = [float(at[f"m_res_est_{x}_Am2"]) for x in "xyz"]
        ee = [float(rows[-1][f"m_res_est_{x}_Am2"]) for x in "xyz"]
        fmt = lambda v: " ".join(f"{x:+.5f}" for x in v)  # noqa: E731
        pct = lambda v: " ".join(f"{100 * (x - t) / abs(t):+.1f}" for x, t in zip(v, truth))  # noqa: E731
        print(f"| {k} | {tp:.0f} | {fmt(truth)} | {fmt(e3)} (t = {float(at['t_s']):.0f} s) | {pct(e3)} | {fmt(ee)} | {pct(ee)} |")


def budget(rows, t0):
    """Mean and RMS of each source's torque in {p} after t0, and the static tilt of the mean."""
    sel = [r for r in rows if float(r["t_s"]) >= t0]
    out = {}
    for src in ("gg", "coil", "res", "aero", "srp"):
        v = [[float(r[f"n_{src}_p_{x}_Nm"]) for x in "xyz"] for r in sel]
        out[src] = ([sum(c[i] for c in v) / len(v) for i in range(3)], [rms([c[i] for c in v]) for i in range(3)])
    return out


def point(a):
    runs = [("star tracker, no subtraction", ["--knowledge", "tracker"]),
            ("star tracker, subtracted", ["--knowledge", "tracker", "--set", "est.rdip_on=1"]),
            ("MEKF, subtracted", ["--knowledge", "mekf", "--set", "est.rdip_on=1"]),
            ("MEKF, subtracted, float", ["--law", "adcs-float", "--knowledge", "mekf", "--set", "est.rdip_on=1"]),
            ("star tracker, subtracted, pointing gain x 4 (2e-4)", ["--knowledge", "tracker", "--set", "est.rdip_on=1",
                                                                    "--kpoint", 2e-4]),
            ("MEKF, subtracted, pointing gain x 4 (2e-4)", ["--knowledge", "mekf", "--set", "est.rdip_on=1",
                                                            "--kpoint", 2e-4])]
    res = pmap(a.jobs, [(args + ["--orbits", 10], None) for _, args in runs])
    print("3U preset (cubesat-3u.scn), full environment, 10 orbits, energy-based pointing; tilt of the minimum "
          "axis from the vertical over orbits 6-10 (plant.csv, 10 s rows):\n")
    print("| run | POINTING from [s] | tilt median [deg] | 90th percentile | max | knowledge error median [deg] |")
    print("|---|---:|---:|---:|---:|---:|")
    for (name, _), (s, rows, _) in zip(runs, res):
        last = [r for r in rows if float(r["t_s"]) >= 5 * ORBIT_S]
        tl = sorted(float(r["tilt_deg"]) for r in last)
        ke = sorted(float(r["know_err_deg"]) for r in last if float(r["know_err_deg"]) >= 0.0)
        print(f"| {name} | {float(s['t_first_pointing_s']):.0f} | {statistics.median(tl):.1f} | "
              f"{tl[int(0.9 * len(tl))]:.1f} | {tl[-1]:.1f} | {statistics.median(ke) if ke else float('nan'):.2f} |")
    b = budget(res[2][1], 5 * ORBIT_S)
    print("\nTorque budget of the MEKF run with the subtraction, orbits 6-10, principal frame [N m] (mean / RMS):\n")
    print("| source | mean x | mean y | mean z | RMS x | RMS y | RMS z |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    names = {"gg": "gravity gradient", "coil": "torquer (command + remanence)", "res": "residual dipole (scenario)",
             "aero": "aerodynamic", "srp": "solar pressure"}
    for k, (m, r) in b.items():
        print(f"| {names[k]} | " + " | ".join(f"{x:+.2e}" for x in m) + " | " + " | ".join(f"{x:.2e}" for x in r) + " |")
    kx = 4 * W_O ** 2 * (I_P[1] - I_P[2])  # roll about x_p (textbook 6.167, yaw decoupled)
    ky = 3 * W_O ** 2 * (I_P[0] - I_P[2])  # pitch about y_p (6.162)
    env = [b["aero"][0][i] + b["srp"][0][i] for i in range(2)]
    gg = [b["gg"][0][i] for i in range(2)]
    print(f"\nGravity-gradient stiffness: about x_p 4 w_o^2 (I_y - I_z) = {kx:.2e} N m/rad, about y_p "
          f"3 w_o^2 (I_x - I_z) = {ky:.2e} N m/rad (w_o = {W_O:.4e} rad/s). The mean aerodynamic + solar torque, "
          f"{env[0]:+.2e} / {env[1]:+.2e} N m about x_p / y_p, held by the gravity gradient alone is a static tilt "
          f"of {math.degrees(abs(env[0]) / kx):.1f} / {math.degrees(abs(env[1]) / ky):.1f} deg; the mean "
          f"gravity-gradient torque that balances it, {gg[0]:+.2e} / {gg[1]:+.2e} N m, is that tilt's "
          f"({math.degrees(abs(gg[0]) / kx):.1f} / {math.degrees(abs(gg[1]) / ky):.1f} deg). The energy law damps "
          f"rates: it has no stiffness of its own against a steady torque.")


GOAL_LIT_DEG, GOAL_ECL_DEG, GOAL_SHARE = 2.0, 5.0, 0.95


def goal_rows(rows):
    """The knowledge goal per campaign run (tools/campaign task rows): ok, valid knowledge over
    the second orbit (at least 99 % of its rows), sunlit RMS <= 2 deg and eclipse RMS <= 5 deg.
    Returns [(run_id, lit, ecl, valid, met)]."""
    out = []
    for r in rows:
        lit, ecl, val = r.get("know_lit_rms_deg"), r.get("know_ecl_rms_deg"), r.get("know_valid_share")
        met = (r.get("status") == "ok" and val is not None and val >= 0.99 and lit is not None and
               ecl is not None and lit <= GOAL_LIT_DEG and ecl <= GOAL_ECL_DEG)
        out.append((r.get("run_id"), lit, ecl, val, met))
    return out


def goal(a):
    """The knowledge goal over a campaign's results.parquet (tools/campaign, e.g.
    campaigns/knowledge-albedo-3u.toml); exit status 0 when at least 95 % of the runs meet it. A
    run that did not run (status not ok, no figures) counts against the goal. --record NAME: the
    figures into build/results/NAME.json (tools/figures.py), with the campaign's wall time."""
    import pyarrow.parquet as pq
    rows = pq.read_table(os.path.join(a.dir, "results.parquet")).to_pylist()
    g = goal_rows(rows)
    status = {r.get("run_id"): r.get("status") for r in rows}

    def f(x, spec):
        return format(x, spec) if isinstance(x, float) else "-"
    for rid, lit, ecl, val, met in g:
        print(f"run {rid}: sunlit RMS {f(lit, '.3f')} deg, eclipse RMS {f(ecl, '.3f')} deg, valid "
              f"{f(val, '.3f')}{'' if status[rid] == 'ok' else ' (' + str(status[rid]) + ')'}"
              f"{'' if met else '  NOT MET'}")
    n = sum(1 for x in g if x[4])
    lits = sorted(x[1] for x in g if isinstance(x[1], float) and x[1] == x[1])
    ecls = sorted(x[2] for x in g if isinstance(x[2], float) and x[2] == x[2])
    print(f"{n} of {len(g)} runs ({100.0 * n / max(len(g), 1):.0f} %) meet sunlit RMS <= {GOAL_LIT_DEG} deg and "
          f"eclipse RMS <= {GOAL_ECL_DEG} deg over the second orbit; sunlit RMS median "
          f"{statistics.median(lits):.3f} worst {lits[-1]:.3f} deg, eclipse median {statistics.median(ecls):.3f} "
          f"worst {ecls[-1]:.3f} deg")
    if a.record:
        meta = {}
        cj = os.path.join(a.dir, "campaign.json")
        if os.path.exists(cj):
            with open(cj) as fh:
                meta = json.load(fh)
        worst = max((x for x in g if isinstance(x[1], float)), key=lambda x: max(x[1], x[2]))
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        import figures
        print("estimation: figures recorded in " + figures.record(a.record, {
            "runs": len(g), "ran": sum(1 for x in g if status[x[0]] == "ok"), "met": n,
            "met_pct": round(100.0 * n / max(len(g), 1), 1),
            "lit_p50_deg": round(statistics.median(lits), 3), "lit_worst_deg": round(lits[-1], 3),
            "ecl_p50_deg": round(statistics.median(ecls), 3), "ecl_worst_deg": round(ecls[-1], 3),
            "worst_run": int(worst[0]), "wall_s": round(float(meta.get("wall_s", float("nan"))), 0),
            "workers": int(meta.get("workers", 0))}))
    return 0 if n >= GOAL_SHARE * len(g) else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["accuracy", "rdip", "point", "goal"])
    ap.add_argument("dir", nargs="?", help="goal: the campaign's results folder (build/campaign/NAME)")
    ap.add_argument("--jobs", type=integer(1, 2), default=2)
    ap.add_argument("--seeds", type=integer(1, 100), default=4)
    ap.add_argument("--orbits", type=integer(1, 100), default=8)
    ap.add_argument("--record", metavar="NAME", help="accuracy, goal: the figures into build/results/NAME.json")
    a = ap.parse_args()
    if a.what == "goal":
        if not a.dir:
            ap.error("goal: the campaign's results folder")
        sys.exit(goal(a))
    {"accuracy": accuracy, "rdip": rdip, "point": point}[a.what](a)


if __name__ == "__main__":
    main()
