"""tools/igrf_gen.py: the data file is the recorded copy, and regenerating changes nothing."""

import filecmp
import hashlib
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
GEN = os.path.join(ROOT, "tools", "igrf_gen.py")


def test_shc_is_the_recorded_copy():
    with open(os.path.join(ROOT, "data", "igrf", "IGRF14.shc"), "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    assert digest == "717f6dce821a8f2bfcc6a77f79cc227ba91f61aeb458d5433e8c72450d48f8e0"


def test_regenerating_changes_nothing(tmp_path):
    p = subprocess.run([sys.executable, GEN, "--out", str(tmp_path)], capture_output=True,
                       text=True, check=True)
    files = p.stdout.split()
    assert len(files) == 2 * 13 + 2 + 1
    for rel in files:
        assert filecmp.cmp(os.path.join(ROOT, rel), os.path.join(tmp_path, rel), shallow=False), rel
    # and nothing generated is left uncommitted-by-design: every file in gen/ comes from the tool
    gen_dir = os.path.join(ROOT, "fsw", "igrf", "gen")
    assert sorted(os.path.join("fsw/igrf/gen", f) for f in os.listdir(gen_dir)) == \
        sorted(f for f in files if f.startswith("fsw/igrf/gen/"))


def test_single_degree(tmp_path):
    p = subprocess.run([sys.executable, GEN, "--out", str(tmp_path), "--degree", "5"],
                       capture_output=True, text=True, check=True)
    assert sorted(p.stdout.split()) == ["fsw/igrf/gen/igrf_tab_n05_fixed.c",
                                        "fsw/igrf/gen/igrf_tab_n05_float.c"]
    bad = subprocess.run([sys.executable, GEN, "--out", str(tmp_path), "--degree", "14"],
                         capture_output=True, text=True)
    assert bad.returncode != 0


def test_tables_hold_the_file_values():
    """Spot values of the generated C against the .shc text (g10, h11 at 2025 and 2030)."""
    with open(os.path.join(ROOT, "fsw", "igrf", "gen", "igrf_tab_n01_fixed.c")) as f:
        src = f.read()
    # g10 2025 = -29350.0 -> round(-29350 * 65536); h11 2030 = 4438.0
    assert str(round(-29350.0 * 65536)) in src
    assert str(round(4438.0 * 65536)) in src
    with open(os.path.join(ROOT, "sim", "igrf", "igrf_tab_double.c")) as f:
        src = f.read()
    assert "-29619.4" in src and "-31543.0" in src
