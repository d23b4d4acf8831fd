"""HIL sessions (issue 7): adcs-plant and adcs-fsw as separate processes on a real SocketCAN
vcan0 (native, or inside User-Mode Linux through hil/uml), run by hil/py/hil_session.py.

Sessions here are short (10..40 s simulated; lock-step runs at ~50-80 simulated s per wall s
inside UML) so that the whole file stays within about two to three minutes of wall time, UML
boots included. The 3-orbit main job is `make hil-session`; the 10-minute real-time run is
tools/bench/80-hil.sh.
"""

import json
import os
import subprocess
import sys
from collections import Counter

import cantools
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import hil_session  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SCN = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
BIN = os.path.join(ROOT, "build", "host", "bin")
DB = cantools.database.load_file(os.path.join(ROOT, "fsw", "icd", "adcs.dbc"))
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


def _read_stats(path):
    out = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            k, _, v = line.strip().partition(" ")
            try:
                out[k] = int(v)
            except ValueError:
                out[k] = v
    return out


def session(tmp_path, name, duration_s, **kw):
    out = str(tmp_path / name)
    kw.setdefault("law", "bdot")
    s = hil_session.run_session(SCN, out, duration_s, seed=kw.pop("seed", 1), report=False,
                                progress_s=0, **kw)
    assert s["ok"], json.dumps(s, indent=1, default=str)
    assert s["logs"]["missing_from_candump"] == 0 and s["logs"]["extra_in_candump"] == 0, s["logs"]
    return out, s, _read_stats(os.path.join(out, "plant-stats.txt")), \
        _read_stats(os.path.join(out, "fsw-stats.txt"))


def decode(fid, data):
    return DB.get_message_by_frame_id(fid).decode(bytes.fromhex(data), decode_choices=False)


# ---- python-can beside the nodes: cycle order, cycle times, DBC, a ground mode command ----

def test_python_can_sees_every_cycle_and_commands_the_mode(tmp_path):
    out, s, ps, fs = session(tmp_path, "probe", 30.0, during=f"{PROBE}:listen")
    assert ps["lockstep_misses"] == 0 and ps["ack_timeouts"] == 0
    assert s["inside"]["during"].get("value"), s["inside"]["during"]
    probe = json.load(open(os.path.join(out, "probe.json")))
    frames = probe["frames"]
    # every frame python-can saw decodes with the DBC (0x7FF: candump's start-up marker)
    for fid, data in frames:
        decode(fid, data)
    # split python-can's view into cycles at each HARNESS_TIME; each full cycle carries SYNC,
    # MAG_MEAS, MTQ_CMD, OBC_TLM in that order (DESIGN.md "Time in a HIL session")
    cycles, cur = [], None
    for fid, data in frames:
        if fid == 0x010:
            if cur is not None:
                cycles.append(cur)
            cur = {"t_us": decode(fid, data)["HARNESS_TIME_T"], "ids": []}
        elif cur is not None:
            cur["ids"].append(fid)
    assert len(cycles) >= 295, len(cycles)  # python-can joined before the plant started
    for c in cycles:
        ids = c["ids"]
        want = [0x080, 0x182, 0x203, 0x181]
        pos = [ids.index(i) for i in want if i in ids]
        assert len(pos) == 4 and pos == sorted(pos), (c["t_us"], [hex(i) for i in ids])
    # harness times: 100 ms apart, the DBC's cycle time of SYNC
    ts = [c["t_us"] for c in cycles]
    assert all(b - a == DB.get_message_by_name("SYNC").cycle_time * 1000 for a, b in zip(ts, ts[1:]))
    # each periodic frame appears once per its DBC cycle time (in cycles of 100 ms)
    counts = Counter(fid for fid, _ in frames)
    n_cyc = len(cycles) + 1
    for msg in DB.messages:
        if msg.cycle_time and msg.frame_id in counts and msg.frame_id != 0x010:
            expect = n_cyc * 100 / msg.cycle_time
            assert abs(counts[msg.frame_id] - expect) <= 1.0 + 0.01 * expect, (msg.name, counts[msg.frame_id], expect)
    # the simulated-time bus log: every frame decodes; periods exact
    log = read_log(os.path.join(out, "bus.log"))
    for _, fid, data in log:
        decode(fid, data)
    for name in ("SYNC", "MAG_MEAS", "MTQ_CMD", "ASB_QUAT", "MAG_STATUS"):
        msg = DB.get_message_by_name(name)
        tt = [t for t, fid, _ in log if fid == msg.frame_id]
        d = [round((b - a) * 1e3, 3) for a, b in zip(tt, tt[1:])]
        assert all(abs(x - msg.cycle_time) < 1.0 for x in d[:-2]), (name, sorted(set(d)))
    # the ground command changed the mode; telemetry shows SAFE from then on, coils off
    cmd_i = [i for i, (_, fid, _) in enumerate(log) if fid == 0x201]
    assert len(cmd_i) == 1 and probe["mode_cmd"] is not None
    before = [decode(f, d)["OBC_TLM_MODE"] for _, f, d in log[:cmd_i[0]] if f == 0x181]
    after = [decode(f, d) for _, f, d in log[cmd_i[0]:] if f == 0x181]
    cmds_after = [decode(f, d) for _, f, d in log[cmd_i[0]:] if f == 0x203]
    assert set(before) == {1}  # DETUMBLE
    assert after and all(t["OBC_TLM_MODE"] == 0 for t in after[1:])
    assert after[-1]["OBC_TLM_TRANSITIONS"] == 1
    assert all(c["MTQ_CMD_ENABLE"] == 0 for c in cmds_after[1:])
    assert fs["mode"] == 0 and fs["accepted_mode_cmd"] == 1


