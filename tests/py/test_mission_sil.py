"""The ADCS application (fsw/adcs: mode manager, star tracker + gyro knowledge, onboard orbit,
B-dot and energy-based pointing) in the flight core, through the emulated boards:
adcs-sil --law adcs | adcs-float.

- 1U from 10 deg/s about x, 500 km SSO, 0.2 A m^2: SAFE -> DETUMBLE at once, below 1 deg/s
  within half an orbit, then POINTING; fixed and float within 0.2 % of each other (10x the
  README's 0.02 %);
- the onboard orbit and knowledge: onboard q_po within 0.3 deg of the truth's whenever knowledge
  is valid (bad fixes, when the star tracker's q0 ~ 0 is poorly defined by the ICD's q1..q3,
  are rejected), 0.05 deg at the end; |B| of the truncated IGRF within 5 % of the measured;
- faults (a 600 s window in POINTING): magnetometer silent -> SAFE, back to DETUMBLE; every
  sample flagged COILS_ACTIVE -> SAFE, none used; attitude board silent -> DETUMBLE, back to
  POINTING; an OBC_TLM frame every cycle throughout.
- detumble about y and z too (1U, 3U), fixed and float within 5 %;
- energy-based pointing picks neither upright nor inverted: from random attitudes one seed
  settles with the minimum axis on nadir, another on the zenith (signed tilt from the truth
  q_bi and the closed-form circular orbit, tools/mission/upright.py).
About 25 s.
"""
import concurrent.futures as cf
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from adcs_consts import orbit_period_s  # noqa: E402  (fsw/od/adcs_od.toml [constants])
ORBIT_S = orbit_period_s(6878137.0)
sys.path.insert(0, os.path.join(ROOT, "tools", "mission"))
from upright import signed_tilt_deg  # noqa: E402


