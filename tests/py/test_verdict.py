"""The HIL session verdict (hil/py/verdict.py verdict, rt_deadlines; hil/py/logcheck.py log_check_files) as
pure functions of a session folder: no bus. Each criterion gets its negative control: the
defect it guards is injected into a copy of a real session's folder (tests/py/data/verdict:
a 3 s lock-step session and a 5 s real-time session, recorded with hil/session, the node
counters as the nodes wrote them) and the verdict must catch it, naming it.

The counters below are listed here, not taken from the module: a counter dropped from the
verdict's lists makes its test fail.
"""

import json
import os
import shutil
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import logcheck  # noqa: E402
import verdict  # noqa: E402

DATA = os.path.join(ROOT, "tests", "py", "data", "verdict")

# every transmit and error counter each node writes, that an ok session must have at 0
PLANT_COUNTERS = ["interrupted", "start_failed", "node_lost", "link_timeouts", "link_errors",
                  "link_send_failures", "model_full", "unexpected_frames", "port_rx_drops",
                  "port_tx_drops", "port_tx_errors", "port_rx_errors", "port_err_frames",
                  "port_bus_off"]
PLANT_LOCKSTEP = ["lockstep_misses"]
PLANT_RT = ["deadline_misses", "rt_tx_failed", "rt_records_full"]
FSW_COUNTERS = ["tx_failed", "node_errors", "port_tx_drops", "port_rx_drops", "port_tx_errors",
                "port_rx_errors", "port_err_frames", "port_bus_off", "node_pending_overflows",
                "node_out_overflows", "core_errors"]


def folder(tmp_path, kind):
    """A copy of the recorded session folder and its session.json content (the verdict's
    input: what _finish passes it)."""
    out = str(tmp_path / kind)
    shutil.copytree(os.path.join(DATA, kind), out)
    with open(os.path.join(out, "session.json"), encoding="utf-8") as f:
        s = json.load(f)
    s.pop("deadlines", None)
    s["logs"] = logcheck.log_check(out)
    if kind == "realtime":
        # budgets just above what this recording measured, so that the baseline is ok and one
        # injected late cycle, reply or command breaks them
        rec = verdict.read_rt_records(out)
        s["options"].update(
            rt_start_budget_us=max(r[2] for r in rec["cycles"]) + 1,
            rt_reply_budget_us=max(r[3] for r in rec["syncs"]) + 1,
            rt_cmd_budget_us=max(r[4] for r in rec["syncs"] if r[4] >= 0) - 20000 + 1)
    return out, s


def judge(out, s):
    s = json.loads(json.dumps(s))
    if os.path.exists(os.path.join(out, "bus.log")) and os.path.exists(os.path.join(out, "bus-wall.log")):
        s["logs"] = logcheck.log_check(out)
    return verdict.verdict(s, out)


def edit_stats(path, key, value=None, rename=None, delete=False):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    out, seen = [], False
    for line in lines:
        k, _, v = line.partition(" ")
        if k == key:
            seen = True
            if delete:
                continue
            line = f"{rename or k} {v if value is None else value}"
        out.append(line)
    assert seen, f"{key} is not in {path}: the recorded node does not write it"
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


def log_lines(path):
    with open(path, encoding="ascii") as f:
        return f.read().splitlines()


def write_lines(path, lines):
    with open(path, "w", encoding="ascii") as f:
        f.write("\n".join(lines) + "\n")


@pytest.fixture(params=["lockstep", "realtime"])
def session(tmp_path, request):
    return folder(tmp_path, request.param)


def test_the_recorded_sessions_are_ok(session):
    out, s = session
    assert judge(out, s) == []
    assert s["logs"]["frames_bus"] == s["logs"]["frames_sim_log"] > 400


# ---- the counters ----

@pytest.mark.parametrize("node,key", [("plant", k) for k in PLANT_COUNTERS]
                         + [("fsw", k) for k in FSW_COUNTERS])
