#!/usr/bin/env bash
# Runs each cmocka test binary given on the command line; prints one summary line and fails if
# any binary failed. TEST_RUNNER, if set, is put in front of each binary (the ARM Linux build
# runs its tests under "qemu-arm -L /usr/arm-linux-gnueabihf"). TEST_JOBS binaries run at a time
# (default: the number of CPUs; tools/run-jobs.sh), each one's output printed whole, in order.
# Usage: tools/run-unit-tests.sh BIN...
set -u
. "$(dirname "$0")/run-jobs.sh"
run_one() {
    # shellcheck disable=SC2086 # TEST_RUNNER is a command line: split it
    ${TEST_RUNNER:-} "$1"
}
run_jobs run_one "$@" || exit 2
pass=0; fail=0; failed=()
for ((i = 0; i < $#; i++)); do
    t=${*:i+1:1}
    if [ "${job_rc[i]}" -eq 0 ]; then pass=$((pass + 1)); else fail=$((fail + 1)); failed+=("$t"); fi
done
for t in "${failed[@]+"${failed[@]}"}"; do echo "FAILED: $t"; done
echo "unit test binaries${TEST_RUNNER:+ (under $TEST_RUNNER)}: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
