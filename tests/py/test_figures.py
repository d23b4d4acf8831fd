"""tools/figures.py: the READMEs' figure blocks are what figures.json renders (drift fails
`make test`), and the check sees a changed value, a hand-edited README, a lost end marker and
a block without a figure (negative controls on a copy of the repository's files)."""
import json
import re
import os
import shutil
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "figures.py")


def figures(*args, root=ROOT, figs=None, timeout=60):
    cmd = [sys.executable, TOOL, "--root", str(root),
           "--figures", str(figs or os.path.join(root, "figures.json")), *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def test_readmes_agree_with_figures():
    p = figures("--check")
    assert p.returncode == 0, p.stderr


def copy(tmp_path):
    """The READMEs with figure blocks and figures.json in a scratch root (no git there: files
    found by walking)."""
    for rel in subprocess.run(["git", "-C", ROOT, "ls-files", "*.md"], capture_output=True,
                              text=True, check=True).stdout.split():
        with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
            if "<!-- fig:" not in f.read():
                continue
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(os.path.join(ROOT, rel), tmp_path / rel)
    shutil.copy(os.path.join(ROOT, "figures.json"), tmp_path / "figures.json")
    figs = json.loads((tmp_path / "figures.json").read_text())
    return figs, tmp_path / "README.md"


def test_check_sees_drift(tmp_path):
    figs, readme = copy(tmp_path)
    assert figures("--check", root=tmp_path).returncode == 0
    original = readme.read_text()
    # a measured value changed in figures.json: the README is now stale
    v = figs["figures"]["top-figures"]["values"]
    v["lib_flash_B"] += 4
    (tmp_path / "figures.json").write_text(json.dumps(figs))
    p = figures("--check", root=tmp_path)
    assert p.returncode == 1 and "README.md: differs from figures.json" in p.stderr
    assert f"{v['lib_flash_B']} B / " in p.stderr  # the diff shows the value
    # render brings it back in line
    assert figures("render", root=tmp_path).returncode == 0
    assert figures("--check", root=tmp_path).returncode == 0
    assert f"{v['lib_flash_B']} B / " in readme.read_text()
    # a number edited by hand in a block
    v["lib_flash_B"] -= 4
    (tmp_path / "figures.json").write_text(json.dumps(figs))
    m = re.search(r"\((\d+) B stack; budget 500", original)
    assert m, "the propagation's stack figure is in the README"
    edited = int(m.group(1)) + 9
    readme.write_text(original.replace(m.group(0), f"({edited} B stack; budget 500"))
    p = figures("--check", root=tmp_path)
    assert p.returncode == 1 and f"{edited} B stack" in p.stderr
    # an end marker lost, and a block that no figure writes
    readme.write_text(original.replace("<!-- /fig -->", "", 1))
    assert "without its" in figures("--check", root=tmp_path).stderr
    readme.write_text(original + "\n<!-- fig:nobody -->\nx\n<!-- /fig -->\n")
    assert "fig:nobody has no figure" in figures("--check", root=tmp_path).stderr
    readme.write_text(original)
    del figs["figures"]["igrf-agreement"]
    (tmp_path / "figures.json").write_text(json.dumps(figs))
    assert "fig:igrf-agreement has no figure" in figures("--check", root=tmp_path).stderr


def test_update_takes_results(tmp_path):
    figs, readme = copy(tmp_path)
    res = tmp_path / "results"
    res.mkdir()
    (res / "cm3-size.json").write_text(json.dumps({"values": {"image_flash_B": 12345}}))
    (res / "igrf-agreement.json").write_text(json.dumps({"values": {"fixed_vs_double_nT": 7.5}}))
    p = figures("update", "--results", str(res), root=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "12345 B / " in readme.read_text()
    assert "plant max 7.5 nT" in (tmp_path / "docs" / "parts.md").read_text()
    assert figures("--check", root=tmp_path).returncode == 0
    # values not measured keep their committed value
    new = json.loads((tmp_path / "figures.json").read_text())["figures"]
    assert new["top-figures"]["values"]["lib_flash_B"] == \
        figs["figures"]["top-figures"]["values"]["lib_flash_B"]


def test_record_cli(tmp_path):
    p = subprocess.run([sys.executable, TOOL, "record", "x", "a=1", "b=2.5", "c=word",
                        "--results", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "x.json").read_text())
    assert data["values"] == {"a": 1, "b": 2.5, "c": "word"} and data["recorded_at"]


def test_ranges_widen_once_per_recorded_run(tmp_path):
    """A figure's "ranges" key (an absolute wall time): update keeps its min, max and count
    over recorded runs, counting a run once however often update takes it in."""
    figs = {"figures": {"t": {"template": "{wall_s_min:.0f}-{wall_s_max:.0f} s ({wall_s_n})",
                              "values": {"wall_s": 300, "wall_s_min": 193, "wall_s_max": 382,
                                         "wall_s_n": 2}, "ranges": ["wall_s"]}}}
    path, res = tmp_path / "figures.json", tmp_path / "results"
    path.write_text(json.dumps(figs))
    run = lambda *a: subprocess.run([sys.executable, TOOL, "--figures", str(path), "--root",  # noqa
                                     str(tmp_path), *a],
                                    capture_output=True, text=True, cwd=tmp_path)
    assert run("record", "t", "wall_s=150", "--results", str(res)).returncode == 0
    for _ in range(2):
        run("update", "--results", str(res))
    v = json.loads(path.read_text())["figures"]["t"]["values"]
    assert (v["wall_s"], v["wall_s_min"], v["wall_s_max"], v["wall_s_n"]) == (150, 150, 382, 3)
    assert run("record", "t", "wall_s=400", "--results", str(res)).returncode == 0
    run("update", "--results", str(res))
    v = json.loads(path.read_text())["figures"]["t"]["values"]
    assert (v["wall_s_min"], v["wall_s_max"], v["wall_s_n"]) == (150, 400, 4)


def test_deterministic_figures_reproduce():
    """make test reruns every deterministic measurement of figures.json (instruction counts,
    sizes, the seeded MEKF runs) and fails if a value differs from the committed one, so from
    the README (test_readmes_agree_with_figures)."""
    figs = json.load(open(os.path.join(ROOT, "figures.json"), encoding="utf-8"))
    det = sorted(n for n, f in figs["figures"].items()
                 if any(m.get("deterministic") for m in f.get("measure", [])))
    print("deterministic figures:", det)
    assert {"top-figures", "mekf"} <= set(det)
    # every QEMU count and size again (35 s alone at a load of 15; more beside other tests)
    p = figures("verify", timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "every deterministic figure reproduced" in p.stdout


def test_verify_sees_a_value_no_run_gives(tmp_path):
    """Negative control: a committed value that the rerun does not reproduce (the NEES count
    one epoch better, an instruction count 1.5x lower) fails verify, the value named."""
    figs = json.load(open(os.path.join(ROOT, "figures.json"), encoding="utf-8"))
    figs["figures"]["mekf"]["values"]["nees_in"] += 1
    figs["figures"]["top-figures"]["values"]["prop_fixed_exp"] /= 1.5
    path = tmp_path / "figures.json"
    path.write_text(json.dumps(figs), encoding="utf-8")
    p = subprocess.run([sys.executable, TOOL, "--figures", str(path), "verify", "mekf",
                        "top-figures"], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "differs from figures.json: mekf.nees_in:" in p.stderr
    assert "differs from figures.json: top-figures.prop_fixed_exp:" in p.stderr
