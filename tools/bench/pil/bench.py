"""Processor-in-the-loop figures (tools/bench/85-pil.sh). Prints one line per figure
and records them in build/results/pil.json (tools/figures.py).

1. Flash and RAM of both flight images against the budget (64 KiB, 16 KiB with the stack).
2. The link, node pre-operational, for each way of QEMU's UART to the guest's line
   (pil.HOST_WAYS): SDO round trips (one frame to the image and its answer, one at a time),
   and the cost per frame of a burst (frames sent at once, timed until the image took them
   all); C<->C round trips on vcan0 (the Linux port, adcs-canport) in the same boot as the
   reference.
3. Lock-step sessions of the main job's scenario and options (hil/hil.mk: ctrl-detumble-3u,
   seed 1, the ADCS application) of PIL_SESSION_S simulated seconds (default 300): the host
   fixed-point node, then the cm3 image the default way, in the same run: speed of each (the
   steady state, from the logger's stamps of the first and last SYNC, and the plant's own
   count, start-up included), their ratio, whether the bus logs are equal; the target's
   figures (instructions per control cycle, CPU load at 48 MHz, stack high-water mark, the
   watchdog). The other ways for PIL_OTHER_S seconds (default 60; 0 skips them).
4. The floor: the bytes the link carries per control cycle, each way, times the cost per byte
   of the burst (2.), against the speed measured.
Both boards of the mcu port side by side in the same run (pil.BOARDS: mps2-an385, whose CMSDK
UART holds one byte, and lm3s6965evb, a PL011 with 16-entry FIFOs): their images' sizes, QEMU
alone on each way, a lock-step session of each beside the host node's, each one's floor. The
UML link figures (2.) are mps2-an385's.

Wall-clock figures on a shared machine: indicative (the load average is printed with them);
it fails only if it cannot measure.
"""

import json
import os
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import figures  # noqa: E402
import hil_session  # noqa: E402
import elf32  # noqa: E402
import pil  # noqa: E402
import qmp  # noqa: E402
import stats_file  # noqa: E402
import vcanrun  # noqa: E402

CM3 = os.path.join(ROOT, "build", "cm3", "bin")
IMAGES = {"fixed": os.path.join(CM3, "adcs-fsw-fixed.elf"),
          "float": os.path.join(CM3, "adcs-fsw-float.elf")}
BOARDS = pil.BOARDS
OTHER_BOARDS = [b for b in BOARDS if b != pil.DEFAULT_BOARD]


def board_image(board: str, num: str = "fixed") -> str:
    return os.path.join(pil.cm3_bin(board), f"adcs-fsw-{num}.elf")


def bkey(board: str) -> str:
    """The prefix of a board's figures in pil.json (none for the default board's)."""
    return "" if board == pil.DEFAULT_BOARD else board.replace("-", "_") + "_"
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
OPTS = {"law": "adcs", "seed": 1}   # hil/hil.mk's main job
PY = os.path.join(ROOT, ".venv", "bin", "python")
LINK_N = 200
res = {}


def load() -> str:
    return f"load average {os.getloadavg()[0]:.1f}"


def steady(out: str) -> tuple:
    """(simulated s, wall s) between the first and the last SYNC: wall from the logger's
    kernel stamps (bus-wall.log), simulated from the model's (bus.log)."""
    def span(path):
        ts = [float(ln.split()[0].strip("()")) for ln in open(path, encoding="ascii")
              if len(ln.split()) == 3 and ln.split()[2].startswith(f"{icd.ID.SYNC:03X}#")]
        return ts[-1] - ts[0]
    return span(os.path.join(out, "bus.log")), span(os.path.join(out, "bus-wall.log"))


stats = stats_file.numbers  # a "name value" file, decimal fractions as numbers


def sizes() -> None:
    for board in BOARDS:
        for num in IMAGES:
            size_of(board, num)


