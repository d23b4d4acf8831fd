"""The field in the plant's telemetry (IGRF-14 through ECI -> ECEF -> body) against ppigrf."""
import csv
import datetime as dt
import math
import os
import subprocess
import sys

import numpy as np
import ppigrf

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import tle2state  # noqa: E402  (ERFA through ctypes: the held GCRS -> CIRS matrix)

SIM = os.path.join(ROOT, "build", "host", "bin", "adcs-sim")


def dcm(q):
    q0, q1, q2, q3 = q
    return np.array([
        [q0*q0 + q1*q1 - q2*q2 - q3*q3, 2*(q1*q2 + q3*q0), 2*(q1*q3 - q2*q0)],
        [2*(q1*q2 - q3*q0), q0*q0 - q1*q1 + q2*q2 - q3*q3, 2*(q2*q3 + q1*q0)],
        [2*(q1*q3 + q2*q0), 2*(q2*q3 - q1*q0), q0*q0 - q1*q1 - q2*q2 + q3*q3]])


def test_field_against_ppigrf(tmp_path):
    out = tmp_path / "f.csv"
    lines = []
    for ln in open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")):
        k = ln.split("=")[0].strip()
        if k == "output":
            ln = f"output = {out}\n"
        elif k == "duration_s":
            ln = "duration_s = 5600\n"
        elif k == "output_period_s":
            ln = "output_period_s = 400\n"
        elif k == "q_bp":
            ln = "q_bp = 0.8 0.36 0.48 0.0\n"  # B_b really is a body frame
        lines.append(ln)
    (tmp_path / "f.scn").write_text("".join(lines))
    subprocess.run([SIM, str(tmp_path / "f.scn")], check=True, capture_output=True)
    rows = list(csv.DictReader(open(out)))
    epoch = dt.datetime(2026, 3, 20, 12, 0, 0)
    jd1, jd2 = tle2state.utc_jd("2026-03-20T12:00:00")
    c = (tle2state._d * 9)()
    tle2state._erfa.eraC2i06a(jd1, jd2 + 69.184 / 86400.0, c)
    c2i = np.array(list(c)).reshape(3, 3)
    a_bp = dcm([0.8, 0.36, 0.48, 0.0])
    worst = 0.0
    for r in rows:
        t = float(r["t[s]"])
        # ERA by the IAU 2000 formula (IERS Conventions 2010 eq. 5.15), UT1 = UTC
        du = (jd1 - 2451545.0) + jd2 + t / 86400.0
        era = 2 * math.pi * ((0.7790572732640 + 1.00273781191135448 * du) % 1.0)
        ce, se = math.cos(era), math.sin(era)
        a_ei = np.array([[ce, se, 0], [-se, ce, 0], [0, 0, 1]]) @ c2i
        a_pi = dcm([float(r[f"q_pi_{i}[-]"]) for i in range(4)])
        b_b = np.array([float(r[f"B_b_{a}[T]"]) for a in "xyz"]) * 1e9
        b_e = a_ei @ a_pi.T @ a_bp.T @ b_b
        lat, lon = math.radians(float(r["lat[deg]"])), math.radians(float(r["lon[deg]"]))
        east = np.array([-math.sin(lon), math.cos(lon), 0.0])
        north = np.array([-math.sin(lat) * math.cos(lon), -math.sin(lat) * math.sin(lon),
                          math.cos(lat)])
        up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon),
                       math.sin(lat)])
        ours = np.array([b_e @ east, b_e @ north, b_e @ up])
        be, bn, bu = ppigrf.igrf(float(r["lon[deg]"]), float(r["lat[deg]"]),
                                 float(r["alt[m]"]) / 1e3, epoch + dt.timedelta(seconds=t))
        ref = np.array([be.item(), bn.item(), bu.item()])
        worst = max(worst, np.linalg.norm(ours - ref))
    print(f"\nplant B (IGRF-14 n = 13, ECI -> ECEF -> body) vs ppigrf over one orbit: worst "
          f"{worst:.2f} nT")
    assert worst < 0.5  # README: 0.05 nT; held to 10x
