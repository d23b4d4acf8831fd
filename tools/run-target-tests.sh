#!/usr/bin/env bash
# Runs each Cortex-M3 test image under qemu-system-arm -M $CM3_BOARD (default mps2-an385; the
# images' board, fsw/port/mcu/board/) with semihosting (tools/cross/run-cm3.sh): the image's
# console is this script's output, its exit status QEMU's (cmocka returns the number of failed
# tests; a fault exception ends the image with status 1, see fsw/port/mcu/mcu_rt.c). An image
# that has not finished after TARGET_TEST_TIMEOUT seconds (default 300) fails. Prints one summary
# line and fails if any image failed. TEST_JOBS images run at a time (default: the number of
# CPUs; each QEMU is one thread; tools/run-jobs.sh), each one's console printed whole, in order.
# Usage: tools/run-target-tests.sh IMAGE... [-- HOST_ONLY_TEST_SOURCE...]
set -u
timeout_s=${TARGET_TEST_TIMEOUT:-300}
images=(); skipped=()
while [ "$#" -gt 0 ]; do
    if [ "$1" = "--" ]; then shift; skipped=("$@"); break; fi
    images+=("$1"); shift
done
skipped=("${skipped[@]/\/dev\/null/}")

. "$(dirname "$0")/run-jobs.sh"
run_one() {
    echo "== $1 (qemu-system-arm -M ${CM3_BOARD:-mps2-an385})"
    timeout "$timeout_s" bash tools/cross/run-cm3.sh "$1"
}
run_jobs run_one "${images[@]+"${images[@]}"}" || exit 2
pass=0; fail=0; failed=()
for ((i = 0; i < ${#images[@]}; i++)); do
    img=${images[i]} rc=${job_rc[i]}
    if [ "$rc" -eq 0 ]; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        [ "$rc" -eq 124 ] && failed+=("$img (timed out after ${timeout_s} s)") || failed+=("$img (status $rc)")
    fi
done
for s in "${skipped[@]+"${skipped[@]}"}"; do
    [ -n "$s" ] || continue
    mark=$(grep -o "ADCS_TARGET_SKIP\(_${CM3_BOARD:-mps2-an385}\)\?:.*" "$s" | head -1)
    echo "not on ${CM3_BOARD:-mps2-an385}: $s (${mark%%:*}: $(printf '%s' "${mark#*:}" | sed 's/^ *//; s/ *\*\/.*$//'))"
done
for f in "${failed[@]+"${failed[@]}"}"; do echo "FAILED: $f"; done
echo "target test images (${CM3_BOARD:-mps2-an385}): $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
