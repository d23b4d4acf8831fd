#!/usr/bin/env bash
# Runs every benchmark script tools/bench/NN-<name>.sh in name order. Benchmarks print figures; a slow
# machine never fails them, but a benchmark that cannot run at all does.
set -eu
cd "$(dirname "$0")/.."
for b in tools/bench/[0-9][0-9]-*.sh; do
    [ -e "$b" ] || continue
    echo "== $(basename "$b" .sh)"
    bash "$b"
done
