"""The ICD (fsw/icd/adcs.dbc) against its C code and the software-in-the-loop bus log.

- the checked-in generated C is what tools/gen-icd.py produces from the DBC today, and the
  scale header (adcs/adcs_icd_scale.h) gives every signal the DBC's factor and offset (a
  changed factor in its text is caught);
- the C pack/unpack of every message agrees with cantools on every signal, for random raw
  values across each signal's range (the C code is loaded with ctypes);
- the drivers' scale constants are the DBC's factors;
- a 3-orbit adcs-sil run: every logged frame decodes with the DBC (`cantools decode`), the
  frame counts match the DBC cycle times, the measured field matches the plant truth within the
  magnetometer's error model, and the run is deterministic in its seed.
"""
import collections
import ctypes
import filecmp
import math
import os
import random
import re
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
DBC = icd.DBC
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
SCN = os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")


@pytest.fixture(scope="module")
def db():
    return icd.db()


def test_generated_code_is_reproducible(tmp_path):
    subprocess.run([sys.executable, os.path.join(ROOT, "tools", "gen-icd.py"), str(tmp_path)],
                   check=True)
    assert filecmp.cmp(tmp_path / "adcs_icd.c", os.path.join(ROOT, "fsw", "icd", "adcs_icd.c"),
                       shallow=False)
    assert filecmp.cmp(tmp_path / "adcs_icd.h",
                       os.path.join(ROOT, "fsw", "include", "adcs", "adcs_icd.h"), shallow=False)
    assert filecmp.cmp(tmp_path / "adcs_icd_scale.h",
                       os.path.join(ROOT, "fsw", "include", "adcs", "adcs_icd_scale.h"), shallow=False)


def _scale_mismatches(db, text):
    """Signals whose _SCALE or _OFFSET in the scale header text is not the DBC's."""
    got = {m.group(1): float(m.group(2))
           for m in re.finditer(r"#define (ADCS_ICD_\w+_(?:SCALE|OFFSET)) \(([^)]+)\)", text)}
    bad = []
    for msg in db.messages:
        for sig in msg.signals:
            name = f"ADCS_ICD_{msg.name}_{sig.name}".upper()
            if got.get(name + "_SCALE") != float(sig.scale) or got.get(name + "_OFFSET") != float(sig.offset):
                bad.append(name)
    return bad


def test_scale_header_is_the_dbc(db):
    with open(os.path.join(ROOT, "fsw", "include", "adcs", "adcs_icd_scale.h")) as f:
        text = f.read()
    assert _scale_mismatches(db, text) == []
    changed = text.replace("MTQ_TLM_I_X_SCALE (0.05)", "MTQ_TLM_I_X_SCALE (0.5)")
    assert changed != text and _scale_mismatches(db, changed) == ["ADCS_ICD_MTQ_TLM_MTQ_TLM_I_X"]


def _ctype(sig):
    # cantools' C generator: the smallest of 8/16/32/64 bits that holds the signal.
    for bits, (s, u) in ((8, (ctypes.c_int8, ctypes.c_uint8)), (16, (ctypes.c_int16, ctypes.c_uint16)),
                         (32, (ctypes.c_int32, ctypes.c_uint32)), (64, (ctypes.c_int64, ctypes.c_uint64))):
        if sig.length <= bits:
            return s if sig.is_signed else u
    raise AssertionError(sig.name)


def _snake(name):
    return name.lower()


def _raw_range(sig):
    lo = -(1 << (sig.length - 1)) if sig.is_signed else 0
    hi = (1 << (sig.length - 1)) - 1 if sig.is_signed else (1 << sig.length) - 1
    if sig.minimum is not None:
        lo = max(lo, math.ceil(round((sig.minimum - sig.offset) / sig.scale, 9)))
    if sig.maximum is not None:
        hi = min(hi, math.floor(round((sig.maximum - sig.offset) / sig.scale, 9)))
    return lo, hi


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    so = tmp_path_factory.mktemp("icd") / "libicd.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-I", os.path.join(ROOT, "fsw", "include"),
                    os.path.join(ROOT, "fsw", "icd", "adcs_icd.c"), "-o", str(so)], check=True)
    return ctypes.CDLL(str(so))


