"""The HIL session runner: the plant node adcs-plant, a flight node (adcs-fsw on the host, the
ARM Linux build under qemu-arm) and a bus logger on one SocketCAN bus, brought up by hil/uml
(native vcan0 or inside User-Mode Linux, chosen and reported), then a session folder with the
bus logs, telemetry, a verdict and a report (hil/py/hil_report.py).

    hil/session SCENARIO [--orbits X | --duration-s S] [--seed N] [--real-time]
                [--law adcs|adcs-float|bdot|bdot-float|none] [--set NAME=VALUE]...
                [--tumble DEG_S] [--gain X] [--kpoint K] [--mtq-max AM2] [--duty-ms MS]
                [--ideal-boards] [--knowledge tracker|mekf] [--css-albedo]
                [--css-cal measured|nominal] [--fault SPEC]...
                [--flight-node host|qemu-arm|external|cm3] [--boards mag,mtq,asb,css]
                [--logger canlog|candump] [--out DIR] [--no-report] [--progress-s S]
                [--rt-prio N] [--rt-mlock] [--rt-cpus LIST] [--rt-start-budget-us US]
                [--rt-reply-budget-us US] [--rt-cmd-budget-us US] [--rt-allowed-breaks N]

The parameter options are adcs-sil's (hil/runopts.h): the same options give the same run, and
a lock-step session's bus.log and plant.csv equal adcs-sil's byte for byte.

Inside the bus (one vcan-run: every node of a session must share its vcan0, hil/README.md) this
file runs again as ``--inside``: it starts the logger, then the flight node (each says
"ready"), then the plant, relays the plant's progress lines, and when the plant has finished
stops the flight node and the logger with SIGTERM (they write their counters and flush), so
no process outlives the session.

The session folder:
    bus.log          the bus in candump -L format, simulated time (the plant's bus model)
    bus-wall.log     what the logger saw on vcan0, kernel time (the check that nothing was lost)
    plant.csv        plant truth and the flight's telemetry per output period
    plant-stats.txt  the plant's counters (misses, timeouts, faults, the link)
    fsw-stats.txt    the flight node's counters (rejected frames per reason, mode, SDO, ...);
                     with --flight-node cm3 the image's account and the target's figures
                     (cm3_*: instructions per control cycle, stack, flash, RAM, watchdog)
    qemu.err         --flight-node cm3: QEMU's messages
    flight-tlm.csv   the flight telemetry decoded from bus.log with the DBC (cantools)
    report/          PNG plots and summary.md (hil/py/hil_report.py), written whatever the verdict
    rt-cycles.csv    real time: every paced cycle's start lateness (k, simulated t, us)
    rt-syncs.csv     real time: every SYNC's board replies (count, latest), its command's latency
    session.json     what was run, where (native/uml), the host check, every node's exit
                     status, and the verdict (verdict()): ok only if no frame was lost, no
                     lock-step miss or link timeout happened, nothing unexpected was on the
                     bus, every node exited 0, every counter it judges was there and 0, the
                     hook (if any) finished without error, and in real time no deadline broke
                     its budget more often than allowed (rt_deadlines, RT_BUDGETS)

``run_inside(cfg, during=None)`` is the same thing as a library for tests that want python-can
on the bus beside the nodes: ``during(info)`` runs while the session runs.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
# the session's parts, each a module of its own with its own tests
import buses  # noqa: E402
from progress import Progress  # noqa: E402
import scenario_file  # noqa: E402
from logcheck import log_check  # noqa: E402
from supervise import host_check, iface_state, rt_env, start_node, terminate, wait_quiet  # noqa: E402
from telemetry import decode_flight  # noqa: E402
import stats_file  # noqa: E402
from verdict import parse_logger_line, verdict  # noqa: E402
sys.path.append(os.path.join(ROOT, "tools"))
from adcs_consts import orbit_period_s  # noqa: E402  (fsw/od/adcs_od.toml [constants])

HOST_BIN = os.path.join(ROOT, "build", "host", "bin")
ARM_BIN = os.path.join(ROOT, "build", "armhf", "bin")
QEMU_ARM = ["qemu-arm", "-L", "/usr/arm-linux-gnueabihf"]
# --flight-node cm3: the Cortex-M3 flight image of the board (--board: mps2-an385, the default,
# or lm3s6965evb; hil/py/pil.py BOARDS) under qemu-system-arm -M BOARD (hil/py/pil.py),
# -icount shift=CM3_ICOUNT: 2^5 ns of virtual time per instruction, so that the image's SysTick
# (25 MHz on both boards) counts 1.25 instructions a tick
CM3_BIN = os.path.join(ROOT, "build", "cm3", "bin")
CM3_BOARDS = ("mps2-an385", "lm3s6965evb")
CM3_ICOUNT = 5
PIL_PY = os.path.join(ROOT, "hil", "py", "pil.py")
FLIGHT_RCVBUF = 8388608
LOGGER_RCVBUF = 67108864  # a lock-step session outruns the logger between its wake-ups
# What a session leaves in its folder; a rerun into the same folder removes these first.
OUTPUTS = ("bus.log", "bus-wall.log", "plant.csv", "plant-stats.txt", "fsw-stats.txt",
           "flight-tlm.csv", "session.json", "inside.json", "session-cfg.json", "fsw.err",
           "logger.err", "plant.err", "report", "qemu.err")


def _orbit_duration_s(scenario: str, orbits: float) -> float:
    """--orbits as a duration: orbits times the period of the scenario's semi-major axis."""
    a = float(scenario_file.read(scenario).get("orbit_a_m", 6878137.0))
    return orbit_period_s(a, orbits)


