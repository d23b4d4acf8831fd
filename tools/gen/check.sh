#!/usr/bin/env bash
# Are generated files up to date with their sources? (tools/gen/stamp.py describes the stamp.)
#
#   tools/gen/check.sh INPUT... -- OUTPUT...      (run from the repository root)
#
# Recomputes "adcs-gen: INPUT@sha256:HEX ...;" from the inputs' content and looks for it in
# every output. Exit status 0: every output carries it; 1: some output is missing or stale
# (named on stderr); 2: usage, or an input is missing. Cheap (one sha256sum per input, one grep
# per output): the Makefile runs it on every build.
set -u
inputs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do inputs+=("$1"); shift; done
[ $# -gt 1 ] && [ "${#inputs[@]}" -gt 0 ] || { echo "usage: $0 INPUT... -- OUTPUT..." >&2; exit 2; }
shift
line="adcs-gen:"
for i in "${inputs[@]}"; do
    [ -r "$i" ] || { echo "gen check: input $i missing" >&2; exit 2; }
    h=$(sha256sum "$i") || exit 2
    line+=" $i@sha256:${h%% *}"
done
line+=";"
rc=0
for o in "$@"; do
    if [ ! -f "$o" ] || ! grep -qF -- "$line" "$o"; then
        echo "gen check: $o is not generated from the current ${inputs[*]}" >&2
        rc=1
    fi
done
exit "$rc"
