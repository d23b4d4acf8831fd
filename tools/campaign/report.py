"""The report of a campaign: figures (a dict, what the README and the tests hold) and
report/report.md with three plots: the CDF of the detumble time, the pointing error
percentiles per orbit, the outcome against the most influential dispersion (largest |Spearman
rank correlation|).

Definitions (the columns of results.parquet, tools/campaign/task.py):
- detumble time: out_t_below_1deg_s, the first time the body rate stays below 1 deg/s
  (hil/harness; -1: never), and the time to each mode out_t_first_{detumble,pointing}_s;
- pointing error: the tilt of the minimum axis from the LVLH vertical (plant.csv tilt_deg),
  per orbit p50 / p95 / max of each run; the per-orbit percentiles over runs are of each run's
  p95 (the error a run stays within 95 % of that orbit);
- knowledge error: out_know_err_max_deg over the run, know_orbit<k>_p95_deg per orbit.
"""
import math
import os

import numpy as np


def _never_last(x):
    """Times with -1 (never) or NaN as +inf, for ranks and CDFs."""
    x = np.asarray(x, dtype=float)
    return np.where((x < 0) | ~np.isfinite(x), np.inf, x)


def spearman(x, y):
    """Spearman's rank correlation (average ranks for ties), NaN when either is constant."""
    def ranks(v):
        order = np.argsort(v, kind="mergesort")
        r = np.empty(len(v))
        sv = np.asarray(v)[order]
        i = 0
        while i < len(v):
            j = i
            while j + 1 < len(v) and sv[j + 1] == sv[i]:
                j += 1
            r[order[i:j + 1]] = 0.5 * (i + j)
            i = j + 1
        return r
    rx, ry = ranks(np.asarray(x, float)), ranks(np.asarray(y, float))
    if np.std(rx) == 0 or np.std(ry) == 0:
        return float("nan")
    return float(np.corrcoef(rx, ry)[0, 1])


def influence(df, outcome):
    """[(|rho|, rho, input column)] for every dispersed input, largest first."""
    y = _never_last(df[outcome].to_numpy())
    y = np.where(np.isinf(y), np.nanmax(np.where(np.isinf(y), np.nan, y), initial=0.0) * 2 + 1, y)
    out = []
    for c in df.columns:
        if c.startswith("in_") and not c.endswith(("_q0", "_q1", "_q2", "_q3")) and "_axis_" not in c:
            rho = spearman(df[c].to_numpy(float), y)
            if math.isfinite(rho):
                out.append((abs(rho), rho, c))
    return sorted(out, reverse=True)


def figures(df, orbit_s):
    """The campaign's figures: counts by status, detumble and mode times, pointing and
    knowledge statistics (over the runs that ran: status ok)."""
    ok = df[df["status"] == "ok"]
    f = {"runs": int(len(df)), "ok": int(len(ok))}
    for s in ("failed", "invalid", "crash", "timeout", "error"):
        f[s] = int((df["status"] == s).sum())
    if len(ok) == 0:
        return f
    n_orb = int(ok["orbits_seen"].max())
    if "out_t_below_1deg_s" in ok:
        t = _never_last(ok["out_t_below_1deg_s"])
        fin = t[np.isfinite(t)]
        f["detumbled"] = int(len(fin))
        for k in range(1, n_orb + 1):
            f[f"detumbled_within_{k}_orbits"] = int(np.sum(t <= k * orbit_s))
        if len(fin):
            f["detumble_p50_s"] = float(np.percentile(fin, 50))
            f["detumble_p90_s"] = float(np.percentile(fin, 90))
            f["detumble_max_s"] = float(fin.max())
    if "out_t_first_pointing_s" in ok:
        tp = _never_last(ok["out_t_first_pointing_s"])
        for k in range(1, n_orb + 1):
            f[f"pointing_within_{k}_orbits"] = int(np.sum(tp <= k * orbit_s))
        fin = tp[np.isfinite(tp)]
        if len(fin):
            f["pointing_p50_s"] = float(np.percentile(fin, 50))
            f["pointing_max_s"] = float(fin.max())
    last = f"tilt_orbit{n_orb}_p95_deg"
    if last in ok:
        f["last_orbit"] = n_orb
        f["tilt_last_orbit_p95_median_deg"] = float(np.nanmedian(ok[last]))
        f["tilt_last_orbit_p95_worst_deg"] = float(np.nanmax(ok[last]))
    if "out_know_err_max_deg" in ok:
        f["know_err_max_p95_deg"] = float(np.percentile(ok["out_know_err_max_deg"], 95))
        f["know_err_max_worst_deg"] = float(ok["out_know_err_max_deg"].max())
    if "truth_principal_axes_deg" in ok:
        # the harness's knowledge error compares the onboard body attitude with the principal
        # frame's: it includes this angle (tools/campaign/README.md)
        f["principal_axes_max_deg"] = float(ok["truth_principal_axes_deg"].max())
        f["principal_axes_p95_deg"] = float(np.percentile(ok["truth_principal_axes_deg"], 95))
    for c in ("out_lockstep_misses", "out_core_errors", "out_law_errors", "out_fallbacks"):
        if c in ok:
            f[c[4:]] = int(ok[c].sum())
    f["wall_per_run_s"] = float(ok["wall_s"].mean())
    return f


