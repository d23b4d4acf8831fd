"""The HIL session runner (issue 7): the plant node adcs-plant, the flight node adcs-fsw (host
build, or the ARM Linux build under qemu-arm) and a candump -L logger on one SocketCAN bus,
brought up by hil/uml (native vcan0 or inside User-Mode Linux, chosen and reported), then a
session folder with the bus log, telemetry and a report (hil/py/hil_report.py).

    hil/session SCENARIO [--orbits X | --duration-s S] [--seed N] [--real-time] [--law adcs|bdot]
                [--flight-node host|qemu-arm] [--fault SPEC]... [--out DIR] [--no-report]

Inside the bus (one vcan-run: every node of a session must share its vcan0, hil/README.md)
this file runs again as ``--inside``: it starts the logger, then the flight node (waits for its
"ready"), then the plant, relays the plant's progress lines, and when the plant has finished
stops the flight node and the logger with SIGTERM (they write their counters and flush), so
no process outlives the session. Files are written under temporary names (``.part``) and
renamed when complete; a session that fails or is interrupted leaves no ``.part`` behind.

The session folder:
    bus.log          the bus in candump -L format, simulated time (the plant's bus model)
    bus-wall.log     what candump -L saw on vcan0, kernel time (the check that nothing was lost)
    plant.csv        plant truth per output period
    plant-stats.txt  the plant's counters (misses, timeouts, faults, real-time jitter)
    fsw-stats.txt    the flight node's counters (rejected frames per reason, mode, ...)
    flight-tlm.csv   the flight telemetry decoded from bus.log with the DBC (cantools)
    report/          PNG plots and summary.md (hil/py/hil_report.py)
    session.json     what was run, where (native/uml), and the exit status of each node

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

HOST_BIN = os.path.join(ROOT, "build", "host", "bin")
ARM_BIN = os.path.join(ROOT, "build", "armhf", "bin")
QEMU_ARM = ["qemu-arm", "-L", "/usr/arm-linux-gnueabihf"]
RCVBUF = 8388608
LOGGER_RCVBUF = 67108864  # the logger's: a lock-step session outruns it for seconds at a time


def _orbit_duration_s(scenario: str, orbits: float) -> float:
    import math
    a = 6878137.0
    with open(scenario, encoding="utf-8") as f:
        for line in f:
            parts = line.split("#", 1)[0].split("=")
            if len(parts) == 2 and parts[0].strip() == "orbit_a_m":
                a = float(parts[1])
    return orbits * 2.0 * math.pi * math.sqrt(a ** 3 / 3.986004418e14)


def bdot_gain(scenario: str, gain: float = 1.0) -> str:
    """The B-dot gain of adcs-sil --law bdot for this scenario, as the plant computes it."""
    out = subprocess.run([os.path.join(HOST_BIN, "adcs-plant"), scenario, "--gain", str(gain),
                          "--print-gain"], capture_output=True, text=True, check=True)
    return out.stdout.strip()


def _terminate(p: subprocess.Popen, timeout: float = 5.0) -> int:
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    return p.returncode


def _wait_logged(log_path: str, tag: int) -> None:
    """cansend a marker (0x7FF) until candump has written it: the logger is listening."""
    for _ in range(200):
        subprocess.run(["cansend", "vcan0", f"7FF#{tag:02X}"], check=False)
        time.sleep(0.05)
        with open(log_path, encoding="ascii", errors="replace") as f:
            if f"7FF#{tag:02X}" in f.read():
                return
    raise RuntimeError("candump did not log the marker")


def _count_lines(path: str) -> int:
    try:
        with open(path, "rb") as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


def run_inside(cfg: dict, during=None) -> int:
    """Run one session on the vcan0 that exists here. cfg: scenario, out, seed, duration_s,
    real_time, flight_node, faults, bdot_k, mode (initial flight mode), ack_timeout_ms."""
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
    # writing through hostfs while the nodes run made it fall behind and lose frames
    shm = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else out
    wall_part = os.path.join(shm, f"adcs-bus-wall-{os.getpid()}.log.part")
    rc = 1
    try:
        logf = open(wall_part, "w", encoding="ascii")
        dump = subprocess.Popen(["candump", "-L", "-r", str(LOGGER_RCVBUF), "vcan0"], stdout=logf,
                                stderr=subprocess.DEVNULL)
        procs.append(dump)
        _wait_logged(wall_part, 0)

        r_fd, w_fd = (-1, -1) if cfg.get("real_time") else os.pipe()
        fsw = [os.path.join(HOST_BIN, "adcs-fsw")]
        if cfg.get("flight_node") == "qemu-arm":
            fsw = QEMU_ARM + [os.path.join(ARM_BIN, "adcs-fsw")]
        fsw += ["--can", "vcan0", "--stats", os.path.join(out, "fsw-stats.txt")]
        if cfg.get("law", "adcs") == "adcs":
            fsw += ["--law", "adcs", "--tables", cfg["tables"]]
        elif cfg.get("law") == "bdot":
            fsw += ["--law", "bdot", "--bdot-k", cfg["bdot_k"]]
        else:
            fsw += ["--law", "none"]
        if cfg.get("mode"):
            fsw += ["--mode", cfg["mode"]]
        if cfg.get("real_time"):
            fsw += ["--clock", "monotonic"]
        else:
            fsw += ["--clock", "lockstep", "--ack-fd", str(w_fd)]
        fsw_err = open(os.path.join(out, "fsw.err"), "w", encoding="utf-8")
        # lock-step: the nodes yield to the logger (their timing does not matter, its does)
        nice = [] if cfg.get("real_time") else ["nice", "-n", "5"]

        def start_flight():
            p = subprocess.Popen(nice + fsw, stderr=subprocess.PIPE, text=True,
                                 pass_fds=() if w_fd < 0 else (w_fd,))
            procs.append(p)
            line = p.stderr.readline()
            fsw_err.write(line)
            if "ready" not in line:
                raise RuntimeError(f"flight node did not start: {line}{p.stderr.read()}")
            threading.Thread(target=lambda: shutil.copyfileobj(p.stderr, fsw_err),
                             daemon=True).start()
            return p

        # lock-step: the flight node waits for the plant's time frames, so it starts first;
        # real time: it runs on its own clock from its start, so it starts after the plant
        # (whose first cycle is 300 ms after its own start), and the plant logs all it sends
        flight = None if cfg.get("real_time") else start_flight()

        plant = [os.path.join(HOST_BIN, "adcs-plant"), cfg["scenario"], "--out", out,
                 "--can", "vcan0", "--duration-s", str(cfg["duration_s"]),
                 "--progress-s", str(cfg.get("progress_s", 60))]
        if cfg.get("seed") is not None:
            plant += ["--seed", str(cfg["seed"])]
        if cfg.get("real_time"):
            plant += ["--real-time"]
        else:
            plant += ["--ack-fd", str(r_fd), "--ack-timeout-ms",
                      str(cfg.get("ack_timeout_ms", 2000))]
        for f in cfg.get("faults", []):
            plant += ["--fault", f]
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
            # the hook says when it is on the bus (info["ready"].set()), then the plant starts
            info["ready"].wait(30.0)
        t0 = time.monotonic()
        pl = subprocess.Popen(nice + plant, stderr=subprocess.PIPE, text=True,
                              pass_fds=() if r_fd < 0 else (r_fd,))
        procs.append(pl)
        if flight is None:
            time.sleep(0.05)
            flight = start_flight()
            info["flight"] = flight
        for fd in (r_fd, w_fd):
            if fd >= 0:
                os.close(fd)
        info["plant"] = pl
        info["t0"] = t0
        for ln in pl.stderr:
            sys.stderr.write(ln)
            sys.stderr.flush()
            if "cycles done, listening until stopped" in ln:
                # real time: stop the flight node first, so that the plant logs its last frame
                time.sleep(0.2)
                status["fsw_rc"] = _terminate(flight)
                pl.send_signal(signal.SIGTERM)
        status["plant_rc"] = pl.wait()
        status["wall_s"] = time.monotonic() - t0
        if th is not None:
            th.join(60.0)
            status["during"] = info["during_result"]
        # the logger has every frame of the bus model (plus its start-up marker), or 10 s passed
        want = _count_lines(os.path.join(out, "bus.log"))
        for _ in range(200):
            if _count_lines(wall_part) >= want + 1:
                break
            time.sleep(0.05)
        time.sleep(0.2)
        status["fsw_rc"] = _terminate(flight) if "fsw_rc" not in status else status["fsw_rc"]
        status["candump_rc"] = _terminate(dump)
        logf.close()
        shutil.copyfile(wall_part, wall_final + ".part")
        os.replace(wall_final + ".part", wall_final)
        os.remove(wall_part)
        rc = 0 if status["plant_rc"] == 0 and status["fsw_rc"] == 0 and not stopping["flag"] else 1
    except Exception as e:
        status["error"] = repr(e)
        sys.stderr.write(f"hil-session: {e!r}\n")
    finally:
        for p in procs:
            _terminate(p)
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


def decode_flight(out: str) -> None:
    """flight-tlm.csv: OBC_TLM, MAG_MEAS and MTQ_CMD decoded from bus.log with the DBC."""
    import csv
    import cantools
    db = cantools.database.load_file(os.path.join(ROOT, "fsw", "icd", "adcs.dbc"))
    names = {"OBC_TLM": "tlm", "MAG_MEAS": "mag", "MTQ_CMD": "cmd"}
    last = {}
    rows = []
    with open(os.path.join(out, "bus.log"), encoding="ascii") as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3:
                continue
            t = float(parts[0].strip("()"))
            ident, data = parts[2].split("#", 1)
            try:
                msg = db.get_message_by_frame_id(int(ident, 16))
            except KeyError:
                continue
            if msg.name not in names:
                continue
            try:
                sig = msg.decode(bytes.fromhex(data), decode_choices=False)
            except Exception:
                continue
            last[names[msg.name]] = sig
            if msg.name == "OBC_TLM":
                row = {"t_s": f"{t:.6f}"}
                for k, v in sig.items():
                    row[k] = v
                for k, v in last.get("mag", {}).items():
                    row[k] = v
                for k, v in last.get("cmd", {}).items():
                    row[k] = v
                rows.append(row)
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    tmp = os.path.join(out, "flight-tlm.csv.part")
    with open(tmp, "w", newline="", encoding="ascii") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(out, "flight-tlm.csv"))


def _frames(path: str) -> list:
    out = []
    with open(path, encoding="ascii", errors="replace") as f:
        for line in f:
            parts = line.split()
            if len(parts) == 3 and "#" in parts[2]:
                out.append(parts[2].upper())
    return out


def log_check(out: str) -> dict:
    """The simulated-time bus log (the plant's bus model) against what candump saw on vcan0:
    the same frames (ID and data), as multisets; candump's start-up markers (0x7FF) aside."""
    from collections import Counter
    sim = Counter(_frames(os.path.join(out, "bus.log")))
    wall = _frames(os.path.join(out, "bus-wall.log"))
    while wall and wall[0].startswith("7FF#"):
        wall.pop(0)
    wall_c = Counter(wall)
    return {"frames_sim_log": sum(sim.values()), "frames_candump": sum(wall_c.values()),
            "missing_from_candump": sum((sim - wall_c).values()),
            "extra_in_candump": sum((wall_c - sim).values())}


def run_session(scenario: str, out: str, duration_s: float, seed=None, real_time=False,
                flight_node="host", faults=(), report=True, vcan_mode="auto",
                ack_timeout_ms=2000, progress_s=60.0, timeout_s=None, mode=None,
                during=None, law="adcs") -> dict:
    """Host side: the whole session, one call. Returns session.json's content."""
    import vcanrun
    os.makedirs(out, exist_ok=True)
    cfg = {"scenario": os.path.abspath(scenario), "out": os.path.abspath(out),
           "duration_s": duration_s, "seed": seed, "real_time": real_time,
           "flight_node": flight_node, "faults": list(faults), "bdot_k": bdot_gain(scenario),
           "ack_timeout_ms": ack_timeout_ms, "progress_s": progress_s, "mode": mode,
           "during": during}
    if law == "adcs":
        # the ground's uplink and gains for the ADCS application, as adcs-sil --law adcs
        tables = subprocess.run([os.path.join(HOST_BIN, "adcs-plant"), scenario,
                                 "--print-adcs-tables"], capture_output=True, text=True,
                                check=True).stdout
        cfg["tables"] = os.path.join(cfg["out"], "adcs-tables.txt")
        with open(cfg["tables"], "w", encoding="ascii") as f:
            f.write(tables)
    cfg["law"] = law
    cfg_path = os.path.join(out, "session-cfg.json")
    with open(cfg_path, "w", encoding="utf-8") as f:
        json.dump(cfg, f, indent=1)
    if timeout_s is None:
        timeout_s = 120.0 + duration_s * (1.2 if real_time else 0.5)
    t0 = time.monotonic()
    interrupted = False
    try:
        res = vcanrun.run([sys.executable, os.path.abspath(__file__), "--inside", cfg_path],
                          mode=vcan_mode, timeout=timeout_s, cwd=ROOT, stdout=sys.stdout,
                          stderr=sys.stderr)
        bus = {"mode": res.mode, "reason": res.reason, "returncode": res.returncode,
               "boot_s": res.boot_s, "wall_s": res.wall_s}
    except KeyboardInterrupt:
        interrupted = True
        bus = {"mode": "?", "returncode": 130}
    _clean_parts(out)
    inside = {}
    try:
        with open(os.path.join(out, "inside.json"), encoding="utf-8") as f:
            inside = json.load(f)
    except OSError:
        pass
    ok = (not interrupted and bus["returncode"] == 0 and inside.get("rc") == 0
          and os.path.exists(os.path.join(out, "bus.log")))
    session = {"scenario": scenario, "duration_s": duration_s, "seed": seed, "law": law,
               "clock": "real-time" if real_time else "lock-step", "flight_node": flight_node,
               "faults": list(faults), "bus": bus, "inside": inside, "ok": ok,
               "interrupted": interrupted, "wall_s": time.monotonic() - t0}
    if ok:
        session["logs"] = log_check(out)
        decode_flight(out)
        if report:
            import hil_report
            hil_report.make_report(out, session)
    tmp = os.path.join(out, "session.json.part")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(session, f, indent=1, default=str)
    os.replace(tmp, os.path.join(out, "session.json"))
    return session


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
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
    p.add_argument("--flight-node", choices=("host", "qemu-arm"), default="host")
    p.add_argument("--fault", action="append", default=[])
    p.add_argument("--mode", choices=("safe", "detumble", "pointing", "scripted"))
    p.add_argument("--law", choices=("adcs", "bdot"), default="adcs",
                   help="adcs: the ADCS application (SAFE -> DETUMBLE -> POINTING, adcs-sil "
                        "--law adcs); bdot: B-dot only in DETUMBLE (adcs-sil --law bdot)")
    p.add_argument("--out", default=None)
    p.add_argument("--vcan", choices=("auto", "native", "uml"), default="auto")
    p.add_argument("--progress-s", type=float, default=60.0)
    p.add_argument("--no-report", action="store_true")
    a = p.parse_args(argv)
    dur = a.duration_s if a.duration_s else _orbit_duration_s(a.scenario, a.orbits or 3.0)
    out = a.out or os.path.join("build", "hil", time.strftime("session-%Y%m%d-%H%M%S"))
    s = run_session(a.scenario, out, dur, seed=a.seed, real_time=a.real_time,
                    flight_node=a.flight_node, faults=a.fault, report=not a.no_report,
                    vcan_mode=a.vcan, progress_s=a.progress_s, mode=a.mode, law=a.law)
    sys.stderr.write(f"hil-session: {'ok' if s['ok'] else 'FAILED'}; bus {s['bus'].get('mode')} "
                     f"({s['bus'].get('reason', '')}); session folder {out}\n")
    return 0 if s["ok"] else (130 if s["interrupted"] else 1)


if __name__ == "__main__":
    sys.exit(main())
