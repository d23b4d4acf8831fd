"""Attitude estimation in the flight application, in the loop (adcs-sil: plant, emulated boards,
bus model, the flight node): the MEKF of the magnetometer, the sun sensor board and the gyro
as the knowledge source, the residual dipole estimated and subtracted, the estimator telemetry
OBC_EST on the bus. The truth is the plant's (plant.csv), the flight side is read from the bus
only (OBC_ATT, OBC_EST): nothing here looks into the flight node.

Seconds each: one orbit of the 3U preset, and runs of 1500-4500 s of the disturbance-free 3U.
"""

import csv
import math
import os
import subprocess
import sys

import pytest

import figs

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
sys.path.insert(0, os.path.join(ROOT, "tools", "mission"))
import estimation  # noqa: E402
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
REPLAY = os.path.join(ROOT, "build", "host", "bin", "adcs-est-replay")
SCN = os.path.join(ROOT, "sim", "scenarios")
DB = icd.db()
EST = DB.get_message_by_name("OBC_EST")
ORBIT_S = 5677.0
# the torquer board's remanence (sim/boards/mtq_board.c), the only residual dipole of
# mission-point-3u-ideal.scn (torque_residual off)
BOARD_RESIDUAL = (0.001, -0.0005, 0.0008)


def sil(out, scn, *args):
    r = subprocess.run([SIL, os.path.join(SCN, scn), "--quiet", "--out", str(out)] + [str(a) for a in args],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    summary = {}
    for line in r.stdout.splitlines():
        k, _, v = line.partition(" ")
        summary.setdefault(k, v)  # the harness's figures come first
    rows = list(csv.DictReader(open(os.path.join(out, "plant.csv"))))
    return summary, rows


def est_frames(out):
    """OBC_EST of the bus log: {t_us of its cycle's SYNC: decoded}."""
    frames = {}
    with open(os.path.join(out, "bus.log")) as f:
        for line in f:
            t, _, frame = line.split()
            fid, data = frame.split("#")
            if int(fid, 16) == EST.frame_id:
                t_us = round(float(t[1:-1]) * 1e6)
                frames[t_us - t_us % 100000] = EST.decode(bytes.fromhex(data), decode_choices=False)
    return frames


@pytest.fixture(scope="module")
def mekf_orbit(tmp_path_factory):
    out = tmp_path_factory.mktemp("mekf")
    s, rows = sil(out, "cubesat-3u.scn", "--orbits", 1, "--knowledge", "mekf")
    return out, s, rows


def test_mekf_starts_converges_and_knows_the_attitude(mekf_orbit):
    out, s, rows = mekf_orbit
    # the run starts in eclipse: no sun vector, no TRIAD; the first one in sunlight
    assert int(s["est_triad"]) == 1 and int(s["est_dropped"]) == 0
    first_lit = next(float(r["t_s"]) for r in rows if float(r["sun_frac"]) >= 1.0)
    conv = [float(r["t_s"]) for r in rows if r["est_filter"] == "2"]
    # measured: CONVERGED 10 s after the first sunlit sample (held below 1.5x)
    assert conv and first_lit <= conv[0] <= first_lit + 14.0, (first_lit, conv[:1])
    assert rows[-1]["est_filter"] == "2" and s["obc_est_filter_end"] == "2"
    # the true knowledge error (OBC_ATT against the plant) once converged, held below 1.5x of
    # this run's 0.433 deg sunlit, 0.358 deg in eclipse, 0.853 deg at worst (a seeded run: a
    # change of the flight code that makes it 1.5x worse fails here; the goals were 2 and 5)
    lit = [float(r["know_err_deg"]) for r in rows if r["est_filter"] == "2" and float(r["sun_frac"]) >= 1.0]
    ecl = [float(r["know_err_deg"]) for r in rows if r["est_filter"] == "2" and float(r["sun_frac"]) <= 0.0]
    assert len(lit) > 250 and len(ecl) > 50
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))  # noqa: E731
    assert rms(lit) <= 0.64 and rms(ecl) <= 0.53, (rms(lit), rms(ecl))
    assert max(lit + ecl) <= 1.27, max(lit + ecl)
    # both vectors were used, none refused for bad input
    assert int(s["est_mag_updates"]) > 20000 and int(s["est_sun_updates"]) > 5000
    assert int(s["est_update_errors"]) == 0 and int(s["est_ref_errors"]) == 0
    assert int(s["est_sun_errors"]) == 0 and int(s["missed_css"]) == 0


