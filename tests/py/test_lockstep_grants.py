"""Time grants in the lock-step barrier change nothing observable (hil/README.md "Time grants").

tests/py/lockstep_digests.json holds the sha256 of bus.log and plant.csv of fifteen sessions
recorded with the two-tick barrier before grants existed (the main job over 0.3 orbits, six
presets of sim/scenarios, both number systems, both laws, the MEKF, albedo, four faults). Here:

- adcs-sil with `--grants off` (the two-tick barrier, still selectable) gives those digests
  byte for byte; with grants (the default) plant.csv byte for byte, and bus.log byte for byte
  once HARNESS_TIME_GRANT is cleared in the harness's time frames (decoded and re-encoded with
  the DBC by cantools): the grant bit is the one thing a grant changes on the bus, as it must
  (a node can only take a grant it is told of); the node never sent a cycle start other than the
  one it sent ahead (node_grant_mismatches 0), and a fault shortens the grants in its window;
- the same inside User-Mode Linux with the host flight node (one boot, several sessions): grants
  on, off, and a node that ignores them (one refused grant, then two ticks, logs unchanged);
  each HIL session equal to its SIL run, verdict ok where the two-tick one was;
- every cyclic frame's period in a decoded bus.log is its GenMsgCycleTime in the DBC.

Negative controls: a changed bit anywhere but the grant defeats the masked comparison; without
the mask the grant run differs; a DBC whose HARNESS_TIME cycle time says 100 ms, and a log with
SYNC frames missing, fail the period check.
"""
import hashlib
import json
import os
import subprocess
import sys

import cantools
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import stats_file  # noqa: E402
import hil_session  # noqa: E402
import vcanrun  # noqa: E402

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
DBC = icd.DBC
DB = icd.db()
HT = DB.get_message_by_name("HARNESS_TIME")
DIGESTS = json.load(open(os.path.join(ROOT, "tests", "py", "lockstep_digests.json")))
CASES = {c["name"]: c for c in DIGESTS["cases"]}


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _lines(path):
    with open(path, encoding="ascii") as f:
        return f.readlines()


def masked(lines):
    """bus.log with HARNESS_TIME_GRANT cleared in every time frame (cantools decode/encode), the
    rest of each line as it was; and how many time frames carried a grant."""
    out, granted = [], 0
    for ln in lines:
        stamp, iface, frame = ln.rstrip("\n").split(" ")
        ident, data = frame.split("#", 1)
        if int(ident, 16) == HT.frame_id:
            sig = HT.decode(bytes.fromhex(data), decode_choices=False, scaling=False)
            granted += sig["HARNESS_TIME_GRANT"]
            sig["HARNESS_TIME_GRANT"] = 0
            data = HT.encode(sig, scaling=False).hex().upper()
        out.append(f"{stamp} {iface} {ident}#{data}\n")
    return out, granted


def lines_sha(lines):
    return hashlib.sha256("".join(lines).encode("ascii")).hexdigest()


stats = stats_file.values


