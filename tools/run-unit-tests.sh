#!/usr/bin/env bash
# Runs each cmocka test binary given on the command line; prints one summary line and fails if
# any binary failed. TEST_RUNNER, if set, is put in front of each binary (the ARM Linux build
# runs its tests under "qemu-arm -L /usr/arm-linux-gnueabihf"). Usage: tools/run-unit-tests.sh BIN...
set -u
pass=0; fail=0; failed=()
for t in "$@"; do
    # shellcheck disable=SC2086 # TEST_RUNNER is a command line: split it
    if ${TEST_RUNNER:-} "$t"; then pass=$((pass + 1)); else fail=$((fail + 1)); failed+=("$t"); fi
done
for t in "${failed[@]+"${failed[@]}"}"; do echo "FAILED: $t"; done
echo "unit test binaries${TEST_RUNNER:+ (under $TEST_RUNNER)}: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
