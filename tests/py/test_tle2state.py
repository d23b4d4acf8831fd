"""tools/tle2state.py: TEME -> GCRS against Vallado's published example, and the plant's
propagation of the resulting state against SGP4 itself."""
import csv
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import tle2state  # noqa: E402

# python-sgp4's README example TLE (ISS, December 2019).
L1 = "1 25544U 98067A   19343.69339541  .00001764  00000-0  38792-4 0  9991"
L2 = "2 25544  51.6439 211.2001 0007417  17.6667  85.6398 15.50103472202482"


def test_teme_to_gcrs_vallado_example():
    """Vallado, Crawford, Hujsak, Kelso, 'Revisiting Spacetrack Report #3' (AIAA 2006-6753),
    the TEME -> GCRF example at 2004-04-06 07:51:28.386009 UTC."""
    jd1, jd2 = tle2state.utc_jd("2004-04-06T07:51:28.386009")
    m = tle2state.teme_to_gcrs_matrix(jd1, jd2)
    r = m @ np.array([5094.18016210, 6127.64465950, 6380.34453270])
    d_m = np.linalg.norm(r - np.array([5102.508958, 6123.011401, 6378.136928])) * 1e3
    print(f"\nTEME -> GCRS, Vallado 2006 example: {d_m:.4f} m from the published GCRF")
    assert d_m < 0.1


def test_plant_follows_sgp4(tmp_path):
    iso, r0, v0 = tle2state.state(L1, L2)
    out = tmp_path / "tle.csv"
    scn = tmp_path / "tle.scn"
    with open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")) as f:
        drop = {"orbit_a_m", "orbit_e", "orbit_i_deg", "orbit_raan_deg", "orbit_argp_deg",
                "orbit_nu_deg", "orbit", "epoch_utc", "duration_s", "output", "output_period_s"}
        keep = [ln for ln in f if ln.split("=")[0].strip() not in drop]
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "tle2state.py"), "-"],
                          input=f"ISS\n{L1}\n{L2}\n", capture_output=True, text=True, check=True)
    scn.write_text("".join(keep) + proc.stdout +
                   f"duration_s = 1200\noutput_period_s = 600\noutput = {out}\n")
    subprocess.run([os.path.join(ROOT, "build", "host", "bin", "adcs-sim"), str(scn)],
                   check=True, capture_output=True)
    rows = list(csv.DictReader(open(out)))
    first = np.array([float(rows[0][f"r_i_{a}[m]"]) for a in "xyz"])
    assert np.linalg.norm(first - r0) < 1e-3
    jd1, jd2 = tle2state.utc_jd(iso)
    worst = 0.0
    for row in rows[1:]:
        t = float(row["t[s]"])
        sat = tle2state.Satrec.twoline2rv(L1, L2)
        err, r, _ = sat.sgp4(jd1, jd2 + t / 86400.0)
        assert err == 0
        r_ref = tle2state.teme_to_gcrs_matrix(jd1, jd2 + t / 86400.0) @ (np.array(r) * 1e3)
        ours = np.array([float(row[f"r_i_{a}[m]"]) for a in "xyz"])
        worst = max(worst, np.linalg.norm(ours - r_ref))
    print(f"\nplant (two-body + J2) vs SGP4 over 20 min from the TLE state: {worst:.0f} m")
    # SGP4 carries drag, J3, J4 and its own mean-element theory, the plant two-body + J2 only:
    # measured 13 m after 20 min. (The frame rotation itself is held by the Vallado example.)
    assert worst < 500.0
