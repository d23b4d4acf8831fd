# Sourced by tools/run-unit-tests.sh and tools/run-target-tests.sh (not run on its own).
# run_jobs FUNC ITEM...: runs "FUNC ITEM" for every item, TEST_JOBS of them at a time (default:
# the number of CPUs; TEST_JOBS=1 runs them one after the other; a caller may set the shell
# variable run_jobs_max instead, which its children do not see). Each one's output (standard
# output and error together) is printed whole, in the items' order, as soon as it and every item
# before it have finished, so parallel runs never interleave. Afterwards the array job_rc holds
# each item's exit status, in the items' order.
run_jobs() {
    local fn=$1; shift
    local items=("$@") n=$# jobs=${run_jobs_max:-${TEST_JOBS:-$(nproc 2>/dev/null || echo 1)}}
    local dir i running=0 shown=0
    [ "$jobs" -ge 1 ] 2>/dev/null || { echo "run_jobs: $jobs jobs at a time is not a count (TEST_JOBS)" >&2; return 2; }
    dir=$(mktemp -d "${TMPDIR:-/tmp}/run-jobs.XXXXXX") || return 2
    job_rc=()
    _run_jobs_flush() {
        while [ "$shown" -lt "$n" ] && [ -e "$dir/$shown.rc" ]; do
            cat "$dir/$shown.out"
            job_rc[shown]=$(cat "$dir/$shown.rc")
            shown=$((shown + 1))
        done
    }
    for ((i = 0; i < n; i++)); do
        while [ "$running" -ge "$jobs" ]; do
            wait -n
            running=$((running - 1))
            _run_jobs_flush
        done
        # the status goes to a temporary name first: a .rc file is never half-written
        ( "$fn" "${items[i]}" >"$dir/$i.out" 2>&1; echo $? >"$dir/$i.tmp"; mv "$dir/$i.tmp" "$dir/$i.rc" ) &
        running=$((running + 1))
    done
    while [ "$running" -gt 0 ]; do
        wait -n
        running=$((running - 1))
        _run_jobs_flush
    done
    wait
    _run_jobs_flush
    rm -rf "$dir"
    [ "$shown" -eq "$n" ] || { echo "run_jobs: $((n - shown)) of $n items left no status" >&2; return 2; }
}