def test_c_and_dbc_agree_on_every_signal(db, lib):
    rnd = random.Random(5)
    checked = 0
    for msg in db.messages:
        fields = [(_snake(s.name), _ctype(s)) for s in msg.signals]
        Struct = type(msg.name, (ctypes.Structure,), {"_fields_": fields})
        base = "adcs_icd_" + _snake(msg.name)
        pack = getattr(lib, base + "_pack")
        unpack = getattr(lib, base + "_unpack")
        for trial in range(100):
            raw = {}
            for s in msg.signals:
                lo, hi = _raw_range(s)
                raw[s.name] = lo if trial == 0 else hi if trial == 1 else rnd.randint(lo, hi)
            st = Struct(**{_snake(k): v for k, v in raw.items()})
            buf = (ctypes.c_uint8 * 8)()
            n = pack(buf, ctypes.byref(st), ctypes.c_size_t(8))
            assert n == msg.length, msg.name
            ref = msg.encode(raw, scaling=False, strict=True)
            assert bytes(buf)[:msg.length] == ref, (msg.name, raw)
            back = Struct()
            assert unpack(ctypes.byref(back), bytes(ref), ctypes.c_size_t(msg.length)) == 0
            dec = msg.decode(ref, decode_choices=False, scaling=False)
            for s in msg.signals:
                assert getattr(back, _snake(s.name)) == dec[s.name] == raw[s.name], (msg.name, s.name)
                # the generated range check is the DBC's [min|max]
                rng = getattr(lib, base + "_" + _snake(s.name) + "_is_in_range")
                rng.argtypes = [_ctype(s)]
                rng.restype = ctypes.c_bool
                assert rng(raw[s.name]), (msg.name, s.name, raw[s.name])
            checked += len(msg.signals)
    assert checked > 100 * 100


def test_out_of_range_raw_values_are_refused_by_the_c_range_checks(db, lib):
    n = 0
    for msg in db.messages:
        for s in msg.signals:
            lo, hi = _raw_range(s)
            full_lo = -(1 << (s.length - 1)) if s.is_signed else 0
            full_hi = (1 << (s.length - 1)) - 1 if s.is_signed else (1 << s.length) - 1
            rng = getattr(lib, "adcs_icd_" + _snake(msg.name) + "_" + _snake(s.name) + "_is_in_range")
            rng.argtypes = [_ctype(s)]
            rng.restype = ctypes.c_bool
            for v in (lo - 1, hi + 1):
                if full_lo <= v <= full_hi:
                    assert not rng(v), (msg.name, s.name, v)
                    n += 1
    assert n >= 20


def test_driver_constants_are_the_dbc_factors(db):
    text = open(os.path.join(ROOT, "fsw", "include", "adcs", "drv.h")).read()
    const = {m.group(1): int(m.group(2)) for m in re.finditer(r"#define (DRV_\w+) (-?\d+)", text)}
    sig = {s.name: s for m in db.messages for s in m.signals}
    assert sig["MAG_MEAS_X"].scale == const["DRV_MAG_NT_PER_LSB"]                 # nT
    assert sig["MTQ_CMD_X"].scale * 1000 == const["DRV_MTQ_UAM2_PER_LSB"]          # mA m2 -> uA m2
    assert sig["MTQ_CMD_X"].maximum / sig["MTQ_CMD_X"].scale == const["DRV_MTQ_CMD_RAW_MAX"]
    assert sig["MTQ_CMD_DURATION"].maximum == const["DRV_MTQ_DURATION_MAX_MS"]
    assert sig["MTQ_TLM_I_X"].scale * 1000 == pytest.approx(const["DRV_MTQ_UA_PER_LSB"])  # mA -> uA
    assert sig["ASB_GYRO_X"].scale * 1e6 == pytest.approx(const["DRV_GYRO_URAD_S_PER_LSB"])
    assert sig["ASB_QUAT_Q1"].scale == 2.0 ** -const["DRV_QUAT_LSB_SHIFT"]
    assert sig["SYNC_COUNTER"].maximum == const["DRV_SYNC_COUNTER_MAX"]
    css = open(os.path.join(ROOT, "fsw", "include", "adcs", "drv_css.h")).read()
    cconst = {m.group(1): int(m.group(2)) for m in re.finditer(r"#define (DRV_CSS_\w+) (-?\d+)", css)}
    assert sig["CSS_MEAS_C0"].scale == cconst["DRV_CSS_UA_PER_LSB"]                 # uA
    assert sig["CSS_MEAS_C0"].maximum / sig["CSS_MEAS_C0"].scale == cconst["DRV_CSS_RAW_FULL"]
    assert db.get_message_by_name("HARNESS_TIME").dbc.attributes["AdcsFlight"].value == 0


