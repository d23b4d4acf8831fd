"""The test runners' verdicts (tools/run-pytest.sh, tools/run-unit-tests.sh,
tools/run-target-tests.sh, their parallel runs through tools/run-jobs.sh), each on a small
suite made here:

- run-pytest.sh: the tests not marked serial run on worker processes and the serial ones after
  them in a pass of their own, alone; a failing test in either pass fails the whole command
  (negative controls, one per pass), so does a suite with no test; a skip's reason is printed
  from the parallel pass too;
- run-unit-tests.sh: every binary's output comes out whole and in the order given, however the
  runs overlap; one failing binary fails the run and is named; TEST_JOBS=1 runs one at a time;
- run-target-tests.sh: an image QEMU cannot run counts as failed and fails the run;
- run-suites.sh (make test's suites side by side): each suite's output whole and in order, a
  failing suite fails the run and is named.
"""
import os
import pathlib
import shutil
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOOLS = ROOT / "tools"


def clean_env(**extra):
    """The environment without pytest's own variables (this test may run on an xdist worker)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}
    env.update(extra)
    return env


def run_pytest(d, jobs="2"):
    return subprocess.run(["bash", str(TOOLS / "run-pytest.sh"), str(d)], capture_output=True,
                          text=True, env=clean_env(PYTEST_JOBS=jobs), timeout=600)


# Two tests that take one lock without waiting (BlockingIOError when the other holds it), say
# they are running and keep it until the other is running too, or 10 s: beside each other one
# of them fails; one after the other both pass.
HOLD = '''
import fcntl, os, time, pytest
HERE = os.path.dirname(__file__)

def hold(me, other):
    with open(os.path.join(HERE, "lock"), "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        open(os.path.join(HERE, me), "w").close()
        end = time.monotonic() + 10
        while time.monotonic() < end and not os.path.exists(os.path.join(HERE, other)):
            time.sleep(0.05)
'''

PARALLEL = HOLD + '''
def test_holds_a():
    assert os.environ.get("PYTEST_XDIST_WORKER", "").startswith("gw")
    hold("a", "b")

def test_skipped():
    pytest.skip("the reason given")
'''

SERIAL = HOLD + '''
@pytest.mark.serial
def test_holds_b():
    assert "PYTEST_XDIST_WORKER" not in os.environ
    hold("b", "a")
'''


def suite(tmp_path, name, files):
    """tmp_path/NAME: this suite's conftest.py (the serial marker, the skip summary) and files."""
    d = tmp_path / name
    d.mkdir()
    shutil.copy(ROOT / "tests" / "py" / "conftest.py", d / "conftest.py")
    for f, text in files.items():
        (d / f).write_text(text)
    return d


def test_serial_tests_run_alone_after_the_parallel_pass(tmp_path):
    p = run_pytest(suite(tmp_path, "ok", {"test_a.py": PARALLEL, "test_b.py": SERIAL}))
    assert p.returncode == 0, p.stdout + p.stderr
    one, two = p.stdout.split("run-pytest: pass 2 of 2")
    # pass 1: the parallel test on a worker, the skip and its reason printed; pass 2: the
    # serial one in the runner's own process, after the other let the lock go
    assert "1 passed, 1 skipped" in one and "1 tests skipped, by reason" in one, one
    assert "the reason given" in one
    assert "1 passed, 2 deselected" in two and "skipped: none" in two, two
    assert "pass 1 exit status 0, pass 2 exit status 0" in p.stdout


def test_a_failure_in_either_pass_fails_the_run(tmp_path):
    # the parallel pass: the serial test unmarked runs beside the other and fails (the control
    # of the test above: the lock does find tests that overlap)
    unmarked = SERIAL.replace("@pytest.mark.serial\n", "").replace(
        '    assert "PYTEST_XDIST_WORKER" not in os.environ\n', "")
    p = run_pytest(suite(tmp_path, "par", {"test_a.py": PARALLEL, "test_b.py": unmarked}))
    assert p.returncode == 1, p.stdout
    assert "BlockingIOError" in p.stdout and "pass 1 exit status 1, pass 2 exit status 5" in p.stdout
    # the serial pass
    p = run_pytest(suite(tmp_path, "ser", {"test_a.py": PARALLEL, "test_b.py": SERIAL.replace(
        'hold("b", "a")', 'hold("b", "a"); assert 1 == 2')}))
    assert p.returncode == 1, p.stdout
    assert "assert 1 == 2" in p.stdout and "pass 1 exit status 0, pass 2 exit status 1" in p.stdout