def test_obc_est_every_cycle_and_its_shadow_bit_is_the_plant_s(mekf_orbit):
    out, s, rows = mekf_orbit
    frames = est_frames(out)
    assert len(frames) == int(s["cycles"]) == int(s["est_frames"])
    assert all(f["OBC_EST_SRC"] == 1 for f in frames.values())
    counters = [f["OBC_EST_COUNTER"] for _, f in sorted(frames.items())]
    assert all((b - a) % 16 == 1 for a, b in zip(counters, counters[1:]))
    # the onboard Sun model and shadow test (from the onboard orbit, once a second) against the
    # plant's conical shadow: they agree but near an umbra/penumbra contact (the rows are 10 s
    # apart, the onboard test runs once a second)
    contacts = [float(r["t_s"]) for a, r in zip(rows, rows[1:]) if (float(a["sun_frac"]) >= 0.5) != (float(r["sun_frac"]) >= 0.5)]
    n = bad = 0
    for r in rows:
        t = float(r["t_s"])
        f = frames.get(round(t * 1e6))
        if f is None or any(abs(t - c) <= 12.0 for c in contacts):
            continue
        n += 1
        bad += f["OBC_EST_LIT"] != (1 if float(r["sun_frac"]) >= 0.99 else 0)
    assert n > 500 and bad == 0, (n, bad)
    # the filter state of the frame is what plant.csv shows
    assert all(int(r["est_filter"]) == frames[round(float(r["t_s"]) * 1e6)]["OBC_EST_FILTER"]
               for r in rows[1:])