def plant_args(opts: dict) -> list:
    """The parameter options as adcs-sil and adcs-plant take them (hil/runopts.h)."""
    out = ["--law", opts.get("law", "adcs")]
    if opts.get("seed") is not None:
        out += ["--seed", str(opts["seed"])]
    for key, flag in (("gain", "--gain"), ("kpoint", "--kpoint"), ("mtq_max", "--mtq-max"),
                      ("duty_ms", "--duty-ms"), ("tumble", "--tumble")):
        if opts.get(key) is not None:
            out += [flag, str(opts[key])]
    if opts.get("ideal_boards"):
        out.append("--ideal-boards")
    if opts.get("boards"):
        out += ["--boards", opts["boards"]]
    if opts.get("knowledge") is not None:
        out += ["--knowledge", opts["knowledge"]]
    if opts.get("css_albedo"):
        out.append("--css-albedo")
    if opts.get("css_cal") is not None:
        out += ["--css-cal", opts["css_cal"]]
    if opts.get("pace"):
        out += ["--pace", str(opts["pace"])]
    if opts.get("grants") == "off":
        out += ["--grants", "off"]  # the two-tick lock-step barrier
    for s in opts.get("sets", []):
        out += ["--set", s]
    for f in opts.get("faults", []):
        out += ["--fault", f]
    return out


def _cm3_image(law: str, board: str = CM3_BOARDS[0]) -> str:
    """The flight image of the law's number system for the board (fsw/fsw.mk: build/cm3 for
    mps2-an385, build/cm3-<board> for another)."""
    if board not in CM3_BOARDS:
        raise SystemExit(f"hil-session: --board {board}: one of {', '.join(CM3_BOARDS)}")
    d = CM3_BIN if board == CM3_BOARDS[0] else os.path.join(ROOT, "build", f"cm3-{board}", "bin")
    return os.path.join(d, "adcs-fsw-float.elf" if law.endswith("-float")
                        else "adcs-fsw-fixed.elf")


