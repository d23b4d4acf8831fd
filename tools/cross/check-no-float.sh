#!/usr/bin/env bash
# The fixed-point build's guarantee: no floating point reaches the Cortex-M3 (no FPU) image.
# Fails, naming the object and the symbol, if any archive, object or linked image given holds or
# references a soft-float helper of the compiler run time, or (with --libm) calls into libm.
#
#   soft-float helpers: the Arm EABI ones (__aeabi_fadd, __aeabi_dmul, __aeabi_i2f, __aeabi_f2iz,
#     __aeabi_cdcmple, __aeabi_ul2d, __aeabi_h2f, ...) and GCC's generic names (__addsf3,
#     __muldf3, __floatsisf, __fixdfsi, __extendsfdf2, __truncdfsf2, __eqsf2, __mulsc3, ...):
#     every libgcc routine whose name carries a floating mode (sf df hf sc dc); the integer
#     helpers (__aeabi_ldivmod, __aeabi_lmul, __clzsi2, __udivmoddi4, ...) carry none and pass.
#   libm: a symbol that the given libm.a defines and that one of the files leaves undefined.
#
# nm sees defined and undefined symbols, so an archive member that merely calls a helper is
# caught before any link. Usage: check-no-float.sh [--libm LIBM_A] FILE...   (NM=... selects nm)
set -eu
NM=${NM:-arm-none-eabi-nm}
# The Cortex-M3 objects are fat LTO objects: named as ELF, nm reads their machine code's symbols,
# not the LTO plugin's view of the intermediate code (which calls no helper yet).
NM="$NM --target=elf32-littlearm"
libm=
if [ "${1:-}" = "--libm" ]; then libm=$2; shift 2; fi
[ "$#" -gt 0 ] || { echo "usage: $0 [--libm LIBM_A] FILE..." >&2; exit 2; }

# One ERE per helper family, anchored on the whole symbol name. GCC's mode letters: sf/df float
# and double, hf half, sc/dc complex; tf/xf do not occur on Arm and would match innocent newlib
# names (__dprintf). Checked against every symbol of libgcc, libc, libm and librdimon of this
# multilib: it matches exactly libgcc's floating routines.
float_re='^(__aeabi_(c?[fd]|u?[il]2[fd]|h2f|f2h|d2h)[a-z0-9_]*'
float_re+='|__[a-z]+(sf|df|hf|sc|dc)(si|di|ti|sf|df|hf)?[0-9]*'
float_re+='|__gnu_[a-z0-9_]*(sf|df|h2f|f2h|d2h|float2h)[a-z0-9_]*)$'

# "file[:member] symbol" for every symbol of every file (nm -A prefixes the file name).
# nm must succeed on every file: a missing file is an error, never an empty (passing) list.
for f in "$@"; do [ -f "$f" ] || { echo "no-float check: $f: no such file" >&2; exit 2; }; done
raw=$($NM -A "$@" 2>/dev/null) || { echo "no-float check: $NM failed on $*" >&2; exit 2; }
syms=$(printf '%s\n' "$raw" | awk 'NF >= 2 { f = $1; sub(/:[0-9a-f]*$/, "", f); print f, $NF }')
bad=$(printf '%s\n' "$syms" | awk -v re="$float_re" '$2 ~ re' | sort -u)

if [ -n "$libm" ]; then
    [ -f "$libm" ] || { echo "no-float check: $libm: no such file" >&2; exit 2; }
    libm_syms=$($NM --defined-only "$libm" 2>/dev/null | awk 'NF == 3 && $2 ~ /[TW]/ { print $3 }' | sort -u)
    [ -n "$libm_syms" ] || { echo "no-float check: no symbols in $libm" >&2; exit 2; }
    undef=$($NM -A -u "$@" 2>/dev/null | awk 'NF >= 2 { f = $1; sub(/:$/, "", f); print f, $NF }')
    libm_bad=$(printf '%s\n' "$undef" | awk 'NR == FNR { m[$1] = 1; next } ($2 in m) { print $0 " (libm)" }' \
        <(printf '%s\n' "$libm_syms") - | sort -u)
    bad=$(printf '%s\n%s\n' "$bad" "$libm_bad" | sed '/^$/d')
fi

if [ -n "$bad" ]; then
    echo "no-float check FAILED: floating point in the fixed-point build:" >&2
    printf '%s\n' "$bad" | sed 's/^/  /' >&2
    exit 1
fi
echo "no-float check: no soft-float helper${libm:+, no libm} in $*"
