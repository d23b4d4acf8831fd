"""adcs-sim: telemetry columns and units, torques by source, and refusal of bad scenarios."""
import csv
import os
import re
import subprocess

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM = os.path.join(ROOT, "build", "host", "bin", "adcs-sim")
PRESET = os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")


def scenario(tmp_path, **repl):
    lines = []
    for ln in open(PRESET):
        key = ln.split("=")[0].strip()
        if key in repl:
            if repl[key] is not None:
                lines.append(f"{key} = {repl[key]}\n")
        else:
            lines.append(ln)
    p = tmp_path / "s.scn"
    p.write_text("".join(lines))
    return p


def test_telemetry(tmp_path):
    out = tmp_path / "t.csv"
    scn = scenario(tmp_path, duration_s=3000, output_period_s=50, output=out,
                   coil_dipole_b_Am2="0.05 0 0")  # starts in eclipse: run into the Sun
    subprocess.run([SIM, str(scn)], check=True, capture_output=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    cols = list(rows[0].keys())
    assert all(re.fullmatch(r"[A-Za-z_0-9]+\[[^\]]+\]", c) for c in cols), cols
    for need in ["t[s]", "r_i_x[m]", "q_po_0[-]", "w_po_p_x[rad/s]", "w_pi_p_x[rad/s]",
                 "B_b_x[T]", "E_kin[J]", "E_gg[J]", "E_gyro[J]"]:
        assert need in cols
    assert len(rows) == 61
    last = rows[-1]
    b = np.array([float(last[f"B_b_{a}[T]"]) for a in "xyz"])
    assert 18e-6 < np.linalg.norm(b) < 60e-6
    # Every switched-on source acts; the jets (off) do not.
    for src in ["gg", "coil", "residual", "aero", "srp"]:
        n = max(abs(float(r[f"N_{src}_p_x[Nm]"])) + abs(float(r[f"N_{src}_p_y[Nm]"])) +
                abs(float(r[f"N_{src}_p_z[Nm]"])) for r in rows)
        assert n > 0.0, src
    assert all(float(r["N_jet_p_x[Nm]"]) == 0.0 for r in rows)
    q = np.array([[float(r[f"q_po_{i}[-]"]) for i in range(4)] for r in rows])
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)


def test_bad_scenarios_are_refused(tmp_path):
    out = tmp_path / "never.csv"
    for repl, key in [({"orbit_e": None}, "orbit_e"),
                      ({"orbit_e": "1.2"}, "orbit_e"),
                      ({"inertia_p_kgm2": "0.05 0.01 0.01"}, "inertia_p_kgm2"),
                      ({"inertia_p_kgm2": "-0.04 0.04 0.007"}, "inertia_p_kgm2"),
                      ({"orbit_a_m": "6500000", "orbit_e": "0.05"}, "orbit_a_m"),
                      ({"plate": "0.034 1 0 0 0.05 0"}, "plate")]:
        scn = scenario(tmp_path, output=out, **repl)
        p = subprocess.run([SIM, str(scn)], capture_output=True, text=True)
        assert p.returncode == 1, p.stderr
        assert key in p.stderr, p.stderr
        assert not out.exists()
    scn = scenario(tmp_path, output=out)
    with open(scn, "a") as f:
        f.write("wheel_count = 3\n")
    p = subprocess.run([SIM, str(scn)], capture_output=True, text=True)
    assert p.returncode == 1 and "wheel_count: unknown key" in p.stderr
    assert not out.exists()
