#!/usr/bin/env bash
# Runs test suites side by side (`make test`: most of their time is single-threaded emulators
# and a few long test programs, so together they keep the cores busy where one after the other
# would not), each one's output printed whole, in the order given, as soon as it and those before
# it are done (tools/run-jobs.sh); then one line per suite and a summary. Fails if any suite
# failed, and names it. TEST_JOBS=1 runs them one after the other (and each suite's own runner
# one test at a time). Usage: tools/run-suites.sh COMMAND...   (each COMMAND a shell command line)
set -u
. "$(dirname "$0")/run-jobs.sh"
run_one() {
    local t0=$SECONDS rc
    echo "== suite: $1"
    bash -c "$1"
    rc=$?
    echo "== suite: $1: status $rc after $((SECONDS - t0)) s"
    return "$rc"
}
if [ "${TEST_JOBS:-}" = 1 ]; then run_jobs_max=1; else run_jobs_max=$#; fi
[ "$#" -gt 0 ] || { echo "run-suites: no suite given" >&2; exit 2; }
echo "run-suites: $# suites, $run_jobs_max at a time"
start=$SECONDS
run_jobs run_one "$@" || exit 2
fail=0
for ((i = 0; i < $#; i++)); do
    s=${*:i+1:1}
    if [ "${job_rc[i]}" -eq 0 ]; then echo "suite ok: $s"; else fail=$((fail + 1)); echo "FAILED: suite $s (status ${job_rc[i]})"; fi
done
echo "suites: $(($# - fail)) passed, $fail failed ($((SECONDS - start)) s)"
[ "$fail" -eq 0 ]
