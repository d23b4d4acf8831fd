"""The harness's knowledge error (plant.csv know_err_deg, the summary's know_err_*) judges the
flight's estimate in the frame the flight estimates: the flight takes the body axes for the
principal ones, so the truth it is compared with is q_bo (A(q_bo) = A(q_bp) A(q_po)), not the
plant's principal q_po. A dispersed inertia with products turns the principal axes away from
the body's (the 3U's x and y moments are within 2 %: tens of degrees about z), and a comparison
with q_po read that turn as a knowledge error (the knowledge campaign's 35 deg run).
Here the 3U preset with its principal axes turned 30 deg about z, the star tracker's knowledge:
the error stays that of the tracker (0.09 deg). Control: the harness as it was (the estimate
against q_po) read 30.02 deg max on this very run (measured with the build before the change),
which the 0.5 deg bound refuses; the run's truth shows the turn between q_po and q_bo (30 deg) that
such a comparison reads."""

import csv
import math
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
TURN_DEG = 30.0


def qmul(a, b):
    """Hamilton product a b (scalar first)."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def angle_deg(a, b):
    d = abs(sum(x * y for x, y in zip(a, b)))
    return 2.0 * math.degrees(math.acos(min(1.0, d)))


def test_knowledge_error_in_the_body_frame(tmp_path):
    h = math.radians(TURN_DEG) / 2.0
    q_bp = (math.cos(h), 0.0, 0.0, math.sin(h))
    text = open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")).read()
    lines = [f"q_bp = {' '.join(repr(x) for x in q_bp)}" if ln.startswith("q_bp") else ln
             for ln in text.splitlines()]
    scn = tmp_path / "turned.scn"
    scn.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    r = subprocess.run([SIL, str(scn), "--duration-s", "300", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
    summ = dict(ln.split()[:2] for ln in r.stdout.splitlines() if len(ln.split()) >= 2)
    print("know_err_max_deg", summ["know_err_max_deg"], "end", summ["know_err_end_deg"])
    assert float(summ["know_err_max_deg"]) < 0.5   # the tracker's (0.09 deg measured)
    rows = list(csv.DictReader(open(out / "plant.csv")))
    errs = [float(x["know_err_deg"]) for x in rows if float(x["know_err_deg"]) >= 0.0]
    assert len(errs) > 20 and max(errs) < 0.5
    # control: the truth compared with q_po reads the turn of the principal axes, A(q_bo) =
    # A(q_bp) A(q_po) being q_po q_bp in the Hamilton product of the plant (sim_quat_comp)
    for x in rows[::5]:
        q_po = tuple(float(x[f"q_po_{i}"]) for i in range(4))
        q_bo = qmul(q_po, q_bp)
        assert abs(angle_deg(q_po, q_bo) - TURN_DEG) < 1e-6
