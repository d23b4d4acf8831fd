#!/usr/bin/env python3
"""Run one rigid-body + gravity-gradient scenario in adcs-sim and in Basilisk, compare.

The scenario: a circular two-body orbit (J2 off), gravity gradient the only torque, a body
tumbling at ~0.02 rad/s relative to LVLH from 20 deg off it. adcs-sim runs it from a generated scenario file; its first telemetry row
(r, v, q_pi, w_pi at t = 0) initialises Basilisk's spacecraft hub (RK4, same step, same mu,
GravityGradientEffector), so both start from the same state to the printed precision.
Compared after the run: the rotation angle between the two attitudes (A_pi ours vs [BN] from
Basilisk's sigma_BN; both map inertial components to body components, Wisniewski eq. 3.32 is
Basilisk's EP2C), the rate difference and the position difference.

Usage: tools/plant_vs_basilisk.py [--orbits N] [--step S] [--json]
Prints a one-line summary (or JSON) with the differences and each side's wall time.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from argtypes import real  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIM = os.path.join(ROOT, "build", "host", "bin", "adcs-sim")
from adcs_consts import MU_EARTH_M3_S2 as MU, R_EARTH_M as R_EQ, orbit_period_s  # noqa: E402
INERTIA = (8.0, 10.0, 4.0)  # kg m^2

SCENARIO = """\
epoch_utc        = 2026-03-20T12:00:00Z
duration_s       = {duration}
step_s           = {step}
output_period_s  = {duration}
control_period_s = {duration}
seed             = 1
output           = {output}
inertia_p_kgm2   = {ix} {iy} {iz}
q_bp             = 1 0 0 0
orbit            = kepler
orbit_a_m        = {a}
orbit_e          = 0
orbit_i_deg      = 97.4
orbit_raan_deg   = 30
orbit_argp_deg   = 0
orbit_nu_deg     = 0
orbit_j2         = off
orbit_drag       = off
att_q_po         = {q}
att_w_po_p_rad_s = 0.01 -0.004 0.02
wheel_h_b_Nms    = 0 0 0
coil_dipole_b_Am2 = 0 0 0
field            = dipole
torque_gg        = on
torque_coil      = off
torque_residual  = off
torque_aero      = off
torque_srp       = off
torque_jet       = off
"""


def dcm_from_q(q):
    """A(q) of Wisniewski eq. (3.32) (rows: the rotated frame's axes in the reference frame)."""
    q0, q1, q2, q3 = q
    return np.array([
        [q0*q0 + q1*q1 - q2*q2 - q3*q3, 2*(q1*q2 + q3*q0), 2*(q1*q3 - q2*q0)],
        [2*(q1*q2 - q3*q0), q0*q0 - q1*q1 + q2*q2 - q3*q3, 2*(q2*q3 + q1*q0)],
        [2*(q1*q3 + q2*q0), 2*(q2*q3 - q1*q0), q0*q0 - q1*q1 - q2*q2 + q3*q3]])


def rot_angle(a, b):
    c = (np.trace(a @ b.T) - 1.0) / 2.0
    s = np.linalg.norm([a @ b.T - (a @ b.T).T]) / (2.0 * math.sqrt(2.0))
    return math.atan2(s, c)


def run_ours(orbits, step, workdir):
    a = R_EQ + 500e3
    period = orbit_period_s(a)
    duration = round(orbits * period / step) * step
    half = math.radians(20.0) / 2
    ax = np.array([0.48, 0.6, 0.64])
    q = [math.cos(half)] + list(math.sin(half) * ax)
    out = os.path.join(workdir, "plant.csv")
    scn = os.path.join(workdir, "match.scn")
    with open(scn, "w") as f:
        f.write(SCENARIO.format(duration=f"{duration:.6f}", step=step, output=out,
                                ix=INERTIA[0], iy=INERTIA[1], iz=INERTIA[2], a=a,
                                q=" ".join(f"{x:.15f}" for x in q)))
    t0 = time.perf_counter()
    subprocess.run([SIM, scn], check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return rows[0], rows[-1], duration, wall


def vec(row, names):
    return np.array([float(row[n]) for n in names])


def run_basilisk(first, duration, step, inertia=INERTIA):
    from Basilisk.simulation import GravityGradientEffector, spacecraft
    from Basilisk.utilities import RigidBodyKinematics as rbk
    from Basilisk.utilities import SimulationBaseClass, macros, simIncludeGravBody

    r0 = vec(first, ["r_i_x[m]", "r_i_y[m]", "r_i_z[m]"])
    v0 = vec(first, ["v_i_x[m/s]", "v_i_y[m/s]", "v_i_z[m/s]"])
    q0 = vec(first, ["q_pi_0[-]", "q_pi_1[-]", "q_pi_2[-]", "q_pi_3[-]"])
    w0 = vec(first, ["w_pi_p_x[rad/s]", "w_pi_p_y[rad/s]", "w_pi_p_z[rad/s]"])
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("plant")
    proc.addTask(sim.CreateNewTask("dyn", macros.sec2nano(step)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = "sc"
    sc.hub.mHub = 1.0
    sc.hub.IHubPntBc_B = [[inertia[0], 0, 0], [0, inertia[1], 0], [0, 0, inertia[2]]]
    sc.hub.r_CN_NInit = r0.tolist()
    sc.hub.v_CN_NInit = v0.tolist()
    sc.hub.sigma_BNInit = [[x] for x in rbk.C2MRP(dcm_from_q(q0))]
    sc.hub.omega_BN_BInit = [[x] for x in w0]
    sim.AddModelToTask("dyn", sc)
    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    earth.mu = MU
    grav.addBodiesTo(sc)
    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gg"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)
    sim.AddModelToTask("dyn", gg)
    rec = sc.scStateOutMsg.recorder(macros.sec2nano(duration))
    sim.AddModelToTask("dyn", rec)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    wall = time.perf_counter() - t0
    return (np.array(rec.r_BN_N[-1]), rbk.MRP2C(rec.sigma_BN[-1]),
            np.array(rec.omega_BN_B[-1]), rec.times()[-1] * 1e-9, wall)


def compare(orbits=1.0, step=0.1, bsk_inertia=INERTIA):
    """bsk_inertia: Basilisk's inertia (a different one is the negative control)."""
    with tempfile.TemporaryDirectory() as d:
        first, last, duration, wall_ours = run_ours(orbits, step, d)
    r_b, c_b, w_b, t_b, wall_bsk = run_basilisk(first, duration, step, bsk_inertia)
    if abs(t_b - float(last["t[s]"])) > 1e-6:
        raise RuntimeError(f"end times differ: {t_b} vs {last['t[s]']}")
    q_end = vec(last, ["q_pi_0[-]", "q_pi_1[-]", "q_pi_2[-]", "q_pi_3[-]"])
    c_o = dcm_from_q(q_end)
    w_o = vec(last, ["w_pi_p_x[rad/s]", "w_pi_p_y[rad/s]", "w_pi_p_z[rad/s]"])
    r_o = vec(last, ["r_i_x[m]", "r_i_y[m]", "r_i_z[m]"])
    q_po = vec(last, ["q_po_0[-]", "q_po_1[-]", "q_po_2[-]", "q_po_3[-]"])
    return {
        "orbits": orbits, "step_s": step, "duration_s": duration,
        "attitude_diff_rad": rot_angle(c_o, c_b),
        "rate_diff_rad_s": float(np.linalg.norm(w_o - w_b)),
        "position_diff_m": float(np.linalg.norm(r_o - r_b)),
        "libration_angle_end_rad": 2 * math.atan2(np.linalg.norm(q_po[1:]), abs(q_po[0])),
        "wall_ours_s": wall_ours, "wall_basilisk_s": wall_bsk,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orbits", type=real(0.001, 100.0), default=1.0)
    ap.add_argument("--step", type=real(0.001, 60.0), default=0.1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    res = compare(args.orbits, args.step)
    if args.json:
        print(json.dumps(res))
    else:
        print(f"plant vs Basilisk, rigid body + gravity gradient, {res['orbits']:g} orbit(s), "
              f"RK4 h = {res['step_s']:g} s: attitude difference "
              f"{res['attitude_diff_rad']:.3e} rad, rate difference "
              f"{res['rate_diff_rad_s']:.3e} rad/s, position difference "
              f"{res['position_diff_m']:.3e} m (libration angle at the end "
              f"{res['libration_angle_end_rad']:.3f} rad)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
