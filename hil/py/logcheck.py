"""The log check of a HIL session: the simulated-time bus log (the plant's bus model, bus.log)
against what the logger saw on the interface (bus-wall.log), frame by frame per sender, both
read strictly (a line that is not a frame is counted, never skipped). Pure: files in, a dict
out (tests/py/test_verdict.py, tests/py/test_session_parts.py).
"""

from __future__ import annotations

import os
import re
from collections import defaultdict

import icd


# One line of a candump -L log: "(seconds) interface frame", the frame as can-utils' lib.c
# writes it: a standard (3 hex digits) or extended (8 hex digits) identifier; "#" and data
# bytes, "#R" and an optional length for a remote frame, "##" a flags digit and data for CAN FD.
# An error frame is an 8-digit identifier with CAN_ERR_FLAG (0x20000000) set.
LOG_LINE = re.compile(r"^\((\d+\.\d+)\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})"
                      r"(#R[0-9A-F]?|#(?:[0-9A-F]{2}){0,8}|##[0-9A-F](?:[0-9A-F]{2}){0,64})$")
CAN_ERR_FLAG = 0x20000000


def parse_log(path: str) -> dict:
    """A candump -L log read strictly: {"frames": [(kind, id, payload)], "unreadable": [(line
    number, text)]}. kind: "std", "ext" (29-bit), "err" (an error frame); payload: the data
    in hex, "R" and the length for a remote frame, "#" and the flags for CAN FD. A line that is
    not a frame is kept as unreadable, never skipped."""
    frames, bad = [], []
    with open(path, encoding="ascii", errors="replace") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            head, _, frame = line.rpartition(" ")
            m = LOG_LINE.match(f"{head} {frame.upper()}")  # hex digits of either case
            if m is None:
                bad.append((n, line[:120]))
                continue
            ident, payload = m[3], m[4][1:]
            i = int(ident, 16)
            kind = "std" if len(ident) == 3 else "err" if i & CAN_ERR_FLAG else "ext"
            frames.append((kind, i, payload))
    return {"frames": frames, "unreadable": bad}


def sender(kind: str, i: int):
    """The sender of a frame: the DBC's (hil/py/icd.py) for a frame of the ICD, "harness" for
    the time frame, "ground" for NMT, the mode command and the SDO requests, else the CANopen
    node id (the onboard computer 1, the boards 2..5); an identifier the ICD does not have is
    the node of its low seven bits (CANopen's predefined set); "extended" and "error" for the
    others."""
    if kind == "ext":
        return "extended"
    if kind == "err":
        return "error"
    node = icd.sender(i)
    if node is None:
        return i & 0x7F
    return node.lower() if node in ("HARNESS", "GROUND") else icd.node_id(node)


def _streams(parsed: dict) -> dict:
    """{(sender, kind, id, remote): [payload, ...]} of a parsed log, in the log's order."""
    out = defaultdict(list)
    for kind, i, payload in parsed["frames"]:
        out[(sender(kind, i), kind, i, payload.startswith("R"))].append(payload)
    return dict(out)


def log_check_files(sim_path: str, wall_path: str, tail_ok: bool = False) -> dict:
    """The simulated-time bus log (the plant's bus model) against what the logger saw on the
    interface: every message of every node (standard, extended, remote, error and FD frames
    alike), with the same data, in the order its node sent it (messages of one node may
    interleave differently: the model arbitrates frames ready at once by identifier, as CAN
    does, where vcan keeps the order of the send calls). tail_ok: an external node goes on
    after the plant has stopped listening; what the logger saw of it after the plant's last
    frame of that message is not the session's. A line of either log that is not a frame is
    counted (unreadable), never skipped."""
    ps, pw = parse_log(sim_path), parse_log(wall_path)
    sim, wall = _streams(ps), _streams(pw)
    missing = extra = reordered = 0
    first = []
    for key in sorted(set(sim) | set(wall), key=str):
        a, b = sim.get(key, []), wall.get(key, [])
        n = min(len(a), len(b))
        missing += max(0, len(a) - len(b))
        extra += 0 if tail_ok else max(0, len(b) - len(a))
        diff = [k for k in range(n) if a[k] != b[k]]
        reordered += len(diff)
        if (diff or len(a) != len(b)) and len(first) < 5:
            first.append({"sender": str(key[0]), "kind": key[1], "id": f"0x{key[2]:X}",
                          "remote": key[3], "bus_log": len(a), "bus_wall_log": len(b),
                          "first_difference": diff[0] if diff else n})
    count = lambda p, k: sum(1 for f in p["frames"] if f[0] == k)
    return {"frames_sim_log": len(ps["frames"]), "frames_bus": len(pw["frames"]),
            "missing_from_bus": missing, "extra_on_bus": extra, "out_of_order": reordered,
            "unreadable_lines": len(ps["unreadable"]) + len(pw["unreadable"]),
            "first_unreadable": (ps["unreadable"] + pw["unreadable"])[:3],
            "extended_frames": count(pw, "ext"), "error_frames": count(pw, "err"),
            "remote_frames": sum(1 for f in pw["frames"] if f[2].startswith("R")),
            "differences": first}


def log_check(out: str, tail_ok: bool = False) -> dict:
    """log_check_files on a session folder's bus.log and bus-wall.log."""
    return log_check_files(os.path.join(out, "bus.log"), os.path.join(out, "bus-wall.log"),
                           tail_ok)


def files_equal(a: str, b: str) -> tuple:
    """(True, None) when the two files hold the same bytes, else (False, the offset of the
    first byte that differs or is missing from one of them)."""
    with open(a, "rb") as fa, open(b, "rb") as fb:
        x, y = fa.read(), fb.read()
    if x == y:
        return True, None
    n = min(len(x), len(y))
    return False, next((i for i in range(n) if x[i] != y[i]), n)

