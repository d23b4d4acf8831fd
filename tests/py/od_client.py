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
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import adcs_od as od  # noqa: E402  (the objects by name, from fsw/od/adcs_od.toml)
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
EDS = icd.EDS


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

        def var(name):
            """The object od.NAME = (index, sub) names."""
            return sdo[name[0]][name[1]] if name[1] else sdo[name[0]]
        gain, commit, commits, crc = od.BDOT_K_NNMS, od.COMMIT, od.COMMITS, od.ACTIVE_CRC
        res["identity"] = [var(v).raw for v in (od.VENDOR_NUMBER, od.PRODUCT_NUMBER, od.REVISION_NUMBER, od.SERIAL_NUMBER)]
        res["device_type"] = var(od.DEVICE_TYPE).raw
        res["gain"] = var(gain).raw
        res["commits_before"] = var(commits).raw
        res["crc_before"] = var(crc).raw
        uplink = var(od.ORBIT_UPLINK_PACKED).raw  # the whole uplink set, a segmented upload
        res["uplink_len"] = len(uplink)
        # bad writes: the CiA 301 abort codes, and nothing changes
        res["aborts"] = {
            "read_only": _abort_code(lambda: setattr(var(od.VENDOR_NUMBER), "raw", 7)),
            "too_high": _abort_code(lambda: setattr(var(gain), "raw", od.PARAMS["bdot_k_nNms"].max + 1)),
            "too_low": _abort_code(lambda: setattr(var(od.BDOT_B_MIN_NT), "raw", od.PARAMS["bdot_b_min_nT"].min - 1)),
            "no_object": _abort_code(lambda: sdo.download(0x5000, 0, b"\x00\x00\x00\x00")),
            "no_sub": _abort_code(lambda: sdo.download(od.IX_B_DOT_LAW, 99, b"\x00\x00\x00\x00")),
            "length": _abort_code(lambda: sdo.download(*gain, b"\x01\x02")),
            "preop_only": _abort_code(lambda: setattr(var(od.CYCLE_US), "raw", 2 * od.PARAMS["cycle_us"].default)),
            "write_only": _abort_code(lambda: var(commit).raw),
        }
        # an inconsistent set (I_x above I_y): the commit is refused and says where
        ix = var(od.POINT_INERTIA_X).raw
        var(od.POINT_INERTIA_X).raw = 2_000_000_000
        res["aborts"]["commit_refused"] = _abort_code(lambda: setattr(var(commit), "raw", od.KEY_COMMIT))
        res["refusal"] = var(od.REFUSAL).raw
        var(od.POINT_INERTIA_X).raw = ix  # the shadow back to the active set
        res["gain_after_bad"] = var(gain).raw
        res["commits_after_bad"] = var(commits).raw
        res["crc_after_bad"] = var(crc).raw
        # a new gain set and the orbit again (segmented download), committed mid-session
        var(od.ORBIT_UPLINK_PACKED).raw = uplink
        var(gain).raw = 0  # B-dot gain 0: the coils are commanded to zero from here
        var(commit).raw = od.KEY_COMMIT
        res["commit_t_us"] = t_sim["us"]
        res["commits_after"] = var(commits).raw
        res["crc_after"] = var(crc).raw
        res["gain_after"] = var(gain).raw
    except Exception as e:  # reported to the test
        res["error"] = repr(e)
    finally:
        net.disconnect()
    path = os.path.join(info["out"], "od-client.json")
    with open(path + ".part", "w", encoding="ascii") as f:
        json.dump(res, f)
    os.replace(path + ".part", path)
    return {"error": res.get("error")}
