#!/usr/bin/env python3
"""Campaign speed on this machine, measured in one run (tools/bench/90-campaign.sh):

- the one-orbit SIL run itself: run_one called directly in this process, no Dask (N runs);
- task overhead: the same N runs as Dask tasks on a LocalCluster of one worker, one after the
  other: (wall per task - wall per direct run) / wall per direct run; and the scheduler's own
  round trip, no-op tasks through the same worker;
- speed-up: the same N runs on one worker and on two (the machine's two cores): wall(1) / wall(2).

The runs are those of a campaign of 3U one-orbit runs (mission-3u's dispersions, 1 orbit), the
same run ids in every part, so every part does the same work. Times move with the machine's
load (other jobs share its two cores): the figures are ratios measured side by side, and the
load average is printed with them.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runner  # noqa: E402
import spec as spec_mod  # noqa: E402
import task  # noqa: E402


def noop(x):
    return x


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--record", metavar="NAME")
    a = ap.parse_args()
    from distributed import Client, LocalCluster
    sp = spec_mod.load(os.path.join(spec_mod.ROOT, "tools", "campaign", "campaigns", "mission-3u.toml"))
    sp["campaign"].pop("orbits")
    sp["campaign"]["orbits"] = 1.0
    plan = runner.Plan(sp)
    jobs = [plan.job(i) for i in range(a.runs)]
    send = [{k: v for k, v in j.items() if not k.startswith("_")} for j in jobs]
    load0 = os.getloadavg()[0]

    t0 = time.monotonic()
    direct = [task.run_one(j) for j in send]
    t_direct = (time.monotonic() - t0) / a.runs
    assert all(r["status"] == "ok" for r in direct), [r["reason"] for r in direct]

    walls = {}
    for n in (1, 2):
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                          memory_limit=0, silence_logs=40) as cl, Client(cl) as c:
            c.submit(noop, 0).result()  # the workers are up
            if n == 1:
                t0 = time.monotonic()
                for i in range(200):
                    c.submit(noop, i, pure=False).result()
                rt = (time.monotonic() - t0) / 200
            t0 = time.monotonic()
            rows = runner.execute(jobs, progress=False, client=c)
            walls[n] = time.monotonic() - t0
            assert all(r["status"] == "ok" for r in rows)
            # the same runs, the same results: Dask changes nothing of a run
            assert [r["plant_sha256"] for r in rows] == [r["plant_sha256"] for r in direct]
    per_task = walls[1] / a.runs
    overhead = (per_task - t_direct) / t_direct
    speedup = walls[1] / walls[2]
    load1 = os.getloadavg()[0]
    print(f"campaign: one-orbit 3U SIL run, direct: {t_direct:.2f} s wall ({a.runs} runs)")
    print(f"campaign: as Dask tasks on one worker: {per_task:.2f} s per run: task overhead "
          f"{100 * overhead:+.2f} % of a run (goal <= 5 %); scheduler round trip of a no-op task "
          f"{1e3 * rt:.1f} ms ({100 * rt / t_direct:.2f} % of a run)")
    print(f"campaign: {a.runs} runs on 1 worker {walls[1]:.1f} s, on 2 workers {walls[2]:.1f} s: "
          f"speed-up {speedup:.2f} (goal >= 1.8), load average {load0:.1f} -> {load1:.1f}, "
          f"{os.cpu_count()} CPUs ({_cpu()})")
    if a.record:
        sys.path.insert(0, os.path.join(spec_mod.ROOT, "tools"))
        import figures
        figures.record(a.record, {"run_direct_s": round(t_direct, 2), "task_overhead_pct": round(100 * overhead, 2),
                                  "noop_ms": round(1e3 * rt, 1), "noop_pct": round(100 * rt / t_direct, 2),
                                  "speedup": round(speedup, 2), "wall1_s": round(walls[1], 1),
                                  "wall2_s": round(walls[2], 1), "bench_runs": a.runs,
                                  "load_before": round(load0, 1), "load_after": round(load1, 1)})
    return 0


def _cpu():
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "?"


if __name__ == "__main__":
    sys.exit(main())
