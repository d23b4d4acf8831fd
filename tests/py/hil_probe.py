"""python-can beside the nodes of a HIL session (run inside the bus by hil/py/hil_session.py,
cfg "during"): listens to vcan0 for the whole session and, once the harness time has passed
MODE_CMD_AT_S, sends a ground mode command (OBC_MODE_CMD: SAFE). Writes what it saw to
OUT/probe.json; test_hil.py judges it.
"""

import json
import os
import socket
import time

import can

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
            if sent is None and m.arbitration_id == 0x010:
                t_us = int.from_bytes(bytes(m.data)[3:8], "little")
                if t_us >= MODE_CMD_AT_S * 1e6:
                    data = bytes([MODE_SAFE | (1 << 4), 0xA5])
                    bus.send(can.Message(arbitration_id=0x201, data=data, is_extended_id=False))
                    sent = {"after_frame": len(frames), "harness_t_us": t_us}
    finally:
        bus.shutdown()
    res = {"frames": frames, "mode_cmd": sent}
    path = os.path.join(info["out"], "probe.json")
    with open(path + ".part", "w", encoding="ascii") as f:
        json.dump(res, f)
    os.replace(path + ".part", path)
    return {"n": len(frames), "mode_cmd": sent}
