"""pytest configuration of tests/py: the run's summary says how many tests were skipped and
why, one line per reason, so that a skip is never silent (ADCS_ALLOW_NO_VCAN=1 skips the
tests that need the bus knowingly; this is where the run says how many that was).

The marker "serial": tools/run-pytest.sh runs the tests not marked so on several processes
(pytest-xdist, a file's tests on one process), then the serial ones alone, one at a time. A test
is serial when it
- holds something to wall-clock time (a real-time session's budgets, jitter or deadline misses,
  a latency, a speed), which another process on the same cores would change; or
- changes or builds in the shared tree (a file put into fsw/, `make` in the checkout), which a
  test running beside it would see half done.
Everything else must be able to run beside any other test: outputs under tmp_path, or under
build/ with names no other file's tests write."""

from collections import Counter


def _reason(report) -> str:
    lr = report.longrepr
    if isinstance(lr, tuple) and len(lr) == 3:
        return str(lr[2]).removeprefix("Skipped: ")
    return str(lr)


def pytest_configure(config):
    config.addinivalue_line("markers", "serial: run alone, after the parallel pass "
                            "(tools/run-pytest.sh; tests/py/conftest.py says when a test is)")


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    skipped = terminalreporter.stats.get("skipped", [])
    if not skipped:
        terminalreporter.write_line("skipped: none")
        return
    reasons = Counter(_reason(r) for r in skipped)
    terminalreporter.write_sep("=", f"{len(skipped)} tests skipped, by reason")
    for reason, n in reasons.most_common():
        terminalreporter.write_line(f"{n:5d}  {reason}")