@pytest.mark.parametrize("defect", ["nonzero", "missing", "renamed", "not a number"])
def test_every_counter_is_read_and_must_be_zero(session, node, key, defect):
    out, s = session
    path = os.path.join(out, f"{node}-stats.txt")
    if defect == "nonzero":
        edit_stats(path, key, value=3)
    elif defect == "missing":
        edit_stats(path, key, delete=True)
    elif defect == "renamed":
        edit_stats(path, key, rename=key + "_total")
    else:
        edit_stats(path, key, value="many")
    why = judge(out, s)
    assert why and any(key in w for w in why), why


def test_a_pending_overflow_is_a_fault_effect_only_when_a_fault_was_injected(session):
    """A babbling node overflows the flight node's pending queue by design (as in adcs-sil):
    with a fault injected the count is reported, not judged; without one it is not ok, and
    missing it is not ok either way."""
    out, s = session
    path = os.path.join(out, "fsw-stats.txt")
    edit_stats(path, "node_pending_overflows", value=62)
    assert any("node_pending_overflows" in w for w in judge(out, s))
    s["options"]["faults"] = ["babble:0x001:500@5-7"]
    sess = json.loads(json.dumps(s))
    sess["logs"] = logcheck.log_check(out)
    assert verdict.verdict(sess, out) == []
    assert sess["fault_effects"] == {"node_pending_overflows": 62}
    edit_stats(path, "node_pending_overflows", delete=True)
    assert any("no node_pending_overflows" in w for w in judge(out, s))


@pytest.mark.parametrize("key", PLANT_LOCKSTEP)
def test_lock_step_counters(tmp_path, key):
    out, s = folder(tmp_path, "lockstep")
    edit_stats(os.path.join(out, "plant-stats.txt"), key, value=1)
    assert any(key in w for w in judge(out, s))
    edit_stats(os.path.join(out, "plant-stats.txt"), key, delete=True)
    assert any(f"no {key}" in w for w in judge(out, s))


@pytest.mark.parametrize("key", PLANT_RT + ["rt_cycle_us", "rt_catchup_cycles"])
def test_real_time_counters(tmp_path, key):
    out, s = folder(tmp_path, "realtime")
    edit_stats(os.path.join(out, "plant-stats.txt"), key, delete=True)
    why = judge(out, s)
    assert any(key in w for w in why), why
    if key in PLANT_RT:
        out, s = folder(tmp_path / "b", "realtime")
        edit_stats(os.path.join(out, "plant-stats.txt"), key, value=1)
        assert any(key in w for w in judge(out, s))


@pytest.mark.parametrize("name", ["plant-stats.txt", "fsw-stats.txt"])
def test_a_missing_statistics_file_is_not_ok(session, name):
    out, s = session
    os.remove(os.path.join(out, name))
    why = judge(out, s)
    assert any(name in w for w in why), why


def test_an_external_flight_node_has_no_statistics_file_of_ours(tmp_path):
    out, s = folder(tmp_path, "realtime")
    os.remove(os.path.join(out, "fsw-stats.txt"))
    s["flight_node"] = "external"
    assert judge(out, s) == []


def test_unreadable_and_duplicated_statistics_lines(session):
    out, s = session
    path = os.path.join(out, "fsw-stats.txt")
    with open(path, "a", encoding="utf-8") as f:
        f.write("tx_failed 0\nthis is not a counter\n")
    why = judge(out, s)
    assert any("tx_failed written twice" in w for w in why), why
    assert any("unreadable line" in w for w in why), why


def test_the_plant_mode_must_be_the_session_clock(session):
    out, s = session
    s["clock"] = "lock-step" if s["clock"] == "real-time" else "real-time"
    assert any("mode" in w for w in judge(out, s))


# ---- the nodes, the hook, the logger, the interface ----

@pytest.mark.parametrize("node", ["plant", "fsw", "logger"])
def test_a_node_that_did_not_exit_0(session, node):
    out, s = session
    s["inside"][f"{node}_rc"] = 1
    assert f"{node} exited 1" in judge(out, s)
    del s["inside"][f"{node}_rc"]
    assert f"{node} exited None" in judge(out, s)


