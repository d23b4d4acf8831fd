#!/usr/bin/env bash
# Flash and RAM of the fixed-point flight software on Cortex-M3 (arm-none-eabi-size):
# - the fixed flight library: every member of libadcs_fsw_fixed.a and libadcs_fsw_common.a,
#   i.e. all fixed-point routines whether an application uses them or not;
# - the flight image build/cm3/bin/adcs-fsw-fixed.elf as linked (only what it calls, plus
#   start-up and the C library's exit path).
# flash = text + data (initial values of .data live in flash), RAM = data + bss; the stack is not
# included (the image's linker script reserves it separately).
# Writes build/results/cm3-size.json (tools/figures.py).
set -eu
cd "$(dirname "$0")/../.."
libs=(build/cm3/lib/libadcs_fsw_fixed.a build/cm3/lib/libadcs_fsw_common.a)
img=build/cm3/bin/adcs-fsw-fixed.elf
for f in "${libs[@]}" "$img"; do
    [ -f "$f" ] || { echo "$f missing: run 'make bench'" >&2; exit 1; }
done
sizes() { # prints "text data bss" summed over the given files (archives: all members)
    arm-none-eabi-size -t "$@" 2>/dev/null | awk '$NF == "(TOTALS)" { t = $1; d = $2; b = $3 } END { print t + 0, d + 0, b + 0 }'
}
read -r t d b < <(sizes "${libs[@]}")
members=$(( $(arm-none-eabi-ar t "${libs[0]}" | wc -l) + $(arm-none-eabi-ar t "${libs[1]}" | wc -l) ))
echo "fixed flight library (libadcs_fsw_fixed.a + libadcs_fsw_common.a, $members objects): flash $((t + d)) B (text $t, data $d), RAM $((d + b)) B (data $d, bss $b)"
lib=(lib_flash_B=$((t + d)) lib_ram_B=$((d + b)) lib_objects=$members)
read -r t d b < <(arm-none-eabi-size "$img" | awk 'NR == 2 { print $1, $2, $3 }')
echo "fixed flight image (adcs-fsw-fixed.elf): flash $((t + d)) B (text $t, data $d), RAM $((d + b)) B static (data $d, bss $b)"
.venv/bin/python tools/figures.py record cm3-size "${lib[@]}" image_flash_B=$((t + d)) \
    image_ram_B=$((d + b)) >/dev/null
