"""HIL sessions: adcs-plant and a flight node (adcs-fsw, or the ARM Linux build under qemu-arm)
as separate processes on a real SocketCAN vcan0 (native, or inside User-Mode Linux through
hil/uml), with the bus logger, run by hil/py/hil_session.py.

Sessions here are short (10..40 s simulated; lock-step runs at 100-200 simulated s per wall s
inside UML, so a session is its UML boot and a few seconds). The property that a session
equals adcs-sil on any valid scenario is tests/py/test_hil_equals_sil.py's; the fault end
states are tests/py/test_faults_sil.py's; the 3-orbit main job is `make hil-session`.
"""

import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import hil_session  # noqa: E402
import logcheck  # noqa: E402
import stats_file  # noqa: E402
import verdict  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the HIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
BIN = os.path.join(ROOT, "build", "host", "bin")
DB = icd.db()
PROBE = os.path.join(ROOT, "tests", "py", "hil_probe.py")


def read_log(path):
    """candump -L -> [(t_s, id, data_hex)]"""
    out = []
    with open(path, encoding="ascii") as f:
        for line in f:
            p = line.split()
            if len(p) == 3 and "#" in p[2]:
                ident, data = p[2].split("#", 1)
                out.append((float(p[0].strip("()")), int(ident, 16), data.upper()))
    return out


_read_stats = stats_file.values


def session(tmp_path, name, duration_s, ok=True, **kw):
    out = str(tmp_path / name)
    kw.setdefault("law", "bdot")
    kw.setdefault("seed", 1)
    s = hil_session.run_session(SCN, out, duration_s, report=kw.pop("report", False),
                                progress_s=0, **kw)
    if ok:
        assert s["ok"], json.dumps(s, indent=1, default=str)
        assert s["logs"]["missing_from_bus"] == 0 and s["logs"]["extra_on_bus"] == 0, s["logs"]
    stats = [os.path.join(out, n) for n in ("plant-stats.txt", "fsw-stats.txt")]
    return (out, s) + tuple(_read_stats(p) if os.path.exists(p) else {} for p in stats)


def sil(tmp_path, name, duration_s, *args, rc=0):
    out = str(tmp_path / name)
    r = subprocess.run([os.path.join(BIN, "adcs-sil"), SCN, "--seed", "1", "--duration-s",
                        str(duration_s), "--out", out, "--quiet"] + list(args), capture_output=True,
                       text=True)
    assert r.returncode == rc, r.stderr
    return out


def same(a, b, name):
    """Byte equality of one file of two session folders (logcheck.files_equal; its negative
    control is tests/py/test_verdict.py's, and test_lockstep_is_deterministic_and_equals_sil
    shows it false on a real pair)."""
    return logcheck.files_equal(os.path.join(a, name), os.path.join(b, name))[0]


def lines_before(path, t_s):
    """The lines of a candump -L log stamped before t_s."""
    with open(path, encoding="ascii") as f:
        return [ln for ln in f if float(ln.split()[0].strip("()")) < t_s]


def decode(fid, data):
    return DB.get_message_by_frame_id(fid).decode(bytes.fromhex(data), decode_choices=False)


# ---- python-can beside the nodes: cycle order, cycle times, DBC, a ground mode command ----

