#!/usr/bin/env bash
# One full control step with the MEKF as the knowledge source on the emulated Cortex-M3
# (tools/bench/cases/adcs_mekf_step.inc): drivers (gyro, magnetometer, sun sensors) + core +
# onboard orbit + truncated IGRF + MEKF (propagation, process noise folded once a second, one
# vector a cycle, the sun's least squares on odd cycles) + Sun model and shadow test once a
# second + mode manager + law + residual-dipole step + OBC_EST, fixed point and soft float,
# in a converged steady state; the budget is 40,000 instructions (fixed); the CPU share at
# 10 Hz on a 48 MHz core, one cycle per instruction (a lower bound, tools/bench/README.md).
set -eu
cd "$(dirname "$0")/../.."
for set in adcs_mekf_fixed adcs_mekf_float; do
    img=build/cm3/bin/bench/$set.elf
    [ -f "$img" ] || { echo "no $img: run 'make bench'" >&2; exit 1; }
    bash tools/bench/cm3-count.sh "$img" | awk -v s="$set" '
        / instructions per call/ {
            sub(":", "", $1);
            printf "%s %s: %.0f instructions per step, %.2f %% of a 48 MHz Cortex-M3 at 10 Hz (1 cycle/instruction)%s\n",
                   s, $1, $2, 100 * $2 * 10 / 48e6, s ~ /fixed/ ? ($2 <= 40000 ? ", within the 40,000 budget" : ", ABOVE the 40,000 budget") : "";
        }'
done