# ---- determinism and equivalence ----

def sil(tmp_path, duration_s, seed=1):
    out = str(tmp_path / "sil")
    subprocess.run([os.path.join(BIN, "adcs-sil"), SCN, "--law", "bdot", "--seed", str(seed),
                    "--duration-s", str(duration_s), "--out", out, "--quiet"], check=True,
                   capture_output=True)
    return out


def plant_truth(path, cols=("t_s", "b_true_s_x_nT", "b_true_s_y_nT", "b_true_s_z_nT",
                            "m_mean_x_Am2", "m_mean_y_Am2", "m_mean_z_Am2", "w_bi_b_x_rad_s",
                            "w_bi_b_y_rad_s", "w_bi_b_z_rad_s", "q_bi_0", "q_bi_1", "q_bi_2",
                            "q_bi_3", "alt_m")):
    import csv
    with open(path, encoding="ascii") as f:
        rows = list(csv.DictReader(f))
    return [tuple(r[c] for c in cols) for r in rows]


def test_lockstep_is_deterministic_and_equals_sil(tmp_path):
    a, _, pa, _ = session(tmp_path, "a", 40.0)
    b, _, pb, _ = session(tmp_path, "b", 40.0)
    la = open(os.path.join(a, "bus.log"), encoding="ascii").read()
    assert la == open(os.path.join(b, "bus.log"), encoding="ascii").read()
    assert pa["frames"] == pb["frames"] > 3000
    s = sil(tmp_path, 40.0)
    # the same plant trajectory as adcs-sil, digit for digit, and even the same bus log
    ta, ts = plant_truth(os.path.join(a, "plant.csv")), plant_truth(os.path.join(s, "plant.csv"))
    assert len(ta) == len(ts) == 40 and ta == ts
    assert la == open(os.path.join(s, "bus.log"), encoding="ascii").read()
    # and a different seed gives a different log (the comparison can fail)
    c, _, _, _ = session(tmp_path, "c", 10.0, seed=2)
    assert open(os.path.join(c, "bus.log"), encoding="ascii").read() != la[:len(la) // 4]


def test_adcs_application_session_equals_sil(tmp_path):
    """The ADCS application (mode manager, onboard orbit, knowledge, B-dot, pointing) in the
    flight node: SAFE -> DETUMBLE within 2 s, and the same bus log and trajectory as adcs-sil
    --law adcs."""
    a, _, pa, fa = session(tmp_path, "adcs", 40.0, law="adcs")
    out = str(tmp_path / "sil-adcs")
    subprocess.run([os.path.join(BIN, "adcs-sil"), SCN, "--law", "adcs", "--seed", "1",
                    "--duration-s", "40", "--out", out, "--quiet"], check=True, capture_output=True)
    assert open(os.path.join(a, "bus.log")).read() == open(os.path.join(out, "bus.log")).read()
    assert plant_truth(os.path.join(a, "plant.csv")) == plant_truth(os.path.join(out, "plant.csv"))
    assert fa["law"] == "adcs-fixed" and fa["mode"] == 1 and fa["transitions"] == 1
    modes = [decode(f, d)["OBC_TLM_MODE"] for t, f, d in read_log(os.path.join(a, "bus.log"))
             if f == 0x181]
    assert modes[0] == 0 and set(modes[25:]) == {1}


# ---- the ARM Linux fixed-point flight node under qemu-arm ----

def test_qemu_arm_flight_node_gives_the_host_bus_log(tmp_path):
    r = subprocess.run(["make", "-s", "hil-arm"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    h, _, _, fh = session(tmp_path, "host", 20.0)
    q, _, _, fq = session(tmp_path, "qemu", 20.0, flight_node="qemu-arm")
    assert fh["law"] == fq["law"] == "bdot-fixed"
    assert open(os.path.join(h, "bus.log")).read() == open(os.path.join(q, "bus.log")).read()
    # and with the ADCS application
    h, _, _, fh = session(tmp_path, "host-adcs", 10.0, law="adcs")
    q, _, _, fq = session(tmp_path, "qemu-adcs", 10.0, law="adcs", flight_node="qemu-arm")
    assert fh["law"] == fq["law"] == "adcs-fixed"
    assert open(os.path.join(h, "bus.log")).read() == open(os.path.join(q, "bus.log")).read()


# ---- fault injection: documented end states, every bad frame counted ----

T0 = 5.0  # faults start here [s simulated]
FAULTS = {
    # spec: (duration_s, check(plant_stats, fsw_stats, log))
    "corrupt:0x182@5-8": "every short MAG_MEAS rejected for its DLC; the window closes at the "
                         "deadline (coils off), no lock-step miss",
    "dup:0x182@5-8": "every duplicate MAG_MEAS rejected (repeated counter / stale)",
    "delay:0x182:30000@5-8": "every MAG_MEAS late beyond the 20 ms deadline rejected as stale",
    "drop:0x184@5-8": "every dropped gyro frame counted missed; the command still goes out",
    "mag-silent@5-": "no measurement: coils off at each deadline, MAG_OK 0, mode stays DETUMBLE",
    "mag-stuck@5-": "the law takes the magnetometer as stuck after 10 equal samples: coils off",
    "coil-dead:0@5-": "the x coil carries no current although commanded",
    "time-drop@5-5.25": "each missing time frame is a cycle without SYNC and command (a counted "
                        "miss); the flight cycles resume at the next time frame",
    "babble:0x001:500@5-7": "the babbling ID is rejected by the flight node, frame for frame; no "
                            "cycle is lost",
    "busoff:mtq@5-": "the torquer is silent: its telemetry counted missed, MTQ_OK 0 after 3 s",
}


@pytest.mark.parametrize("spec", list(FAULTS))
def test_fault(tmp_path, spec):
    dur = 12.0
    out, s, ps, fs = session(tmp_path, "f", dur, faults=[spec], ack_timeout_ms=1000)
    n = ps["fault_0_frames"]
    assert n > 0, spec
    assert ps["ack_timeouts"] == 0
    log = read_log(os.path.join(out, "bus.log"))
    tlm = [decode(f, d) for _, f, d in log if f == 0x181]
    cmds = [(t, decode(f, d)) for t, f, d in log if f == 0x203]
    kind = spec.split("@")[0].split(":")[0]
    if kind == "corrupt":
        # missed: the 30 cycles without a measurement, and the gap they leave in the board's
        # 4-bit rolling counter when the next one is accepted (30 mod 16)
        assert n == 30 and fs["rejected_mag_dlc"] == n and fs["missed_mag"] == n + n % 16
        assert ps["lockstep_misses"] == 0 and fs["fsw_rejected"] == n
    elif kind == "dup":
        assert n == 30 and fs["rejected_mag_counter"] + fs["rejected_mag_stale"] == n
        assert fs["fsw_rejected"] == n and fs["missed_mag"] == 0
    elif kind == "delay":
        assert n == 30 and fs["rejected_mag_stale"] == n and fs["missed_mag"] >= n
        assert ps["lockstep_misses"] == 0
    elif kind == "drop":
        assert n == 30 and fs["missed_asb"] == n + n % 16 and fs["fsw_rejected"] == 0
        assert ps["lockstep_misses"] == 0 and len(cmds) == int(dur * 10)
    elif kind == "mag-silent":
        silent_cycles = int((dur - T0) * 10)
        assert fs["missed_mag"] == silent_cycles and ps["lockstep_misses"] == 0
        assert all(c["MTQ_CMD_ENABLE"] == 0 for t, c in cmds if t > T0 + 0.05)
        assert tlm[-1]["OBC_TLM_MAG_OK"] == 0 and tlm[-1]["OBC_TLM_MODE"] == 1
    elif kind == "mag-stuck":
        assert fs["law_stuck"] >= int((dur - T0) * 10) - 11
        assert all(c["MTQ_CMD_ENABLE"] == 0 for t, c in cmds if t > T0 + 1.2)
    elif kind == "coil-dead":
        mtq = [decode(f, d) for t, f, d in log if f == 0x183 and t > T0 + 0.2]
        assert all(m["MTQ_TLM_I_X"] == 0 for m in mtq)
        assert any(m["MTQ_TLM_I_Y"] != 0 for m in mtq)
    elif kind == "time-drop":
        assert n == 3 and ps["lockstep_misses"] == 3 and fs["cycles"] == int(dur * 10) - 3
        assert len([1 for _, f, _ in log if f == 0x080]) == int(dur * 10) - 3
    elif kind == "babble":
        assert n == 4000 and fs["rejected_other_id"] == n and fs["fsw_rejected"] == n
        assert ps["lockstep_misses"] == 0
    elif kind == "busoff":
        assert fs["missed_mtq"] >= int((dur - T0) * 10) - 1
        assert tlm[-1]["OBC_TLM_MTQ_OK"] == 0 and tlm[-1]["OBC_TLM_MAG_OK"] == 1
        assert not any(f == 0x183 for t, f, _ in log if t > T0 + 0.05)


# ---- real time ----

def test_real_time_short_session_reports_jitter(tmp_path):
    out, s, ps, fs = session(tmp_path, "rt", 15.0, real_time=True)
    assert ps["mode"] == "real-time" and ps["cycles"] == 150
    for k in ("cycle_late_p50_us", "cycle_late_p99_us", "cycle_late_max_us",
              "sync_period_dev_p50_us", "sync_period_dev_p99_us", "sync_period_dev_max_us"):
        assert k in ps, k
    assert fs["sync_late_n"] >= 140
    # on a shared 2-core machine inside UML: the median start within 2 ms, few misses
    assert ps["cycle_late_p50_us"] < 2000 and ps["late_cycles"] <= 3
    assert ps["lockstep_misses"] <= 8, ps
    print(f"\nreal time 15 s: cycle start late p50/p99/max {ps['cycle_late_p50_us']}/"
          f"{ps['cycle_late_p99_us']}/{ps['cycle_late_max_us']} us, SYNC period dev p50/p99/max "
          f"{ps['sync_period_dev_p50_us']}/{ps['sync_period_dev_p99_us']}/"
          f"{ps['sync_period_dev_max_us']} us, cycles without command {ps['lockstep_misses']}")


# ---- Ctrl-C ----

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


def test_ctrl_c_stops_everything_and_leaves_no_partial_file(tmp_path):
    import signal
    import time
    out = str(tmp_path / "int")
    p = subprocess.Popen([os.path.join(ROOT, "hil", "session"), SCN, "--duration-s", "3000",
                          "--progress-s", "5", "--no-report", "--out", out], cwd=ROOT,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    seen = ""
    for line in p.stderr:
        seen += line
        if "simulated" in line:  # the progress line: the session is running
            break
    p.send_signal(signal.SIGINT)
    _, rest = p.communicate(timeout=60)
    seen += rest or ""
    assert p.returncode == 130, seen
    time.sleep(0.5)
    assert _procs_mentioning(out) == []
    assert not [n for n in os.listdir(out) if n.endswith(".part")]
    s = json.load(open(os.path.join(out, "session.json")))
    assert s["interrupted"] and not s["ok"]
