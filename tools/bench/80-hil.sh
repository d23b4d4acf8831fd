#!/usr/bin/env bash
# HIL speed and real-time figures, beside the SIL speed of the same scenario:
#  1. lock-step HIL sessions (adcs-plant + adcs-fsw + the logger on vcan0, native or inside
#     User-Mode Linux, as hil/session chooses), with time grants and with the two-tick barrier
#     (two of each, alternating, in this run): simulated seconds per wall second, bus frames
#     per wall second (the plant's wall time, boot excluded), hop pairs per cycle, their ratio,
#     the logs of the two equal;
#  2. adcs-sil over the same scenario and duration;
#  3. a real-time session at 10 Hz: cycle-start lateness and SYNC period deviation (p50, p99,
#     max) and deadline misses (cycles without a torquer command). HIL_RT_S simulated (= wall)
#     seconds, default 600 (10 minutes); HIL_RT_S=0 skips it.
# Prints figures; never fails on a time.
set -eu
cd "$(dirname "$0")/../.."
scn=sim/scenarios/ctrl-detumble-3u.scn
dur=${HIL_LS_S:-1200}
rt=${HIL_RT_S:-600}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
stat() { awk -v k="$1" '$1 == k {print $2}' "$2"; }

# lock-step with time grants (the default) and with the two-tick barrier, in this run: two
# sessions of each, alternating, the faster of each mode taken; before each pair the floor's
# pieces in the same bus (tools/bench/vcan/floor.py --pieces: a hop pair of each barrier's
# cycle, the cycle's work without the bus, adcs-sil over 60 s of the scenario)
for rep in 1 2; do
    HIL_FLOOR_S=60 hil/uml/vcan-run -q -t 600 -- .venv/bin/python tools/bench/vcan/floor.py "$out/floor-$rep" --pieces \
        >"$out/floor-$rep.txt" 2>&1 || echo "hil floor pieces: failed ($(tail -1 "$out/floor-$rep.txt"))"
    for mode in off on; do
        if ! hil/session "$scn" --duration-s "$dur" --seed 1 --grants $mode --no-report --progress-s 0 \
                --out "$out/ls-$mode-$rep" >"$out/ls-$mode-$rep.txt" 2>&1; then
            echo "hil lock-step (grants $mode): session failed"; tail -5 "$out/ls-$mode-$rep.txt"; exit 0
        fi
    done
done
for mode in off on; do
    a="$out/ls-$mode-1/plant-stats.txt"; b="$out/ls-$mode-2/plant-stats.txt"
    if awk -v x="$(stat wall_s "$a")" -v y="$(stat wall_s "$b")" 'BEGIN {exit !(y < x)}'; then
        ln -s "ls-$mode-2" "$out/ls-$mode"
    else
        ln -s "ls-$mode-1" "$out/ls-$mode"
    fi
done
bus=$(.venv/bin/python -c "import json;s=json.load(open('$out/ls-on/session.json'));print(s['bus']['mode'])")
for mode in off on; do
    ps="$out/ls-$mode/plant-stats.txt"
    name=$([ $mode = on ] && echo "time grants" || echo "two-tick barrier")
    awk -v s="$(stat sim_s "$ps")" -v w="$(stat wall_s "$ps")" -v f="$(stat frames "$ps")" -v m="$bus" \
        -v miss="$(stat lockstep_misses "$ps")" -v x="$(stat exchanges "$ps")" -v c="$(stat cycles "$ps")" \
        -v x0="$(stat exchanges_startup "$ps")" \
        -v w1="$(stat wall_s "$out/ls-$mode-1/plant-stats.txt")" -v w2="$(stat wall_s "$out/ls-$mode-2/plant-stats.txt")" \
        -v name="$name" 'BEGIN {
        printf "hil lock-step, %s (%s, 3U tumble, ADCS app, 10 Hz): %.0f s simulated in %.1f s wall (of %.1f, %.1f): %.1f x real time, %.0f frames per wall second, %.2f hop pairs per cycle (%d of the start-up, then %.3f a cycle), %.0f us a cycle, %d misses\n", name, m, s, w, w1, w2, s / w, f / w, x / c, x0, (x - x0) / c, w / c * 1e6, miss }'
done
awk -v a="$(stat wall_s "$out/ls-off/plant-stats.txt")" -v b="$(stat wall_s "$out/ls-on/plant-stats.txt")" 'BEGIN {
    printf "hil lock-step, grants against the two-tick barrier in this run: %.2f x faster\n", a / b }'