def _flight_cmd(cfg: dict, stats: str) -> list:
    law = cfg.get("law", "adcs")
    if cfg.get("flight_node") == "cm3":
        # the image as a node process: says "ready" once on the bus, writes the image's
        # counters to stats at SIGTERM (hil/py/pil.py main)
        return [sys.executable, PIL_PY, _cm3_image(law, cfg.get("board", CM3_BOARDS[0])),
                "--iface", cfg.get("iface", "vcan0"),
                "--icount", str(CM3_ICOUNT), "--stats", stats]
    exe = "adcs-fsw-float" if law.endswith("-float") else "adcs-fsw"
    if cfg.get("flight_node") == "qemu-arm":
        cmd = QEMU_ARM + [os.path.join(ARM_BIN, exe)]
    else:
        cmd = [os.path.join(HOST_BIN, exe)]
    node_grants = (cfg.get("options") or {}).get("node_grants")
    return cmd + ["--can", cfg.get("iface", "vcan0"),
                  "--clock", "monotonic" if cfg.get("real_time") else "lockstep",
                  "--stats", stats, "--rcvbuf", str(FLIGHT_RCVBUF)] + \
        (["--grants", node_grants] if node_grants else [])


def run_inside(cfg: dict, during=None) -> int:
    """Run one session on the vcan0 that exists here. cfg: scenario, out, duration_s,
    real_time, flight_node, law, plant_args, progress_s, logger."""
    out = cfg["out"]
    os.makedirs(out, exist_ok=True)
    procs = []
    stopping = {"flag": False}
    status = {"mode": os.environ.get("ADCS_VCAN_MODE", "?")}

    def on_signal(signum, _frame):
        stopping["flag"] = True
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    wall_final = os.path.join(out, "bus-wall.log")
    # the logger writes to memory (the guest's private /dev/shm under UML), copied at the end:
    # writing through hostfs while the nodes run costs the guest's only CPU
    shm = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else out
    wall_part = os.path.join(shm, f"adcs-bus-wall-{os.getpid()}.log.part")
    rc = 1
    logf = None
    iface = cfg.get("iface", "vcan0")
    status["iface_before"] = iface_state(iface)
    try:
        if cfg.get("logger", "canlog") == "candump":
            # can-utils' candump, one system call per frame: for the cross-check of the logger
            logf = open(wall_part, "w", encoding="ascii")
            dump = subprocess.Popen(["candump", "-L", "-r", str(LOGGER_RCVBUF), iface],
                                    stdout=logf, stderr=subprocess.DEVNULL)
            procs.append(dump)
            time.sleep(0.3)  # candump has bound its socket
        else:
            dump = start_node([os.path.join(HOST_BIN, "adcs-canlog"), "--out", wall_part,
                           "--rcvbuf", str(LOGGER_RCVBUF), "--can", iface],
                          os.path.join(out, "logger.err"), "the logger", procs,
                          env=rt_env(cfg))
        # lock-step: the flight node waits for the plant's time frames, so it starts first;
        # real time: it runs on its own clock from its start, so it starts after the plant,
        # which waits (bounded) for its boot-up frame and logs everything it sends
        external = cfg.get("flight_node") == "external"
        fcmd = _flight_cmd(cfg, os.path.join(out, "fsw-stats.txt"))
        prio = (cfg.get("rt_host") or {}).get("prio") if cfg.get("real_time") else None
        if prio and shutil.which("chrt"):
            # the flight node stands in for a computer of its own: in the real-time class too,
            # one below the plant's (which answers its SYNC); chrt says so if refused
            fcmd = ["chrt", "-f", str(max(1, int(prio) - 1))] + fcmd
            status["fsw_rt_prio"] = max(1, int(prio) - 1)
        start_flight = lambda: start_node(fcmd, os.path.join(out, "fsw.err"), "the flight node", procs)
        flight = None if cfg.get("real_time") or external else start_flight()
        info = {"out": out, "plant": None, "flight": flight, "ready": threading.Event()}
        th = None
        if during is not None:
            res = {}

            def _during():
                try:
                    res["value"] = during(info)
                except Exception as e:  # reported, the session still ends cleanly
                    res["error"] = repr(e)
                finally:
                    info["ready"].set()
            th = threading.Thread(target=_during, daemon=True)
            th.start()
            info["during_result"] = res
            info["ready"].wait(30.0)  # the hook says when it is on the bus
        plant = [os.path.join(HOST_BIN, "adcs-plant"), cfg["scenario"], "--out", out,
                 "--can", iface, "--duration-s", f"{cfg['duration_s']:.6f}",
                 "--progress-s", str(cfg.get("progress_s", 60))] + list(cfg.get("plant_args", []))
        if cfg.get("real_time"):
            plant.append("--real-time")
        if external:
            # an external computer: bounded wait for its heartbeat; the dictionary if it answers
            plant += ["--node-wait-s", str(cfg.get("node_wait_s", 10)), "--sdo-optional"]
        t0 = time.monotonic()
        pl = subprocess.Popen(plant, stderr=subprocess.PIPE, text=True, env=rt_env(cfg))
        procs.append(pl)
        info["plant"] = pl
        info["t0"] = t0
        first = []
        if flight is None and not external:
            # real time: the flight node's boot-up frame must find the plant listening (it
            # says so on its first line, or fails)
            first.append(pl.stderr.readline())
            flight = start_flight()
            info["flight"] = flight
        with open(os.path.join(out, "plant.err"), "w", encoding="utf-8") as perr:
            for ln in first:
                perr.write(ln)
                sys.stderr.write(ln)
            for ln in pl.stderr:
                perr.write(ln)
                sys.stderr.write(ln)
                sys.stderr.flush()
                if "cycles done, listening until stopped" in ln:
                    # real time: stop the flight node first, so that the plant logs its last
                    # frame (an external one is not ours to stop: the plant listens a moment)
                    if flight is not None:
                        status["fsw_rc"] = terminate(flight)
                    time.sleep(0.2 if flight is not None else 1.0)
                    pl.send_signal(signal.SIGTERM)
        status["plant_rc"] = pl.wait()
        status["wall_s"] = time.monotonic() - t0
        if th is not None:
            th.join(60.0)
            status["during"] = dict(info["during_result"])
            if th.is_alive():
                status["during"]["still_running"] = True
        if "fsw_rc" not in status:
            status["fsw_rc"] = terminate(flight) if flight is not None else 0
        if logf is not None:
            wait_quiet(wall_part)
        status["logger_rc"] = terminate(dump)
        if getattr(dump, "pump", None) is not None:
            dump.pump.join(10.0)  # logger.err complete, its last line in it
        if logf is not None:
            logf.close()
        status["logger_kind"] = cfg.get("logger", "canlog")
        if status["logger_kind"] == "canlog":
            try:
                with open(os.path.join(out, "logger.err"), encoding="utf-8") as f:
                    status["logger"] = parse_logger_line(f.read())
            except OSError:
                pass
            lg = status.get("logger") or {}
            status["logger_frames"] = lg.get("frames")
            status["logger_rx_drops"] = lg.get("rx_drops")
        shutil.copyfile(wall_part, wall_final + ".part")
        os.replace(wall_final + ".part", wall_final)
        rc = 0 if (status["plant_rc"] == 0 and status["fsw_rc"] == 0 and status["logger_rc"] == 0
                   and not stopping["flag"]) else 1
    except Exception as e:
        status["error"] = repr(e)
        sys.stderr.write(f"hil-session: {e}\n")
    finally:
        for p in procs:
            terminate(p)
        status["iface_after"] = iface_state(iface)
        if os.path.exists(wall_part):
            os.remove(wall_part)
        for s, h in old.items():
            signal.signal(s, h)
        status["interrupted"] = stopping["flag"]
        status["rc"] = rc
        tmp = os.path.join(out, "inside.json.part")
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(status, f, indent=1, default=str)
        os.replace(tmp, os.path.join(out, "inside.json"))
    return rc


