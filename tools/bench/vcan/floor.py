"""The floor of a lock-step HIL cycle on this bus (run inside it by tools/bench/78-hil-floor.sh):

1. the cost of one system call and one clock read here (inside User-Mode Linux a system call is
   traced by the UML kernel: tens of microseconds on one host, a few on another);
2. the cost of one hop pair of the barrier, measured as the session makes it: a burst of frames
   in one batched send, the answer in one batched receive (adcs-hop ping/echo);
3. a short lock-step session (plant, flight node, batch logger) under strace -c: system calls
   per control cycle for each process, and the context switches each one reports (getrusage);
4. the cycle's work without the bus: adcs-sil over the same scenario in this guest;
5. the same session without strace: the measured cycle time; the floor per cycle is the hop
   pairs per cycle x a hop pair, and beside it that plus the work (on one virtual CPU nothing
   overlaps: the two-tick / grants ratio can be at most the ratio of those floors).

Each for the two-tick barrier (--grants off) and with time grants (the default), in this run:
the untraced sessions alternate (two-tick, grants, two-tick, grants, ...: HIL_FLOOR_REPS pairs,
default 4), the ratio of each pair is printed with their median, and the fastest of each mode
gives its measured cycle, so that a change of the host's load falls on both; the hop pairs and
the work are measured again before each pair, their medians give the floor.

Prints "name value" lines; never fails on a time. `floor.py OUT --pieces` measures the hop
pairs and the work alone (tools/bench/80-hil.sh, between its sessions).
"""
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
BIN = os.path.join(ROOT, "build", "host", "bin")
SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
DUR_S = float(os.environ.get("HIL_FLOOR_S", "120"))
OUT = sys.argv[1]


def stats(path):
    out = {}
    for line in open(path, encoding="utf-8"):
        k, _, v = line.strip().partition(" ")
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = v
    return out


def strace_total(path):
    """The total number of system calls strace -c counted (its "total" line)."""
    for line in open(path, encoding="utf-8"):
        p = line.split()
        if p and p[-1] == "total":
            return int(p[3])  # % time, seconds, usecs/call, calls, [errors], total
    return 0


def session(out, traced, grants=True):
    os.makedirs(out, exist_ok=True)
    wrap = (lambda name: ["strace", "-c", "-f", "-o", os.path.join(out, f"strace-{name}.txt")]) if traced \
        else (lambda name: [])
    log = subprocess.Popen(wrap("logger") + [os.path.join(BIN, "adcs-canlog"), "--out", "/dev/shm/floor.log",
                                              "--rcvbuf", str(64 << 20)], stderr=subprocess.PIPE, text=True,
                           start_new_session=True)
    assert "ready" in log.stderr.readline()
    fsw = subprocess.Popen(wrap("fsw") + [os.path.join(BIN, "adcs-fsw"), "--stats", os.path.join(out, "fsw-stats.txt")],
                           stderr=subprocess.PIPE, text=True, start_new_session=True)
    assert "ready" in fsw.stderr.readline()
    t0 = time.monotonic()
    rc = subprocess.run(wrap("plant") + [os.path.join(BIN, "adcs-plant"), SCN, "--law", "adcs", "--seed", "1",
                        "--duration-s", f"{DUR_S:.6f}", "--out", out, "--progress-s", "0"]
                        + ([] if grants else ["--grants", "off"])).returncode
    wall = time.monotonic() - t0
    import signal
    for p in (fsw, log):  # the program and its strace, one process group each
        os.killpg(p.pid, signal.SIGTERM)
    try:
        fsw.wait(30)
    except subprocess.TimeoutExpired:
        fsw.kill()
    err = log.communicate(timeout=30)[1]
    os.remove("/dev/shm/floor.log")
    m = re.search(r"ctx_voluntary (\d+) ctx_involuntary (\d+)", err)
    return rc, wall, stats(os.path.join(out, "plant-stats.txt")), stats(os.path.join(out, "fsw-stats.txt")), \
        (int(m[1]), int(m[2])) if m else (0, 0)


