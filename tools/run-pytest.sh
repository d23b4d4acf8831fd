#!/usr/bin/env bash
# Runs the pytest suites in tests/py with the project environment, in two passes: the tests
# marked serial (they measure wall-clock time, or change the shared tree: tests/py/conftest.py
# says which and why) alone, one at a time, and every other test on PYTEST_JOBS processes
# (pytest-xdist, default: the number of CPUs; each file's tests stay on one process, so a
# module's fixtures run once). PYTEST_JOBS=1, -s/--capture=no, --pdb, --trace or -m: one plain
# pass of everything selected. The run fails if either pass fails; pytest's "no tests collected"
# (exit 5) counts as a failure when neither pass ran a test: a suite that ran nothing has shown
# nothing. Each pass prints its slowest tests and its skips (conftest.py).
set -u
cd "$(dirname "$0")/.."
# every suite, unless the arguments name files or directories (then only those)
paths=tests/py
jobs=${PYTEST_JOBS:-$(nproc 2>/dev/null || echo 1)}
for a in "$@"; do
    case "$a" in
        -s|--capture=no|--pdb|--trace|-m|-m*) jobs=1 ;;
        -*) ;;
        *) [ -e "${a%%::*}" ] && paths= ;;
    esac
done
pytest=(.venv/bin/python -m pytest -q --durations=25)
if [ "$jobs" -le 1 ] 2>/dev/null; then
    "${pytest[@]}" $paths "$@"
    rc=$?
else
    .venv/bin/python -c "import xdist" 2>/dev/null \
        || { echo "run-pytest: pytest-xdist missing from .venv (requirements.txt; make setup)" >&2; exit 4; }
    echo "run-pytest: pass 1 of 2: the tests not marked serial, on $jobs processes"
    "${pytest[@]}" -n "$jobs" --dist loadfile -m "not serial" $paths "$@"
    rc1=$?
    echo "run-pytest: pass 2 of 2: the tests marked serial, one at a time"
    "${pytest[@]}" -m serial $paths "$@"
    rc2=$?
    echo "run-pytest: pass 1 exit status $rc1, pass 2 exit status $rc2"
    # the first real failure decides; 5 (nothing collected) only if both passes had nothing
    rc=0
    for r in "$rc1" "$rc2"; do
        [ "$r" -eq 0 ] || [ "$r" -eq 5 ] || { rc=$r; break; }
    done
    [ "$rc" -eq 0 ] && [ "$rc1" -eq 5 ] && [ "$rc2" -eq 5 ] && rc=5
fi
[ "$rc" -eq 5 ] && echo "pytest collected no tests" >&2
exit "$rc"