def _clean_parts(out: str) -> None:
    for name in os.listdir(out) if os.path.isdir(out) else []:
        if name.endswith(".part"):
            os.remove(os.path.join(out, name))


def prepare_out(out: str) -> None:
    """An --out folder is new, empty, or an earlier session's (whose outputs are removed so
    that nothing of that run is taken for this one's); anything else is refused."""
    if not os.path.exists(out):
        os.makedirs(out)
        return
    names = os.listdir(out)
    if not names:
        return
    if "session.json" not in names and "session-cfg.json" not in names and "inside.json" not in names:
        raise SystemExit(f"hil-session: {out} is not empty and holds no earlier session: "
                         "give a new or empty folder")
    for n in names:
        p = os.path.join(out, n)
        if n in OUTPUTS or n.endswith(".part"):
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)


def _make_cfg(scenario: str, out: str, duration_s: float, real_time=False, flight_node="host",
              progress_s=60.0, during=None, logger="canlog", iface="vcan0", node_wait_s=10.0,
              board=CM3_BOARDS[0], **opts) -> dict:
    if flight_node == "cm3" and real_time:
        raise SystemExit("hil-session: --flight-node cm3 runs lock-step only: the image's loop "
                         "takes its clock from the harness's time frames (fsw/port/mcu/README.md)")
    if flight_node == "external" and not real_time:
        raise SystemExit("hil-session: --flight-node external needs --real-time: lock-step moves "
                         "the flight node's clock with the harness's time frames, and an external "
                         "computer runs on its own clock")
    prepare_out(out)
    opts.setdefault("law", "adcs")
    cfg = {"scenario": os.path.abspath(scenario), "out": os.path.abspath(out),
           "duration_s": duration_s, "real_time": real_time, "flight_node": flight_node,
           "law": opts["law"], "plant_args": plant_args(opts), "progress_s": progress_s,
           "during": during, "logger": logger, "options": opts, "iface": iface,
           "node_wait_s": node_wait_s, "board": board,
           "rt_host": {"prio": opts.get("rt_prio"), "mlock": bool(opts.get("rt_mlock")),
                       "cpus": opts.get("rt_cpus")},
           "host_check": host_check()}
    if flight_node == "cm3":
        _cm3_image(cfg["law"], board)  # a board that does not exist stops here
    with open(os.path.join(out, "session-cfg.json"), "w", encoding="utf-8") as f:
        json.dump(cfg, f, indent=1)
    return cfg