# ---- the software-in-the-loop run ----

# The manual dipole law (the ground's torquer check-out, 0.1 A m^2 on each axis): the plant's
# truth does not depend on the sensors, so another seed changes the noise and nothing else.
MANUAL = ["--law", "manual", "--set", "manual.m_x_Am2=0.1", "--set", "manual.m_y_Am2=-0.1",
          "--set", "manual.m_z_Am2=0.1"]


def _run(out, seed, orbits="3"):
    r = subprocess.run([SIL, SCN, "--seed", str(seed), "--orbits", orbits, "--out", str(out),
                        "--quiet"] + MANUAL, capture_output=True, text=True, check=True)
    return dict(line.split() for line in r.stdout.splitlines())


@pytest.fixture(scope="module")
def sil(tmp_path_factory):
    base = tmp_path_factory.mktemp("sil")
    a = _run(base / "a", 1)
    return base, a


def _log_lines(path):
    with open(path) as f:
        return f.read().splitlines()


def test_sil_log_decodes_entirely_with_cantools_decode(sil, db):
    base, summary = sil
    log = base / "a" / "bus.log"
    r = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", DBC],
                       stdin=open(log), capture_output=True, text=True, check=True)
    lines = r.stdout.splitlines()
    assert len(lines) == int(summary["frames"])
    undecoded = [l for l in lines if "::" not in l or "Unknown" in l or "rror" in l]
    assert not undecoded[:5]


def test_sil_log_every_signal_inside_its_dbc_range(sil, db):
    base, summary = sil
    ranges = {m.frame_id: (m, [(s.name, *_raw_range(s)) for s in m.signals]) for m in db.messages}
    n = 0
    for line in _log_lines(base / "a" / "bus.log"):
        fid, data = line.split()[2].split("#")
        msg, rs = ranges[int(fid, 16)]
        raw = msg.decode(bytes.fromhex(data), decode_choices=False, scaling=False)
        for name, lo, hi in rs:
            assert lo <= raw[name] <= hi, (line, name)
        n += 1
    assert n == int(summary["frames"])


