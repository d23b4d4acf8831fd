"""Code per number system lives in fsw/num/ only (tools/check/fsw-one-layer.sh, run by every
build as fsw-one-layer-check).

- negative controls: a stray fsw/x/y_fixed.c in this tree fails `make fsw-one-layer-check`
  (and so `make`) and is named; so does a per-number-system file beside a unit that is
  allow-listed, a hand-written one next to the generated IGRF tables, an allow-list entry whose
  file is gone, and a C file of fsw/num/ outside fixed/ and float/;
- the check passes this tree, whose remaining per-number-system files are exactly the allow-list;
- the layer: fixed/ and float/ hold the same file names, except the fixed scalar primitives
  (the float side's scalars are libm's); its sources and headers (adcs/num_{fixed,float}.h
  among them) include only the layer's headers, with an injected upward include as control.
"""
import pathlib
import shutil
import subprocess

import pytest

pytestmark = pytest.mark.serial  # puts a file into fsw/ and runs make in the checkout (conftest.py)
ROOT = pathlib.Path(__file__).resolve().parents[2]
CHECK = ROOT / "tools" / "check" / "fsw-one-layer.sh"
ALLOW = ROOT / "tools" / "check" / "fsw-one-layer-allow.txt"


def check(root, allow=ALLOW):
    return subprocess.run(["bash", str(CHECK), str(root), str(allow)], capture_output=True, text=True)


def tree(tmp_path, files, allow=()):
    for f in files:
        p = tmp_path / f
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("")
    a = tmp_path / "allow.txt"
    a.write_text("# comment\n" + "".join(f"{x}  # to go\n" for x in allow))
    return a


def test_make_fails_on_a_stray_file_in_this_tree():
    stray = ROOT / "fsw" / "x" / "y_fixed.c"
    assert not stray.parent.exists()
    stray.parent.mkdir()
    try:
        stray.write_text("int y_fixed(void);\n")
        r = subprocess.run(["make", "--no-print-directory", "fsw-one-layer-check"], cwd=ROOT,
                           capture_output=True, text=True)
    finally:
        shutil.rmtree(stray.parent)
    assert r.returncode != 0
    assert "fsw/x/y_fixed.c is a per-number-system file outside fsw/num/" in r.stderr
    r = subprocess.run(["make", "--no-print-directory", "fsw-one-layer-check"], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # and the build runs it: `make` (all) depends on the check
    r = subprocess.run(["make", "-pq", "--no-print-directory", "all"], cwd=ROOT, capture_output=True, text=True)
    assert any(line.startswith("all:") and "fsw-one-layer-check" in line for line in r.stdout.splitlines())


def test_this_tree_is_clean_and_its_offenders_are_the_allow_list():
    r = check(ROOT)
    assert r.returncode == 0, r.stderr
    found = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "fsw").rglob("*_f[il]*.c")
                   if p.name.endswith(("_fixed.c", "_float.c"))
                   and not str(p.relative_to(ROOT)).startswith(("fsw/num/", "fsw/igrf/gen/")))
    allowed = sorted(x.split("#")[0].strip() for x in ALLOW.read_text().splitlines() if x.split("#")[0].strip())
    assert found == allowed


def test_offenders_named_one_each(tmp_path):
    a = tree(tmp_path, ["fsw/num/fixed/vec3.c", "fsw/num/float/vec3.c", "fsw/ctrl/bdot_fixed.c",
                        "fsw/ctrl/bdot_float.c", "fsw/ctrl/law_num.c", "fsw/ctrl/new_float.c",
                        "fsw/igrf/gen/igrf_tab_n08_fixed.c", "fsw/igrf/kernel_fixed.c",
                        "fsw/ctrl/bdot_fixed.h"],
             allow=["fsw/ctrl/bdot_fixed.c", "fsw/ctrl/bdot_float.c"])
    r = check(tmp_path, a)
    assert r.returncode == 1
    named = sorted(line.split(": ")[1].split()[0] for line in r.stderr.splitlines())
    assert named == ["fsw/ctrl/new_float.c", "fsw/igrf/kernel_fixed.c"]


def test_allowed_files_pass(tmp_path):
    a = tree(tmp_path, ["fsw/num/fixed/quat.c", "fsw/ctrl/bdot_fixed.c", "fsw/ctrl/bdot_num.c"],
             allow=["fsw/ctrl/bdot_fixed.c"])
    r = check(tmp_path, a)
    assert r.returncode == 0, r.stderr
    assert "but the 1 allowed" in r.stdout


def test_a_gone_entry_fails(tmp_path):
    a = tree(tmp_path, ["fsw/ctrl/bdot_num.c"], allow=["fsw/ctrl/bdot_fixed.c"])
    r = check(tmp_path, a)
    assert r.returncode == 1 and "names fsw/ctrl/bdot_fixed.c, which is gone" in r.stderr


def test_a_layer_file_outside_fixed_and_float_fails(tmp_path):
    a = tree(tmp_path, ["fsw/num/fixed/vec3.c", "fsw/num/vec3.c", "fsw/num/double/vec3.c"])
    r = check(tmp_path, a)
    assert r.returncode == 1
    assert "fsw/num/vec3.c has the name of a file of fixed/ or float/" in r.stderr
    assert "fsw/num/double/vec3.c is in fsw/num/ but in neither" in r.stderr


def test_a_routine_common_to_both_sides_passes(tmp_path):
    a = tree(tmp_path, ["fsw/num/fixed/vec3.c", "fsw/num/float/vec3.c", "fsw/num/isqrt.c"])
    r = check(tmp_path, a)
    assert r.returncode == 0, r.stderr


def test_usage_error():
    r = subprocess.run(["bash", str(CHECK), "/nonexistent"], capture_output=True, text=True)
    assert r.returncode == 2


def test_layer_has_the_same_file_names_on_both_sides():
    fixed = {p.name for p in (ROOT / "fsw/num/fixed").iterdir()}
    flt = {p.name for p in (ROOT / "fsw/num/float").iterdir()}
    assert fixed - flt == {"scalar.c"} and flt - fixed == set()


# The layer's public headers: what its sources and adcs/num_{fixed,float}.h may include.
LAYER_HEADERS = {f"adcs/{h}.h" for h in ("vec3", "mat3", "quat", "euler", "att", "igrf", "fxmath",
                                          "isqrt", "qformat", "status", "num", "num_fixed", "num_float")}


def upward_includes(texts):
    """(file, header) for every quoted include of the layer's files that is not the layer's."""
    out = []
    for name, text in sorted(texts.items()):
        for line in text.splitlines():
            s = line.strip()
            if s.startswith("#include \""):
                h = s.split('"')[1]
                if h not in LAYER_HEADERS and h != "internal.h":
                    out.append((name, h))
    return out


def layer_texts():
    files = [*(ROOT / "fsw/num").glob("*/*.[ch]"),
             *(ROOT / "fsw/include" / h for h in sorted(LAYER_HEADERS))]
    return {str(p.relative_to(ROOT)): p.read_text() for p in files}


def test_the_layer_includes_nothing_above_it():
    texts = layer_texts()
    assert len([n for n in texts if n.startswith("fsw/num/")]) >= 14
    assert upward_includes(texts) == []
    # negative control: the include that num_fixed.h had before the layer is named
    name = "fsw/include/adcs/num_fixed.h"
    texts[name] = texts[name].replace('#include "adcs/att.h"', '#include "adcs/att.h"\n#include "adcs/orb.h"')
    assert upward_includes(texts) == [(name, "adcs/orb.h")]
