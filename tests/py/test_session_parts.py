"""The HIL session's parts on their own, no bus: the ICD module (hil/py/icd.py), the scenario
reader (hil/py/scenario_file.py), process supervision (hil/py/supervise.py) and the sender
rule of the log check (hil/py/logcheck.py). The verdict and the log check as a whole are
tests/py/test_verdict.py's. Each check has its negative control: the defect injected, caught.
"""

import os
import sys
import textwrap
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import hil_session  # noqa: E402
import icd  # noqa: E402
import logcheck  # noqa: E402
import scenario_file  # noqa: E402
import supervise  # noqa: E402


@pytest.fixture
def other_dbc(tmp_path, monkeypatch):
    """icd reading a changed copy of the DBC: edit(text) -> the copy in use."""
    def use(edit):
        p = tmp_path / "changed.dbc"
        p.write_text(edit(open(icd.DBC, encoding="utf-8").read()), encoding="utf-8")
        monkeypatch.setattr(icd, "DBC", str(p))
        for f in (icd.db, icd._by_id, icd.node_id):
            f.cache_clear()
        return str(p)
    yield use
    for f in (icd.db, icd._by_id, icd.node_id):
        f.cache_clear()


def test_icd_names_ids_senders_and_layouts():
    assert icd.frame_id("MTQ_CMD") == icd.ID.MTQ_CMD and icd.name_of(icd.ID.MTQ_CMD) == "MTQ_CMD"
    assert icd.name_of(0x123) is None and icd.sender(0x123) is None
    assert [icd.node_id(n) for n in ("OBC", "MAG", "MTQ", "ASB", "CSS")] == [1, 2, 3, 4, 5]
    with pytest.raises(KeyError):
        icd.node_id("GROUND")  # no heartbeat: not a CANopen node
    # the onboard computer sends the boards' configuration requests (0x600 + the board)
    assert icd.sender(icd.ID.MAG_CFG_REQ) == "OBC" and icd.ID.MAG_CFG_REQ in icd.ids_from("OBC")
    # HARNESS_TIME's layout: tick in bits 0-22, the grant bit 23, t in bits 24-63
    d = icd.encode("HARNESS_TIME", {"HARNESS_TIME_TICK": 5, "HARNESS_TIME_GRANT": 1,
                                    "HARNESS_TIME_T": 500000})
    assert d == (5 | 1 << 23 | 500000 << 24).to_bytes(8, "little")
    assert icd.decode(icd.ID.HARNESS_TIME, d)["HARNESS_TIME_T"] == 500000
    with pytest.raises(AttributeError):
        icd.ID.NO_SUCH_FRAME
    assert 0x1018 in icd.od() and icd.od()[0x1018].name == "Identity"  # the EDS, read once
    assert icd.od() is icd.od()


def test_icd_follows_its_dbc(other_dbc):
    """Negative control: what icd says comes from the file, not from a copy of it."""
    before = (icd.ID.OBC_HEARTBEAT, icd.node_id("MAG"), icd.sender(icd.ID.HARNESS_TIME))
    assert before == (0x701, 2, "HARNESS")
    other_dbc(lambda t: t.replace(" 1794 ", " 1798 ")
              .replace("BO_ 16 HARNESS_TIME: 8 HARNESS", "BO_ 16 HARNESS_TIME: 8 OBC"))
    assert (icd.ID.OBC_HEARTBEAT, icd.node_id("MAG"), icd.sender(0x010)) == (0x701, 6, "OBC")


def test_log_check_senders_come_from_the_dbc(other_dbc):
    s = logcheck.sender
    assert [s("std", i) for i in (0x010, 0x000, 0x201, 0x601, 0x080, 0x182, 0x602, 0x123)] == \
        ["harness", "ground", "ground", "ground", 1, 2, 1, 0x23]
    assert (s("ext", 0x182), s("err", 0x20000004)) == ("extended", "error")
    other_dbc(lambda t: t.replace("BO_ 513 OBC_MODE_CMD: 2 GROUND", "BO_ 513 OBC_MODE_CMD: 2 MAG"))
    assert s("std", 0x201) == 2  # the mode command now a board's: its stream is the board's


SCN = textwrap.dedent("""\
    # a comment = not a key
    orbit_a_m = 7000000.0   # semi-major axis
    plate = 1 0 0
    plate = 0 1 0
    #gain = 3
    gain=2
    """)


