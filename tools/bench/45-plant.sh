#!/usr/bin/env bash
# Plant throughput (simulated seconds per wall second), printed, never failing on a time:
#  1. one orbit of the 3U preset with every environment term the runner has, 10 Hz control,
#     the default 0.1 s step;
#  2. the matched rigid-body + gravity-gradient scenario in adcs-sim and in Basilisk (bsk), same
#     RK4 step, side by side, as a ratio (tools/plant_vs_basilisk.py);
#  3. cost against the dynamics rate (control period = step) and against the IGRF degree.
# adcs-sim figures are the best of three runs (the machine is shared).
set -eu
cd "$(dirname "$0")/../.."
SIM=build/host/bin/adcs-sim
PY=.venv/bin/python
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run NAME KEY=VALUE...: the 3U preset with keys replaced (KEY=- removes the key), prints
# "sim_s wall_s steps"
run() {
    local name=$1; shift
    local f="$tmp/$name.scn"
    cp sim/scenarios/cubesat-3u.scn "$f"
    sed -i "s|^output .*|output = $tmp/$name.csv|" "$f"
    for kv in "$@"; do
        local k=${kv%%=*} v=${kv#*=}
        if [ "$v" = "-" ]; then
            sed -i "/^$k[ =]/d" "$f"
        elif grep -q "^$k " "$f" || grep -q "^$k=" "$f"; then
            sed -i "s|^$k[ =].*|$k = $v|" "$f"
        else
            echo "$k = $v" >> "$f"
        fi
    done
    # best of three: the machine is shared, the minimum is the least disturbed run
    for _ in 1 2 3; do
        "$SIM" "$f" 2>&1 >/dev/null | awk '/simulated in/ {print $2, $6, $(NF-6)}'
    done | sort -g -k2 | head -1
}

rate() { awk -v s="$1" -v w="$2" 'BEGIN { printf "%.0f", (w > 0 ? s / w : 0) }'; }

echo "adcs-sim, 3U preset, one orbit (5677 s), 10 Hz control, step 0.1 s, IGRF degree 13,"
echo "J2, gravity gradient, coils (the environment terms of sim/env once merged):"
read -r s w n < <(run full)
echo "  $(rate "$s" "$w") simulated s per wall s ($n steps, $w s wall)"

echo
echo "matched rigid body + gravity gradient, one orbit, RK4 h = 0.1 s (tools/plant_vs_basilisk.py):"
$PY tools/plant_vs_basilisk.py --json > "$tmp/bsk.json"
$PY - "$tmp/bsk.json" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
d = r["duration_s"]
o, b = d / r["wall_ours_s"], d / r["wall_basilisk_s"]
print(f"  adcs-sim {o:.0f} sim s/wall s (process start and CSV included), Basilisk {b:.0f} "
      f"sim s/wall s (ExecuteSimulation only): ratio adcs-sim/Basilisk {o / b:.1f}")
print(f"  attitude difference after the orbit {r['attitude_diff_rad']:.2e} rad")
PYEOF

echo
echo "cost against the dynamics step (IGRF 13, coils on, control period = step, one orbit):"
printf "  %8s %12s %14s\n" "step[s]" "sim s/wall s" "us per step"
for h in 0.02 0.05 0.1 0.2 0.5 1.0; do
    read -r s w n < <(run "h$h" step_s=$h control_period_s=$h)
    printf "  %8s %12s %14s\n" "$h" "$(rate "$s" "$w")" \
        "$(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }')"
done

echo
echo "cost against the field model (step 0.1 s, coils on, one orbit):"
printf "  %-14s %12s %14s\n" "field" "sim s/wall s" "us per step"
for d in dipole 1 2 4 8 10 13; do
    if [ "$d" = dipole ]; then
        read -r s w n < <(run fdip field=dipole field_degree=-)
        label="dipole"
    else
        read -r s w n < <(run "f$d" field_degree=$d)
        label="IGRF n = $d"
    fi
    printf "  %-14s %12s %14s\n" "$label" "$(rate "$s" "$w")" \
        "$(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }')"
done
echo
echo "without any field evaluation (gravity gradient only, coils off): "
read -r s w n < <(run nofield torque_coil=off)
echo "  $(rate "$s" "$w") sim s/wall s, $(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }') us per step"
