"""tools/typed_figures.py: the folder READMEs of fsw/, sim/ and tools/ hold no more typed
measurement figures (outside tools/figures.py blocks) than the ratchet allows, and the ratchet
is not above what they hold. Negative controls on a scratch copy: a typed figure added to a
README fails the check with the README named, the same figure inside a block does not, and a
ratchet left above a README's count asks to be lowered."""
import os
import shutil
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "typed_figures.py")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import typed_figures  # noqa: E402


def run(*args, root=ROOT):
    return subprocess.run([sys.executable, TOOL, "--root", str(root), *args],
                          capture_output=True, text=True, timeout=60)


def test_readmes_at_their_ratchet():
    p = run("--list")
    print(p.stdout)
    assert p.returncode == 0, p.stdout + p.stderr
    found = typed_figures.count()
    assert set(found) >= {"fsw/adcs/README.md", "fsw/igrf/README.md", "sim/README.md",
                          "tools/bench/README.md"}
    assert "fsw/ctrl/README.md" not in found


def scratch(tmp_path):
    for rel in typed_figures.readmes():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(os.path.join(ROOT, rel), tmp_path / rel)
    (tmp_path / "tools").mkdir(exist_ok=True)
    shutil.copy(typed_figures.RATCHET, tmp_path / "tools" / "typed-figures-ratchet.txt")
    return tmp_path


FIGURE = "The whole step took 25,441 instructions, measured on the Cortex-M3.\n"


def test_a_typed_figure_fails_and_a_block_does_not(tmp_path):
    root = scratch(tmp_path)
    assert run(root=root).returncode == 0
    readme = root / "sim" / "README.md"
    original = readme.read_text()
    readme.write_text(original + "\n" + FIGURE)
    p = run(root=root)
    assert p.returncode == 1 and "sim/README.md:" in p.stderr and "allowed" in p.stderr
    # the same sentence as a table row under a result header
    readme.write_text(original + "\n| step | instructions |\n|---|---:|\n| POINTING | 25,441 |\n")
    assert run(root=root).returncode == 1
    # inside a figure block (written from a run) it is no typed figure
    readme.write_text(original + "\n<!-- fig:x -->\n" + FIGURE + "<!-- /fig -->\n")
    assert run(root=root).returncode == 0
    # nor in inline code or a code fence
    readme.write_text(original + "\n```\n" + FIGURE + "```\n")
    assert run(root=root).returncode == 0


def test_a_ratchet_above_the_count_asks_to_be_lowered(tmp_path):
    root = scratch(tmp_path)
    rel = "tools/bench/README.md"
    n = len(typed_figures.count()[rel])
    assert n > 0
    path = root / "tools" / "typed-figures-ratchet.txt"
    text = path.read_text()
    path.write_text(text.replace(f"{rel} {n}\n", f"{rel} {n + 1}\n"))
    p = run(root=root)
    assert p.returncode == 2 and f"{rel}: {n} typed figure lines, the ratchet allows {n + 1}" \
        in p.stderr


def test_parameters_are_not_figures():
    """What the heuristic must leave alone: a key's range, a default, a budget."""
    for line in ("| `mag_bias_nT` | constant bias [nT] | each component within +-20,000 nT |",
                 "the core's 100 ms cycle with a 70 ms pulse",
                 "flash / RAM against 64 / 16 KiB"):
        assert typed_figures.typed_lines(line + "\n") == [], line