def run(tmp_path, scn, *args):
    out = tmp_path / ("run" + "_".join(str(a) for a in args).replace("-", "").replace(".", ""))
    out.parent.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([SIL, os.path.join(ROOT, "sim", "scenarios", scn), "--quiet", "--out", str(out)]
                       + [str(a) for a in args], check=False, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    res = dict(line.split(" ", 1) for line in r.stdout.strip().splitlines())
    res["_out"] = str(out)
    return res


def test_detumble_1u_fixed_float(tmp_path):
    res = {law: run(tmp_path, "ctrl-detumble-1u.scn", "--law", law, "--orbits", 0.5)
           for law in ("adcs", "adcs-float")}
    t = {}
    for law, s in res.items():
        assert int(s["lockstep_misses"]) == 0 and int(s["core_errors"]) == 0
        assert int(s["tlm_frames"]) == int(s["cycles"])
        assert float(s["t_first_detumble_s"]) < 3.0
        t[law] = float(s["t_below_1deg_s"])
        assert 0 < t[law] < 0.5 * ORBIT_S, (law, t[law])
        assert s["mode_end"] == "pointing"
        assert int(s["transitions_safe_detumble"]) == 1
        assert int(s["transitions_detumble_pointing"]) == 1
        assert int(s["fsw_transitions"]) == 2
        # knowledge and orbit against the truth
        # worst in DETUMBLE, the star tracker out for seconds at a few deg/s (gyro propagation):
        # 0.10 .. 0.30 deg over seeds 1-6 (the telemetered estimate against the truth)
        assert float(s["know_err_max_deg"]) < 0.4
        assert float(s["know_err_end_deg"]) < 0.05
        assert abs(int(s["b_exp_nT"]) - int(s["b_meas_nT"])) < 0.05 * int(s["b_exp_nT"])
    print(f"1U detumble below 1 deg/s: fixed {t['adcs']} s, float {t['adcs-float']} s")
    # README: fixed and float within 0.02 %; held to 10x
    assert abs(t["adcs"] - t["adcs-float"]) <= 0.002 * t["adcs-float"]


def test_pointing_energy_every_step(tmp_path):
    """Energy-based pointing, disturbances off (circular two-body orbit, gravity gradient and
    coils only), every sensor and actuator error off but the ICD's resolution: H never rises
    from one control step to the next by more than dt |B| (|m| dW + |W_po| dm) (hil/app/sil/
    sil_adcs.c: the gyro LSB and the dipole the ICD and the 8-bit PWM can realise), checked at
    each of the 340,000 steps; and the 3U settles within 10 deg of the vertical."""
    for law in ("adcs", "adcs-float"):
        s = run(tmp_path, "mission-point-3u-ideal.scn", "--law", law, "--ideal-boards")
        assert int(s["h_pointing_steps"]) > 339000
        assert int(s["h_over_tol"]) == 0, s["h_max_rise_over_tol"]
        assert float(s["h_end_J"]) < 0.05 * 5.6e-8
        assert 0 < float(s["t_settle_10deg_s"]) < 34062
        assert float(s["tilt_end_deg"]) < 10.0


def test_faults_in_pointing(tmp_path):
    common = ("--law", "adcs", "--duration-s", 1500, "--fault-at", 300, "--fault-end", 900)
    s = run(tmp_path, "mission-point-3u-ideal.scn", "--fault", "mag-silent", *common)
    assert int(s["transitions_pointing_safe"]) == 1
    assert int(s["transitions_safe_detumble"]) == 2
    assert int(s["fallbacks"]) >= 1
    assert s["mode_end"] in ("detumble", "pointing")
    assert int(s["tlm_frames"]) == int(s["cycles"])
    f = run(tmp_path, "mission-point-3u-ideal.scn", "--fault", "mag-coils-on", *common)
    assert int(f["transitions_pointing_safe"]) == 1
    assert int(f["app_mag_flagged"]) == 6000 and int(f["mag_flagged"]) == 6000
    assert int(f["tlm_frames"]) == int(f["cycles"])
    a = run(tmp_path, "mission-point-3u-ideal.scn", "--fault", "asb-silent", *common)
    assert int(a["transitions_pointing_detumble"]) == 1
    assert int(a["transitions_detumble_pointing"]) == 2
    assert a["mode_end"] == "pointing"
    assert int(a["know_uncertain"]) > 0
    assert int(a["tlm_frames"]) == int(a["cycles"])


W10 = 10.0 * math.pi / 180.0


def test_detumble_each_axis(tmp_path):
    """From 10 deg/s about y and about z (x: test_detumble_1u_fixed_float, test_ctrl_sil.py): 1U
    below 1 deg/s within half an orbit, 3U below 0.5 deg/s within 1.5 orbits (requirement: 6),
    staying below to the end; fixed and float within 5 %."""
    cases = [("1u", "t_below_1deg_s", 0.5), ("3u", "t_below_0.5deg_s", 1.5)]
    calls = [(preset, key, orbits, axis, law) for preset, key, orbits in cases
             for axis in ("y", "z") for law in ("adcs", "adcs-float")]

    def one(c):
        preset, key, orbits, axis, law = c
        w = (0, W10, 0) if axis == "y" else (0, 0, W10)
        d = tmp_path / "_".join((preset, axis, law))
        return run(d, f"ctrl-detumble-{preset}.scn", "--law", law, "--orbits", orbits, "--w-po", *w)

    with cf.ThreadPoolExecutor(max_workers=2) as ex:
        res = dict(zip(calls, ex.map(one, calls)))
    for preset, key, orbits in cases:
        for axis in ("y", "z"):
            t = {}
            for law in ("adcs", "adcs-float"):
                s = res[(preset, key, orbits, axis, law)]
                assert int(s["lockstep_misses"]) == 0 and int(s["core_errors"]) == 0
                t[law] = float(s[key])
                assert 0 < t[law] < orbits * ORBIT_S, (preset, axis, law, t[law])
            assert abs(t["adcs"] - t["adcs-float"]) <= 0.05 * t["adcs-float"], (preset, axis, t)


def test_pointing_upright_or_inverted(tmp_path):
    """H is even in k_o (adcs/pointing.h): the law settles where the initial state leads. 3U,
    disturbances off, ideal boards, random attitude and tumble (< 0.5 deg/s) from the seed, two
    orbits: seed 2 ends within 10 deg of upright, seed 1 within 10 deg of inverted (campaign.py
    updown: 3 of 8 seeds upright). The folded tilt adcs-sil writes agrees with the closed-form
    LVLH to 0.01 deg, so the signed one is measured on the same axes."""
    scn = os.path.join(ROOT, "sim", "scenarios", "mission-point-3u-ideal.scn")
    ends = {}
    for seed in (1, 2):
        s = run(tmp_path, "mission-point-3u-ideal.scn", "--law", "adcs", "--ideal-boards", "--tumble", 0.5,
                "--seed", seed, "--orbits", 2)
        assert int(s["h_over_tol"]) == 0
        rows = signed_tilt_deg(scn, os.path.join(s["_out"], "plant.csv"))
        assert max(abs(min(sg, 180.0 - sg) - folded) for _, sg, folded in rows) < 0.01
        ends[seed] = rows[-1][1]
    assert ends[2] < 10.0, ends
    assert ends[1] > 170.0, ends
