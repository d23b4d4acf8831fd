"""Fault injection through the lock-step harness (hil/harness.h; the grammar of hil/README.md
"Faults"): the documented end state of each fault, and every bad frame counted by the flight
node. adcs-sil and a HIL session run the same harness (tests/py/test_hil_equals_sil.py holds
them equal under drawn faults too), so the end states are checked here, where a run takes a
fraction of a second: the B-dot law alone (DETUMBLE throughout, the mode changes only by ground
command), so that each end state is the drivers' and the law's. The ADCS application's own
fallbacks are tests/py/test_mission_sil.py's.
"""
import os
import sys
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
DB = icd.db()
DUR = 12.0
T0 = 5.0  # the faults start here [s simulated]
CYCLES = int(DUR * 10) - 1  # operational cycles (cycle 0 is the start-up)


def run(tmp_path, spec):
    out = tmp_path / "run"
    r = subprocess.run([SIL, SCN, "--law", "bdot", "--seed", "1", "--duration-s", str(DUR),
                        "--out", str(out), "--quiet", "--fault", spec], capture_output=True,
                       text=True)
    s = {}
    for line in r.stdout.splitlines():
        k, _, v = line.partition(" ")
        try:
            s[k] = int(v)
        except ValueError:
            s[k] = v
    log = []
    with open(out / "bus.log", encoding="ascii") as f:
        for line in f:
            p = line.split()
            ident, data = p[2].split("#", 1)
            log.append((float(p[0].strip("()")), int(ident, 16), data))
    return r.returncode, s, log


def decode(fid, data):
    return DB.get_message_by_frame_id(fid).decode(bytes.fromhex(data), decode_choices=False)


FAULTS = [
    "corrupt:0x182@5-8",      # every short MAG_MEAS rejected for its DLC, counted missed
    "dup:0x182@5-8",          # every duplicate rejected (repeated counter / stale)
    "delay:0x182:30000@5-8",  # every MAG_MEAS later than the command phase: stale
    "drop:0x184@5-8",         # every dropped gyro frame counted missed; commands go on
    "mag-silent@5-",          # no measurement: coils off at each command, MAG_OK 0
    "mag-stuck@5-",           # taken as stuck after 10 equal samples: coils off
    "coil-dead:0@5-",         # the x coil carries no current although commanded
    "time-drop@5-5.25",       # each missing tick pair: a cycle without SYNC and command
    "babble:0x001:500@5-7",   # the babbling ID rejected frame for frame, no cycle lost
    "busoff:mtq@5-",          # the torquer silent: its telemetry missed, MTQ_OK 0 after 3 s
]


@pytest.mark.parametrize("spec", FAULTS)
def test_fault_end_state(tmp_path, spec):
    rc, s, log = run(tmp_path, spec)
    n = s["fault_0_frames"]
    assert n > 0, spec
    assert s["link_timeouts"] == 0 and s["cycles"] == CYCLES
    tlm = [decode(f, d) for _, f, d in log if f == icd.ID.OBC_TLM]
    cmds = [(t, decode(f, d)) for t, f, d in log if f == icd.ID.MTQ_CMD]
    kind = spec.split("@")[0].split(":")[0]
    if kind != "time-drop":
        assert rc == 0 and s["lockstep_misses"] == 0, spec
    if kind == "corrupt":
        # missed: the 30 cycles without a measurement, and the gap they leave in the board's
        # 4-bit rolling counter when the next one is accepted (30 mod 16)
        assert n == 30 and s["rejected_mag_dlc"] == n and s["missed_mag"] == n + n % 16
        assert s["fsw_rejected"] == n
    elif kind == "dup":
        assert n == 30 and s["rejected_mag_counter"] + s["rejected_mag_stale"] == n
        assert s["fsw_rejected"] == n and s["missed_mag"] == 0
    elif kind == "delay":
        assert n == 30 and s["rejected_mag_stale"] == n and s["missed_mag"] >= n
    elif kind == "drop":
        assert n == 30 and s["missed_asb"] == n + n % 16 and s["fsw_rejected"] == 0
        assert len(cmds) == CYCLES
    elif kind == "mag-silent":
        silent = int((DUR - T0) * 10)
        assert s["missed_mag"] == silent
        assert all(c["MTQ_CMD_ENABLE"] == 0 for t, c in cmds if t > T0 + 0.05)
        assert tlm[-1]["OBC_TLM_MAG_OK"] == 0 and tlm[-1]["OBC_TLM_MODE"] == 1
    elif kind == "mag-stuck":
        assert s["law_stuck"] >= int((DUR - T0) * 10) - 11
        assert all(c["MTQ_CMD_ENABLE"] == 0 for t, c in cmds if t > T0 + 1.2)
    elif kind == "coil-dead":
        mtq = [decode(f, d) for t, f, d in log if f == icd.ID.MTQ_TLM and t > T0 + 0.2]
        assert all(m["MTQ_TLM_I_X"] == 0 for m in mtq)
        assert any(m["MTQ_TLM_I_Y"] != 0 for m in mtq)
    elif kind == "time-drop":
        # the ticks at 5.0, 5.02, 5.1, 5.12, 5.2, 5.22 s: three cycles without SYNC or command
        assert n == 6 and s["lockstep_misses"] == 3 and rc == 1
        assert s["fsw_cycles"] == CYCLES - 3
        assert len([1 for _, f, _ in log if f == icd.ID.SYNC]) == CYCLES - 3
    elif kind == "babble":
        assert n == 4000 and s["rejected_other_id"] == n and s["fsw_rejected"] == n
    elif kind == "busoff":
        assert s["missed_mtq"] >= int((DUR - T0) * 10) - 1
        assert tlm[-1]["OBC_TLM_MTQ_OK"] == 0 and tlm[-1]["OBC_TLM_MAG_OK"] == 1
        assert not any(f == icd.ID.MTQ_TLM for t, f, _ in log if t > T0 + 0.05)


@pytest.mark.parametrize("spec,why", [
    ("drop:abc@5-8", "identifier"), ("delay:0x182:abc", "`abc`"), ("drop:0x184@8-5", "not before T1"),
    ("drop:0x184@xyz", "T0"), ("babble:0x001:60", "111"), ("coil-dead:3", "AXIS"),
    ("busoff:obc", "board"), ("nonsense", "unknown"), ("drop:0x800", "identifier"),
    ("mag-silent:1", "no argument"), ("delay:0x182:10@1.0000005-2", "T0")])
def test_bad_fault_specs_are_refused_with_the_reason(tmp_path, spec, why):
    r = subprocess.run([SIL, SCN, "--duration-s", "1", "--out", str(tmp_path / "x"), "--quiet",
                        "--fault", spec], capture_output=True, text=True)
    assert r.returncode == 2 and why in r.stderr, (spec, r.stderr)
    assert not (tmp_path / "x").exists()
