"""tools/gg_stability.py against the textbook's conditions and against the eigenvalues of the
linearised equations themselves: pitch (6.157) and roll/yaw (6.164a,b) are stable exactly when
all their characteristic roots are on the imaginary axis (computed here with numpy from the
state matrices, independently of the conditions 6.168a-c the tool evaluates)."""
import importlib.util
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "gg_stability.py"
spec = importlib.util.spec_from_file_location("gg_stability", TOOL)
gg = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gg)

KEYS = ["6.163 pitch J1>J3", "6.166 |k1|<1,|k3|<1", "6.168a k1*k3>0", "6.168b 1+3k1+k1k3>0",
        "6.168c (1+3k1+k1k3)^2-16k1k3>0"]


def eig_stable(j1, j2, j3):
    """(pitch, roll/yaw) stability from the roots of the linear equations, n = 1."""
    pitch = np.roots([1.0, 0.0, 3.0 * (j1 - j3) / j2])                 # (6.162)
    k1 = (j2 - j3) / j1
    k3 = (j2 - j1) / j3
    # x = (th1, th1', th3, th3'), (6.164a,b)
    a = np.array([[0, 1, 0, 0],
                  [-4 * k1, 0, 0, -(k1 - 1)],
                  [0, 0, 0, 1],
                  [0, -(1 - k3), -k3, 0]], dtype=float)
    ev = np.linalg.eigvals(a)
    # purely imaginary and distinct (a double root on the axis grows linearly: unstable)
    on_axis = np.max(np.abs(ev.real)) < 1e-7
    distinct = np.min(np.abs(ev[:, None] - ev[None, :])[~np.eye(4, dtype=bool)]) > 1e-6
    return bool(np.max(np.abs(pitch.real)) < 1e-12 and abs(j1 - j3) > 0), bool(on_axis and distinct)


# (J1, J2, J3), the textbook conditions that hold, region; k1, k3 worked out in the comment
CASES = [
    # k1 = 6/8 = 0.75, k3 = 2/4 = 0.5: every condition (Lagrange region)
    ((8.0, 10.0, 4.0), [True, True, True, True, True], "Lagrange"),
    # J1 < J3: k1 = 0.5, k3 = 0.75, roll/yaw fine, pitch not
    ((4.0, 10.0, 8.0), [False, True, True, True, True], "unstable"),
    # J2 between J1 and J3: k1 = 0.4, k3 = -0.5, k1 k3 < 0; b = 1 + 1.2 - 0.2 = 2,
    # c = 4 + 3.2 > 0
    ((10.0, 8.0, 4.0), [True, True, False, True, True], "unstable"),
    # k1 = -0.05, k3 = -0.9 (J2 = 1, J3 = 1 + 0.05 J1, J1 = 1 + 0.9 J3): DeBra-Delp region
    ((1.9 / 0.955, 1.0, 1.0 + 0.05 * 1.9 / 0.955), [True, True, True, True, True], "DeBra-Delp"),
    # k1 = -0.1, k3 = -0.8 (J1 = 1.8/0.92, J3 = 1 + 0.1 J1): only 6.168c fails
    ((1.8 / 0.92, 1.0, 1.0 + 0.1 * 1.8 / 0.92), [True, True, True, True, False], "unstable"),
    # k1 = -0.5, k3 = -0.2 (J1 = 1.2/0.9, J3 = 1 + 0.5 J1): pitch (k1 < k3), b = -0.4 and
    # c = 0.16 - 1.6 fail
    ((1.2 / 0.9, 1.0, 1.0 + 0.5 * 1.2 / 0.9), [False, True, True, False, False], "unstable"),
    # not a rigid body: k1 = (1 - 3)/1 = -2, k3 = 0; b = -5, c = 25
    ((1.0, 1.0, 3.0), [False, False, False, False, True], "unstable"),
]


@pytest.mark.parametrize("j,holds,region", CASES)
def test_conditions_by_hand(j, holds, region):
    c = gg.conditions(*j)
    assert [c[k] for k in KEYS] == holds
    assert c["region"] == region


@pytest.mark.parametrize("j,holds,region", CASES[:6])
def test_verdict_matches_eigenvalues(j, holds, region):
    c = gg.conditions(*j)
    pitch, rollyaw = eig_stable(*j)
    assert c["6.163 pitch J1>J3"] == pitch
    assert c["roll/yaw stable"] == rollyaw


def test_random_inertias_against_eigenvalues():
    rng = np.random.default_rng(6168)
    n_checked = 0
    for _ in range(3000):
        j = rng.uniform(0.1, 10.0, 3)
        if not (j[0] + j[1] > j[2] and j[1] + j[2] > j[0] and j[0] + j[2] > j[1]):
            continue
        c = gg.conditions(*j)
        b = 1 + 3 * c["k1"] + c["k1"] * c["k3"]
        # stay off the boundaries, where a root count at 1e-7 cannot decide
        if min(abs(c["k1"] * c["k3"]), abs(b), abs(b * b - 16 * c["k1"] * c["k3"]),
               abs(j[0] - j[2])) < 1e-3:
            continue
        pitch, rollyaw = eig_stable(*j)
        assert c["6.163 pitch J1>J3"] == pitch, j
        assert c["roll/yaw stable"] == rollyaw, j
        assert c["6.166 |k1|<1,|k3|<1"]
        n_checked += 1
    assert n_checked > 1000


def test_cli_writes_png_and_prints(tmp_path):
    png = tmp_path / "gg.png"
    out = subprocess.run([sys.executable, str(TOOL), "8", "10", "4", "--png", str(png),
                          "--name", "test"], capture_output=True, text=True, check=True).stdout
    assert "k1 = 0.7500, k3 = 0.5000" in out
    assert "region Lagrange" in out
    assert out.count("holds") == 5
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    js = subprocess.run([sys.executable, str(TOOL), "4", "10", "8", "--png", str(png), "--json"],
                        capture_output=True, text=True, check=True).stdout
    c = json.loads(js)
    assert c["6.163 pitch J1>J3"] is False and c["roll/yaw stable"] is True
    bad = subprocess.run([sys.executable, str(TOOL), "0", "1", "1", "--png", str(png)],
                         capture_output=True, text=True, check=False)
    assert bad.returncode == 2
