#!/usr/bin/env bash
# One full control step of the flight software on the emulated Cortex-M3 (tools/bench/cases/
# adcs_step.inc): drivers (gyro, star tracker every 5th cycle, magnetometer) + core + onboard
# orbit + knowledge with gyro propagation + truncated IGRF at the flight degree + mode manager +
# B-dot (DETUMBLE) or the energy law (POINTING), fixed point and soft float; and the CPU share
# at 10 Hz on a 48 MHz core, counting one cycle per instruction (a lower bound: a Cortex-M3
# takes 1-12 cycles per instruction, QEMU models no wait states; tools/bench/README.md).
set -eu
cd "$(dirname "$0")/../.."
for set in adcs_fixed adcs_float; do
    img=build/cm3/bin/bench/$set.elf
    [ -f "$img" ] || { echo "no $img: run 'make bench'" >&2; exit 1; }
    bash tools/bench/cm3-count.sh "$img" | awk -v s="$set" '
        / instructions per call/ {
            sub(":", "", $1);
            printf "%s %s: %.0f instructions per step, %.2f %% of a 48 MHz Cortex-M3 at 10 Hz (1 cycle/instruction)\n",
                   s, $1, $2, 100 * $2 * 10 / 48e6;
        }'
done