def make(df, orbit_s, out_dir, title="campaign", meta=None):
    """Writes out_dir/report/{report.md, cdf_detumble.png, pointing_per_orbit.png,
    influence.png}; returns (figures, path of report.md)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rep = os.path.join(out_dir, "report")
    os.makedirs(rep, exist_ok=True)
    fig = figures(df, orbit_s)
    ok = df[df["status"] == "ok"]
    md = [f"# Campaign {title}", ""]
    if meta:
        c = meta["campaign"]
        md += [f"{c.get('description', '')}".strip(), "",
               f"- file `{os.path.relpath(meta['file'], start=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))}`, "
               f"campaign seed {c['seed']}, {c['runs']} runs of {meta['duration_s']:.0f} s "
               f"({meta['duration_s'] / orbit_s:.2f} orbits), law {c['law']}, mode {c['mode']}, "
               f"flight parameters {c['flight']}",
               f"- {meta['workers']} workers ({meta['scheduler']}), wall {meta['wall_s']:.1f} s, "
               f"host {meta['host']}, git {meta['git'][:12]}", ""]
    md += ["| status | runs |", "|---|---:|"]
    md += [f"| {s} | {fig.get(s, 0)} |" for s in ("ok", "failed", "invalid", "crash", "timeout", "error")]
    bad = df[df["status"] != "ok"]
    if len(bad):
        md += ["", "Runs not ok (rerun one alone: `tools/campaign/cli.py rerun DIR ID`):", "",
               "| run | status | reason |", "|---:|---|---|"]
        md += [f"| {int(r.run_id)} | {r.status} | {str(r.reason)[:160]} |" for r in bad.itertuples()]
    md += ["", "| figure | value |", "|---|---:|"]
    md += [f"| {k} | {v:.4g} |" if isinstance(v, float) else f"| {k} | {v} |" for k, v in fig.items()]

    if len(ok) and "out_t_below_1deg_s" in ok:
        t = np.sort(_never_last(ok["out_t_below_1deg_s"]))
        fin = t[np.isfinite(t)]
        plt.figure(figsize=(6, 4))
        if len(fin):
            plt.step(fin, np.arange(1, len(fin) + 1) / len(t), where="post")
        plt.xlabel("time to stay below 1 deg/s [s]")
        plt.ylabel("fraction of runs")
        plt.ylim(0, 1.02)
        plt.grid(alpha=0.3)
        plt.title(f"detumble time CDF ({len(fin)} of {len(t)} runs detumbled)")
        plt.tight_layout()
        plt.savefig(os.path.join(rep, "cdf_detumble.png"), dpi=100)
        plt.close()
        md += ["", "![detumble time CDF](cdf_detumble.png)"]
    if len(ok):
        n_orb = int(ok["orbits_seen"].max())
        ks = [k for k in range(1, n_orb + 1) if f"tilt_orbit{k}_p95_deg" in ok]
        if ks:
            plt.figure(figsize=(6, 4))
            for q, st in ((50, "-o"), (90, "-s"), (100, "-^")):
                ys = [np.nanpercentile(ok[f"tilt_orbit{k}_p95_deg"], q) for k in ks]
                plt.plot(ks, ys, st, label=f"{'max' if q == 100 else f'p{q}'} over runs")
            plt.xlabel("orbit")
            plt.ylabel("pointing error, each run's p95 in the orbit [deg]")
            plt.xticks(ks)
            plt.grid(alpha=0.3)
            plt.legend()
            plt.title("pointing error per orbit (tilt of the minimum axis)")
            plt.tight_layout()
            plt.savefig(os.path.join(rep, "pointing_per_orbit.png"), dpi=100)
            plt.close()
            md += ["", "![pointing error per orbit](pointing_per_orbit.png)", "",
                   "| orbit | p50 [deg] | p90 [deg] | max [deg] |", "|---:|---:|---:|---:|"]
            for k in ks:
                v = ok[f"tilt_orbit{k}_p95_deg"]
                md.append(f"| {k} | {np.nanpercentile(v, 50):.2f} | {np.nanpercentile(v, 90):.2f} | "
                          f"{np.nanmax(v):.2f} |")
        outcome = "out_t_below_1deg_s" if fig.get("detumbled") else "out_tilt_end_deg"
        if outcome in ok and len(ok) >= 3:
            inf = influence(ok, outcome)
            if inf:
                _, rho, col = inf[0]
                y = ok[outcome].to_numpy(float)
                never = y < 0
                plt.figure(figsize=(6, 4))
                plt.scatter(ok[col][~never], y[~never], s=14, label="runs")
                if never.any():
                    top = np.nanmax(np.where(never, np.nan, y), initial=0.0) * 1.1 + 1
                    plt.scatter(ok[col][never], np.full(never.sum(), top), marker="x", c="r",
                                label="never (plotted at the top)")
                plt.xlabel(col)
                plt.ylabel(outcome)
                plt.grid(alpha=0.3)
                plt.legend()
                plt.title(f"most influential dispersion: Spearman rho = {rho:+.2f}")
                plt.tight_layout()
                plt.savefig(os.path.join(rep, "influence.png"), dpi=100)
                plt.close()
                fig["most_influential"] = col
                fig["most_influential_rho"] = rho
                md += ["", f"![{outcome} against {col}](influence.png)", "",
                       f"Rank correlation of {outcome} with each dispersed input:", "",
                       "| input | Spearman rho |", "|---|---:|"]
                md += [f"| {c} | {r:+.3f} |" for _, r, c in inf[:12]]
    path = os.path.join(rep, "report.md")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(md) + "\n")
    return fig, path