def _finish(cfg: dict, bus: dict, interrupted: bool, wall_s: float, report: bool) -> dict:
    """The verdict, the decoded telemetry, the report and session.json of one session."""
    out = cfg["out"]
    _clean_parts(out)
    inside = {}
    try:
        with open(os.path.join(out, "inside.json"), encoding="utf-8") as f:
            inside = json.load(f)
    except OSError:
        pass
    session = {"scenario": cfg["scenario"], "duration_s": cfg["duration_s"], "clock":
               "real-time" if cfg["real_time"] else "lock-step", "flight_node": cfg["flight_node"],
               "options": cfg["options"], "plant_args": cfg["plant_args"], "bus": bus,
               "inside": inside, "interrupted": interrupted, "wall_s": wall_s,
               "logger": cfg.get("logger", "canlog"), "host_check": cfg.get("host_check"),
               "rt_host": cfg.get("rt_host")}
    if cfg["flight_node"] == "cm3":
        # the target's own account (fsw-stats.txt from hil/py/pil.py): what the report shows
        session["cm3"] = {k: v for k, v in stats_file.values(os.path.join(out, "fsw-stats.txt")).items()
                          if k.startswith("cm3_") or k in ("num", "frames_in", "frames_out",
                                                           "tx_failed", "node_errors")}
    if os.path.exists(os.path.join(out, "bus.log")) and os.path.exists(os.path.join(out, "bus-wall.log")):
        session["logs"] = log_check(out, tail_ok=cfg["flight_node"] == "external")
    session["why_not_ok"] = verdict(session, out)
    session["ok"] = not session["why_not_ok"]
    if os.path.exists(os.path.join(out, "bus.log")):
        try:
            decode_flight(out)
        except Exception as e:  # the report says what it could not read
            session["decode_error"] = repr(e)
    if report:
        import hil_report
        try:
            hil_report.make_report(out, session)
        except Exception as e:
            hil_report.write_summary(out, session, [], error=repr(e))
    tmp = os.path.join(out, "session.json.part")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(session, f, indent=1, default=str)
    os.replace(tmp, os.path.join(out, "session.json"))
    return session


