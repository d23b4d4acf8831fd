#!/usr/bin/env python3
"""Gains of the tilt hold (adcs/pointing.h "tilt hold", fsw/ctrl/README.md "Tilt hold") for a
satellite and orbit, as dictionary values (0x2210: integers in 1e-12 SI units, k_d in 1e-9).

Usage: tools/ctrl/tilt_gains.py SCENARIO [--wc-orbit C] [--hold-deg D] [--format set|toml|json]

C = 6 by default: measured better than 3 on the nominal 3U (tilt median 1.1 against 2.8 deg),
at high solar activity (3.1 against 30.6) and on the boom satellite (1.7 against 2.8, and no
fallback to DETUMBLE), fsw/ctrl/README.md "Tilt hold".

Design: the tilt about each horizontal LVLH axis, linearised about the vertical, with the law's
torque N = k_p e - k_d W + k_i integral(e) of which the coils give, averaged over the orbit, the
share g_a = 1 - <b_a^2> (b = B / |B| in LVLH, a tilted-dipole field along the orbit of the
scenario's inclination):
    I s^3 + g k_d s^2 + (k_gg + g k_p) s + g k_i = 0,
with I and k_gg the axis's inertia and gravity-gradient stiffness (4 w_o^2 (I_y - I_z) about the
flight direction, 3 w_o^2 (I_x - I_z) about the orbit normal). Yaw is free, so the gains must not
depend on which body axis lies where in the horizontal plane: one set for both axes from the
larger horizontal inertia, the smaller share g and no gravity-gradient stiffness (it only adds),
placing a triple pole at s = -w_c, w_c = C w_o:
    k_d = 3 w_c I / g,   k_p = 3 w_c^2 I / g,   k_i = w_c^3 I / g.
The integral limit is what k_p would give at D deg of tilt (it holds a bias up to that size).
Yaw (the minimum axis z_p, on the vertical) is damped at the same rate per unit of inertia, not
3 w_c I_h / g on an axis of inertia I_z:
    k_dz = 3 w_c I_z / g   (= k_d I_z / I_h),
because the coils give the yaw damping -k_dz W_z z_p only with a horizontal torque
k_dz W_z b_z b_h beside it, nearly constant in LVLH over minutes: with k_dz = k_d it was the
tilt error of the runs the tilt hold lost (fsw/ctrl/README.md "Tilt hold").
Printed: the gains as adcs-sil --set options (default), a campaign's sets (toml) or JSON.
"""
import argparse
import json
import math
import os
import sys

MU = 3.986004418e14
R_E = 6378137.0


def scenario(path):
    v = {}
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if "=" in line:
            k, _, x = line.partition("=")
            v[k.strip()] = x.strip()
    return v


def shares(inc_rad, n=3600):
    """g = 1 - <b_a^2> about the LVLH x (flight direction) and y (orbit normal) axes for the
    field of an Earth-centred dipole aligned with the Earth's axis, along a circular orbit of
    inclination inc (argument of latitude u): B_o ~ (cos u sin i, cos i, 2 sin u sin i) up to
    signs, which the squares drop."""
    sx = sy = 0.0
    for k in range(n):
        u = 2 * math.pi * (k + 0.5) / n
        b = (math.cos(u) * math.sin(inc_rad), math.cos(inc_rad), 2 * math.sin(u) * math.sin(inc_rad))
        b2 = sum(c * c for c in b)
        sx += b[0] ** 2 / b2
        sy += b[1] ** 2 / b2
    return 1 - sx / n, 1 - sy / n


def design(scn, wc_orbit=6.0, hold_deg=5.0):
    s = scenario(scn)
    ix, iy, iz = (float(x) for x in s["inertia_p_kgm2"].split())
    if s.get("orbit", "kepler") == "kepler":
        a = float(s["orbit_a_m"])
        inc = math.radians(float(s["orbit_i_deg"]))
    else:
        r = [float(x) for x in s["orbit_r_i_m"].split()]
        v = [float(x) for x in s["orbit_v_i_m_s"].split()]
        rn, vn = math.sqrt(sum(c * c for c in r)), math.sqrt(sum(c * c for c in v))
        a = 1.0 / (2.0 / rn - vn * vn / MU)
        h = (r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2], r[0] * v[1] - r[1] * v[0])
        inc = math.acos(h[2] / math.sqrt(sum(c * c for c in h)))
    w_o = math.sqrt(MU / a ** 3)
    gx, gy = shares(inc)
    g = min(gx, gy)
    ih = max(ix, iy)
    wc = wc_orbit * w_o
    kd = 3 * wc * ih / g
    kdz = 3 * wc * iz / g
    kp = 3 * wc * wc * ih / g
    ki = wc ** 3 * ih / g
    nmax = kp * math.sin(math.radians(hold_deg))
    return {"w_o_rad_s": w_o, "inclination_deg": math.degrees(inc), "share_x": gx, "share_y": gy,
            "k_gg_x_Nm_rad": 4 * w_o ** 2 * (iy - iz), "k_gg_y_Nm_rad": 3 * w_o ** 2 * (ix - iz),
            "w_c_rad_s": wc, "kp_Nm_rad": kp, "kd_Nms_rad": kd, "ki_Nm_rad_s": ki, "n_i_max_Nm": nmax,
            "kdz_Nms_rad": kdz}


def sets(d):
    """The dictionary entries (adcs-sil --set names, SI units; hil/params rounds to the
    integers of 0x2210)."""
    return {"tilt.kp_Nm_rad": d["kp_Nm_rad"], "tilt.kd_Nms_rad": d["kd_Nms_rad"],
            "tilt.ki_Nm_rad_s": d["ki_Nm_rad_s"], "tilt.n_i_max_Nm": d["n_i_max_Nm"],
            "tilt.kdz_Nms_rad": d["kdz_Nms_rad"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--wc-orbit", type=float, default=6.0, help="closed-loop pole / orbit rate")
    ap.add_argument("--hold-deg", type=float, default=5.0, help="integral limit as k_p at this tilt")
    ap.add_argument("--format", choices=["set", "toml", "json"], default="set")
    a = ap.parse_args()
    if not (0.0 < a.wc_orbit <= 100.0 and 0.0 < a.hold_deg <= 90.0):
        sys.exit("tilt_gains.py: --wc-orbit in (0, 100], --hold-deg in (0, 90]")
    d = design(a.scenario, a.wc_orbit, a.hold_deg)
    for k, v in sets(d).items():
        top = 1.0 if k in ("tilt.kd_Nms_rad", "tilt.kdz_Nms_rad") else 1e-3
        if not v <= top:
            sys.exit(f"tilt_gains.py: {k} = {v:.3e} is beyond the dictionary's {top:g} SI")
    if a.format == "json":
        print(json.dumps(d, indent=1))
    elif a.format == "toml":
        print("sets = { " + ", ".join(f'"{k}" = {v:.6e}' for k, v in sets(d).items()) + ' }')
    else:
        print(" ".join(f"--set {k}={v:.6e}" for k, v in sets(d).items()))
    print(f"# {os.path.basename(a.scenario)}: w_o {d['w_o_rad_s']:.4e} rad/s, i {d['inclination_deg']:.1f} deg, "
          f"shares {d['share_x']:.3f} / {d['share_y']:.3f}, k_gg {d['k_gg_x_Nm_rad']:.2e} / "
          f"{d['k_gg_y_Nm_rad']:.2e} N m/rad, w_c {d['w_c_rad_s']:.3e} rad/s", file=sys.stderr)


if __name__ == "__main__":
    main()