def size_of(board: str, num: str) -> None:
    img = board_image(board, num)
    s = elf32.image_size(img)
    print(f"flight image adcs-fsw-{num}.elf ({board}): flash {s['flash_B']:,} B of 65,536 "
          f"({100 * s['flash_B'] / 65536:.0f} %), RAM {s['ram_B']:,} B of 16,384 "
          f"({100 * s['ram_B'] / 16384:.0f} %: .data {s['data_B']} + .bss/.noinit "
          f"{s['bss_B']} + stack {s['stack_B']})"
          + ("" if s["flash_B"] <= 65536 and s["ram_B"] <= 16384 else "  OVER BUDGET"))
    k = bkey(board)
    res.update({f"{k}{num}_flash_B": s["flash_B"], f"{k}{num}_ram_B": s["ram_B"],
                f"{k}{num}_bss_B": s["bss_B"], f"{k}{num}_data_B": s["data_B"],
                f"{k}{num}_stack_B": s["stack_B"]})


def qemu_alone(way: str, n: int = 300, image: str = "") -> dict:
    """QEMU (and the relay, way udp) with no User-Mode Linux: n t-lines written at once into
    the guest's end of the line, timed until the image's n answers ("z" CR) are back; QEMU's
    CPU time (user + system, /proc) per line. A line is 22 bytes in, 2 out."""
    h = pil.HostCm3(image or IMAGES["fixed"], icount=hil_session.CM3_ICOUNT, way=way)
    mon = qmp.Monitor(h.mon_s)
    buf = b""

    def until(pred, timeout=60.0):
        nonlocal buf
        end = time.monotonic() + timeout
        while not pred(buf):
            r, _, _ = select.select([h.uart_s], [], [], max(0.0, end - time.monotonic()))
            if not r:
                raise SystemExit(f"QEMU alone, way {way}: no answer ({buf[-40:]!r})")
            buf += os.read(h.uart_s, 65536)

    def cpu():
        with open(f"/proc/{h.qemu.pid}/stat") as f:
            v = f.read().rsplit(")", 1)[1].split()
        return (int(v[11]) + int(v[12])) / os.sysconf("SC_CLK_TCK")
    try:
        mon.execute("cont")
        until(lambda b: b"t701100\r" in b)  # the power-on boot-up message
        buf = b""
        c0, t0 = cpu(), time.monotonic()
        os.write(h.uart_s, b"t18281122334455667788\r" * n)  # a board frame, dropped pre-op
        until(lambda b: b.count(b"z\r") >= n)
        t, c = time.monotonic() - t0, cpu() - c0
    finally:
        mon.quit()
        h.close()
    return {"wall_line_s": t / n, "cpu_line_s": c / n}


