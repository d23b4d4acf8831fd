#!/usr/bin/env bash
# Host nanoseconds per call for every bench set (tools/bench/cases/*.c): the same cases as the
# Cortex-M3 counts, built for this machine with the host compiler (-O2), best of several runs.
# Wall-clock figures on a shared machine: indicative only, never a pass/fail criterion.
# Writes build/results/host-ns.json (tools/figures.py).
set -eu
cd "$(dirname "$0")/../.."
shopt -s nullglob
progs=(build/host/bin/bench/*)
[ "${#progs[@]}" -gt 0 ] || { echo "no host bench programs: run 'make bench'" >&2; exit 1; }
echo "host: $(uname -m), $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //')"
for p in "${progs[@]}"; do
    echo "-- $(basename "$p")"
    out=$("$p")
    printf '%s\n' "$out"
    mapfile -t pairs < <(printf '%s\n' "$out" | awk -v s="$(basename "$p")" '
        $3 == "ns" { c = $1; sub(":$", "", c); print s "__" c "=" $2 }')
    [ "${#pairs[@]}" -eq 0 ] || .venv/bin/python tools/figures.py record host-ns "${pairs[@]}" >/dev/null
done
