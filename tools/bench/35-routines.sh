#!/usr/bin/env bash
# Cost of the flight routines on the Cortex-M3, fixed point against the soft-float build of the
# same source: instructions per call, stack high-water mark, flash (tools/bench/routines.py;
# the budgets that make target-test asserts are tools/bench/budgets.txt).
set -eu
cd "$(dirname "$0")/../.."
python3 tools/bench/routines.py
