"""Generated files follow their sources (CONTRIBUTING.md "Generated files"; Makefile gen_set, tools/gen/).

In a copy of the repository (with the project .venv and `make setup` done):
- the committed generated files are current (`make gen-check`), and arbitrary modification
  times, as a git checkout leaves them, regenerate nothing;
- an edited DBC makes `make` regenerate fsw/icd/adcs_icd.c and adcs/adcs_icd.h (with the new
  range and a new stamp) before it recompiles the ICD object, which then holds the new code;
- an edited IGRF coefficient file regenerates the tables, holding the new coefficient;
- tools/gen/check.sh: a missing output is stale, a missing input a usage error.
About 10 s.
"""
import os
import pathlib
import random
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
ICD = ["fsw/icd/adcs_icd.c", "fsw/include/adcs/adcs_icd.h", "fsw/include/adcs/adcs_icd_scale.h"]


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    dst = tmp_path_factory.mktemp("repo")
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split()
    rng = random.Random(1)
    for rel in files:
        if not (ROOT / rel).is_file():
            continue  # deleted in the work tree, not yet committed
        (dst / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(ROOT / rel, dst / rel)
        shutil.copymode(ROOT / rel, dst / rel)
        t = rng.uniform(1e9, 1.9e9)  # 2001 .. 2030, any order: what a checkout may leave
        os.utime(dst / rel, (t, t))
    (dst / ".venv").symlink_to((ROOT / ".venv").resolve())
    (dst / "build").mkdir()
    (dst / "build" / ".setup-done").touch()
    os.utime(dst / "build" / ".setup-done", (2e9, 2e9))  # make setup is done: newer than its inputs
    return dst


def make(tree, *args):
    return subprocess.run(["make", "--no-print-directory", *args], cwd=tree, capture_output=True,
                          text=True)


def test_current_and_mtimes_do_not_matter(tree):
    r = make(tree, "gen-check")
    assert r.returncode == 0, r.stdout + r.stderr
    before = {p: (tree / p).stat().st_mtime_ns for p in ICD}
    r = make(tree, "gen")
    assert r.returncode == 0 and "gen-icd" not in r.stdout and "igrf_gen" not in r.stdout, r.stdout
    assert {p: (tree / p).stat().st_mtime_ns for p in ICD} == before


def test_edited_dbc_regenerates_before_compiling(tree):
    obj = "build/host/obj/fsw/icd/adcs_icd.o"
    r = make(tree, obj)
    assert r.returncode == 0, r.stderr
    stamp0 = (tree / ICD[0]).read_text().splitlines()[0]
    dbc = tree / "fsw/icd/adcs.dbc"
    text = dbc.read_text()
    old = 'SG_ MAG_MEAS_X : 0|16@1- (2,0) [-65534|65534] "nT" OBC'
    assert old in text
    dbc.write_text(text.replace(old, old.replace("[-65534|65534]", "[-60000|60000]")))
    os.utime(dbc, (1e9, 1e9))  # older than everything: only the content can tell
    r = make(tree, "gen-check")
    assert r.returncode != 0 and "adcs_icd.c" in r.stderr
    r = make(tree, obj)
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    assert "tools/gen-icd.py" in out and "gcc" in out
    assert out.index("tools/gen-icd.py") < out.index("gcc")  # regenerated, then compiled
    src = (tree / ICD[0]).read_text()
    assert src.splitlines()[0] != stamp0
    fn = src[src.index("bool adcs_icd_mag_meas_mag_meas_x_is_in_range"):]
    assert "30000" in fn[:fn.index("}")]
    assert make(tree, "gen-check").returncode == 0
    nm = subprocess.run(["nm", str(tree / obj)], capture_output=True, text=True, check=True).stdout
    assert "adcs_icd_mag_meas_mag_meas_x_is_in_range" in nm


def test_edited_igrf_file_regenerates_tables(tree):
    shc = tree / "data/igrf/IGRF14.shc"
    text = shc.read_text()
    assert " -29350.0 " in text
    shc.write_text(text.replace(" -29350.0 ", " -29351.0 ", 1))
    r = make(tree, "gen")
    assert r.returncode == 0, r.stdout + r.stderr
    tab = (tree / "fsw/igrf/gen/igrf_tab_n01_fixed.c").read_text()
    assert str(round(-29351.0 * 65536)) in tab and str(round(-29350.0 * 65536)) not in tab
    assert make(tree, "gen-check").returncode == 0


def test_check_script_edges(tree):
    chk = ["bash", "tools/gen/check.sh"]
    r = subprocess.run(chk + ["fsw/icd/adcs.dbc", "tools/gen-icd.py", "--", "no/such/output.c"],
                       cwd=tree, capture_output=True, text=True)
    assert r.returncode == 1 and "no/such/output.c" in r.stderr
    r = subprocess.run(chk + ["no/such/input.dbc", "--", ICD[0]], cwd=tree, capture_output=True)
    assert r.returncode == 2
    assert subprocess.run(chk + ["--", ICD[0]], cwd=tree, capture_output=True).returncode == 2