def test_sil_frame_counts_match_the_cycle_times(sil, db):
    base, summary = sil
    counts = collections.Counter()
    t_first = t_last = None
    for line in _log_lines(base / "a" / "bus.log"):
        m = re.match(r"\((\d+)\.(\d{6})\) vcan0 ([0-9A-F]{3})#([0-9A-F]*)$", line)
        assert m, line
        counts[int(m.group(3), 16)] += 1
    cycles = int(summary["cycles"])
    duration_ms = cycles * 100
    assert int(summary["lockstep_misses"]) == 0
    # Every node on the bus sends every cyclic frame of the DBC at its cycle time: the onboard
    # computer and the four boards (the coarse sun sensor board, node 5, is on the bus in every
    # run), OBC_EST included (the manual law has no estimator: it carries zeros).
    nodes = {fid & 0x7F for fid in counts}
    assert {1, 2, 3, 4, 5} <= nodes
    for msg in db.messages:
        if msg.cycle_time and msg.frame_id > 0x7F and (msg.frame_id & 0x7F) not in nodes:
            continue
        if msg.cycle_time:
            expect = duration_ms / msg.cycle_time
            # the harness ticks the flight clock twice a cycle (the cycle's start and its
            # command phase), plus once at boot and once to start (hil/harness.h)
            if msg.name == "HARNESS_TIME":
                expect = 2 * cycles + 1
            # boot-up heartbeats are one extra frame per node
            extra = 1 if msg.name.endswith("_HEARTBEAT") else 0
            assert abs(counts[msg.frame_id] - expect - extra) <= 1, (msg.name, counts[msg.frame_id], expect)
    # the start-up: one SDO request and one reply per object written, NMT start once
    assert counts[icd.ID.OBC_SDO_RX] == counts[icd.ID.OBC_SDO_TX] == int(summary["sdo_writes"]) > 0
    assert counts[icd.ID.NMT] == 1
    # event frames: star-tracker outage emergencies only (start and end of each)
    assert set(k for k in counts if icd.ID.OBC_EMCY <= k <= icd.ID.CSS_EMCY) <= {icd.ID.ASB_EMCY}
    # each outage: one emergency at its start (counted by the board), one error reset at its end
    starts = int(summary["emergencies"])
    assert starts > 0 and starts <= counts[icd.ID.ASB_EMCY] <= 2 * starts
    assert int(summary["fsw_stale"]) == 0
    assert int(summary["board_rejected"]) == 0


def test_sil_measured_field_matches_truth_within_the_error_model(sil):
    base, _ = sil
    d = np.genfromtxt(base / "a" / "plant.csv", delimiter=",", names=True)
    d = d[d["k"] >= 1]  # from the first sample on
    true = np.stack([d["b_true_s_x_nT"], d["b_true_s_y_nT"], d["b_true_s_z_nT"]], axis=1)
    meas = np.stack([d["b_meas_x_nT"], d["b_meas_y_nT"], d["b_meas_z_nT"]], axis=1)
    assert len(d) > 1500
    assert np.abs(true).max() > 15000  # a real field, not zeros
    # board defaults (sim_mag_params_default): scale, bias, drift +-10 degC, GM 20 nT,
    # white 14.1 nT, 2 nT LSB
    scale = np.array([0.002, -0.001, 0.0015])
    bias = np.array([120.0, -80.0, 50.0])
    drift = np.array([0.5, 0.3, 0.2]) * 10.0
    err = meas - (1.0 + scale) * true - bias
    sigma = math.hypot(20.0, 14.1)
    assert np.all(np.abs(err) < drift + 6.0 * sigma + 1.0)
    assert np.all(np.abs(err.mean(axis=0)) < drift + 3.0 * 20.0)
    assert np.all(err.std(axis=0) < 1.5 * sigma) and np.all(err.std(axis=0) > 0.5 * 14.1)
    # the schedule keeps the coils off while sampling: no sample flagged
    assert int(sil[1]["mag_flagged"]) == 0