def test_python_can_sees_every_cycle_and_commands_the_mode(tmp_path):
    # paced at 5 x real time: python-can reads and answers at its own speed
    out, s, ps, fs = session(tmp_path, "probe", 30.0, during=f"{PROBE}:listen", pace=5)
    assert ps["lockstep_misses"] == 0 and ps["link_timeouts"] == 0
    assert s["inside"]["during"].get("value"), s["inside"]["during"]
    probe = json.load(open(os.path.join(out, "probe.json")))
    frames = probe["frames"]
    for fid, data in frames:
        decode(fid, data)  # every frame python-can saw decodes with the DBC
    # split python-can's view into cycles at each SYNC; each full cycle carries MAG_MEAS, the
    # command-phase tick, MTQ_CMD, OBC_TLM, OBC_ATT in that order (ARCHITECTURE.md "Time in a
    # session"), and its cycle-start tick (HARNESS_TIME at a whole 100 ms, the command-phase
    # tick 20 ms later): with a time grant the node's SYNC goes out in its answer to the grant,
    # before the plant's tick of that cycle start reaches the wire (hil/README.md "Time grants")
    cycles, cur = [], None
    for fid, data in frames:
        if fid == icd.ID.SYNC:
            if cur is not None:
                cycles.append(cur)
            cur = {"t_us": None, "ids": []}
        elif cur is not None:
            t = decode(fid, data)["HARNESS_TIME_T"] if fid == icd.ID.HARNESS_TIME else None
            if t is not None and t % 100000 == 0:
                cur["t_us"] = t
            else:
                cur["ids"].append(fid)
    assert len(cycles) >= 290, len(cycles)
    for c in cycles[1:]:
        ids = c["ids"]
        want = [icd.ID.MAG_MEAS, icd.ID.HARNESS_TIME, icd.ID.MTQ_CMD, icd.ID.OBC_TLM, icd.ID.OBC_ATT]
        pos = [ids.index(i) for i in want if i in ids]
        assert len(pos) == len(want) and pos == sorted(pos), (c["t_us"], [hex(i) for i in ids])
    ts = [t for fid, data in frames if fid == icd.ID.HARNESS_TIME
          for t in [decode(fid, data)["HARNESS_TIME_T"]] if t % 100000 == 0 and t > 0]
    assert all(b - a == DB.get_message_by_name("SYNC").cycle_time * 1000 for a, b in zip(ts, ts[1:]))
    counts = Counter(fid for fid, _ in frames)
    n_cyc = len(cycles) + 1
    for msg in DB.messages:
        if msg.cycle_time and msg.frame_id in counts and msg.frame_id != icd.ID.HARNESS_TIME:
            expect = n_cyc * 100 / msg.cycle_time
            assert abs(counts[msg.frame_id] - expect) <= 1.0 + 0.01 * expect, (msg.name, counts[msg.frame_id], expect)
    log = read_log(os.path.join(out, "bus.log"))
    for name in ("SYNC", "MAG_MEAS", "MTQ_CMD", "OBC_ATT", "ASB_QUAT", "MAG_STATUS"):
        msg = DB.get_message_by_name(name)
        tt = [t for t, fid, _ in log if fid == msg.frame_id]
        d = [round((b - a) * 1e3, 3) for a, b in zip(tt, tt[1:])]
        assert all(abs(x - msg.cycle_time) < 1.0 for x in d[:-2]), (name, sorted(set(d)))
    # the ground command changed the mode; telemetry shows SAFE from then on, coils off
    cmd_i = [i for i, (_, fid, _) in enumerate(log) if fid == icd.ID.OBC_MODE_CMD]
    assert len(cmd_i) == 1 and probe["mode_cmd"] is not None
    before = [decode(f, d)["OBC_TLM_MODE"] for _, f, d in log[:cmd_i[0]] if f == icd.ID.OBC_TLM]
    after = [decode(f, d) for _, f, d in log[cmd_i[0]:] if f == icd.ID.OBC_TLM]
    cmds_after = [decode(f, d) for _, f, d in log[cmd_i[0]:] if f == icd.ID.MTQ_CMD]
    assert set(before) == {1}  # DETUMBLE
    assert after and all(t["OBC_TLM_MODE"] == 0 for t in after[1:])
    assert after[-1]["OBC_TLM_TRANSITIONS"] == 1
    assert all(c["MTQ_CMD_ENABLE"] == 0 for c in cmds_after[1:])
    assert fs["fsw_mode_end"] == 0 and fs["accepted_mode_cmd"] == 1
    # python-can's frames are in the session's log, and nothing else came from outside
    assert ps["other_frames"] == 1 and ps["unexpected_frames"] == 0