def test_no_test_at_all_fails(tmp_path):
    p = run_pytest(suite(tmp_path, "none", {"test_a.py": "x = 1\n"}))
    assert p.returncode == 5 and "pytest collected no tests" in p.stderr


def test_one_pass_when_asked(tmp_path):
    """PYTEST_JOBS=1: one pass of everything, serial tests included; a failure fails it."""
    p = run_pytest(suite(tmp_path, "one", {"test_b.py": SERIAL, "test_c.py": "def test_broken():\n    assert 0\n"}),
                   jobs="1")
    assert p.returncode == 1, p.stdout
    assert "pass 1 of 2" not in p.stdout and "1 failed, 1 passed" in p.stdout


def fake_bins(tmp_path, codes):
    """Test programs: number k sleeps a little (the later ones less, so that runs overlap and
    finish out of order), prints two lines and exits with codes[k]."""
    bins = []
    for k, code in enumerate(codes):
        b = tmp_path / f"bin{k}"
        b.write_text(f"#!/bin/sh\necho start {k}\nsleep 0.{len(codes) - k}\necho end {k} >&2\nexit {code}\n")
        b.chmod(0o755)
        bins.append(str(b))
    return bins


def run_units(bins, jobs):
    return subprocess.run(["bash", str(TOOLS / "run-unit-tests.sh"), *bins], capture_output=True,
                          text=True, env=clean_env(TEST_JOBS=jobs), timeout=60)


def test_unit_runner_keeps_order_and_fails_on_one(tmp_path):
    bins = fake_bins(tmp_path, [0, 0, 0, 0, 0, 0])
    for jobs in ("1", "3"):
        p = run_units(bins, jobs)
        assert p.returncode == 0, p.stdout
        want = "".join(f"start {k}\nend {k}\n" for k in range(6))
        assert p.stdout == want + "unit test binaries: 6 passed, 0 failed\n"
    bins = fake_bins(tmp_path, [0, 0, 3, 0, 0, 0])
    p = run_units(bins, "3")
    assert p.returncode == 1
    assert f"FAILED: {bins[2]}\n" in p.stdout and p.stdout.endswith("5 passed, 1 failed\n")
    assert run_units(bins, "x").returncode != 0  # a count that is none is refused


def test_target_runner_fails_on_an_image_that_does_not_run(tmp_path):
    if shutil.which("qemu-system-arm") is None:
        raise AssertionError("qemu-system-arm missing: make setup installs it")
    bad = tmp_path / "not-an-image.elf"
    bad.write_text("no ELF here\n")
    p = subprocess.run(["bash", str(TOOLS / "run-target-tests.sh"), str(bad), str(bad)],
                       capture_output=True, text=True, env=clean_env(TEST_JOBS="2"), timeout=120)
    assert p.returncode == 1
    assert p.stdout.count(f"FAILED: {bad} (status") == 2, p.stdout
    assert p.stdout.endswith("target test images (mps2-an385): 0 passed, 2 failed\n")


def test_suites_run_side_by_side_and_one_failing_fails_all(tmp_path):
    def run(*cmds):
        return subprocess.run(["bash", str(TOOLS / "run-suites.sh"), *cmds], capture_output=True,
                              text=True, env=clean_env(), timeout=60)
    # the first suite waits for the last to have started: they do run side by side
    flag = tmp_path / "started"
    p = run(f"while [ ! -e {flag} ]; do sleep 0.05; done; echo one", "echo two", f": > {flag}; echo three")
    assert p.returncode == 0, p.stdout
    assert p.stdout.index("one\n") < p.stdout.index("two\n") < p.stdout.index("three\n")
    assert p.stdout.endswith("suites: 3 passed, 0 failed (%s" % p.stdout.rsplit("(", 1)[1])
    p = run("echo fine", "echo broken; exit 3")
    assert p.returncode == 1
    assert "FAILED: suite echo broken; exit 3 (status 3)" in p.stdout and "1 passed, 1 failed" in p.stdout