# the floor of each barrier's cycle: hop pairs per cycle x a hop pair (the mean of the two
# measured in this run), and that plus the cycle's work; on a uniprocessor guest nothing
# overlaps, so the ratio of the two floors bounds the ratio of the speeds
if [ -s "$out/floor-1.txt" ] && [ -s "$out/floor-2.txt" ]; then
    for mode in off on; do
        ps="$out/ls-$mode/plant-stats.txt"
        key=$([ $mode = on ] && echo hop_grants_us || echo hop_two_tick_us)
        name=$([ $mode = on ] && echo "time grants" || echo "two-tick barrier")
        awk -v h1="$(stat $key "$out/floor-1.txt")" -v h2="$(stat $key "$out/floor-2.txt")" \
            -v w1="$(stat work_us "$out/floor-1.txt")" -v w2="$(stat work_us "$out/floor-2.txt")" \
            -v x="$(stat exchanges "$ps")" -v c="$(stat cycles "$ps")" -v w="$(stat wall_s "$ps")" -v name="$name" 'BEGIN {
            h = (h1 + h2) / 2; k = (w1 + w2) / 2; hp = x / c; m = w / c * 1e6;
            printf "hil lock-step floor, %s: %.2f hop pairs per cycle x %.0f us (%.0f, %.0f) = %.0f us of round trips, + the work %.0f us (%.0f, %.0f) = %.0f us; measured cycle %.0f us: %.2f x the round trips, %.2f x round trips + work\n", name, hp, h, h1, h2, hp * h, k, w1, w2, hp * h + k, m, m / (hp * h), m / (hp * h + k);
            printf "%.1f\n", hp * h + k > "/dev/stderr" }' 2>>"$out/floors.txt"
    done
    awk 'NR == 1 {a = $1} NR == 2 {b = $1} END {
        printf "hil lock-step floor, two-tick / grants (round trips + work): %.2f, the most grants can gain here\n", a / b }' "$out/floors.txt"
fi
if .venv/bin/python - "$out/ls-off/bus.log" "$out/ls-on/bus.log" <<'PY'
import sys, cantools
db = cantools.database.load_file("fsw/icd/adcs.dbc"); ht = db.get_message_by_name("HARNESS_TIME")
def norm(p):
    for ln in open(p):
        t, i, f = ln.split(); ident, d = f.split("#", 1)
        if int(ident, 16) == ht.frame_id:
            s = ht.decode(bytes.fromhex(d), scaling=False); s["HARNESS_TIME_GRANT"] = 0
            d = ht.encode(s, scaling=False).hex().upper()
        yield f"{t} {i} {ident}#{d}"
sys.exit(0 if list(norm(sys.argv[1])) == list(norm(sys.argv[2])) else 1)
PY
then echo "hil lock-step bus log, grants == two-tick (the grant bit cleared): yes"; else echo "hil lock-step bus log, grants == two-tick (the grant bit cleared): NO"; fi
if cmp -s "$out/ls-off/plant.csv" "$out/ls-on/plant.csv"; then echo "hil lock-step plant.csv, grants == two-tick: yes"; else echo "hil lock-step plant.csv, grants == two-tick: NO"; fi

t0=$(date +%s.%N)
build/host/bin/adcs-sil "$scn" --law adcs --seed 1 --duration-s "$dur" --out "$out/sil" --quiet >"$out/sil.txt"
t1=$(date +%s.%N)
awk -v c="$(stat cycles "$out/sil.txt")" -v f="$(stat frames "$out/sil.txt")" -v a="$t0" -v b="$t1" 'BEGIN {
    w = b - a; s = c * 0.1;
    printf "sil same scenario: %.0f s simulated in %.2f s wall: %.0f x real time, %.0f frames per wall second\n", s, w, s / w, f / w }'
if cmp -s "$out/ls-on/bus.log" "$out/sil/bus.log"; then echo "hil lock-step bus log == sil bus log: yes"; else echo "hil lock-step bus log == sil bus log: NO"; fi

if [ "$rt" != 0 ]; then
    # a session whose deadlines broke their budgets is not ok (exit 1) and still has figures
    hil/session "$scn" --duration-s "$rt" --seed 1 --real-time --no-report --progress-s 0 \
            --out "$out/rt" >"$out/rt.txt" 2>&1 || true
    if [ -e "$out/rt/plant-stats.txt" ]; then
        p="$out/rt/plant-stats.txt"; f="$out/rt/fsw-stats.txt"
        echo "hil real time 10 Hz, $rt s: plant cycle-start lateness p50/p99/max $(stat cycle_late_p50_us "$p")/$(stat cycle_late_p99_us "$p")/$(stat cycle_late_max_us "$p") us;" \
             "SYNC period deviation p50/p99/max $(stat sync_period_dev_p50_us "$p")/$(stat sync_period_dev_p99_us "$p")/$(stat sync_period_dev_max_us "$p") us;" \
             "flight SYNC lateness p50/p99/max $(stat sync_late_p50_us "$f")/$(stat sync_late_p99_us "$f")/$(stat sync_late_max_us "$f") us;" \
             "SYNCs without command $(stat deadline_misses "$p") of $(stat cycles "$p") cycles, cycles started a period late $(stat late_cycles "$p");" \
             "verdict: $(tail -1 "$out/rt.txt" | cut -c1-300)"
    else
        echo "hil real time: session failed"; tail -5 "$out/rt.txt"
    fi
fi
