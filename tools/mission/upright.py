"""Upright or inverted: the signed tilt of the minimum axis z_p from the LVLH z axis (nadir).

adcs-sil's tilt_deg folds the sign away (the energy law's four equilibria z_p = +-k_o all have
H = 0, adcs/pointing.h); this module keeps it, independently of the simulator's own LVLH code:
the LVLH z axis -r_hat comes from the scenario's circular two-body elements in closed form, the
body z axis in ECI from plant.csv's truth q_bi (third row of A(q_bi), Wisniewski eq. 3.32, body =
principal frame: q_bp = 1). Only for scenarios with orbit = kepler, e = 0, J2 and drag off.

    signed_tilt_deg(scenario_path, plant_csv_path) -> [(t_s, signed, folded_csv)]
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "hil", "py"))
import scenario_file  # noqa: E402  (the one reader of scenario files)

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from adcs_consts import MU_EARTH_M3_S2 as MU  # noqa: E402  (the plant's two-body orbit's)


def _scenario(path):
    kv = scenario_file.read(path)
    if kv.get("orbit") != "kepler" or float(kv.get("orbit_e", "0")) != 0.0 or \
            kv.get("orbit_j2", "off") != "off" or kv.get("orbit_drag", "off") != "off":
        raise ValueError(f"{path}: not a circular two-body orbit")
    if kv.get("q_bp", "1 0 0 0").split() != ["1", "0", "0", "0"]:
        raise ValueError(f"{path}: body frame is not the principal frame")
    return (float(kv["orbit_a_m"]), math.radians(float(kv["orbit_i_deg"])),
            math.radians(float(kv["orbit_raan_deg"])),
            math.radians(float(kv["orbit_argp_deg"]) + float(kv["orbit_nu_deg"])))


def _zb_eci(q0, q1, q2, q3):
    """Third row of A(q_bi) of eq. (3.32): the body z axis resolved in ECI."""
    return (2 * (q3 * q1 + q0 * q2), 2 * (q3 * q2 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3)


def signed_tilt_deg(scenario_path, plant_csv_path):
    a, inc, raan, u0 = _scenario(scenario_path)
    n = math.sqrt(MU / a ** 3)
    out = []
    for r in csv.DictReader(open(plant_csv_path)):
        t = float(r["t_s"])
        u = u0 + n * t
        r_hat = (math.cos(raan) * math.cos(u) - math.sin(raan) * math.sin(u) * math.cos(inc),
                 math.sin(raan) * math.cos(u) + math.cos(raan) * math.sin(u) * math.cos(inc),
                 math.sin(u) * math.sin(inc))
        zb = _zb_eci(*(float(r[f"q_bi_{i}"]) for i in range(4)))
        c = -sum(x * y for x, y in zip(zb, r_hat))
        out.append((t, math.degrees(math.acos(max(-1.0, min(1.0, c)))), float(r["tilt_deg"])))
    return out