def test_sil_is_deterministic_in_its_seed(sil, tmp_path):
    base, a = sil
    b = _run(tmp_path / "b", 1)
    c = _run(tmp_path / "c", 2)
    assert filecmp.cmp(base / "a" / "bus.log", tmp_path / "b" / "bus.log", shallow=False)
    assert filecmp.cmp(base / "a" / "plant.csv", tmp_path / "b" / "plant.csv", shallow=False)
    # negative controls: the comparison sees the smallest differences a run could make (one
    # changed data byte, one dropped frame, one reordered pair of frames)
    lines = open(base / "a" / "bus.log").read().splitlines(keepends=True)
    k = len(lines) // 2
    changed = list(lines)
    head, _, data = changed[k].rstrip("\n").rpartition("#")
    assert data, changed[k]
    changed[k] = f"{head}#{'%02X' % (int(data[:2], 16) ^ 1)}{data[2:]}\n"
    dropped = lines[:k] + lines[k + 1:]
    swapped = lines[:k] + [lines[k + 1], lines[k]] + lines[k + 2:]
    assert lines[k] != lines[k + 1]
    for name, variant in (("changed", changed), ("dropped", dropped), ("swapped", swapped)):
        p = tmp_path / f"{name}.log"
        p.write_text("".join(variant))
        assert not filecmp.cmp(base / "a" / "bus.log", p, shallow=False), name
    la = _log_lines(base / "a" / "bus.log")
    lc = _log_lines(tmp_path / "c" / "bus.log")
    assert la != lc
    # another seed: the noise differs, nothing else. Star-tracker outages are random too, so
    # their emergencies (0x084) move; every other frame keeps its time and identifier, and
    # every frame that carries no measurement keeps its bytes.
    # (measurements, the sun sensors' included; the flight telemetry's attitude-valid flag and
    # the ASB status state follow the outages)
    noisy = {f"{icd.frame_id(n):03X}" for n in ("MAG_MEAS", "ASB_GYRO", "CSS_MEAS", "ASB_QUAT",
                                                 "OBC_TLM", "ASB_STATUS")}
    emcy = f" {icd.ID.ASB_EMCY:03X}#"
    fa = [l for l in la if emcy not in l]
    fc = [l for l in lc if emcy not in l]
    assert len(fa) == len(fc)
    for x, y in zip(fa, fc):
        tx, idx = x.split()[0], x.split()[2].split("#")[0]
        ty, idy = y.split()[0], y.split()[2].split("#")[0]
        assert (tx, idx) == (ty, idy)
        if idx not in noisy:
            assert x == y
    # the plant's truth is untouched (the manual dipole law does not read the sensors)
    ta = np.genfromtxt(base / "a" / "plant.csv", delimiter=",", names=True)
    tc = np.genfromtxt(tmp_path / "c" / "plant.csv", delimiter=",", names=True)
    for col in ("b_true_s_x_nT", "w_bi_b_x_rad_s", "q_bi_0", "m_mean_x_Am2"):
        assert np.array_equal(ta[col], tc[col])
    assert not np.array_equal(ta["b_meas_x_nT"], tc["b_meas_x_nT"])


@pytest.mark.parametrize("fault,counter", [("mag-silent", "missed_mag"),
                                           ("mag-invalid", "rejected_mag_flag"),
                                           ("asb-silent", "missed_asb")])
def test_sil_board_faults_are_counted_and_the_flight_cycle_goes_on(tmp_path, fault, counter):
    r = subprocess.run([SIL, SCN, "--duration-s", "30", "--out", str(tmp_path), "--quiet",
                        "--fault", fault] + MANUAL, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = dict(line.split() for line in r.stdout.splitlines())
    cycles = int(s["cycles"])
    # every cycle: the measurement is counted missing or rejected, and the command still goes
    # out at the deadline (no lock-step miss, no core error)
    assert int(s[counter]) == cycles
    assert int(s["lockstep_misses"]) == 0 and int(s["core_errors"]) == 0
    assert int(s["mtq_commands"]) == cycles


def test_sil_dead_coil_shows_in_the_torquer_telemetry(tmp_path, db):
    subprocess.run([SIL, SCN, "--duration-s", "30", "--out", str(tmp_path), "--quiet",
                    "--fault", "coil-dead-x"] + MANUAL, check=True, capture_output=True)
    msg = db.get_message_by_name("MTQ_TLM")
    i = []
    for line in _log_lines(tmp_path / "bus.log"):
        if " 183#" in line:
            d = msg.decode(bytes.fromhex(line.split("#")[1]))
            i.append((d["MTQ_TLM_I_X"], d["MTQ_TLM_I_Y"]))
    i = np.array(i[2:])
    assert np.all(i[:, 0] == 0.0) and np.all(np.abs(i[:, 1]) > 10.0)


def test_sil_log_reads_with_python_can(sil, db):
    import can
    base, _ = sil
    n = 0
    t_prev = -1.0
    for msg in can.LogReader(str(base / "a" / "bus.log")):
        assert not msg.is_extended_id and msg.dlc <= 8
        db.decode_message(msg.arbitration_id, msg.data)
        assert msg.timestamp >= t_prev     # simulated time never goes backwards
        t_prev = msg.timestamp
        n += 1
        if n == 20000:
            break
    assert n == 20000
