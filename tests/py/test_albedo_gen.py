"""tools/albedo_gen.py and data/albedo: the table is the recorded one, physically plausible, and
regenerating the plant's C array from it changes nothing; a table out of range is refused."""

import filecmp
import hashlib
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
GEN = os.path.join(ROOT, "tools", "albedo_gen.py")
TABLE = os.path.join(ROOT, "data", "albedo", "ceres2018_allsky_10x10.csv")


def grid():
    return [[float(x) for x in line.split(",")] for line in open(TABLE) if not line.startswith("#")]


def test_table_is_the_recorded_one():
    with open(TABLE, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    assert digest == "f7af0cc97f3f20eb76472d13a2fb9eb5b177b4cfa51c8b9654cb3cfdc9d9fd17"


def test_table_is_plausible():
    """18 x 36 in [0, 1]; the area-weighted mean near the Earth's measured 0.29-0.32; ice caps
    bright, subtropical oceans dark (rows from -90 deg latitude)."""
    g = grid()
    assert len(g) == 18 and all(len(r) == 36 for r in g)
    assert all(0.0 <= v <= 1.0 for r in g for v in r)
    w = [math.sin(math.radians(-80 + 10 * i)) - math.sin(math.radians(-90 + 10 * i)) for i in range(18)]
    mean = sum(w[i] * sum(g[i]) / 36 for i in range(18)) / 2.0
    print(f"area-weighted mean {mean:.4f}; zonal means", [round(sum(r) / 36, 3) for r in g])
    assert 0.29 < mean < 0.33
    assert sum(g[0]) / 36 > 0.6                      # Antarctica
    assert sum(g[6]) / 36 < 0.25 and sum(g[11]) / 36 < 0.25  # 30-20 S, 20-30 N


def test_regenerating_changes_nothing(tmp_path):
    subprocess.run([sys.executable, GEN, "--out", str(tmp_path)], check=True)
    rel = os.path.join("sim", "env", "albedo_tab.c")
    assert filecmp.cmp(os.path.join(ROOT, rel), os.path.join(tmp_path, rel), shallow=False)


def test_out_of_range_table_is_refused(tmp_path):
    """Negative control: a copy of the tool and a table with one value above 1."""
    (tmp_path / "tools" / "gen").mkdir(parents=True)
    (tmp_path / "data" / "albedo").mkdir(parents=True)
    shutil.copy(GEN, tmp_path / "tools")
    shutil.copy(os.path.join(ROOT, "tools", "gen", "stamp.py"), tmp_path / "tools" / "gen")
    lines = open(TABLE).read().splitlines()
    i = next(k for k, l in enumerate(lines) if not l.startswith("#"))
    lines[i] = "1.5" + lines[i][lines[i].index(","):]
    (tmp_path / "data" / "albedo" / "ceres2018_allsky_10x10.csv").write_text("\n".join(lines) + "\n")
    r = subprocess.run([sys.executable, str(tmp_path / "tools" / "albedo_gen.py")], capture_output=True,
                       text=True)
    assert r.returncode != 0 and "in [0, 1]" in r.stderr
