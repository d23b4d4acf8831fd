#!/usr/bin/env python3
"""Campaigns of pointing laws side by side: per run, the tilt of the minimum axis from the
vertical over the last orbits (timeseries.parquet of tools/campaign, 10 s rows), and the goal
of the 3U without a boom (fsw/ctrl/README.md "Tilt hold"): median <= 5 deg and 95th percentile
<= 10 deg over orbits 6-10 in at least 90 % of the runs.

Usage: tools/ctrl/tilt_campaign.py DIR [DIR ...] [--from-orbit 5] [--median 5] [--p95 10]
                                   [--share 0.9] [--json OUT]

Each DIR is a campaign's output (build/campaign/NAME). Runs are matched by id; a run that is
not ok counts as missing the goal. Exit 0 when the last DIR meets the goal, 1 when not.
"""
import argparse
import json
import os
import sys

import numpy as np
import pyarrow.parquet as pq


def figures(d, from_orbit):
    meta = json.load(open(os.path.join(d, "campaign.json")))
    orbit_s = meta["orbit_s"]
    res = pq.read_table(os.path.join(d, "results.parquet"), columns=["run_id", "status"]).to_pandas()
    ts = pq.read_table(os.path.join(d, "timeseries.parquet"), columns=["run_id", "t_s", "tilt_deg"]).to_pandas()
    out = {}
    for rid, status in zip(res["run_id"], res["status"]):
        x = ts[(ts["run_id"] == rid) & (ts["t_s"] >= from_orbit * orbit_s)]["tilt_deg"].to_numpy()
        if status != "ok" or len(x) == 0:
            out[int(rid)] = None
            continue
        out[int(rid)] = (float(np.median(x)), float(np.percentile(x, 95)), float(np.max(x)))
    name = meta.get("campaign", {}).get("name") or os.path.basename(os.path.normpath(d))
    return name, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--from-orbit", type=float, default=5.0, help="figures from this many orbits on")
    ap.add_argument("--median", type=float, default=5.0)
    ap.add_argument("--p95", type=float, default=10.0)
    ap.add_argument("--share", type=float, default=0.9)
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args()
    camps = [figures(d, a.from_orbit) for d in a.dirs]
    ids = sorted(set().union(*(set(f) for _, f in camps)))
    print(f"tilt over orbits {a.from_orbit:g}+ [deg]: median / p95 / max per run; goal: median <= {a.median:g} "
          f"and p95 <= {a.p95:g}\n")
    print("| run | " + " | ".join(n for n, _ in camps) + " |")
    print("|---:|" + "---|" * len(camps))
    ok = {n: 0 for n, _ in camps}
    for i in ids:
        cells = []
        for n, f in camps:
            v = f.get(i)
            if v is None:
                cells.append("not ok")
                continue
            good = v[0] <= a.median and v[1] <= a.p95
            ok[n] += good
            cells.append(f"{v[0]:.2f} / {v[1]:.2f} / {v[2]:.1f}{' *' if good else ''}")
        print(f"| {i} | " + " | ".join(cells) + " |")
    summary = {}
    for n, f in camps:
        vals = [v for v in f.values() if v is not None]
        med = [v[0] for v in vals]
        summary[n] = {"runs": len(f), "goal_runs": ok[n], "goal_share": ok[n] / len(f) if f else 0.0,
                      "median_of_medians_deg": float(np.median(med)) if med else float("nan"),
                      "worst_median_deg": max(med) if med else float("nan"),
                      "worst_p95_deg": max(v[1] for v in vals) if vals else float("nan")}
        print(f"\n{n}: {ok[n]} of {len(f)} runs meet the goal ({100 * summary[n]['goal_share']:.0f} %, "
              f"needed {100 * a.share:.0f} %); median of the run medians {summary[n]['median_of_medians_deg']:.2f} deg, "
              f"worst run median {summary[n]['worst_median_deg']:.2f}, worst p95 {summary[n]['worst_p95_deg']:.2f}")
    print("\n(* the run meets the goal)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"from_orbit": a.from_orbit, "goal": [a.median, a.p95, a.share],
                       "runs": {n: {str(k): v for k, v in f.items()} for n, f in camps}, "summary": summary}, f,
                      indent=1)
    last = camps[-1][0]
    sys.exit(0 if summary[last]["goal_share"] >= a.share else 1)


if __name__ == "__main__":
    main()
