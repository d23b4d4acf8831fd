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
About 10 s.
"""
import math
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
ORBIT_S = 2.0 * math.pi * math.sqrt(6878137.0 ** 3 / 3.986004418e14)


def run(tmp_path, scn, *args):
    out = tmp_path / ("run" + "_".join(str(a) for a in args).replace("-", "").replace(".", ""))
    r = subprocess.run([SIL, os.path.join(ROOT, "sim", "scenarios", scn), "--quiet", "--out", str(out)]
                       + [str(a) for a in args], check=False, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return dict(line.split(" ", 1) for line in r.stdout.strip().splitlines())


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
        assert float(s["know_err_max_deg"]) < 0.3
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