def hop(k_in, k_out, n=2000):
    """One hop pair as the session makes it: k_in frames in one batched send, k_out back [us]."""
    echo = subprocess.Popen([os.path.join(BIN, "adcs-hop"), "echo", "vcan0", str(n), str(k_in), str(k_out)],
                            stderr=subprocess.PIPE, text=True)
    assert "ready" in echo.stderr.readline()
    r = subprocess.run([os.path.join(BIN, "adcs-hop"), "ping", "vcan0", str(n), str(k_in), str(k_out)],
                       capture_output=True, text=True)
    echo.wait(30)
    m = re.search(r"us_per_round ([0-9.]+).*recv_calls_per_round ([0-9.]+)", r.stdout)
    return float(m[1]), float(m[2])


def work():
    """The cycle's work without the bus: adcs-sil (plant, boards, bus model, the same flight
    node in the process, bus.log and plant.csv) over the sessions' scenario, in this guest [us a
    cycle]: a 10 s run's time taken from a full one's, so that the program's start-up (exec and
    page faults, dear inside User-Mode Linux) is not spread over the cycles; the fastest of three
    of each, the least disturbed by the host's other work (a floor, not a typical time)."""
    def sil(dur_s):
        t0 = time.monotonic()
        r = subprocess.run([os.path.join(BIN, "adcs-sil"), SCN, "--law", "adcs", "--seed", "1", "--duration-s",
                            f"{dur_s:.6f}", "--out", os.path.join(OUT, "sil"), "--quiet"], capture_output=True,
                           text=True)
        return time.monotonic() - t0, float(re.search(r"^cycles (\d+)", r.stdout, re.M)[1])
    runs = [(sil(10.0), sil(DUR_S)) for _ in range(3)]
    (w0, c0), (w1, c1) = min(r[0] for r in runs), min(r[1] for r in runs)
    return max(0.0, (w1 - w0) / (c1 - c0) * 1e6)


def median(xs):
    xs = sorted(xs)
    return (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2]) / 2