def run_sil(case, out, *extra):
    r = subprocess.run([SIL, case["scenario"], *case["args"], *extra, "--quiet", "--out", out],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    return r.returncode, stats_text(r.stdout)


def stats_text(text):
    out = {}
    for ln in text.splitlines():
        k, _, v = ln.strip().partition(" ")
        try:
            out[k] = int(v)
        except ValueError:
            out[k] = v
    return out


def check_grant_run(case, out, st):
    """A run with grants against the two-tick digests: what it must hold."""
    assert sha(os.path.join(out, "plant.csv")) == case["plant_csv_sha256"], case["name"]
    lines = _lines(os.path.join(out, "bus.log"))
    m, granted = masked(lines)
    assert lines_sha(m) == case["bus_log_sha256"], case["name"]
    assert granted == st["grants"] == st["node_grants"], (case["name"], granted, st)
    assert st["node_grant_mismatches"] == 0 and st["grants_refused"] == 0
    return lines, granted


@pytest.mark.parametrize("name", sorted(CASES))
def test_sil_two_tick_and_grants_against_the_recorded_digests(tmp_path, name):
    case = CASES[name]
    rc2, st2 = run_sil(case, str(tmp_path / "two"), "--grants", "off")
    assert sha(str(tmp_path / "two" / "bus.log")) == case["bus_log_sha256"]
    assert sha(str(tmp_path / "two" / "plant.csv")) == case["plant_csv_sha256"]
    assert st2["grants"] == 0 and st2["node_grants"] == 0
    rc, st = run_sil(case, str(tmp_path / "grants"))
    assert rc == rc2  # the time-drop case fails its misses in both, the others pass in both
    lines, granted = check_grant_run(case, str(tmp_path / "grants"), st)
    # one round trip a cycle where nothing is due: an exchange per cycle, and the start-up's
    cycles = st["cycles"]
    assert st["exchanges"] <= st2["exchanges"] - granted
    faults = [a for a in case["args"] if a.startswith(("mag-", "babble", "time-", "delay"))]
    if not faults:
        assert granted == cycles - 1 and st["grants_shortened"] == 0, st
        assert st["exchanges"] < 1.1 * cycles, st
        # after the start-up (the boot and the SDO upload, a round trip a request) one round
        # trip a cycle: the first cycle's two (no grant before the node is started) and the
        # last drain's are all beyond it; the two-tick run, two a cycle, fails the same bound
        nominal = lambda s: s["exchanges"] - s["exchanges_startup"]
        assert nominal(st) <= cycles + 2, st
        assert not nominal(st2) <= cycles + 2, st2
    else:
        assert 0 < granted < cycles - 1 and st["grants_shortened"] > 0, st
    # the grant bit is there: without the mask the log differs
    assert sha(str(tmp_path / "grants" / "bus.log")) != case["bus_log_sha256"]


def test_the_mask_hides_only_the_grant(tmp_path):
    """Negative control of the masked comparison: one bit changed in a time frame's T, in its
    tick, or in a flight frame defeats it."""
    case = CASES["p-ctrl-detumble-1u"]
    rc, st = run_sil(case, str(tmp_path / "g"))
    lines = _lines(str(tmp_path / "g" / "bus.log"))
    m, granted = masked(lines)
    assert lines_sha(m) == case["bus_log_sha256"] and granted > 0
    ht = [k for k, ln in enumerate(lines) if "vcan0 010#" in ln]
    sync = [k for k, ln in enumerate(lines) if f"vcan0 {icd.ID.SYNC:03X}#" in ln]
    for k, byte, bit in ((ht[500], 4, 0x01), (ht[501], 0, 0x01), (ht[501], 2, 0x40),
                         (sync[300], 0, 0x01)):
        bad = list(lines)
        stamp, iface, frame = bad[k].rstrip("\n").split(" ")
        ident, data = frame.split("#", 1)
        d = bytearray.fromhex(data)
        d[byte] ^= bit
        bad[k] = f"{stamp} {iface} {ident}#{d.hex().upper()}\n"
        assert lines_sha(masked(bad)[0]) != case["bus_log_sha256"], (k, byte, bit)


def period_errors(db, lines):
    """Each cyclic message of the DBC against the log: its mean period (first to last frame over
    count - 1) must be its GenMsgCycleTime within 1 %, and every cyclic message must be there."""
    t = {}
    for ln in lines:
        stamp, _, frame = ln.split(" ")
        t.setdefault(int(frame.split("#", 1)[0], 16), []).append(float(stamp.strip("()")))
    bad = []
    for msg in db.messages:
        if msg.send_type != "Cyclic" or not msg.cycle_time:
            continue
        ts = t.get(msg.frame_id, [])
        if len(ts) < 3:
            bad.append((msg.name, "absent"))
            continue
        period_ms = (ts[-1] - ts[0]) / (len(ts) - 1) * 1e3
        if abs(period_ms - msg.cycle_time) > 0.01 * msg.cycle_time:
            bad.append((msg.name, round(period_ms, 3), msg.cycle_time))
    return bad


def test_dbc_cycle_times_are_what_the_bus_carries(tmp_path):
    case = CASES["p-cubesat-3u"]
    rc, st = run_sil(case, str(tmp_path / "g"))
    assert rc == 0
    lines = _lines(str(tmp_path / "g" / "bus.log"))
    assert period_errors(DB, lines) == []
    # negative controls: the DBC as it was (HARNESS_TIME at 100 ms), and a log without every
    # tenth SYNC
    old = open(DBC, encoding="utf-8").read().replace('BA_ "GenMsgCycleTime" BO_ 16 50;',
                                                      'BA_ "GenMsgCycleTime" BO_ 16 100;')
    assert old != open(DBC, encoding="utf-8").read()
    db_old = cantools.database.load_string(old, database_format="dbc")
    assert [e[0] for e in period_errors(db_old, lines)] == ["HARNESS_TIME"]
    n = [0]

    def keep(ln):
        if f" {icd.ID.SYNC:03X}#" not in ln:
            return True
        n[0] += 1
        return n[0] % 10 != 0
    errs = period_errors(DB, [ln for ln in lines if keep(ln)])
    assert [e[0] for e in errs] == ["SYNC"], errs


CHOICE = vcanrun.probe()


def test_hil_grants_two_tick_and_a_node_without_grants(tmp_path):
    """Inside one bus: the main job's case with grants, a preset with the two-tick barrier, a
    fault with grants, and a flight node that ignores grants. Without a bus: an error, unless
    ADCS_ALLOW_NO_VCAN=1 (then a skip that says why)."""
    if CHOICE.mode is None:
        if os.environ.get("ADCS_ALLOW_NO_VCAN") == "1":
            pytest.skip(f"no vcan bus (ADCS_ALLOW_NO_VCAN=1): {CHOICE.reason}")
        pytest.fail(f"no vcan bus can be brought up here ({CHOICE.reason}); this test needs one "
                    "(set ADCS_ALLOW_NO_VCAN=1 to skip it knowingly)")
    runs = [("main", {}), ("p-ctrl-detumble-3u", {"grants": "off"}),
            ("v-fault-magstuck", {}), ("p-cubesat-3u", {"node_grants": "off"})]
    sessions = []
    for name, extra in runs:
        case = CASES[name]
        a = case["args"]
        kw = {"scenario": os.path.join(ROOT, case["scenario"]), "out": str(tmp_path / name),
              "progress_s": 0, "report": False}
        i = 0
        while i < len(a):
            key, val = a[i].lstrip("-").replace("-", "_"), a[i + 1] if i + 1 < len(a) else None
            if key == "orbits":
                kw["duration_s"] = round(hil_session._orbit_duration_s(kw["scenario"], float(val)), 6)
            elif key == "duration_s":
                kw["duration_s"] = float(val)
            elif key == "fault":
                kw.setdefault("faults", []).append(val)
            elif key in ("seed",):
                kw[key] = int(val)
            elif key in ("gain", "kpoint"):
                kw[key] = float(val)
            else:
                kw[key] = val
            i += 2
        kw.pop("report")
        kw.update(extra)
        sessions.append(kw)
    res = hil_session.run_sessions(sessions)
    for (name, extra), s in zip(runs, res):
        case, out = CASES[name], str(tmp_path / name)
        assert s["ok"] == case["hil_ok"], (name, s["why_not_ok"])
        assert s["ok"], (name, s["why_not_ok"])
        ps = stats(os.path.join(out, "plant-stats.txt"))
        fs = stats(os.path.join(out, "fsw-stats.txt"))
        assert sha(os.path.join(out, "plant.csv")) == case["plant_csv_sha256"], name
        lines = _lines(os.path.join(out, "bus.log"))
        m, granted = masked(lines)
        assert lines_sha(m) == case["bus_log_sha256"], name
        assert fs["node_grant_mismatches"] == 0
        if extra.get("grants") == "off":
            assert granted == ps["grants"] == 0 and sha(os.path.join(out, "bus.log")) == case["bus_log_sha256"]
        elif extra.get("node_grants") == "off":
            # one grant offered, refused, none after: a tick per phase
            assert granted == 1 and ps["grants"] == 0 and ps["grants_refused"] == 1, ps
            assert fs["node_grants"] == 0 and ps["link_timeouts"] == 0
        else:
            assert granted == ps["grants"] == fs["node_grants"] > 0, (ps, fs)
            if name == "main":
                assert ps["exchanges"] < 1.1 * ps["cycles"], ps
            else:
                assert ps["grants_shortened"] > 0
