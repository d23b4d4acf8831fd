"""python-can beside the nodes of a HIL session (run inside the bus by hil/py/hil_session.py,
cfg "during"): listens to vcan0 for the whole session and, once the harness time has passed
MODE_CMD_AT_S, sends a ground mode command (OBC_MODE_CMD: SAFE). Writes what it saw to
OUT/probe.json; test_hil.py judges it.
"""

import json
import os
import sys
import socket
import time

import can

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)

MODE_CMD_AT_S = 10.0
MODE_SAFE = 0


def listen(info):
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    try:
        # SO_RCVBUFFORCE (33 on Linux; Python's socket module does not name it)
        bus.socket.setsockopt(socket.SOL_SOCKET, getattr(socket, "SO_RCVBUFFORCE", 33), 8 << 20)
    except OSError:
        bus.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    info["ready"].set()
    frames = []
    sent = None
    idle_after_exit = 0
    try:
        while idle_after_exit < 5:
            m = bus.recv(0.1)
            pl = info.get("plant")
            if m is None:
                if pl is not None and pl.poll() is not None:
                    idle_after_exit += 1
                continue
            if m.is_error_frame:
                continue
            frames.append([m.arbitration_id, bytes(m.data).hex().upper()])
            if sent is None and m.arbitration_id == icd.ID.HARNESS_TIME:
                t_us = icd.decode(icd.ID.HARNESS_TIME, m.data)["HARNESS_TIME_T"]
                if t_us >= MODE_CMD_AT_S * 1e6:
                    data = icd.encode("OBC_MODE_CMD", {"OBC_MODE_CMD_MODE": MODE_SAFE,
                                                       "OBC_MODE_CMD_COUNTER": 1,
                                                       "OBC_MODE_CMD_KEY": 0xA5})
                    bus.send(can.Message(arbitration_id=icd.ID.OBC_MODE_CMD, data=data, is_extended_id=False))
                    sent = {"after_frame": len(frames), "harness_t_us": t_us}
    finally:
        bus.shutdown()
    res = {"frames": frames, "mode_cmd": sent}
    path = os.path.join(info["out"], "probe.json")
    with open(path + ".part", "w", encoding="ascii") as f:
        json.dump(res, f)
    os.replace(path + ".part", path)
    return {"n": len(frames), "mode_cmd": sent}


def flood(info):
    """A foreign node: random identifiers, SYNC and time frames, 200 a second for 3 s after
    the plant has started (the honest-verdict test: the session must not pass)."""
    import random
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    info["ready"].set()
    rnd = random.Random(7)
    try:
        for _ in range(300):
            if info.get("plant") is not None:
                break
            time.sleep(0.01)
        time.sleep(0.5)
        for k in range(600):
            kind = k % 3
            if kind == 0:
                ident, data = rnd.randrange(0x7F0), bytes(rnd.randrange(256) for _ in range(8))
            elif kind == 1:
                ident, data = icd.ID.SYNC, bytes([rnd.randrange(1, 241)])
            else:
                ident, data = icd.ID.HARNESS_TIME, icd.encode("HARNESS_TIME", {"HARNESS_TIME_TICK": k, "HARNESS_TIME_GRANT": 0, "HARNESS_TIME_T": 10 ** 6 * k})
            bus.send(can.Message(arbitration_id=ident, data=data, is_extended_id=False))
            time.sleep(0.005)
    finally:
        bus.shutdown()
    return {"sent": 600}


def kill_flight(info):
    """Kills the flight node a few seconds into the session (the verdict test)."""
    info["ready"].set()
    for _ in range(500):
        if info.get("plant") is not None and info.get("flight") is not None:
            break
        time.sleep(0.01)
    time.sleep(2.0)
    info["flight"].kill()
    return {"killed": True}


def external_node(info):
    """The "external" flight computer of tests/py/test_hil.py: adcs-fsw on its own clock, started
    by the test (not by the session runner) before the plant, stopped after it."""
    import subprocess
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    stats = os.path.join(info["out"], "external-fsw-stats.txt")
    info["ready"].set()
    for _ in range(3000):  # powered on once the plant is up: its boot-up frame is in the log
        if info.get("plant") is not None:
            break
        time.sleep(0.01)
    p = subprocess.Popen([os.path.join(root, "build", "host", "bin", "adcs-fsw"), "--can", "vcan0",
                          "--clock", "monotonic", "--stats", stats], stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    try:
        for _ in range(6000):
            pl = info.get("plant")
            if pl is not None and pl.poll() is not None:
                break
            time.sleep(0.01)
    finally:
        p.terminate()
        p.wait(10)
    return {"ready": "ready" in line, "rc": p.returncode}


STALL_AT_S = 4.0
STALL_S = 0.35


def stall_plant(info):
    """A real-time session's stalled plant, as a loaded host stalls it: STALL_AT_S seconds into
    the session the plant is stopped (SIGSTOP) for STALL_S, three and a half control cycles,
    then continued (the verdict test: the session must not be ok, and say when)."""
    import signal
    info["ready"].set()
    for _ in range(500):
        if info.get("plant") is not None and info.get("flight") is not None:
            break
        time.sleep(0.01)
    time.sleep(STALL_AT_S)
    pid = info["plant"].pid
    t0 = time.monotonic()
    os.kill(pid, signal.SIGSTOP)
    time.sleep(STALL_S)
    os.kill(pid, signal.SIGCONT)
    return {"stopped_s": time.monotonic() - t0, "after_start_s": time.monotonic() - info["t0"]}


def bad_hook(info):
    """A hook that fails (the verdict test: its error is in the verdict)."""
    info["ready"].set()
    raise AssertionError("the hook's own check failed")


def remote_and_extended(info):
    """A foreign node that sends one remote frame (a request for MAG_MEAS) and one extended
    frame two seconds into the session: frames the nodes' sockets filter out (the verdict
    test: the bus logs or the interface's count must show them)."""
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    info["ready"].set()
    try:
        for _ in range(300):
            if info.get("plant") is not None:
                break
            time.sleep(0.01)
        time.sleep(2.0)
        bus.send(can.Message(arbitration_id=icd.ID.MAG_MEAS, is_remote_frame=True, dlc=8,
                             is_extended_id=False))
        bus.send(can.Message(arbitration_id=0x18FF0182, data=b"\x01\x02", is_extended_id=True))
    finally:
        bus.shutdown()
    return {"sent": 2}
