#!/usr/bin/env bash
# Code per number system lives in the layer only (fsw/num/README.md, CONTRIBUTING.md "The
# number-system rule"): a C file named for a number system (*_fixed.c, *_float.c) anywhere in
# fsw/ outside fsw/num/ fails, and so does a C file in a folder of fsw/num/ other than fixed/ and
# float/ (the Makefile would compile it into neither library) or one at fsw/num/'s top with the
# name of a file of fixed/ or float/ (the top holds what both share: the common library's).
#
#   tools/check/fsw-one-layer.sh [ROOT [ALLOW]]
#
# ROOT is the tree to read (default: this repository), ALLOW the allow-list (default
# tools/check/fsw-one-layer-allow.txt of this repository): the per-number-system files that
# exist today and are to go, one path relative to ROOT per line (# starts a comment). An
# allow-listed file that no longer exists also fails, so that the entry is deleted with it and
# the name cannot come back. The generated IGRF tables (fsw/igrf/gen/igrf_tab_*_{fixed,float}.c,
# tools/igrf_gen.py: data in each format, held to their generator by make gen-check) are not
# code and are not counted.
# Exit status: 0 clean, 1 an offender or a stale entry (one line each on stderr), 2 usage.
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
root=${1:-$here}
allow=${2:-$here/tools/check/fsw-one-layer-allow.txt}
[ $# -le 2 ] && [ -d "$root/fsw" ] && [ -r "$allow" ] ||
    { echo "usage: $0 [ROOT [ALLOW]] (ROOT/fsw a directory, ALLOW readable)" >&2; exit 2; }
allowed=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' "$allow" | sort -u)
found=$(cd "$root" && find fsw -type f \( -name '*_fixed.c' -o -name '*_float.c' \) \
            ! -path 'fsw/num/*' ! -path 'fsw/igrf/gen/igrf_tab_*' | sort)
bad=0
for f in $(comm -23 <(printf '%s\n' "$found" | sed '/^$/d') <(printf '%s\n' "$allowed")); do
    echo "fsw one-layer check: $f is a per-number-system file outside fsw/num/ (move its" \
         "arithmetic into the layer, write the rest once as _num.c)" >&2
    bad=1
done
for f in $(comm -13 <(printf '%s\n' "$found" | sed '/^$/d') <(printf '%s\n' "$allowed")); do
    echo "fsw one-layer check: $allow names $f, which is gone: delete the entry" >&2
    bad=1
done
# fsw/num/*.c beside fixed/ and float/: routines the same in both number systems (integer
# only, into the common library); a name the two sides use there would be a third copy.
for f in $(cd "$root" && find fsw/num -mindepth 2 -type f -name '*.c' ! -path 'fsw/num/fixed/*' \
               ! -path 'fsw/num/float/*' 2>/dev/null | sort); do
    echo "fsw one-layer check: $f is in fsw/num/ but in neither fixed/ nor float/" >&2
    bad=1
done
for f in $(cd "$root" && find fsw/num -maxdepth 1 -type f -name '*.c' 2>/dev/null | sort); do
    n=$(basename "$f")
    if [ -e "$root/fsw/num/fixed/$n" ] || [ -e "$root/fsw/num/float/$n" ]; then
        echo "fsw one-layer check: $f has the name of a file of fixed/ or float/ (a routine" \
             "common to both is not a third copy of theirs)" >&2
        bad=1
    fi
done
[ $bad -eq 0 ] && echo "fsw one-layer check: no per-number-system C file outside fsw/num/" \
    "but the $(printf '%s\n' "$allowed" | sed '/^$/d' | wc -l) allowed, each to go"
exit $bad