def run_session(scenario: str, out: str, duration_s: float, real_time=False, flight_node="host",
                report=True, vcan_mode="auto", progress_s=60.0, timeout_s=None, during=None,
                logger="canlog", iface="vcan0", board=CM3_BOARDS[0], **opts) -> dict:
    """Host side: the whole session, one call. opts: the parameter options of plant_args
    (law, seed, faults, sets, gain, ...); board: the Cortex-M3 board of --flight-node cm3. A physical interface (not vcanN) is used where it is,
    on this host, without the vcan runner. Returns session.json's content."""
    cfg = _make_cfg(scenario, out, duration_s, real_time, flight_node, progress_s, during,
                    logger, iface, board=board, **opts)
    if timeout_s is None:
        timeout_s = 120.0 + duration_s * (1.2 if real_time else 0.5)
        if flight_node == "cm3":
            timeout_s = 120.0 + duration_s * 1.0  # the image's link: a few times real time
    t0 = time.monotonic()
    prog = Progress(sys.stderr, duration_s)
    argv = [sys.executable, os.path.abspath(__file__), "--inside",
            os.path.join(cfg["out"], "session-cfg.json")]
    try:
        if flight_node == "cm3" and iface.startswith("vcan"):
            bus, interrupted = _cm3_bus(cfg, argv, vcan_mode, timeout_s, prog)
        elif iface.startswith("vcan"):
            # the host's real-time class for the User-Mode Linux process (vcanrun.run; a
            # native bus has the plant and the logger take it themselves)
            kw = {"host_rt_prio": opts["rt_prio"]} if opts.get("rt_prio") and real_time else {}
            bus, interrupted = buses.vcan(argv, vcan_mode, timeout_s, prog, **kw)
        else:
            bus, interrupted = buses.native(argv, iface, timeout_s, prog)
        if not interrupted and bus.get("returncode") == 0:
            prog.done()
    finally:
        prog.close()
    return _finish(cfg, bus, interrupted, time.monotonic() - t0, report)


def _cm3_bus(cfg: dict, argv: list, vcan_mode: str, timeout_s: float, stderr) -> tuple:
    """The bus with the session's Cortex-M3 image on it (buses.vcan_cm3)."""
    return buses.vcan_cm3(_cm3_image(cfg["law"], cfg.get("board", CM3_BOARDS[0])), CM3_ICOUNT,
                          os.path.join(cfg["out"], "qemu.err"), argv, vcan_mode, timeout_s, stderr)


