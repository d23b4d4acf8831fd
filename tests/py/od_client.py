"""A ground station on the bus of a HIL session (run inside the bus by hil/py/hil_session.py,
cfg "during"): the Python `canopen` package, loading the flight node's EDS
(fsw/od/adcs_obc.eds), reads and writes its object dictionary over SDO while the session runs.
tests/py/test_od_hil.py judges what it did (OUT/od-client.json).
"""
import json
import os
import sys
import time

import can
import canopen

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
EDS = icd.EDS
COMMIT = 0x74696D63  # "cmit"


def _abort_code(fn):
    """Runs an SDO transfer; returns None if it went through, else the node's abort code."""
    try:
        fn()
        return None
    except canopen.SdoAbortedError as e:
        return e.code


def session(info):
    net = canopen.Network()
    net.connect(interface="socketcan", channel="vcan0")
    node = canopen.RemoteNode(icd.node_id("OBC"), EDS)
    net.add_node(node)
    node.sdo.RESPONSE_TIMEOUT = 5.0
    t_sim = {"us": 0}

    def on_time(can_id, data, timestamp):
        t_sim["us"] = icd.decode(icd.ID.HARNESS_TIME, data)["HARNESS_TIME_T"]
    net.subscribe(icd.ID.HARNESS_TIME, on_time)
    info["ready"].set()
    res = {}
    try:
        # the session's ground node starts the flight node; wait for its heartbeat in OPERATIONAL
        for _ in range(600):
            if node.nmt.state == "OPERATIONAL":
                break
            time.sleep(0.05)
        res["state"] = node.nmt.state
        while t_sim["us"] < 5_000_000:  # well into DETUMBLE
            time.sleep(0.02)
        sdo = node.sdo
        res["identity"] = [sdo[0x1018][k].raw for k in (1, 2, 3, 4)]
        res["device_type"] = sdo[0x1000].raw
        res["gain"] = sdo[0x2100][3].raw
        res["commits_before"] = sdo[0x2F00][2].raw
        res["crc_before"] = sdo[0x2F00][4].raw
        uplink = sdo[0x2601].raw  # the whole uplink set, a segmented upload
        res["uplink_len"] = len(uplink)
        # bad writes: the CiA 301 abort codes, and nothing changes
        res["aborts"] = {
            "read_only": _abort_code(lambda: setattr(sdo[0x1018][1], "raw", 7)),
            "too_high": _abort_code(lambda: setattr(sdo[0x2100][3], "raw", (1 << 30) + 1)),
            "too_low": _abort_code(lambda: setattr(sdo[0x2100][8], "raw", 99)),
            "no_object": _abort_code(lambda: sdo.download(0x5000, 0, b"\x00\x00\x00\x00")),
            "no_sub": _abort_code(lambda: sdo.download(0x2100, 99, b"\x00\x00\x00\x00")),
            "length": _abort_code(lambda: sdo.download(0x2100, 3, b"\x01\x02")),
            "preop_only": _abort_code(lambda: setattr(sdo[0x2010][1], "raw", 200000)),
            "write_only": _abort_code(lambda: sdo[0x2F00][1].raw),
        }
        # an inconsistent set (I_x above I_y): the commit is refused and says where
        ix = sdo[0x2200][1].raw
        sdo[0x2200][1].raw = 2_000_000_000
        res["aborts"]["commit_refused"] = _abort_code(lambda: setattr(sdo[0x2F00][1], "raw", COMMIT))
        res["refusal"] = sdo[0x2F00][3].raw
        sdo[0x2200][1].raw = ix  # the shadow back to the active set
        res["gain_after_bad"] = sdo[0x2100][3].raw
        res["commits_after_bad"] = sdo[0x2F00][2].raw
        res["crc_after_bad"] = sdo[0x2F00][4].raw
        # a new gain set and the orbit again (segmented download), committed mid-session
        sdo[0x2601].raw = uplink
        sdo[0x2100][3].raw = 0  # B-dot gain 0: the coils are commanded to zero from here
        sdo[0x2F00][1].raw = COMMIT
        res["commit_t_us"] = t_sim["us"]
        res["commits_after"] = sdo[0x2F00][2].raw
        res["crc_after"] = sdo[0x2F00][4].raw
        res["gain_after"] = sdo[0x2100][3].raw
    except Exception as e:  # reported to the test
        res["error"] = repr(e)
    finally:
        net.disconnect()
    path = os.path.join(info["out"], "od-client.json")
    with open(path + ".part", "w", encoding="ascii") as f:
        json.dump(res, f)
    os.replace(path + ".part", path)
    return {"error": res.get("error")}
