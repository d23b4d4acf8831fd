#!/usr/bin/env bash
# Runs the pytest suites in tests/py with the project environment. pytest's "no tests collected"
# (exit 5) counts as a failure: a suite that ran nothing has shown nothing.
set -u
cd "$(dirname "$0")/.."
.venv/bin/python -m pytest -q tests/py "$@"
rc=$?
[ "$rc" -eq 5 ] && echo "pytest collected no tests" >&2
exit "$rc"
