#!/usr/bin/env bash
# Runs each cmocka test binary given on the command line; prints one summary line and fails if
# any binary failed. Usage: tools/run-unit-tests.sh BIN...
set -u
pass=0; fail=0; failed=()
for t in "$@"; do
    if "$t"; then pass=$((pass + 1)); else fail=$((fail + 1)); failed+=("$t"); fi
done
for t in "${failed[@]+"${failed[@]}"}"; do echo "FAILED: $t"; done
echo "unit test binaries: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
