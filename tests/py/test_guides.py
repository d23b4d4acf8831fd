"""The guides' commands, run as written: every fenced block of docs/*.md marked ```sh runnable
runs, block after block of one guide in one shell each (`bash -euo pipefail`), from the
repository root as a reader runs them (after `make`), at the short durations the guides write;
what a guide writes goes to its own folder under build/ (OUTPUTS), removed before the run. A guide
fails at its first failing command, and holds no ```sh block that is not run. The three guides
run at once (their sessions mostly wait on User-Mode Linux, not on a core; only one of them
calls make). Negative controls: a guide with a broken command fails and the blocks after it do
not run, a failure inside a pipeline or before the last line fails, an unmarked sh block is
found."""

import concurrent.futures
import os
import re
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GUIDES = ["docs/your-satellite.md", "docs/integration.md", "docs/hil.md"]
OUTPUTS = {"docs/your-satellite.md": ["build/my-sat"], "docs/integration.md": [],
           "docs/hil.md": ["build/hil-guide"]}
TIMEOUT_S = 600

FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.M | re.S)


def blocks(text):
    """[(info string, body)] of every fenced block."""
    return [(m.group(1).strip(), m.group(2)) for m in FENCE.finditer(text)]


def runnable(text):
    return [body for info, body in blocks(text) if info.split() == ["sh", "runnable"]]


def unrun_sh(text):
    """sh blocks that the runner would not run (a command in a guide that no test runs)."""
    return [body for info, body in blocks(text)
            if info.split()[:1] in (["sh"], ["bash"], ["shell"]) and info.split() != ["sh", "runnable"]]


def run_guide(text, cwd):
    """Runs the runnable blocks in order; returns (ok, index of the failing block or None, log)."""
    log = []
    for i, body in enumerate(runnable(text)):
        p = subprocess.run(["bash", "-euo", "pipefail", "-c", body], cwd=cwd, capture_output=True,
                           text=True, timeout=TIMEOUT_S)
        log.append(f"--- block {i} (exit {p.returncode})\n{body}\n{p.stdout[-3000:]}{p.stderr[-3000:]}")
        if p.returncode != 0:
            return False, i, "\n".join(log)
    return True, None, "\n".join(log)


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
        return f.read()


@pytest.fixture(scope="module")
def results():
    def one(g):
        for d in OUTPUTS[g]:
            shutil.rmtree(os.path.join(ROOT, d), ignore_errors=True)
        return run_guide(read(g), ROOT)
    with concurrent.futures.ThreadPoolExecutor(len(GUIDES)) as ex:
        return dict(zip(GUIDES, ex.map(one, GUIDES)))


@pytest.mark.parametrize("guide", GUIDES)
def test_guide_commands_pass(results, guide):
    assert len(runnable(read(guide))) >= 2, guide
    ok, failed, log = results[guide]
    assert ok, f"{guide}: block {failed} failed\n{log}"


@pytest.mark.parametrize("guide", GUIDES)
def test_every_sh_block_of_a_guide_is_run(guide):
    assert unrun_sh(read(guide)) == [], guide


def test_the_front_page_links_each_guide():
    front = read("README.md")
    for g in GUIDES:
        assert f"]({g})" in front, g


def test_every_output_folder_is_under_build_and_named_in_its_guide():
    for g in GUIDES:
        for d in OUTPUTS[g]:
            assert d.startswith("build/") and d in read(g), (g, d)


def test_negative_control_a_broken_command_fails_its_guide(tmp_path):
    bad = (f"# g\n\n```sh runnable\necho one > {tmp_path}/one.txt\n```\n\ntext\n\n"
           "```sh runnable\nbuild/host/bin/adcs-sil --no-such-option\n```\n\n"
           f"```sh runnable\necho three > {tmp_path}/three.txt\n```\n")
    ok, failed, log = run_guide(bad, ROOT)
    assert not ok and failed == 1 and "unknown option --no-such-option" in log, log
    assert (tmp_path / "one.txt").exists() and not (tmp_path / "three.txt").exists()


def test_negative_control_a_failure_inside_a_pipeline_or_a_line_fails():
    for body in ["false | cat", "ls no-such-file\necho after", "grep -q absent-from-it README.md"]:
        ok, failed, _ = run_guide(f"```sh runnable\n{body}\n```\n", ROOT)
        assert not ok and failed == 0, body


def test_negative_control_an_unmarked_sh_block_is_found():
    assert unrun_sh("```sh\nmake\n```\n```sh runnable\nls\n```\n```text\nout\n```\n") == ["make\n"]
    assert len(runnable("```sh\nmake\n```\n```sh runnable\nls\n```\n")) == 1