def test_the_hooks_error_and_a_hook_that_did_not_finish(session):
    out, s = session
    s["inside"]["during"] = {"value": {"frames": 3}}
    assert judge(out, s) == []
    s["inside"]["during"] = {"error": "AssertionError('no SYNC seen')"}
    assert any("hook failed" in w and "no SYNC seen" in w for w in judge(out, s))
    s["inside"]["during"] = {"still_running": True}
    assert any("hook did not finish" in w for w in judge(out, s))


@pytest.mark.parametrize("key", ["frames", "rx_drops", "rx_errors"])
def test_the_loggers_counters(session, key):
    out, s = session
    s["inside"]["logger"][key] += 1
    assert judge(out, s), key
    del s["inside"]["logger"][key]
    assert any(f"no {key}" in w for w in judge(out, s))
    s["inside"].pop("logger")
    assert any("no logger statistics" in w for w in judge(out, s))


def test_a_frame_on_the_interface_the_logger_did_not_write(session):
    """A logger that filtered a frame (a remote or extended one, as a filtering socket would)
    falls short of the interface's own count."""
    out, s = session
    s["inside"]["iface_after"]["tx_packets"] += 1
    assert any("crossed vcan0" in w for w in judge(out, s))


@pytest.mark.parametrize("key", ["rx_dropped", "tx_dropped", "rx_errors", "tx_errors"])
def test_the_interfaces_error_counters(session, key):
    out, s = session
    s["inside"]["iface_after"][key] = (s["inside"]["iface_before"].get(key) or 0) + 1
    assert any(key in w for w in judge(out, s))


# ---- the log comparison ----

def frame_lines(lines, ident):
    return [i for i, ln in enumerate(lines) if ln.split()[-1].startswith(ident + "#")]


def test_a_dropped_frame(session):
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    del lines[frame_lines(lines, "182")[3]]
    write_lines(p, lines)
    assert any("1 frames missing from bus" in w for w in judge(out, s))


def test_a_frame_missing_from_the_model_log(session):
    out, s = session
    p = os.path.join(out, "bus.log")
    lines = log_lines(p)
    del lines[frame_lines(lines, "203")[2]]
    write_lines(p, lines)
    assert any("1 frames extra on bus" in w for w in judge(out, s))


def test_a_reordered_frame(session):
    """Two frames of one node swapped: caught. Frames of different nodes may interleave
    differently (the model arbitrates by identifier, vcan keeps the send order): accepted."""
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    i, j = frame_lines(lines, "182")[2:4]
    a, b = lines[i].rsplit(" ", 1), lines[j].rsplit(" ", 1)
    assert a[1] != b[1]
    lines[i], lines[j] = f"{a[0]} {b[1]}", f"{b[0]} {a[1]}"
    write_lines(p, lines)
    why = judge(out, s)
    assert any("2 frames out of order" in w for w in why), why


def test_frames_of_different_nodes_may_interleave(session):
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    i = frame_lines(lines, "182")[2]
    k = next(k for k in range(i + 1, len(lines)) if not lines[k].split()[-1].startswith("182#"))
    lines[i], lines[k] = lines[k], lines[i]
    write_lines(p, lines)
    assert judge(out, s) == []


def test_one_differing_byte(session):
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    i = frame_lines(lines, "182")[5]
    head, frame = lines[i].rsplit(" ", 1)
    ident, data = frame.split("#")
    data = data[:-1] + ("0" if data[-1] != "0" else "1")
    lines[i] = f"{head} {ident}#{data}"
    write_lines(p, lines)
    why = judge(out, s)
    assert any("1 frames out of order or different" in w for w in why), why


@pytest.mark.parametrize("frame", ["182#R", "182#R8", "0CF00400#0102030405060708",
                                   "18FEF100#", "20000004#0000000000000000", "123##1DEADBEEF"])