def qemu_syscalls(way: str, n: int = 100, image: str = "") -> float:
    """System calls of QEMU per byte of a burst of n t-lines (strace -c -f on it), 0 when
    strace is not there."""
    if not shutil.which("strace"):
        return 0.0
    h = pil.HostCm3(image or IMAGES["fixed"], icount=hil_session.CM3_ICOUNT, way=way)
    mon = qmp.Monitor(h.mon_s)
    log = os.path.join(tempfile.mkdtemp(prefix="adcs-bench-strace."), "strace.txt")
    buf = b""
    try:
        mon.execute("cont")
        time.sleep(0.5)
        os.read(h.uart_s, 65536)
        tr = subprocess.Popen(["strace", "-f", "-c", "-o", log, "-p", str(h.qemu.pid)],
                              stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        os.write(h.uart_s, b"t18281122334455667788\r" * n)
        end = time.monotonic() + 120
        while buf.count(b"z\r") < n and time.monotonic() < end:
            r, _, _ = select.select([h.uart_s], [], [], 1.0)
            if r:
                buf += os.read(h.uart_s, 65536)
        tr.send_signal(signal.SIGINT)
        tr.wait(timeout=30)
    finally:
        mon.quit()
        h.close()
    with open(log) as f:
        m = re.search(r"^-+.*\n\s*100\.00\s+\S+\s+\S+\s+(\d+)", f.read(), re.M)
    shutil.rmtree(os.path.dirname(log), ignore_errors=True)
    # the calls of the idle second before the burst are in the count too: a few hundred
    return int(m.group(1)) / (24.0 * n) if m else 0.0


def guest_alone(n: int = 500) -> float:
    """The guest's side alone: us a frame for Linux's slcan driver on User-Mode Linux's line
    when every line is answered at once (adcs-pil-relay --sink)."""
    guest_end, relay_end = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
    relay = subprocess.Popen([pil.RELAY, "--line-fd", str(relay_end.fileno()), "--sink"],
                             pass_fds=(relay_end.fileno(),), stderr=subprocess.DEVNULL)
    relay_end.close()
    try:
        r = vcanrun.run([PY, os.path.join(ROOT, "tools", "bench", "pil", "guest.py"), str(n)],
                        modules=["slcan"], uml_args=[f"ssl0=fd:{guest_end.fileno()}"],
                        pass_fds=(guest_end.fileno(),), timeout=120)
    finally:
        relay.terminate()
        relay.wait()
        guest_end.close()
    m = re.search(r"guest_frame_us ([0-9.]+) sent (\d+)", r.stdout)
    if r.returncode != 0 or not m or int(m.group(2)) != n:
        sys.exit(f"guest alone: {r.note}{r.stdout}{r.stderr}")
    return float(m.group(1))


def link(tmp: str) -> dict:
    """The link's figures per way, each in its own boot (one QEMU on the host per boot)."""
    got = {}
    for way in pil.HOST_WAYS[:3]:
        key = way.replace("-", "_")
        js = os.path.join(tmp, f"link-{way}.json")
        argv = [PY, os.path.join(ROOT, "tools", "bench", "pil", "inside.py"),
                os.path.join(ROOT, "build", "host", "bin", "adcs-canport"), IMAGES["fixed"], js,
                str(LINK_N)]
        r = pil.run_on_bus(IMAGES["fixed"], argv, icount=hil_session.CM3_ICOUNT, timeout=300,
                           way=way)
        if r.returncode != 0:
            sys.exit(f"link, way {way}: {r.note}{r.stdout}{r.stderr}")
        with open(js) as f:
            j = json.load(f)
        got[way] = j
        print(f"link, way {way} ({load()}): SDO round trips {1 / j['round_trip_s']:,.0f} per "
              f"second ({j['round_trip_s'] * 1e6:,.0f} us each; C<->C on vcan0 in the same boot: "
              f"{j['c_rt_per_s']:,.0f} per second), a burst of {j['n']} frames "
              f"{j['burst_frame_s'] * 1e6:,.0f} us a frame, lost {sum(j['lost'].values())}")
        q = qemu_alone(way)
        j.update(q)
        calls = qemu_syscalls(way)
        print(f"  the same way without User-Mode Linux ({load()}): a burst of t-lines "
              f"{q['wall_line_s'] * 1e6:,.0f} us a line, QEMU's CPU {q['cpu_line_s'] * 1e6:,.0f} "
              f"us a line ({q['cpu_line_s'] / 24 * 1e6:.1f} us a byte), "
              f"{calls:.1f} system calls of QEMU a byte (strace -c -f)")
        res[f"qemu_{key}_syscalls_per_byte"] = round(calls, 1)
        res.update({f"link_{key}_rt_per_s": round(1 / j["round_trip_s"]),
                    f"link_{key}_rt_us": round(j["round_trip_s"] * 1e6),
                    f"link_{key}_burst_us": round(j["burst_frame_s"] * 1e6),
                    f"link_{key}_c_rt_per_s": round(j["c_rt_per_s"]),
                    f"qemu_{key}_line_us": round(q["wall_line_s"] * 1e6),
                    f"qemu_{key}_cpu_line_us": round(q["cpu_line_s"] * 1e6),
                    f"qemu_{key}_cpu_byte_us": round(q["cpu_line_s"] / 24 * 1e6, 1)})
    return got


def board_ways(lk: dict) -> dict:
    """QEMU alone on every way (pil.HOST_WAYS) with each board's image, side by side in this
    run; lk gets each board's figures of way udp for its floor. Returns {board: {way: ...}}."""
    got = {}
    for way in pil.HOST_WAYS:
        key = way.replace("-", "_")
        for board in BOARDS:
            q = qemu_alone(way, image=board_image(board))
            calls = qemu_syscalls(way, image=board_image(board))
            got.setdefault(board, {})[way] = dict(q, calls=calls)
            print(f"QEMU alone, {board}, way {way} ({load()}): a burst of t-lines "
                  f"{q['wall_line_s'] * 1e6:,.0f} us a line, QEMU's CPU "
                  f"{q['cpu_line_s'] / 24 * 1e6:.1f} us a byte, {calls:.1f} system calls a byte")
            k = bkey(board)
            res.update({f"{k}qemu_{key}_line_us_boards": round(q["wall_line_s"] * 1e6),
                        f"{k}qemu_{key}_cpu_byte_us_boards": round(q["cpu_line_s"] / 24 * 1e6, 1),
                        f"{k}qemu_{key}_syscalls_per_byte_boards": round(calls, 1)})
    return got


def session(tmp: str, node: str, dur: float, way: str = "udp", law: str = "adcs",
            grants: str = "on", board: str = pil.DEFAULT_BOARD,
            link: str = pil.DEFAULT_LINK, tag: str = "") -> dict:
    out = os.path.join(tmp, f"{node}-{board}-{way}-{law}-{int(dur)}-grants-{grants}-{link}{tag}")
    os.environ["ADCS_PIL_WAY"] = way
    os.environ["ADCS_PIL_LINK"] = link
    s = hil_session.run_session(SCENARIO, out, dur, flight_node=node, report=node == "cm3",
                                progress_s=0, board=board, **dict(OPTS, law=law, grants=grants))
    if not os.path.exists(os.path.join(out, "bus-wall.log")):
        err = ""
        for name in ("fsw.err", "plant.err", "qemu.err"):
            if os.path.exists(os.path.join(out, name)):
                err += f"\n{name}: " + open(os.path.join(out, name)).read()[-1500:]
        sys.exit(f"session {node} {way}: no bus log: {s['why_not_ok']} {s['bus']}{err}")
    sim, wall = steady(out)
    ps = stats(os.path.join(out, "plant-stats.txt"))
    return {"out": out, "ok": s["ok"], "why": s["why_not_ok"], "x": sim / wall,
            "x_all": ps["sim_s"] / ps["wall_s"], "fs": stats(os.path.join(out, "fsw-stats.txt")),
            "frames": ps.get("frames", 0), "wall": wall, "sim_all": ps["sim_s"],
            "qemu_cpu_s": s["bus"].get("qemu_cpu_s", 0.0)}


def _hops(s: dict) -> float:
    ps = stats(os.path.join(s["out"], "plant-stats.txt"))
    return ps["exchanges"] / max(1, ps["cycles"])


def _masked(path: str) -> list:
    """bus.log with the harness time frames' HARNESS_TIME_GRANT cleared (cantools)."""
    ht = icd.message("HARNESS_TIME")
    out = []
    for ln in open(path, encoding="ascii"):
        t, i, fr = ln.split()
        ident, d = fr.split("#", 1)
        if int(ident, 16) == ht.frame_id:
            sig = ht.decode(bytes.fromhex(d), scaling=False)
            sig["HARNESS_TIME_GRANT"] = 0
            d = ht.encode(sig, scaling=False).hex().upper()
        out.append(f"{t} {i} {ident}#{d}")
    return out


def floor_of(board: str, c: dict, per_byte: float) -> None:
    """The floor of a board's session c: the bytes its link carried per control cycle, each
    way, times QEMU's CPU per byte on a burst (QEMU alone, way udp); and QEMU's CPU in the
    session itself, per byte and per control cycle (its whole run, the boot included, over the
    bytes and cycles of the session: the less load-bound figure of the two)."""
    f, x = c["fs"], c["x"]
    cyc = f["cm3_cycles"] + 1
    b_in, b_out = f["cm3_link_rx_bytes"] / cyc, f["cm3_link_tx_bytes"] / cyc
    floor_x = 0.1 / ((b_in + b_out) * per_byte)
    print(f"floor, {board}: per control cycle {f['frames_in'] / cyc:.1f} frames ({b_in:.0f} "
          f"bytes) to the image and {b_out:.0f} bytes back; at QEMU's {per_byte * 1e6:.1f} us of "
          f"CPU a byte (QEMU alone, way udp, this run) {(b_in + b_out) * per_byte * 1e3:.2f} ms of "
          f"QEMU a cycle: at most {floor_x:.0f} x real time with a core of its own; measured "
          f"{x:.1f} x ({load()})")
    n_bytes = f["cm3_link_rx_bytes"] + f["cm3_link_tx_bytes"]
    if c["qemu_cpu_s"] > 0 and n_bytes > 0:
        in_byte, in_cyc = c["qemu_cpu_s"] / n_bytes, c["qemu_cpu_s"] / cyc
        print(f"  in the session, {board}: QEMU's CPU {c['qemu_cpu_s']:.1f} s over {n_bytes:,} "
              f"bytes and {cyc:,} cycles: {in_byte * 1e6:.1f} us a byte, {in_cyc * 1e3:.2f} ms a "
              f"control cycle (at most {0.1 / in_cyc:.0f} x real time with a core of its own)")
        res.update({f"{bkey(board)}session_qemu_us_per_byte": round(in_byte * 1e6, 1),
                    f"{bkey(board)}session_qemu_ms_per_cycle": round(in_cyc * 1e3, 2)})
    k = bkey(board)
    res.update({f"{k}board_bytes_per_cycle": round(b_in + b_out),
                f"{k}board_us_per_byte": round(per_byte * 1e6, 1),
                f"{k}board_floor_x": round(floor_x)})


def other_boards(tmp: str, host: dict, f0: dict, dur: float, ways: dict) -> None:
    """The other boards' images in lock-step beside the host node of this run: speed, ratio,
    equal bus logs, the target's figures, the floor."""
    for board in OTHER_BOARDS:
        c = session(tmp, "cm3", dur, "udp", board=board)
        equal = open(os.path.join(host["out"], "bus.log"), "rb").read() == \
            open(os.path.join(c["out"], "bus.log"), "rb").read()
        f = c["fs"]
        print(f"session {dur:.0f} s, cm3 image on {board}, way udp ({load()}): "
              f"{'ok' if c['ok'] else 'FAILED: ' + '; '.join(c['why'])}, {c['x']:.1f} x real "
              f"time steady ({c['x_all']:.1f} x with the start-up); cm3 / host speed "
              f"{c['x'] / host['x']:.3f}; bus.log == the host node's: {'yes' if equal else 'NO'}; "
              f"{f['cm3_instructions_per_cycle']:,} instructions per cycle mean, "
              f"{f['cm3_instructions_cycle_max']:,} the worst "
              f"({f0['cm3_instructions_per_cycle']:,} / {f0['cm3_instructions_cycle_max']:,} on "
              f"{pil.DEFAULT_BOARD}), stack "
              f"high-water mark {f['cm3_stack_high_water_B']:,} B, watchdog "
              f"{'never fired' if f['cm3_resets'] == 0 and f['cm3_last_cause'] == 0 else 'FIRED'}")
        k = bkey(board)
        res.update({f"{k}cm3_x": round(c["x"], 1), f"{k}cm3_over_host": round(c["x"] / host["x"], 2),
                    f"{k}bus_log_equal": "yes" if equal else "no",
                    f"{k}instructions_per_cycle": f["cm3_instructions_per_cycle"],
                    f"{k}stack_high_water_B": f["cm3_stack_high_water_B"],
                    f"{k}wdog": "never fired" if f["cm3_resets"] == 0 and f["cm3_last_cause"] == 0
                    else "FIRED"})
        floor_of(board, c, ways[board]["udp"]["cpu_line_s"] / 24.0)


def wakes(s: dict) -> tuple:
    """The image's account per control cycle of a session: the thread's wake-ups (it slept
    waiting for bytes and woke), its receive bursts, frames per receive burst, send bursts."""
    f = s["fs"]
    n = max(1, f["cm3_cycles"])
    return (f["cm3_link_rx_sleeps"] / n, f["cm3_bursts_in"] / n,
            f["frames_in"] / max(1, f["cm3_bursts_in"]), f["cm3_bursts_out"] / n)


def links(tmp: str) -> None:
    """The links (pil.LINKS: Linux's slcan driver, one frame in flight, or adcs-pil-bridge's
    bursts) with each barrier (two ticks, time grants), alternating, twice, in this run: speed,
    the image's wake-ups per cycle, equal logs (the grant bit cleared between the barriers)."""
    dur = float(os.environ.get("PIL_LINK_S", "60"))
    runs: dict = {}
    for rep in range(2):
        for link in pil.LINKS[::-1] if rep == 0 else pil.LINKS:
            for grants in ("off", "on"):
                s = session(tmp, "cm3", dur, "udp", grants=grants, link=link, tag=f"-{rep}")
                runs.setdefault((link, grants), []).append(s)
                w = wakes(s)
                print(f"session {dur:.0f} s, cm3 image, link {link}, "
                      f"{'time grants' if grants == 'on' else 'two ticks'} ({load()}): "
                      f"{'ok' if s['ok'] else 'FAILED: ' + '; '.join(s['why'])}, {s['x']:.1f} x "
                      f"real time steady; per"
                      f" control cycle the image woke {w[0]:.2f} times, {w[1]:.2f} receive "
                      f"bursts ({w[2]:.2f} frames each), {w[3]:.2f} send bursts")
    ref = {g: open(os.path.join(runs[("slcan", g)][0]["out"], "bus.log"), "rb").read()
           for g in ("off", "on")}
    equal = all(open(os.path.join(s["out"], "bus.log"), "rb").read() == ref[g]
                for (_, g), ss in runs.items() for s in ss)
    same = _masked(os.path.join(runs[("slcan", "off")][0]["out"], "bus.log")) == \
        _masked(os.path.join(runs[("burst", "on")][0]["out"], "bus.log"))

    def x(k):
        return [s["x"] for s in runs[k]]
    for link in pil.LINKS:
        r = [a / b for a, b in zip(x((link, "on")), x((link, "off")))]
        print(f"link {link}: time grants {' and '.join(f'{v:.2f}' for v in r)} x the two-tick "
              f"speed (each pair in turn)")
        res[f"cm3_{link}_grants_over_two_tick"] = round(min(r), 2)
        res[f"cm3_{link}_wakes_per_cycle_grants"] = round(wakes(runs[(link, "on")][0])[0], 2)
        res[f"cm3_{link}_wakes_per_cycle_two_tick"] = round(wakes(runs[(link, "off")][0])[0], 2)
    r = [a / b for a, b in zip(x(("burst", "on")), x(("slcan", "off")))]
    print(f"burst link with time grants against the slcan link with two ticks: "
          f"{' and '.join(f'{v:.2f}' for v in r)} x; every bus.log equal to the slcan link's "
          f"with its barrier: {'yes' if equal else 'NO'}; two ticks == grants (the grant bit "
          f"cleared): {'yes' if same else 'NO'}")
    res.update({"cm3_burst_grants_over_slcan_two_tick": round(min(r), 2),
                "links_bus_log_equal": "yes" if equal and same else "no", "link_s": dur})


def sessions(tmp: str, lk: dict, ways: dict) -> None:
    links(tmp)
    dur = float(os.environ.get("PIL_SESSION_S", "300"))
    host = session(tmp, "host", dur)
    # the image with the two-tick barrier and with time grants, alternating, in this run
    two = [session(tmp, "cm3", dur, "udp", grants="off")]
    cm3 = session(tmp, "cm3", dur, "udp")
    two.append(session(tmp, "cm3", dur / 2, "udp", grants="off"))
    granted2 = session(tmp, "cm3", dur / 2, "udp")
    for name, s in (("host fixed-point node adcs-fsw", host), ("cm3 image, way udp", cm3)):
        print(f"session {dur:.0f} s, main job's scenario and options, {name} ({load()}): "
              f"{'ok' if s['ok'] else 'FAILED: ' + '; '.join(s['why'])}, {s['x']:.1f} x real "
              f"time steady ({s['x_all']:.1f} x with the start-up)")
    equal = open(os.path.join(host["out"], "bus.log"), "rb").read() == \
        open(os.path.join(cm3["out"], "bus.log"), "rb").read()
    print(f"bus.log of the cm3 image == bus.log of the host fixed-point node: "
          f"{'yes' if equal else 'NO'}; cm3 / host speed {cm3['x'] / host['x']:.3f}")
    ratio = [cm3["x"] / two[0]["x"], granted2["x"] / two[1]["x"]]
    t0, g0 = two[0]["fs"], cm3["fs"]
    same = _masked(os.path.join(two[0]["out"], "bus.log")) == _masked(os.path.join(cm3["out"], "bus.log"))
    print(f"cm3 image, the two-tick barrier {two[0]['x']:.1f} x and {two[1]['x']:.1f} x real time, "
          f"time grants {cm3['x']:.1f} x and {granted2['x']:.1f} x (alternating, {load()}): grants "
          f"{ratio[0]:.2f} x and {ratio[1]:.2f} x the two-tick speed; the image's account per control "
          f"cycle: frames in {t0['frames_in'] / t0['cm3_cycles']:.2f} -> {g0['frames_in'] / g0['cm3_cycles']:.2f}, "
          f"ticks {t0['node_ticks'] / t0['cm3_cycles']:.2f} -> {g0['node_ticks'] / g0['cm3_cycles']:.2f}, "
          f"answers (bursts out) {t0['frames_out'] / t0['cm3_cycles']:.2f} frames -> "
          f"{g0['frames_out'] / g0['cm3_cycles']:.2f}, grants taken {g0.get('node_grants', 0):,}; "
          f"hop pairs per cycle {_hops(two[0]):.2f} -> {_hops(cm3):.2f}; bus.log equal (the grant "
          f"bit cleared): {'yes' if same else 'NO'}")
    # the floor beside the measured cycle, each barrier: the link's bytes a cycle times QEMU's
    # CPU a byte (way udp, QEMU alone, this run), and the hop pairs a cycle
    per_byte = ways[pil.DEFAULT_BOARD]["udp"]["cpu_line_s"] / 24.0

    def cyc_floor(s):
        fs = s["fs"]
        n = fs["cm3_cycles"] + 1
        return (fs["cm3_link_rx_bytes"] + fs["cm3_link_tx_bytes"]) / n, \
            (fs["cm3_link_rx_bytes"] + fs["cm3_link_tx_bytes"]) / n * per_byte * 1e3
    (b2, f2), (bg, fg) = cyc_floor(two[0]), cyc_floor(cm3)
    print(f"cm3 image per control cycle, the two-tick barrier -> time grants: hop pairs "
          f"{_hops(two[0]):.2f} -> {_hops(cm3):.2f}; the link's bytes {b2:.0f} -> {bg:.0f}, at QEMU's "
          f"{per_byte * 1e6:.1f} us of CPU a byte a floor of {f2:.2f} -> {fg:.2f} ms; measured cycle "
          f"{100.0 / two[0]['x']:.2f} -> {100.0 / cm3['x']:.2f} ms ({100.0 / two[1]['x']:.2f} -> "
          f"{100.0 / granted2['x']:.2f} ms in the second pair)")
    res.update({"cm3_two_tick_x": round(two[0]["x"], 1), "cm3_grants_over_two_tick":
                round(min(ratio), 2)})
    f = cm3["fs"]
    print(f"target, over {f['cm3_cycles']} control cycles (SysTick at -icount shift="
          f"{f['cm3_icount_shift']}): {f['cm3_instructions_per_cycle']:,} instructions per cycle "
          f"mean, {f['cm3_instructions_cycle_max']:,} the worst, {f['cm3_instructions_tick_max']:,} "
          f"the longest tick; CPU load at 48 MHz {f['cm3_load_48MHz_ppm'] / 1e4:.3f} % mean, "
          f"{f['cm3_load_max_48MHz_ppm'] / 1e4:.3f} % worst; stack high-water mark "
          f"{f['cm3_stack_high_water_B']:,} B of {f['cm3_stack_B']:,}; watchdog "
          f"{'never fired' if f['cm3_resets'] == 0 and f['cm3_last_cause'] == 0 else 'FIRED'} "
          f"({f['cm3_resets']} resets, kicked {f['cm3_wdog_kicks']:,} times)")
    res.update({"session_s": dur, "host_x": round(host["x"], 1), "cm3_x": round(cm3["x"], 1),
                "cm3_over_host": round(cm3["x"] / host["x"], 2),
                "bus_log_equal": "yes" if equal else "no",
                "instructions_per_cycle": f["cm3_instructions_per_cycle"],
                "instructions_cycle_max": f["cm3_instructions_cycle_max"],
                "load_48MHz_pct": round(f["cm3_load_48MHz_ppm"] / 1e4, 3),
                "load_max_48MHz_pct": round(f["cm3_load_max_48MHz_ppm"] / 1e4, 3),
                "stack_high_water_B": f["cm3_stack_high_water_B"],
                "wdog": "never fired" if f["cm3_resets"] == 0 and f["cm3_last_cause"] == 0
                else "FIRED",
                "load_average": round(os.getloadavg()[0], 1)})
    # the floor: the bytes QEMU's UART moves per control cycle, times QEMU's CPU per byte
    cyc = f["cm3_cycles"] + 1
    b_in = f["cm3_link_rx_bytes"] / cyc
    b_out = f["cm3_link_tx_bytes"] / cyc
    lines_in = f["frames_in"] / cyc
    per_byte = lk["udp"]["cpu_line_s"] / 24.0  # a line: 22 bytes in, "z\r" out
    floor_x = 0.1 / ((b_in + b_out) * per_byte)
    # (printed per board by floor_of below)
    res.update({"bytes_in_per_cycle": round(b_in), "bytes_out_per_cycle": round(b_out),
                "frames_in_per_cycle": round(lines_in, 1), "us_per_byte": round(per_byte * 1e6, 1),
                "qemu_ms_per_cycle": round((b_in + b_out) * per_byte * 1e3, 2),
                "floor_x": round(floor_x)})
    floor_of(pil.DEFAULT_BOARD, cm3, ways[pil.DEFAULT_BOARD]["udp"]["cpu_line_s"] / 24.0)
    other_boards(tmp, host, f, dur, ways)
    other = float(os.environ.get("PIL_OTHER_S", "60"))
    res["other_s"] = other
    if other > 0:
        for way in pil.HOST_WAYS[1:3]:
            s = session(tmp, "cm3", other, way)
            print(f"session {other:.0f} s, cm3 image, way {way} ({load()}): "
                  f"{'ok' if s['ok'] else 'FAILED'}, {s['x']:.1f} x real time steady")
            res[f"cm3_{way.replace('-', '_')}_x"] = round(s["x"], 1)
        # the float image (software floating point) against the host's float node
        fh = session(tmp, "host", other, law="adcs-float")
        fc = session(tmp, "cm3", other, law="adcs-float")
        same = open(os.path.join(fh["out"], "bus.log"), "rb").read() == \
            open(os.path.join(fc["out"], "bus.log"), "rb").read()
        ff = fc["fs"]
        print(f"session {other:.0f} s, the float image (software floating point): "
              f"{'ok' if fc['ok'] else 'FAILED'}, {fc['x']:.1f} x real time, "
              f"{ff['cm3_instructions_per_cycle']:,} instructions per control cycle "
              f"({ff['cm3_instructions_per_cycle'] / f['cm3_instructions_per_cycle']:.1f} x the "
              f"fixed image's), stack high-water mark {ff['cm3_stack_high_water_B']:,} B; bus.log "
              f"== the host float node's: {'yes' if same else 'NO'}")
        res.update({"float_instructions_per_cycle": ff["cm3_instructions_per_cycle"],
                    "float_stack_high_water_B": ff["cm3_stack_high_water_B"],
                    "float_bus_log_equal": "yes" if same else "no",
                    "float_load_48MHz_pct": round(ff["cm3_load_48MHz_ppm"] / 1e4, 3),
                    "float_x": round(fc["x"], 1)})
        os.environ["ADCS_PIL_WAY"] = "udp"


def main() -> int:
    for p in [board_image(b, n) for b in BOARDS for n in IMAGES] + [os.path.join(ROOT, "build", "host", "bin", n)
                                      for n in ("adcs-plant", "adcs-fsw", "adcs-canport",
                                                "adcs-pil-relay", "adcs-pil-bridge")]:
        if not os.path.exists(p):
            print(f"{p} missing: run 'make bench'", file=sys.stderr)
            return 1
    sizes()
    choice = vcanrun.probe()
    print(f"bus: {choice.mode} ({choice.reason})")
    if choice.mode is None:
        return 1
    g = guest_alone()
    print(f"the guest's side alone (Linux's slcan on User-Mode Linux's line, every line "
          f"answered at once by adcs-pil-relay --sink; {load()}): {g:.0f} us a frame")
    res["guest_frame_us"] = round(g)
    with tempfile.TemporaryDirectory(prefix="adcs-bench-pil.") as tmp:
        lk = link(tmp)
        ways = board_ways(lk)
        sessions(tmp, lk, ways)
    figures.record("pil", res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
