"""Real-time HIL deadlines (tools/bench/82-realtime.sh): the same real-time session four times,
idle and with the cores loaded (LOADERS CPU-bound processes started here beside it), each
without and with the real-time class (hil/session --rt-prio P --rt-mlock: SCHED_FIFO and
mlockall for the plant and the logger, and inside User-Mode Linux the host's SCHED_FIFO for the
UML process, RLIMIT_RTTIME-bounded), printed side by side: cycle-start lateness p50 / p99 /
max, the budget breaks (start, boards' reply, command; hil_session.rt_deadlines at the default
budgets), cycles a whole period late, the verdict, and the host's load before each run.

    .venv/bin/python tools/bench/realtime.py [--duration-s S] [--loaders N] [--prio P]
                                             [--cases idle,idle-rt,load,load-rt]

Prints figures; never fails on a time (it fails only when a session could not run at all).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import stats_file  # noqa: E402


stats = stats_file.values  # the nodes' "name value" files


def run(case, dur, prio, loaders, tmp):
    out = os.path.join(tmp, case)
    cmd = [os.path.join(ROOT, "hil", "session"), SCN, "--real-time", "--law", "bdot", "--seed",
           "1", "--duration-s", str(dur), "--no-report", "--progress-s", "0", "--out", out]
    if case.endswith("-rt"):
        cmd += ["--rt-prio", str(prio), "--rt-mlock"]
    load = []
    if case.startswith("load"):
        # CPU-bound processes, one a core by default; stopped by their own ids below
        load = [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(loaders)]
        time.sleep(1.0)
    before = os.getloadavg()
    t0 = time.monotonic()
    try:
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    finally:
        for p in load:
            p.kill()
            p.wait()
    wall = time.monotonic() - t0
    sj = os.path.join(out, "session.json")
    if not os.path.exists(sj):
        sys.exit(f"{case}: the session did not run: {r.stderr[-2000:]}")
    s = json.load(open(sj))
    ps = stats(os.path.join(out, "plant-stats.txt"))
    d = s.get("deadlines") or {}
    return {"case": case, "load_before": before[0], "wall_s": wall, "ok": s["ok"],
            "why": s["why_not_ok"], "p50": ps.get("cycle_late_p50_us"),
            "p99": ps.get("cycle_late_p99_us"), "max": ps.get("cycle_late_max_us"),
            "cycles": d.get("start_late", {}).get("n"),
            "start_breaks": d.get("start_late", {}).get("breaks"),
            "reply_breaks": d.get("reply", {}).get("breaks"),
            "reply_worst": d.get("reply", {}).get("worst_us"),
            "cmd_breaks": d.get("cmd_late", {}).get("breaks"),
            "whole": d.get("whole_cycle_late"), "sched": ps.get("rt_sched"),
            "mlock": ps.get("rt_mlock"), "host_rt": (s.get("bus") or {}).get("host_rt"),
            "bus": (s.get("bus") or {}).get("mode"),
            "throttle": (s.get("host_check") or {}).get("rt_throttle")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration-s", type=float, default=float(os.environ.get("RT_BENCH_S", 600)))
    ap.add_argument("--loaders", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--prio", type=int, default=50)
    ap.add_argument("--cases", default="idle,idle-rt,load,load-rt")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for case in a.cases.split(","):
            rows.append(run(case, a.duration_s, a.prio, a.loaders, tmp))
            r = rows[-1]
            print(f"  {case}: done, load before {r['load_before']:.1f}, "
                  f"verdict {'ok' if r['ok'] else 'not ok'}", flush=True)
    print(f"real time, {a.duration_s:.0f} s simulated a session (ctrl-detumble-3u, B-dot, 10 Hz), "
          f"bus {rows[0]['bus']}, RT class SCHED_FIFO {a.prio} + mlockall, load: "
          f"{a.loaders} CPU-bound processes; kernel RT throttling {rows[0]['throttle']}")
    print("| case | host load before | sched (plant) | host class of UML | cycle start late "
          "p50 / p99 / max [us] | start breaks (> 10 ms) | reply breaks (> 20 ms), worst [us] "
          "| command breaks (> 10 ms late) | cycles a whole period late | verdict |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        hr = r["host_rt"]
        hrs = ("fifo %d" % hr["asked"] if hr and hr.get("applied") else
               f"refused: {hr.get('why')}" if hr else "other")
        print(f"| {r['case']} | {r['load_before']:.1f} | {r['sched']} | {hrs} | {r['p50']} / "
              f"{r['p99']} / {r['max']} | {r['start_breaks']} of {r['cycles']} | "
              f"{r['reply_breaks']}, {r['reply_worst']} | {r['cmd_breaks']} | {r['whole']} | "
              f"{'ok' if r['ok'] else 'not ok'} |")
    for r in rows:
        if not r["ok"]:
            print(f"  {r['case']}: " + "; ".join(r["why"])[:600])


if __name__ == "__main__":
    main()