def test_remote_extended_error_and_fd_frames_are_seen(session, frame):
    """A frame the old comparison's regex (3-digit identifier with data) skipped: on the bus
    but not in the model's log, it is extra."""
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    t = lines[len(lines) // 2].split()[0]
    lines.insert(len(lines) // 2, f"{t} vcan0 {frame}")
    write_lines(p, lines)
    s["inside"]["iface_after"]["tx_packets"] += 1  # the interface counted it
    s["inside"]["logger"]["frames"] += 1           # and the logger wrote it
    why = judge(out, s)
    assert why == ["1 frames extra on bus (bus.log vs bus-wall.log)"], why
    logs = logcheck.log_check(out)
    assert logs["remote_frames"] == (1 if "#R" in frame else 0)
    assert logs["extended_frames"] == (1 if len(frame.split("#")[0]) == 8
                                       and not frame.startswith("2") else 0)
    assert logs["error_frames"] == (1 if frame.startswith("2000") else 0)


def test_a_remote_frame_is_not_a_data_frame_of_the_same_identifier(session):
    """A MAG_MEAS replaced by a remote request for it: the same count of 0x182 frames, but not
    the same frames."""
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    i = frame_lines(lines, "182")[4]
    lines[i] = lines[i].rsplit(" ", 1)[0] + " 182#R8"
    write_lines(p, lines)
    why = judge(out, s)
    assert any("missing from bus" in w for w in why) and any("extra on bus" in w for w in why), why


def test_a_line_that_is_not_a_frame(session):
    out, s = session
    p = os.path.join(out, "bus-wall.log")
    lines = log_lines(p)
    lines.insert(10, "DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 3)")
    write_lines(p, lines)
    why = judge(out, s)
    assert any("not frames" in w and "DROPCOUNT" in w for w in why), why


def test_parse_log_reads_every_candump_form(tmp_path):
    p = tmp_path / "x.log"
    p.write_text("(1.000001) vcan0 123#\n(1.000002) vcan0 7ff#deadbeef\n(1.000003) can0 12345678#01\n"
                 "(1.000004) vcan0 080#R\n(1.000005) vcan0 080#R0\n(1.000006) vcan0 20000100#00\n"
                 "(1.000007) vcan0 123##0\n(1.0) vcan0 1234#00\n(1.0) vcan0 123#0\n"
                 "(1.0) vcan0 123#001122334455667788\n")
    r = logcheck.parse_log(str(p))
    assert r["frames"] == [("std", 0x123, ""), ("std", 0x7FF, "DEADBEEF"),
                           ("ext", 0x12345678, "01"), ("std", 0x80, "R"), ("std", 0x80, "R0"),
                           ("err", 0x20000100, "00"), ("std", 0x123, "#0")]
    assert [n for n, _ in r["unreadable"]] == [8, 9, 10]


# ---- byte equality (the helper the HIL tests compare bus.log and plant.csv with) ----

def test_files_equal_catches_one_differing_byte_and_a_missing_one(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    body = bytes(range(256)) * 40
    a.write_bytes(body)
    b.write_bytes(body)
    assert logcheck.files_equal(str(a), str(b)) == (True, None)
    b.write_bytes(body[:5000] + bytes([body[5000] ^ 1]) + body[5001:])
    assert logcheck.files_equal(str(a), str(b)) == (False, 5000)
    b.write_bytes(body[:-1])
    assert logcheck.files_equal(str(a), str(b)) == (False, len(body) - 1)


# ---- real-time deadlines ----

def rt_edit(out, name, row, col, value):
    p = os.path.join(out, name)
    lines = log_lines(p)
    cells = lines[row + 1].split(",")
    cells[col] = str(value)
    lines[row + 1] = ",".join(cells)
    write_lines(p, lines)
    return float(cells[1])


def test_default_budgets():
    b = verdict.rt_budgets({}, 100000, 20000)
    assert b == {"rt_start_budget_us": 10000, "rt_reply_budget_us": 20000,
                 "rt_cmd_budget_us": 10000, "rt_allowed_breaks": 0}
    assert verdict.rt_budgets({"rt_start_budget_us": 5000, "rt_allowed_breaks": 2},
                                  100000, 20000)["rt_start_budget_us"] == 5000


def test_a_late_cycle_start_says_when_and_how_much(tmp_path):
    out, s = folder(tmp_path, "realtime")
    t = rt_edit(out, "rt-cycles.csv", 20, 2, 356912)
    why = judge(out, s)
    assert any("1 cycles started late" in w and "356912 us" in w and f"t = {t:.1f} s" in w
               for w in why), why
    # allowed by the option: ok; one more than allowed: not
    s["options"]["rt_allowed_breaks"] = 1
    assert judge(out, s) == []
    rt_edit(out, "rt-cycles.csv", 30, 2, s["options"]["rt_start_budget_us"] + 1)
    assert any("2 cycles started late" in w for w in judge(out, s))


def test_a_whole_cycle_late_at_the_default_budgets(tmp_path):
    out, s = folder(tmp_path, "realtime")
    for k in ("rt_start_budget_us", "rt_reply_budget_us", "rt_cmd_budget_us"):
        s["options"].pop(k)
    rt_edit(out, "rt-cycles.csv", 5, 2, 100000)
    why = judge(out, s)
    assert any("over the budget of 10000 us" in w and "100000 us" in w for w in why), why


def test_a_late_command(tmp_path):
    out, s = folder(tmp_path, "realtime")
    lim = s["options"]["rt_cmd_budget_us"]
    t = rt_edit(out, "rt-syncs.csv", 12, 4, 20000 + lim + 500)
    why = judge(out, s)
    assert any("torquer commands late" in w and f"t = {t:.1f} s" in w for w in why), why


def test_a_late_board_reply_and_an_unanswered_sync(tmp_path):
    out, s = folder(tmp_path, "realtime")
    lim = s["options"]["rt_reply_budget_us"]
    rt_edit(out, "rt-syncs.csv", 12, 3, lim + 1)
    assert any("boards answered late" in w for w in judge(out, s))
    out, s = folder(tmp_path / "b", "realtime")
    rt_edit(out, "rt-syncs.csv", 14, 2, 0)
    assert any("fewer board replies" in w for w in judge(out, s))


@pytest.mark.parametrize("name", ["rt-cycles.csv", "rt-syncs.csv"])
def test_missing_real_time_records(tmp_path, name):
    out, s = folder(tmp_path, "realtime")
    os.remove(os.path.join(out, name))
    assert any("no real-time records" in w for w in judge(out, s))


def test_a_cycle_missing_from_the_records(tmp_path):
    out, s = folder(tmp_path, "realtime")
    p = os.path.join(out, "rt-cycles.csv")
    write_lines(p, log_lines(p)[:-1])
    assert any("paced cycles" in w for w in judge(out, s))


# ---- the Cortex-M3 image's link ----

CM3_ZERO = ["cm3_resets", "cm3_link_rx_ring_full", "cm3_link_tx_ring_full",
            "cm3_link_uart_rx_overruns", "cm3_link_uart_tx_overruns"]
BRIDGE_ZERO = ["slcan_bridge_dropped_to_line", "slcan_bridge_send_errors",
               "slcan_bridge_malformed"]


def as_cm3(out, s, link):
    """The recorded session judged as one of the Cortex-M3 image on link (its counters zero)."""
    s["flight_node"] = "cm3"
    path = os.path.join(out, "fsw-stats.txt")
    with open(path, "a", encoding="utf-8") as f:
        f.write("".join(f"{k} 0\n" for k in CM3_ZERO) + f"cm3_link {link}\n")
        if link == "burst":
            f.write("".join(f"{k} 0\n" for k in BRIDGE_ZERO))
    return path


@pytest.mark.parametrize("link", ["slcan", "burst"])
def test_a_cm3_session_on_either_link_is_ok(tmp_path, link):
    out, s = folder(tmp_path, "lockstep")
    as_cm3(out, s, link)
    assert judge(out, s) == []


@pytest.mark.parametrize("key", BRIDGE_ZERO)
@pytest.mark.parametrize("defect", ["nonzero", "missing"])
def test_the_burst_links_bridge_counters(tmp_path, key, defect):
    out, s = folder(tmp_path, "lockstep")
    path = as_cm3(out, s, "burst")
    if defect == "nonzero":
        edit_stats(path, key, value=2)
    else:
        edit_stats(path, key, delete=True)
    why = judge(out, s)
    assert why and any(key in w for w in why), why