def test_scenario_reader_reads_and_replaces(tmp_path):
    v = scenario_file.values(scenario_file.parse(SCN))
    assert v == {"orbit_a_m": "7000000.0", "plate": ["1 0 0", "0 1 0"], "gain": "2"}
    out = scenario_file.replace(SCN, {"gain": 5, "orbit_a_m": 7e6, "absent": 1})
    lines = out.splitlines()
    assert lines[1] == "orbit_a_m = 7000000.0" and lines[5] == "gain = 5"
    # the commented key and every other line as they were (negative control: #gain stays)
    assert [lines[k] for k in (0, 2, 3, 4)] == [SCN.splitlines()[k] for k in (0, 2, 3, 4)]
    p = tmp_path / "s.scn"
    p.write_text(SCN)
    assert scenario_file.read(str(p))["orbit_a_m"] == "7000000.0"
    # the session's --orbits takes the period of that semi-major axis, the default without it
    t = hil_session._orbit_duration_s(str(p), 2.0)
    assert t == pytest.approx(2 * 5828.5166, rel=1e-7)
    p.write_text(SCN.replace("orbit_a_m", "#orbit_a_m"))
    assert hil_session._orbit_duration_s(str(p), 1.0) == pytest.approx(5676.9780, rel=1e-7)


def test_supervise_starts_stops_and_refuses(tmp_path):
    ready = [sys.executable, "-c", "import sys, time; sys.stderr.write('x: ready\\n'); "
             "sys.stderr.flush(); sys.stderr.write('last line\\n'); time.sleep(60)"]
    procs = []
    p = supervise.start_node(ready, str(tmp_path / "a.err"), "a", procs)
    assert procs == [p] and p.poll() is None
    # what the node writes after "ready" is pumped to its file while it runs
    deadline = time.monotonic() + 30
    while "last line" not in open(tmp_path / "a.err").read() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert supervise.terminate(p) == -15
    p.pump.join(5)
    assert open(tmp_path / "a.err").read() == "x: ready\nlast line\n"
    # negative control: a node that never says ready is refused, with what it said
    with pytest.raises(RuntimeError, match="b did not start: oops"):
        supervise.start_node([sys.executable, "-c", "import sys; sys.stderr.write('oops\\n')"],
                             str(tmp_path / "b.err"), "b", procs)
    # a node that ignores SIGTERM is killed after the bound
    stubborn = supervise.start_node(
        [sys.executable, "-c", "import signal, sys, time; signal.signal(signal.SIGTERM, "
         "signal.SIG_IGN); sys.stderr.write('ready\\n'); sys.stderr.flush(); time.sleep(60)"],
        str(tmp_path / "c.err"), "c", procs)
    assert supervise.terminate(stubborn, timeout=0.5) == -9


def test_supervise_waits_for_a_quiet_file(tmp_path):
    import threading
    path = tmp_path / "grow"
    path.write_text("")

    def grow():
        for _ in range(10):
            with open(path, "a") as f:
                f.write("x")
            time.sleep(0.05)
    th = threading.Thread(target=grow)
    th.start()
    supervise.wait_quiet(str(path), quiet_s=0.3, limit_s=10)
    th.join()
    assert path.read_text() == "x" * 10  # it waited until the writer had finished
    # negative control: with a limit shorter than the writing, it returns before the end
    path.write_text("")
    th = threading.Thread(target=grow)
    th.start()
    supervise.wait_quiet(str(path), quiet_s=0.3, limit_s=0.1)
    short = len(path.read_text())
    th.join()
    assert short < 10


def test_stats_files_read_one_way(tmp_path):
    import stats_file
    p = tmp_path / "s.txt"
    p.write_text("frames 12\nmode lock-step\nload 0.25\nbad line here\nframes 13\n")
    r = stats_file.read(str(p))
    assert r["values"] == {"frames": 13, "mode": "lock-step", "load": "0.25"}
    assert r["bad"] == ["bad line here"] and r["dup"] == ["frames"]
    assert stats_file.numbers(str(p)) == {"frames": 13, "mode": "lock-step", "load": 0.25}
    # a missing file: no values (the verdict says so), never an empty file's {}
    assert stats_file.read(str(tmp_path / "none"))["values"] is None
    assert stats_file.values(str(tmp_path / "none")) == {}


def test_telemetry_modes_decode_obc_tlm_only(tmp_path):
    import telemetry
    raw = bytes([0x21, 5, 0, 0, 0, 0, 0, 0])  # mode 1, counter 2
    lines = [f"(0.{k:06d}) vcan0 {icd.ID.OBC_TLM:03X}#" + icd.encode(
        "OBC_TLM", dict(icd.decode(icd.ID.OBC_TLM, raw, decode_choices=False),
                        OBC_TLM_MODE=m, OBC_TLM_COUNTER=k)).hex().upper() for k, m in enumerate((0, 1, 2))]
    # negative controls: the same bytes under another identifier, and a remote request for it
    lines += [f"(0.5) vcan0 {icd.ID.MAG_MEAS:03X}#{raw.hex().upper()}",
              f"(0.6) vcan0 {icd.ID.OBC_TLM:03X}#R"]
    p = tmp_path / "bus.log"
    p.write_text("\n".join(lines) + "\n")
    assert telemetry.modes(str(p)) == [0, 1, 2]