def replay(out, num):
    r = subprocess.run([REPLAY, os.path.join(out, "bus.log"), num], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return dict(line.split() for line in r.stdout.splitlines())


def test_float_and_fixed_agree_on_the_same_data(mekf_orbit):
    """The fixed run's bus log fed to a flight node of each number system (tools/est/replay):
    the fixed one reproduces the recorded telemetry exactly (the replay is faithful), the float
    one within 1.5x of this run's 0.00737 deg (the goal was 0.1) on every cycle both call
    valid, in the same filter state on every cycle."""
    out, s, _ = mekf_orbit
    same = replay(out, "fixed")
    assert int(same["cycles_replayed"]) == int(same["cycles_recorded"]) == int(s["cycles"])
    assert float(same["angle_max_deg"]) == 0.0 and int(same["filter_state_differs"]) == 0
    other = replay(out, "float")
    assert int(other["both_valid"]) > 40000
    assert 0.0 < float(other["angle_max_deg"]) <= 0.011, other
    assert int(other["filter_state_differs"]) == 0, other


def test_an_unconverged_filter_is_a_silent_attitude_board(tmp_path):
    """The mode manager sees knowledge only while the filter is CONVERGED with a fresh gyro."""
    # the 3U without disturbances and rates of 0.001 rad/s: with the star tracker it points
    # from 62 s; with the MEKF only once the filter has converged after the eclipse
    s, rows = sil(tmp_path / "a", "mission-point-3u-ideal.scn", "--duration-s", 1500, "--knowledge", "mekf")
    conv = next(float(r["t_s"]) for r in rows if r["est_filter"] == "2")
    assert conv <= float(s["t_first_pointing_s"]) <= conv + 120.0, (conv, s["t_first_pointing_s"])
    # no sun sensor board: no TRIAD, no knowledge, never POINTING
    s, rows = sil(tmp_path / "b", "mission-point-3u-ideal.scn", "--duration-s", 1500, "--knowledge", "mekf",
                  "--fault", "css-silent")
    assert int(s["est_triad"]) == 0 and s["t_first_pointing_s"] == "-1.0"
    assert s["mode_end"] == "detumble" and int(s["app_att_used"]) == 0
    assert all(r["est_filter"] == "0" for r in rows)
    # the gyro lost while pointing: the filter is dropped, DETUMBLE after exactly 100 cycles
    # (att_loss), a new TRIAD when the gyro is back (in sunlight), POINTING again
    s, rows = sil(tmp_path / "c", "mission-point-3u-ideal.scn", "--duration-s", 2000, "--knowledge", "mekf",
                  "--fault", "asb-silent", "--fault-at", 1300, "--fault-end", 1400)
    assert int(s["est_dropped"]) == 1 and int(s["est_triad"]) == 2
    assert int(s["transitions_pointing_detumble"]) == 1 and int(s["transitions_detumble_pointing"]) == 2
    back = [float(r["t_s"]) for r in rows if float(r["t_s"]) > 1300 and r["mode"] == "1"]
    assert back and 1310.0 <= back[0] <= 1320.0, back[:1]
    assert rows[-1]["mode"] == "2" and rows[-1]["est_filter"] == "2"


@pytest.mark.parametrize("law", ["adcs", "adcs-float"])
def test_residual_dipole_estimated_and_subtracted(tmp_path, law):
    """The disturbance-free 3U whose only residual is the torquer board's: the estimate comes
    within 15 % per axis and, subtracted, cancels that torque."""
    runs = {}
    for on in (0, 1):
        runs[on] = sil(tmp_path / f"r{on}", "mission-point-3u-ideal.scn", "--law", law, "--duration-s", 4500,
                       "--set", f"est.rdip_on={on}")
    for on, (s, rows) in runs.items():
        assert s["obc_est_rdip_end"] == ("3" if on else "2"), s["obc_est_rdip_end"]
        for ax, truth in zip("xyz", BOARD_RESIDUAL):
            est = float(s[f"m_res_est_{ax}_Am2"])
            assert abs(est - truth) <= 0.15 * abs(truth), (on, ax, est, truth)
            assert float(s[f"m_res_true_{ax}_Am2"]) == pytest.approx(truth)
        assert int(s["est_rdip_solves"]) > 300
    assert int(runs[0][0]["est_rdip_subtracted"]) == 0 and int(runs[1][0]["est_rdip_subtracted"]) > 1000
    # the torquer's mean torque (command and remanence, the plant's) over the last 300 s: the
    # subtraction takes the remanence's torque away
    def mean_coil_torque(rows):
        last = [r for r in rows if float(r["t_s"]) >= 4200.0]
        m = [sum(float(r[f"n_coil_p_{a}_Nm"]) for r in last) / len(last) for a in "xyz"]
        return math.sqrt(sum(x * x for x in m))
    assert mean_coil_torque(runs[1][1]) < 0.5 * mean_coil_torque(runs[0][1])


# the first seed's figures of tools/mission/estimation.py accuracy (fig:est-loop), each a
# deterministic figure of a seeded SIL run: (key, what it is, at most the README's worst)
EST_LOOP = [("start", "TRIAD [s]", None), ("conv", "CONVERGED [s]", "conv_max_s"),
            ("good", "error below 2 deg from [s]", None),
            ("lit", "second-orbit sunlit RMS [deg]", "lit_worst_deg"),
            ("ecl", "second-orbit eclipse RMS [deg]", "ecl_worst_deg"),
            ("max2", "second-orbit max [deg]", None),
            ("ff", "float vs fixed on the same data, max [deg]", "ff_worst_deg")]


def est_loop_problems(k, committed):
    """What differs between one run's figures and the README's (fig:est-loop)."""
    bad = []
    for key, what, worst in EST_LOOP:
        rec = committed[f"s1_{key}"]
        if k[key] != pytest.approx(rec, rel=1e-6, abs=1e-9):
            bad.append(f"{what}: {k[key]!r}, recorded {rec!r}")
        if worst is not None and k[key] > committed[worst]:
            bad.append(f"{what}: {k[key]!r} above the README's worst {committed[worst]!r}")
    return bad


def test_in_loop_estimation_figures_at_their_value():
    """The README's in-loop estimation figures (fig:est-loop: tools/mission/estimation.py
    accuracy, {seeds} seeds of two orbits of the 3U from a random attitude and a tumble up to
    10 deg/s, full environment, the fixed flight build, its bus log replayed by a float flight
    node) at a reduced size: the first seed alone. The run is seeded and deterministic, so each
    of its figures is held at its recorded value, and below the README's worst over the seeds.
    Negative control: the same figures 1.5 times worse are caught, each named."""
    res = estimation.run(*estimation.accuracy_call(1, estimation.VARIANTS[0][1]))  # no albedo
    k = estimation.accuracy_figures(res)
    print("first seed:", {key: k[key] for key, _, _ in EST_LOOP})
    assert k["rc"] == 0
    committed = figs.figures.load()["figures"]["est-loop"]["values"]
    assert est_loop_problems(k, committed) == []
    worse = dict(k, lit=1.5 * k["lit"], ecl=1.5 * k["ecl"], ff=1.5 * k["ff"],
                 conv=k["conv"] + 0.5 * (k["conv"] - k["start"] + 10.0))
    bad = est_loop_problems(worse, committed)
    for what in ("sunlit RMS", "eclipse RMS", "float vs fixed", "CONVERGED"):
        assert any(what in b for b in bad), (what, bad)
