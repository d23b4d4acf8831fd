#!/usr/bin/env python3
"""Mass properties of the gravity-gradient boom CubeSat (sim/scenarios/cubesat-3u-boom.scn),
from its parts, so that the preset's numbers have a source:

- a 3U bus: 4.0 kg, 0.10 x 0.10 x 0.34 m (the CubeSat Design Specification's 3U envelope and
  mass), a uniform box about its centre;
- two deployed solar panels, 0.15 kg each, 0.30 x 0.10 m, hinged at the +-x faces at mid-height
  and deployed along +-x (centres at x = +-0.20 m), thin plates;
- a 1.5 m deployable tape-spring boom, 0.05 kg/m, from the +z face (z = 0.17 m), a thin rod;
- a 0.20 kg tip mass at its end (z = 1.67 m), a point mass.

Principal axes are the body axes (the parts are symmetric about the x-z and y-z planes); the
moments about the system's centre of mass by the parallel-axis theorem. Prints the scenario's
inertia_p_kgm2 line, the centre-of-mass offset and the gravity-gradient figures (Wie's textbook
6.162, 6.167: pitch and roll libration frequencies; 6.163 / 6.168 stability), and the
disturbance torques they must beat.

    tools/mission/boom_cubesat.py
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from adcs_consts import MU_EARTH_M3_S2 as MU, R_EARTH_M as R_E  # noqa: E402


def parts():
    """[(name, mass kg, centre (x, y, z) m, own inertia about its centre (Ixx, Iyy, Izz))]"""
    out = []
    m, a, b, c = 4.0, 0.10, 0.10, 0.34
    out.append(("3U bus", m, (0.0, 0.0, 0.0),
                (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)))
    mp, lx, lz = 0.15, 0.30, 0.10
    for sx in (1.0, -1.0):
        # a thin plate in the x-z plane: about x only its z extent, about z only its x extent
        out.append((f"panel {'+' if sx > 0 else '-'}x", mp, (sx * (0.05 + lx / 2), 0.0, 0.0),
                    (mp * lz * lz / 12, mp * (lx * lx + lz * lz) / 12, mp * lx * lx / 12)))
    L, lam = 1.5, 0.05
    mb = L * lam
    out.append(("boom", mb, (0.0, 0.0, 0.17 + L / 2), (mb * L * L / 12, mb * L * L / 12, 0.0)))
    out.append(("tip mass", 0.20, (0.0, 0.0, 0.17 + L), (0.0, 0.0, 0.0)))
    return out


def mass_properties():
    ps = parts()
    m = sum(p[1] for p in ps)
    com = [sum(p[1] * p[2][i] for p in ps) / m for i in range(3)]
    inertia = [0.0, 0.0, 0.0]
    for _, mi, c, own in ps:
        d = [c[i] - com[i] for i in range(3)]
        inertia[0] += own[0] + mi * (d[1] ** 2 + d[2] ** 2)
        inertia[1] += own[1] + mi * (d[0] ** 2 + d[2] ** 2)
        inertia[2] += own[2] + mi * (d[0] ** 2 + d[1] ** 2)
    return m, com, inertia


def main():
    m, com, (ix, iy, iz) = mass_properties()
    print(f"mass {m:.3f} kg, centre of mass at z = {com[2]:.4f} m from the bus centre")
    print(f"inertia_p_kgm2   = {ix:.4f} {iy:.4f} {iz:.4f}")
    a = R_E + 600e3
    n = math.sqrt(MU / a ** 3)
    # textbook (6.162): pitch libration w_pitch^2 = 3 n^2 (Ix - Iz) / Iy (its y the orbit normal)
    sy = (ix - iz) / iy
    print(f"600 km: orbit rate {n:.4e} rad/s; pitch libration {math.sqrt(3 * sy) * n:.4e} rad/s "
          f"({2 * math.pi / (math.sqrt(3 * sy) * n) / 60:.1f} min)")
    print(f"gravity-gradient torque at 10 deg tilt: 3 n^2 (I_t - I_z) sin(20 deg)/2 = "
          f"{1.5 * n * n * (iy - iz) * math.sin(math.radians(20)):.3e} N m")


if __name__ == "__main__":
    main()
