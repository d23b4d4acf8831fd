#!/usr/bin/env bash
# Plant throughput (simulated seconds per wall second), printed, never failing on a time:
#  1. one orbit of the 3U preset with the full environment (IGRF-14 degree 13, J2, drag,
#     gravity gradient, coils, residual dipole, aerodynamic plates, solar pressure with conical
#     shadow), 10 Hz control, the default 0.1 s step; and the same with every model at every RK4
#     stage (--per-stage) against the plant's multi-rate default;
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

# run [--per-stage] NAME KEY=VALUE...: the 3U preset with keys replaced (KEY=- removes the
# key), prints "sim_s wall_s steps"
run() {
    local flag=
    if [ "$1" = --per-stage ]; then flag=--per-stage; shift; fi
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
        "$SIM" $flag "$f" 2>&1 >/dev/null | awk '/simulated in/ {print $2, $6, $(NF-6)}'
    done | sort -g -k2 | head -1
}

rate() { awk -v s="$1" -v w="$2" 'BEGIN { printf "%.0f", (w > 0 ? s / w : 0) }'; }

echo "adcs-sim, 3U preset, one orbit (5677 s), 10 Hz control, step 0.1 s, full environment:"
read -r s w n < <(run full)
echo "  multi-rate (default): $(rate "$s" "$w") simulated s per wall s ($n steps, $w s wall)"
cp "$tmp/full.csv" "$tmp/full-multirate.csv"
read -r s w n < <(run --per-stage full)
echo "  every model at every stage: $(rate "$s" "$w") simulated s per wall s ($w s wall)"
$PY - "$tmp/full-multirate.csv" "$tmp/full.csv" <<'PYEOF'
import csv, math, sys
def last(f):
    r = list(csv.DictReader(open(f)))[-1]
    return [float(r[f"q_pi_{i}[-]"]) for i in range(4)], [float(r[f"r_i_{a}[m]"]) for a in "xyz"]
(qa, ra), (qb, rb) = last(sys.argv[1]), last(sys.argv[2])
# angle of qa* qb
w = sum(x * y for x, y in zip(qa, qb))
v = [qa[0]*qb[1] - qa[1]*qb[0] - (qa[2]*qb[3] - qa[3]*qb[2]),
     qa[0]*qb[2] - qa[2]*qb[0] - (qa[3]*qb[1] - qa[1]*qb[3]),
     qa[0]*qb[3] - qa[3]*qb[0] - (qa[1]*qb[2] - qa[2]*qb[1])]
ang = 2 * math.atan2(math.sqrt(sum(x * x for x in v)), abs(w))
print(f"  multi-rate vs every stage after the orbit: attitude {ang:.2e} rad, position "
      f"{math.dist(ra, rb):.2e} m")
PYEOF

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
echo "cost against the dynamics step (full environment, control period = step, one orbit):"
printf "  %8s %12s %14s\n" "step[s]" "sim s/wall s" "us per step"
for h in 0.02 0.05 0.1 0.2 0.5 1.0; do
    read -r s w n < <(run "h$h" step_s=$h control_period_s=$h)
    printf "  %8s %12s %14s\n" "$h" "$(rate "$s" "$w")" \
        "$(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }')"
done

echo
# The environment models (two atmosphere evaluations a step, drag and aerodynamic torque, and the
# Sun) cost more than the IGRF, so the IGRF's own growth is measured without them.
NOENV="torque_residual=off torque_aero=off torque_srp=off orbit_drag=off env_f107_sfu=- \
env_f107a_sfu=- env_kp=- shadow=- residual_dipole_b_Am2=- drag_cd=- drag_area_m2=- mass_kg=- plate=-"
echo "cost against the field model (gravity gradient, J2, coils; no environment models; step 0.1 s):"
printf "  %-14s %12s %14s\n" "field" "sim s/wall s" "us per step"
for d in dipole 1 2 4 8 10 13; do
    if [ "$d" = dipole ]; then
        # shellcheck disable=SC2086
        read -r s w n < <(run fdip field=dipole field_degree=- $NOENV)
        label="dipole"
    else
        # shellcheck disable=SC2086
        read -r s w n < <(run "f$d" field_degree=$d $NOENV)
        label="IGRF n = $d"
    fi
    printf "  %-14s %12s %14s\n" "$label" "$(rate "$s" "$w")" \
        "$(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }')"
done
echo
echo "gravity gradient + J2 only (no field, no environment models):"
# shellcheck disable=SC2086
read -r s w n < <(run nofield torque_coil=off $NOENV)
echo "  $(rate "$s" "$w") sim s/wall s, $(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.2f", 1e6 * w / n }') us per step"
