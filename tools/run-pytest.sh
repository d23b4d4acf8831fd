#!/usr/bin/env bash
# Runs the pytest suites in tests/py with the project environment. pytest's "no tests collected"
# (exit 5) counts as a failure: a suite that ran nothing has shown nothing.
set -u
cd "$(dirname "$0")/.."
# every suite, unless the arguments name files or directories (then only those)
paths=tests/py
for a in "$@"; do
    case "$a" in -*) ;; *) [ -e "${a%%::*}" ] && paths= ;; esac
done
.venv/bin/python -m pytest -q --durations=25 $paths "$@"
rc=$?
[ "$rc" -eq 5 ] && echo "pytest collected no tests" >&2
exit "$rc"
