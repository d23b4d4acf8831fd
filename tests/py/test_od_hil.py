"""The flight node's object dictionary from the ground, over the bus (issue 11): during a
lock-step HIL session (paced at real time, so that a ground tool keeps up), the Python
`canopen` package loads the EDS generated from fsw/od/adcs_od.toml and reads and writes the
dictionary over SDO (tests/py/od_client.py): identity and parameters read back as uploaded,
bad writes answered with their CiA 301 abort codes and changing nothing, an inconsistent set's
commit refused with the object named, and a new gain set committed mid-session changes what
the flight software commands from the next cycle on.
"""
import json
import os
import sys

import cantools
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import hil_session  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the HIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
CLIENT = os.path.join(ROOT, "tests", "py", "od_client.py")
DB = cantools.database.load_file(os.path.join(ROOT, "fsw", "icd", "adcs.dbc"))


def test_canopen_client_reads_writes_and_commits_mid_session(tmp_path):
    out = str(tmp_path / "od")
    s = hil_session.run_session(SCN, out, 25.0, report=False, progress_s=0, law="bdot", seed=1,
                                pace=1, during=f"{CLIENT}:session")
    r = json.load(open(os.path.join(out, "od-client.json")))
    assert "error" not in r, r
    assert s["ok"], s["why_not_ok"]
    assert r["state"] == "OPERATIONAL"
    assert r["identity"][1] == 0x41444353 and r["device_type"] == 0
    assert r["gain"] > 0 and r["uplink_len"] == 49
    a = r["aborts"]
    assert a["read_only"] == 0x06010002 and a["too_high"] == 0x06090031
    assert a["too_low"] == 0x06090032 and a["no_object"] == 0x06020000
    assert a["no_sub"] == 0x06090011 and a["length"] == 0x06070013
    assert a["preop_only"] == 0x08000022 and a["write_only"] == 0x06010001
    assert a["commit_refused"] == 0x08000020 and r["refusal"] == 0x220000
    # nothing of the bad writes or the refused commit flew
    assert r["gain_after_bad"] == r["gain"]
    assert r["commits_after_bad"] == r["commits_before"] == 1
    assert r["crc_after_bad"] == r["crc_before"]
    # the good set flew: one more commit, another active set, the gain 0
    assert r["commits_after"] == 2 and r["crc_after"] != r["crc_before"] and r["gain_after"] == 0
    # and what the flight software commands changed at the commit: the B-dot dipole before it,
    # zero after it (the bus log of the session, decoded with the DBC)
    log = []
    for line in open(os.path.join(out, "bus.log")):
        p = line.split()
        ident, data = p[2].split("#", 1)
        log.append((float(p[0].strip("()")), int(ident, 16), data))
    commit = [k for k, (t, i, d) in enumerate(log) if i == 0x601 and d.startswith("23002F01")]
    # the ground node's at start-up, the client's refused one, the client's good one
    assert len(commit) == 3, commit
    cmds = [DB.decode_message(0x203, bytes.fromhex(d)) for t, i, d in log if i == 0x203]
    idx = [k for k, (t, i, d) in enumerate(log) if i == 0x203]
    before = [c for c, k in zip(cmds, idx) if k < commit[2]][-20:]
    after = [c for c, k in zip(cmds, idx) if k > commit[2]][2:]
    assert before and after
    assert any(abs(c["MTQ_CMD_X"]) + abs(c["MTQ_CMD_Y"]) + abs(c["MTQ_CMD_Z"]) > 0 for c in before)
    assert all(c["MTQ_CMD_X"] == c["MTQ_CMD_Y"] == c["MTQ_CMD_Z"] == 0 for c in after)