# ---- determinism and equivalence ----

def test_lockstep_is_deterministic_and_equals_sil(tmp_path):
    a, _, pa, _ = session(tmp_path, "a", 40.0)
    b, _, pb, _ = session(tmp_path, "b", 40.0, logger="candump")
    assert same(a, b, "bus.log") and same(a, b, "plant.csv")
    assert pa["frames"] == pb["frames"] > 3000
    s = sil(tmp_path, "sil", 40.0, "--law", "bdot")
    assert same(a, s, "bus.log") and same(a, s, "plant.csv")
    # the comparison can fail: over the same first 10 s (equal lengths compared), a 10 s
    # session of seed 1 gives the 40 s session's frames, one of seed 2 does not
    c, _, _, _ = session(tmp_path, "c", 10.0, seed=2)
    d, _, _, _ = session(tmp_path, "d", 10.0, seed=1)
    ref = lines_before(os.path.join(a, "bus.log"), 9.5)
    same_seed = lines_before(os.path.join(d, "bus.log"), 9.5)
    other_seed = lines_before(os.path.join(c, "bus.log"), 9.5)
    assert len(ref) == len(same_seed) == len(other_seed) > 1000
    assert same_seed == ref and other_seed != ref
    # one byte changed in a copy of the real plant.csv: the byte comparison sees it
    flipped = os.path.join(str(tmp_path), "flipped")
    os.makedirs(flipped)
    body = bytearray(open(os.path.join(a, "plant.csv"), "rb").read())
    body[len(body) // 2] ^= 0x01
    open(os.path.join(flipped, "plant.csv"), "wb").write(bytes(body))
    assert not same(a, flipped, "plant.csv")


def test_the_verdict_of_a_real_session_catches_injected_defects(tmp_path):
    """The verdict on a real session's folder, then on copies of it with one defect each: a
    dropped frame, two frames of one node swapped, one differing byte, a renamed counter, a
    missing statistics file, a remote and an extended frame the logger saw (tests/py/
    test_verdict.py has every criterion on recorded folders; this is the live one)."""
    import shutil
    out, s, _, _ = session(tmp_path, "v", 5.0)
    base = json.load(open(os.path.join(out, "session.json")))
    assert verdict.verdict(base, out) == []

    def judged(name, edit):
        d = str(tmp_path / name)
        shutil.copytree(out, d)
        sess = json.loads(json.dumps(base))
        edit(d, sess)
        sess["logs"] = logcheck.log_check(d)
        return verdict.verdict(sess, d)

    def wall(fn):
        def edit(d, sess):
            p = os.path.join(d, "bus-wall.log")
            lines = open(p).read().splitlines()
            fn(lines, sess)
            open(p, "w").write("\n".join(lines) + "\n")
        return edit
    mag = lambda lines: [i for i, ln in enumerate(lines) if " 182#" in ln]

    def drop(lines, sess):
        del lines[mag(lines)[7]]

    def swap(lines, sess):
        i, j = mag(lines)[7:9]
        (hi, fi), (hj, fj) = lines[i].rsplit(" ", 1), lines[j].rsplit(" ", 1)
        lines[i], lines[j] = f"{hi} {fj}", f"{hj} {fi}"

    def flip(lines, sess):
        i = mag(lines)[7]
        lines[i] = lines[i][:-1] + ("1" if lines[i][-1] == "0" else "0")

    def foreign(frame):
        def add(lines, sess):
            lines.insert(len(lines) // 2, f"{lines[len(lines) // 2].split()[0]} vcan0 {frame}")
            sess["inside"]["iface_after"]["tx_packets"] += 1
            sess["inside"]["logger"]["frames"] += 1
        return add

    def rename(d, sess):
        p = os.path.join(d, "fsw-stats.txt")
        text = open(p).read()
        assert "\ntx_failed 0\n" in text
        open(p, "w").write(text.replace("\ntx_failed 0\n", "\ntx_fail 0\n"))

    assert any("missing from bus" in w for w in judged("drop", wall(drop)))
    assert any("out of order" in w for w in judged("swap", wall(swap)))
    assert any("out of order or different" in w for w in judged("flip", wall(flip)))
    assert any("extra on bus" in w for w in judged("rtr", wall(foreign("182#R8"))))
    assert any("extra on bus" in w for w in judged("ext", wall(foreign("18FF0182#00"))))
    assert any("no tx_failed" in w for w in judged("rename", rename))
    assert any("fsw-stats.txt" in w for w in
               judged("nofsw", lambda d, sess: os.remove(os.path.join(d, "fsw-stats.txt"))))


@pytest.mark.parametrize("logger", ["canlog", "candump"])
def test_remote_and_extended_frames_on_the_bus_fail_the_session(tmp_path, logger):
    """A remote and an extended frame from a foreign node: the plant's and the logger's sockets
    take standard data frames only, so adcs-canlog's log falls short of the interface's count;
    candump logs them, and they are extra against the model's log."""
    _, s, _, _ = session(tmp_path, "rtr", 6.0, ok=False, logger=logger, pace=5,
                         during=f"{PROBE}:remote_and_extended")
    assert s["inside"]["during"]["value"] == {"sent": 2}
    assert not s["ok"]
    if logger == "canlog":
        assert any("crossed vcan0" in w for w in s["why_not_ok"]), s["why_not_ok"]
    else:
        assert s["logs"]["remote_frames"] == 1 and s["logs"]["extended_frames"] == 1, s["logs"]
        assert any("2 frames extra on bus" in w for w in s["why_not_ok"]), s["why_not_ok"]


def test_a_failing_hook_fails_the_session(tmp_path):
    _, s, _, _ = session(tmp_path, "hook", 5.0, ok=False, during=f"{PROBE}:bad_hook")
    assert not s["ok"]
    assert any("hook failed" in w and "the hook's own check failed" in w
               for w in s["why_not_ok"]), s["why_not_ok"]


def test_adcs_application_sessions_equal_sil(tmp_path):
    """The ADCS application in the flight node, fixed and float (adcs-fsw-float): SAFE ->
    DETUMBLE within 2 s, and the same bus log and trajectory as adcs-sil."""
    for law in ("adcs", "adcs-float"):
        a, _, pa, fa = session(tmp_path, law, 30.0, law=law)
        s = sil(tmp_path, "sil-" + law, 30.0, "--law", law)
        assert same(a, s, "bus.log") and same(a, s, "plant.csv"), law
        assert fa["num"] == ("float" if law.endswith("float") else "fixed")
        assert fa["fsw_mode_end"] == 1 and fa["fsw_transitions"] == 1
        modes = [decode(f, d)["OBC_TLM_MODE"] for t, f, d in read_log(os.path.join(a, "bus.log"))
                 if f == icd.ID.OBC_TLM]
        assert modes[0] == 0 and set(modes[25:]) == {1}


# ---- the ARM Linux flight node under qemu-arm ----

@pytest.mark.serial  # make in the checkout (conftest.py)
def test_qemu_arm_flight_node_gives_the_host_bus_log(tmp_path):
    r = subprocess.run(["make", "-s", "hil-arm"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    h, _, _, fh = session(tmp_path, "host", 15.0, law="adcs")
    q, _, _, fq = session(tmp_path, "qemu", 15.0, law="adcs", flight_node="qemu-arm")
    assert fh["num"] == fq["num"] == "fixed"
    assert same(h, q, "bus.log") and same(h, q, "plant.csv")


# ---- faults across the bus: the same end state as adcs-sil ----

@pytest.mark.parametrize("spec", ["time-drop@5-5.25", "babble:0x001:500@5-7", "corrupt:0x182@5-8"])
def test_faults_across_the_bus_equal_sil(tmp_path, spec):
    ok = not spec.startswith("time-drop")  # dropped ticks are lock-step misses: not ok
    a, s, ps, fs = session(tmp_path, "f", 12.0, ok=ok, faults=[spec])
    b = sil(tmp_path, "sil", 12.0, "--law", "bdot", "--fault", spec, rc=0 if ok else 1)
    assert same(a, b, "bus.log") and same(a, b, "plant.csv")
    assert s["logs"]["missing_from_bus"] == 0 and s["logs"]["extra_on_bus"] == 0
    if not ok:
        assert not s["ok"] and any("lockstep_misses" in w for w in s["why_not_ok"])


# ---- an honest verdict ----

def test_a_foreign_node_on_the_bus_fails_the_session(tmp_path):
    """A third process floods the bus with random frames, SYNC and time frames: the session
    says so (unexpected frames, lock-step trouble) and is not ok."""
    out, s, ps, _ = session(tmp_path, "flood", 20.0, ok=False, during=f"{PROBE}:flood", pace=5)
    assert not s["ok"], s
    assert ps["unexpected_frames"] > 0
    assert any("unexpected" in w for w in s["why_not_ok"]), s["why_not_ok"]


def test_a_killed_flight_node_fails_the_session_with_a_summary(tmp_path):
    out, s, ps, _ = session(tmp_path, "kill", 60.0, ok=False, report=True, pace=10,
                            during=f"{PROBE}:kill_flight")
    assert not s["ok"]
    # the plant gives up after a few unanswered waits, completes its files and says why
    assert ps["link_timeouts"] >= 3 and ps["lockstep_misses"] > 0 and ps["node_lost"] == 1
    summary = open(os.path.join(out, "report", "summary.md")).read()
    assert "FAILED" in summary and "link_timeouts" in summary, summary


def test_a_reused_folder_keeps_nothing_of_the_earlier_run(tmp_path):
    out, s, _, _ = session(tmp_path, "re", 5.0)
    with open(os.path.join(out, "plant.csv"), "a") as f:
        f.write("a line of the earlier run\n")
    # a rerun that fails at once (a parameter the plant refuses) leaves none of the earlier
    # run's files to be taken for its own
    _, s2, _, _ = session(tmp_path, "re", 3.0, ok=False, sets=["nosuch=1"])
    assert not s2["ok"]
    assert not os.path.exists(os.path.join(out, "plant.csv"))
    assert not os.path.exists(os.path.join(out, "bus-wall.log")) or \
        os.path.getmtime(os.path.join(out, "bus-wall.log")) >= os.path.getmtime(os.path.join(out, "session-cfg.json"))
    # a folder that holds something else is refused
    with open(os.path.join(tmp_path, "other.txt"), "w") as f:
        f.write("x")
    p = subprocess.run([os.path.join(ROOT, "hil", "session"), SCN, "--duration-s", "3",
                        "--out", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode != 0 and "not empty" in p.stderr


# ---- real time ----

@pytest.mark.serial  # wall-clock (conftest.py)
def test_real_time_short_session_reports_jitter(tmp_path):
    out, s, ps, fs = session(tmp_path, "rt", 15.0, real_time=True, ok=False, report=True)
    # every paced cycle and every SYNC recorded, held to the default budgets; the verdict is
    # ok exactly when none was broken (and nothing else went wrong)
    d = s["deadlines"]
    assert d["budgets"] == {"rt_start_budget_us": 10000, "rt_reply_budget_us": 20000,
                            "rt_cmd_budget_us": 10000, "rt_allowed_breaks": 0}
    assert d["start_late"]["n"] + d["catchup_cycles"] == ps["cycles"] == 149
    # the SYNCs: one a paced cycle, give or take the two clocks' phase at the ends
    syncs = verdict.read_rt_records(out)["syncs"]
    assert abs(len(syncs) - d["start_late"]["n"]) <= 2 and d["start_late"]["n"] >= 100, d
    assert d["reply"]["n"] == sum(1 for r in syncs if r[2] > 0) >= len(syncs) - 1
    assert d["cmd_late"]["n"] == sum(1 for r in syncs if r[4] >= 0) >= len(syncs) - 1
    breaks = sum(d[k]["breaks"] for k in ("start_late", "reply", "cmd_late"))
    assert s["ok"] == (breaks == 0 and d["syncs_short_of_replies"] == 0 and not
                       [w for w in s["why_not_ok"] if "budget" not in w and "replies" not in w])
    assert d["start_late"]["worst_us"] == ps["cycle_late_max_us"]
    summary = open(os.path.join(out, "report", "summary.md")).read()
    assert "Cycle start lateness, every cycle" in summary and "latest cycles" in summary
    assert s["logs"]["missing_from_bus"] == 0 and s["logs"]["extra_on_bus"] == 0, s["logs"]
    assert ps["mode"] == "real-time" and ps["cycles"] == 149
    for k in ("cycle_late_p50_us", "cycle_late_p99_us", "cycle_late_max_us",
              "sync_period_dev_p50_us", "sync_period_dev_p99_us", "cmd_after_sync_p50_us"):
        assert k in ps, k
    # the flight node counted its own SYNCs as the plant recorded them
    assert abs(fs["sync_late_n"] - len(syncs)) <= 3, (fs["sync_late_n"], len(syncs))
    # the command at the command phase (20 ms after SYNC; the median, whatever the load: how
    # late the cycles are on this machine is the bench's, tools/bench/82-realtime.sh)
    assert abs(ps["cmd_after_sync_p50_us"] - 20000) < 3000
    print(f"\nreal time 15 s: cycle start late p50/p99/max {ps['cycle_late_p50_us']}/"
          f"{ps['cycle_late_p99_us']}/{ps['cycle_late_max_us']} us, SYNC period dev p50/p99/max "
          f"{ps['sync_period_dev_p50_us']}/{ps['sync_period_dev_p99_us']}/"
          f"{ps['sync_period_dev_max_us']} us, deadline misses {ps['deadline_misses']}, "
          f"verdict {'ok' if s['ok'] else s['why_not_ok']}")


@pytest.mark.serial  # wall-clock (conftest.py)
def test_the_real_time_class_is_taken_or_its_refusal_said(tmp_path):
    """--rt-prio / --rt-mlock: the plant and the logger in SCHED_FIFO with locked memory (as
    root here), the flight node one below, the UML process in the host's class; a CPU list the
    kernel refuses (CPU 63 on this machine) is said on stderr and counted, and the session goes
    on."""
    out, s, ps, _ = session(tmp_path, "rtc", 5.0, real_time=True, ok=False, rt_prio=50,
                            rt_mlock=True, rt_cpus="63")
    assert ps["rt_sched"] == "fifo" and ps["rt_prio"] == 50 and ps["rt_mlock"] == 1, ps
    assert ps["rt_cpus"] == "any" and ps["rt_refused"] == 1
    err = open(os.path.join(out, "plant.err")).read()
    assert "adcs-plant: CPU affinity 63 refused (Invalid argument); running on any CPU" in err, err
    lg = s["inside"]["logger"]
    assert lg["rt_prio"] == 50 and lg["rt_mlock"] == 1 and lg["rt_refused"] == 1, lg
    assert s["inside"]["fsw_rt_prio"] == 49
    if s["bus"]["mode"] == "uml":
        assert s["bus"]["host_rt"]["applied"] and s["bus"]["host_rt"]["threads"] >= 3, s["bus"]
    assert s["host_check"]["cpus"] >= 1 and "rt_throttle" in s["host_check"]


@pytest.mark.serial  # wall-clock (conftest.py)
def test_a_stalled_real_time_plant_is_not_ok_and_says_when(tmp_path):
    """The issue's stalled session, made on purpose: the plant stopped for 0.35 s (three and a
    half cycles) four seconds in. Not ok, whatever the budgets allow short of it, and the
    verdict says at what simulated time and by how much."""
    out, s, ps, _ = session(tmp_path, "stall", 10.0, real_time=True, ok=False,
                            during=f"{PROBE}:stall_plant", rt_allowed_breaks=2)
    stop = s["inside"]["during"]["value"]
    assert stop["stopped_s"] >= 0.3, stop
    d = s["deadlines"]
    assert not s["ok"]
    assert d["start_late"]["worst_us"] >= 250000, d["start_late"]
    assert 3.0 <= d["start_late"]["worst_t_s"] <= 7.0, d["start_late"]
    assert any("cycles started late" in w and f"t = {d['start_late']['worst_t_s']:.1f} s" in w
               for w in s["why_not_ok"]), s["why_not_ok"]
    assert ps["late_cycles"] >= 2


# ---- an external flight computer (without hardware: adcs-fsw started by the test) ----

@pytest.mark.serial  # wall-clock (conftest.py)
def test_external_flight_node_real_time(tmp_path):
    out, s, ps, _ = session(tmp_path, "ext", 10.0, real_time=True, flight_node="external",
                            ok=False, during=f"{PROBE}:external_node")
    assert s["inside"]["during"]["value"]["ready"], s["inside"]["during"]
    assert s["logs"]["missing_from_bus"] == 0 and s["logs"]["extra_on_bus"] == 0, s["logs"]
    ext = _read_stats(os.path.join(out, "external-fsw-stats.txt"))
    # the plant found it by its heartbeat, wrote the dictionary over SDO and started it
    assert ps["sdo_skipped"] == 0 and ps["sdo_writes"] > 60
    assert ext["node_commits"] == 1 and ext["nmt_state"] == 5 and ext["sdo_aborts_sent"] == 0
    assert ps["mode"] == "real-time" and ps["deadline_misses"] <= 5, ps
    assert s["inside"]["iface_before"]["up"] and s["inside"]["iface_after"]["up"]
    assert s["inside"]["fsw_rc"] == 0  # nothing of ours to stop


@pytest.mark.serial  # wall-clock (conftest.py)
def test_external_flight_node_refuses_lock_step_and_waits_bounded(tmp_path):
    with pytest.raises(SystemExit, match="needs --real-time"):
        hil_session.run_session(SCN, str(tmp_path / "ls"), 5.0, flight_node="external",
                                report=False, progress_s=0)
    # nobody on the bus: the plant waits its bound and says what it waited for
    t0 = time.monotonic()
    _, s, ps, _ = session(tmp_path, "none", 5.0, real_time=True, flight_node="external",
                          ok=False, node_wait_s=3.0)
    assert not s["ok"] and time.monotonic() - t0 < 60
    err = open(os.path.join(str(tmp_path / "none"), "plant.err")).read()
    assert "no heartbeat" in err, err


# ---- signals ----

def _procs_mentioning(text):
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if text.encode() in f.read():
                    found.append(int(pid))
        except OSError:
            pass
    return found


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_signal_stops_everything_and_leaves_no_partial_file(tmp_path, sig):
    out = str(tmp_path / "int")
    p = subprocess.Popen([os.path.join(ROOT, "hil", "session"), SCN, "--duration-s", "3000",
                          "--progress-s", "5", "--no-report", "--out", out], cwd=ROOT,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    seen = ""
    for line in p.stderr:
        seen += line
        if "simulated" in line:  # the progress line: the session is running
            break
    p.send_signal(sig)
    _, rest = p.communicate(timeout=60)
    seen += rest or ""
    assert p.returncode == 130, seen
    time.sleep(0.5)
    assert _procs_mentioning(out) == []
    assert not [n for n in os.listdir(out) if n.endswith(".part")]
    s = json.load(open(os.path.join(out, "session.json")))
    assert s["interrupted"] and not s["ok"]
