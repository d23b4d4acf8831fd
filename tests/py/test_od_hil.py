"""The flight node's object dictionary from the ground, over the bus: during a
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

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import adcs_od as od  # noqa: E402
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import hil_session  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the HIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
CLIENT = os.path.join(ROOT, "tests", "py", "od_client.py")
DB = icd.db()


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
    assert a["commit_refused"] == 0x08000020 and r["refusal"] == od.IX_POINTING_LAW << 8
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
    commit = [k for k, (t, i, d) in enumerate(log) if i == icd.ID.OBC_SDO_RX and d.startswith("23002F01")]
    # the ground node's at start-up, the client's refused one, the client's good one
    assert len(commit) == 3, commit
    late = late_cycles(log, commit[2])
    assert late == 0, f"the committed gain acted {late} cycle(s) after the next one"
    # negative control: the same log with the new gain one cycle late (the first command of the
    # cycle the next SYNC opens replaced by the last one before the commit) fails the check
    sync = next(k for k, (t, i, d) in enumerate(log) if k > commit[2] and i == icd.ID.SYNC)
    first = next(k for k, (t, i, d) in enumerate(log) if k > sync and i == icd.ID.MTQ_CMD)
    last = next(k for k in range(commit[2], -1, -1) if log[k][1] == icd.ID.MTQ_CMD)
    one_late = log[:first] + [(log[first][0], icd.ID.MTQ_CMD, log[last][2])] + log[first + 1:]
    assert late_cycles(one_late, commit[2]) == 1


def late_cycles(log, commit):
    """How many cycles after the one that the first SYNC following the commit request opens the
    flight software's commands (MTQ_CMD, 0x203) became the committed set's (gain 0: zero
    dipole), and never went back; the last command before the commit must be the old set's
    (nonzero). Raises if they never did."""
    def dipole(d):
        c = DB.decode_message(icd.ID.MTQ_CMD, bytes.fromhex(d))
        return abs(c["MTQ_CMD_X"]) + abs(c["MTQ_CMD_Y"]) + abs(c["MTQ_CMD_Z"])
    before = [d for t, i, d in log[:commit] if i == icd.ID.MTQ_CMD]
    assert before and dipole(before[-1]) > 0, "the old gain commanded nothing before the commit"
    sync = next(k for k, (t, i, d) in enumerate(log) if k > commit and i == icd.ID.SYNC)
    after = [d for t, i, d in log[sync:] if i == icd.ID.MTQ_CMD]
    assert len(after) > 100, len(after)  # many cycles of the new set were seen
    nonzero = [n for n, d in enumerate(after) if dipole(d) > 0]
    if not nonzero:
        return 0
    assert nonzero == list(range(len(nonzero))), f"a nonzero dipole after the new set: {nonzero}"
    return len(nonzero)