def run_sessions(sessions: list, vcan_mode="auto", report=False) -> list:
    """Several lock-step sessions on one bus, one after the other (one User-Mode Linux boot):
    each item the keyword arguments of run_session (scenario, out, duration_s, ...). Returns
    their session.json contents, in order."""
    cfgs = [_make_cfg(**{k: v for k, v in kw.items()}) for kw in sessions]
    batch = os.path.join(cfgs[0]["out"], "..", f"batch-{os.getpid()}.json")
    with open(batch, "w", encoding="utf-8") as f:
        json.dump([os.path.join(c["out"], "session-cfg.json") for c in cfgs], f)
    timeout_s = 120.0 + sum(c["duration_s"] * 0.5 + 10.0 for c in cfgs)
    t0 = time.monotonic()
    argv = [sys.executable, os.path.abspath(__file__), "--inside-batch", batch]
    if any(c["flight_node"] == "cm3" for c in cfgs):
        # one image for the batch: its QEMU is reset between the sessions (pil.Cm3Node.stop)
        if len({(c["flight_node"], _cm3_image(c["law"], c["board"])) for c in cfgs}) != 1:
            raise SystemExit("hil-session: a cm3 batch runs one image: every session cm3, "
                             "of one number system")
        timeout_s += sum(c["duration_s"] * 0.5 + 20.0 for c in cfgs)
        bus, interrupted = _cm3_bus(cfgs[0], argv, vcan_mode, timeout_s, sys.stderr)
    else:
        bus, interrupted = buses.vcan(argv, vcan_mode, timeout_s, sys.stderr)
    os.remove(batch)
    wall = (time.monotonic() - t0) / len(cfgs)
    return [_finish(c, bus, interrupted, wall, report) for c in cfgs]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--inside-batch"]:
        with open(argv[1], encoding="utf-8") as f:
            paths = json.load(f)
        rc = 0
        for path in paths:
            with open(path, encoding="utf-8") as f:
                rc |= run_inside(json.load(f))
        return rc
    if argv[:1] == ["--inside"]:
        with open(argv[1], encoding="utf-8") as f:
            cfg = json.load(f)
        during = None
        if cfg.get("during"):
            # "FILE.py:FUNCTION", imported here, inside the bus (tests: python-can beside the nodes)
            import importlib.util
            path, func = cfg["during"].rsplit(":", 1)
            spec = importlib.util.spec_from_file_location("hil_during", path)
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
            during = getattr(mod, func)
        return run_inside(cfg, during)
    p = argparse.ArgumentParser(prog="hil/session", description=__doc__.split("\n\n")[0])
    p.add_argument("scenario")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--orbits", type=float)
    g.add_argument("--duration-s", type=float)
    p.add_argument("--seed", type=int)
    p.add_argument("--real-time", action="store_true")
    p.add_argument("--flight-node", choices=("host", "qemu-arm", "external", "cm3"),
                   default="host",
                   help="external: no flight node is started; a computer already on the bus "
                        "(--iface) is the flight node (needs --real-time); cm3: the Cortex-M3 "
                        "flight image under qemu-system-arm (lock-step)")
    p.add_argument("--board", choices=CM3_BOARDS, default=CM3_BOARDS[0],
                   help="--flight-node cm3: the Cortex-M3 board the image is built for and "
                        "QEMU models (default mps2-an385; make CROSS_COMPILE=arm-none-eabi- "
                        "BOARD=lm3s6965evb builds the other)"),
    p.add_argument("--iface", default="vcan0", help="the CAN interface (default vcan0, brought "
                                                     "up by hil/uml; any other must exist)")
    p.add_argument("--boards", default=None, help="the boards to emulate, e.g. mag,asb (default "
                                                   "all: mag,mtq,asb,css)")
    p.add_argument("--node-wait-s", type=float, default=10.0,
                   help="external node: how long to wait for its heartbeat")
    p.add_argument("--law", choices=("adcs", "adcs-float", "bdot", "bdot-float", "none"),
                   default="adcs")
    p.add_argument("--fault", action="append", default=[])
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    p.add_argument("--gain", type=float)
    p.add_argument("--kpoint", type=float)
    p.add_argument("--mtq-max", type=float)
    p.add_argument("--duty-ms", type=int)
    p.add_argument("--tumble", type=float)
    p.add_argument("--ideal-boards", action="store_true")
    p.add_argument("--knowledge", choices=("tracker", "mekf"), default=None,
                   help="attitude knowledge: star tracker + gyro, or magnetometer + sun sensors + gyro")
    p.add_argument("--css-albedo", action="store_true")
    p.add_argument("--css-cal", choices=("measured", "nominal"), default=None)
    p.add_argument("--logger", choices=("canlog", "candump"), default="canlog")
    p.add_argument("--pace", type=float, help="lock-step at most X times real time (for a "
                                              "ground tool on the bus)")
    p.add_argument("--grants", choices=("on", "off"), default=None,
                   help="lock-step time grants (default on), or the two-tick barrier")
    p.add_argument("--node-grants", choices=("on", "off"), default=None,
                   help="off: the host or qemu-arm flight node ignores the grants (as a flight "
                        "computer that does not implement them)")
    p.add_argument("--out", default=None)
    p.add_argument("--vcan", choices=("auto", "native", "uml"), default="auto")
    p.add_argument("--progress-s", type=float, default=60.0)
    p.add_argument("--no-report", action="store_true")
    r = p.add_argument_group("real time (--real-time)", "the host's preparation and the "
                             "deadlines' budgets (hil/README.md \"Real time\")")
    r.add_argument("--rt-prio", type=int, metavar="N", help="SCHED_FIFO priority N (1..99) for "
                   "the plant and the logger; inside User-Mode Linux also the host's SCHED_FIFO "
                   "N for the UML process (kernel RT throttling untouched, RLIMIT_RTTIME set)")
    r.add_argument("--rt-mlock", action="store_true", help="mlockall in the plant and the logger")
    r.add_argument("--rt-cpus", metavar="LIST", help="CPU affinity of the plant and the logger, "
                   "e.g. 1 or 0,1")
    r.add_argument("--rt-start-budget-us", type=int, help="a cycle starts at most this late "
                   "(default 10 %% of the control cycle: 10000)")
    r.add_argument("--rt-reply-budget-us", type=int, help="each board answers SYNC within this "
                   "(default the command phase, the flight's deadline for its sensors: 20000)")
    r.add_argument("--rt-cmd-budget-us", type=int, help="the torquer command at most this after "
                   "the command phase (default 10000)")
    r.add_argument("--rt-allowed-breaks", type=int, help="breaks of each budget the session may "
                   "have and be ok (default 0)")
    a = p.parse_args(argv)
    dur = a.duration_s if a.duration_s else _orbit_duration_s(a.scenario, a.orbits or 3.0)
    dur = round(dur, 6)  # whole microseconds (the plant's command line takes nothing finer)
    out = a.out or os.path.join("build", "hil", time.strftime("session-%Y%m%d-%H%M%S"))
    s = run_session(a.scenario, out, dur, real_time=a.real_time, flight_node=a.flight_node,
                    report=not a.no_report, vcan_mode=a.vcan, progress_s=a.progress_s,
                    logger=a.logger, law=a.law, seed=a.seed, faults=a.fault, sets=a.set,
                    gain=a.gain, kpoint=a.kpoint, mtq_max=a.mtq_max, duty_ms=a.duty_ms,
                    tumble=a.tumble, ideal_boards=a.ideal_boards, pace=a.pace, iface=a.iface,
                    boards=a.boards, node_wait_s=a.node_wait_s, knowledge=a.knowledge,
                    css_albedo=a.css_albedo, css_cal=a.css_cal, grants=a.grants,
                    node_grants=a.node_grants, rt_prio=a.rt_prio,
                    rt_mlock=a.rt_mlock, rt_cpus=a.rt_cpus,
                    rt_start_budget_us=a.rt_start_budget_us,
                    rt_reply_budget_us=a.rt_reply_budget_us, rt_cmd_budget_us=a.rt_cmd_budget_us,
                    rt_allowed_breaks=a.rt_allowed_breaks, board=a.board)
    verdict_text = "ok" if s["ok"] else "FAILED: " + "; ".join(s["why_not_ok"])
    sys.stderr.write(f"hil-session: {verdict_text}; bus {s['bus'].get('mode')} "
                     f"({s['bus'].get('reason', '')}); session folder {out}\n")
    return 0 if s["ok"] else (130 if s["interrupted"] else 1)


if __name__ == "__main__":
    sys.exit(main())
