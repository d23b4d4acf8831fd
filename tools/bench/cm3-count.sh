#!/usr/bin/env bash
# Instructions per call of each case of a Cortex-M3 bench image (tools/bench/harness/bench.h).
# Usage: tools/bench/cm3-count.sh build/cm3/bin/bench/<set>.elf
#
# Method: the image runs under qemu-system-arm -icount shift=0, where every executed instruction
# advances the virtual clock by exactly 2^0 = 1 ns (align=off, sleep=off: nothing else moves it),
# and reads the Cortex-M3 SysTick timer, which counts that clock at the board's 25 MHz: one tick
# is 40 instructions. For each case the image prints the ticks of N calls and of N calls of an
# empty function; instructions per call = (ticks - base) x (1e9 / hz) / 2^shift / N. A tick is
# read with up to one tick of truncation at each end, so the figure is good to +-2 x 40 / N
# instructions (N = 2000: +-0.04), and it is the same on every run on every host.
# The image measures two loops of known length first (bench_calib_cm3.S: 2001 and 3001
# instructions per call); this script fails if either comes out wrong, so a figure it prints
# has been counted by a harness that was just shown to count right.
# The image also reports the stack one call used (bench_cm3.c: painted stack, high-water mark).
# Instructions are not cycles: a Cortex-M3 spends 1 to 12 cycles on one (loads 2, taken
# branches 2-4, UMULL 3-5, divides 2-12) and QEMU models no pipeline or wait states.
set -eu
[ "$#" -eq 1 ] || { echo "usage: $0 IMAGE.elf" >&2; exit 2; }
img=$(realpath "$1")
cd "$(dirname "$0")/../.."
shift_ns=0
out=$(timeout 120 bash tools/cross/run-cm3.sh "$img" -icount shift=$shift_ns,align=off,sleep=off) || { echo "cm3-count: $img failed" >&2; printf '%s\n' "$out" >&2; exit 1; }

printf '%s\n' "$out" | awk -v shift_ns="$shift_ns" -v img="$img" '
    $1 == "bench" && $4 == "overflow" { printf "cm3-count: %s: %s: measurement longer than SysTick range, lower its calls\n", img, $2 > "/dev/stderr"; bad = 1; next }
    $1 == "bench" {
        name = $2; n = $4; ticks = $6; base = $8; hz = $10
        ins = (ticks - base) * (1e9 / hz) / (2 ^ shift_ns) / n
        if (name == "calib_loop2" || name == "calib_loop3") {
            want = (name == "calib_loop2") ? 2001 : 3001
            if (ins < want - 0.05 || ins > want + 0.05) {
                printf "cm3-count: %s: calibration %s counted %.2f instructions, expected %d\n", img, name, ins, want > "/dev/stderr"
                bad = 1
            }
            calib++
            next
        }
        stack = ($11 == "stack") ? sprintf(", %d B stack", $12) : ($11 == "stack_min") ? sprintf(", >= %d B stack", $12) : ""
        printf "%s: %.1f instructions per call%s (Cortex-M3, QEMU -icount, %d calls)\n", name, ins, stack, n
        cases++
    }
    END {
        if (calib != 2) { printf "cm3-count: %s: calibration lines missing\n", img > "/dev/stderr"; bad = 1 }
        if (cases == 0) { printf "cm3-count: %s: no case measured\n", img > "/dev/stderr"; bad = 1 }
        exit bad
    }'