def main():
    r = subprocess.run([os.path.join(BIN, "adcs-hop"), "syscall", "20000"], capture_output=True, text=True)
    m = re.search(r"us_per_syscall ([0-9.]+) us_per_clock_read ([0-9.]+)", r.stdout)
    sys_us, clk_us = float(m[1]), float(m[2])
    print(f"system call {sys_us:.1f} us, clock read {clk_us:.1f} us")
    # a hop pair of the two-tick cycle: 4 frames to the flight node, 3 back (a command phase:
    # measurements and the tick in, MTQ_CMD + OBC_TLM + OBC_ATT out); of a granted cycle: the
    # whole cycle's burst in (the torquer's telemetry, the tick reached, the boards' answers to
    # SYNC, the command-phase tick), the command phase and the next SYNC back
    rt_us, calls = hop(4, 3)
    print(f"hop pair (4 frames in, 3 back, batched, stamps off): {rt_us:.0f} us per round trip, "
          f"{calls:.2f} receive calls per round on the sending side")
    rt_g_us, calls = hop(6, 5)
    print(f"hop pair (6 frames in, 5 back: a granted cycle's): {rt_g_us:.0f} us per round trip, "
          f"{calls:.2f} receive calls per round on the sending side")
    w_us = work()
    print(f"the cycle's work without the bus (adcs-sil, the same scenario, in this guest): {w_us:.0f} us a cycle")
    res = {}
    for mode, grants in (("two-tick", False), ("grants", True)):
        rc, wall, ps, fs, lg = session(os.path.join(OUT, f"traced-{mode}"), True, grants)
        cycles = ps["cycles"]
        calls = {k: strace_total(os.path.join(OUT, f"traced-{mode}", f"strace-{k}.txt"))
                 for k in ("plant", "fsw", "logger")}
        res[mode] = {"calls": calls, "hop_us": [], "work_us": [], "runs": []}
        print(f"{mode}: per control cycle ({int(cycles)} cycles, {ps['exchanges'] / cycles:.2f} "
              f"exchanges = hop pairs): " + ", ".join(f"{k} {v / cycles:.2f} system calls" for k, v in calls.items()))
    # the floor's pieces are measured again before every pair of sessions, so that the host's
    # load, which moves a hop pair by 2-4 x within minutes, falls on the floor and on the
    # sessions alike; the floor of a pair is the median of its pieces
    reps = int(os.environ.get("HIL_FLOOR_REPS", "4"))
    for rep in range(reps):
        h2, hg, w = hop(4, 3)[0], hop(6, 5)[0], work()
        for mode, grants, h in (("two-tick", False, h2), ("grants", True, hg)):
            rc, wall, ps, fs, lg = session(os.path.join(OUT, f"plain-{mode}-{rep}"), False, grants)
            res[mode]["runs"].append((ps["wall_s"] / ps["cycles"] * 1e6, rc, ps, fs, lg))
            res[mode]["hop_us"].append(h)
            res[mode]["work_us"].append(w)
    for mode in ("two-tick", "grants"):
        r = res[mode]
        cycle_us, rc, ps, fs, lg = min(r["runs"], key=lambda x: x[0])
        cycles = ps["cycles"]
        hops = ps["exchanges"] / cycles
        hop_us, work_us = median(r["hop_us"]), median(r["work_us"])
        floor_hops = hops * hop_us
        floor_calls = sum(r["calls"].values()) / cycles * sys_us
        med_us = median([x[0] for x in r["runs"]])
        r.update(cycle_us=cycle_us, med_us=med_us, floor=floor_hops, floor_w=floor_hops + work_us, hops=hops)
        print(f"{mode}: context switches per cycle: plant {ps.get('ctx_voluntary', 0) / cycles:.2f} "
              f"+ {ps.get('ctx_involuntary', 0) / cycles:.2f} involuntary, flight "
              f"{fs.get('ctx_voluntary', 0) / cycles:.2f} + {fs.get('ctx_involuntary', 0) / cycles:.2f}, "
              f"logger {lg[0] / cycles:.3f} + {lg[1] / cycles:.3f}")
        startup = ps.get("exchanges_startup", 0)
        print(f"{mode}: hop pairs per cycle {hops:.2f}: {startup:.0f} exchanges of the start-up (the boot, the "
              f"parameters' SDO upload, a round trip a request), then {(ps['exchanges'] - startup) / cycles:.3f} a "
              f"cycle ({ps['exchanges'] - startup:.0f} over {cycles:.0f} cycles: the first cycle ungranted, the last drain)")
        print(f"{mode}: hop pairs per cycle {hops:.2f}; floor per cycle {hops:.2f} x {hop_us:.0f} us = "
              f"{floor_hops:.0f} us (the round trips alone), + the work {work_us:.0f} us = {floor_hops + work_us:.0f} us; "
              f"all system calls x {sys_us:.1f} us = {floor_calls:.0f} us; measured cycle {cycle_us:.0f} us "
              f"fastest, {med_us:.0f} us median ({0.1e6 / cycle_us:.1f} x real time; of "
              f"{', '.join(f'{x[0]:.0f}' for x in r['runs'])} us; plant exit {rc}); measured / floor "
              f"{cycle_us / max(floor_hops, 1):.2f} (round trips), {cycle_us / max(floor_hops + work_us, 1):.2f} "
              f"(round trips + work)")
    a, b = res["two-tick"], res["grants"]
    pairs = sorted(x[0] / y[0] for x, y in zip(a["runs"], b["runs"]))
    print(f"grants against the two-tick barrier, this run: hop pairs per cycle {a['hops']:.2f} -> "
          f"{b['hops']:.2f}, floor {a['floor']:.0f} -> {b['floor']:.0f} us (+ the work: {a['floor_w']:.0f} -> "
          f"{b['floor_w']:.0f} us, a ratio of {a['floor_w'] / b['floor_w']:.2f} at most), measured cycle "
          f"{a['cycle_us']:.0f} -> {b['cycle_us']:.0f} us (fastest of each): "
          f"{a['cycle_us'] / b['cycle_us']:.2f} x faster; pair by pair "
          f"{', '.join(f'{r:.2f}' for r in pairs)} (median {median(pairs):.2f})")


def pieces():
    """The floor's pieces alone, for tools/bench/80-hil.sh between its sessions: "name value"
    lines (a hop pair of each barrier's cycle and the cycle's work without the bus, us)."""
    os.makedirs(OUT, exist_ok=True)
    print(f"hop_two_tick_us {hop(4, 3)[0]:.1f}")
    print(f"hop_grants_us {hop(6, 5)[0]:.1f}")
    print(f"work_us {work():.1f}")


if __name__ == "__main__":
    if sys.argv[2:] == ["--pieces"]:
        pieces()
    else:
        main()
