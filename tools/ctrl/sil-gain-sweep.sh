#!/usr/bin/env bash
# B-dot gain sweep through the emulated boards (adcs-sil --law bdot --gain X): for the 1U and 3U
# detumble scenarios (sim/scenarios/ctrl-detumble-*.scn, 10 deg/s about x), the time from which
# |W_bi| stays below the threshold (1U: 1 deg/s, 3U: 0.5 deg/s), over 2 orbits (1U) and 6
# orbits (3U), for 0.1x .. 30x the Avanzini-Giulietti gain. Prints a Markdown table.
# Usage: tools/ctrl/sil-gain-sweep.sh [bdot|bdot-float]     (needs: make)
set -eu
cd "$(dirname "$0")/../.."
law=${1:-bdot}
sil=build/host/bin/adcs-sil
[ -x "$sil" ] || { echo "$sil missing: run make" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
orbit_s=5676.98
echo "| preset | gain x A-G | below threshold from [s] | [orbits] | \|W\| at the end [deg/s] |"
echo "|---|---|---|---|---|"
for preset in 1u 3u; do
    if [ "$preset" = 1u ]; then thr=1.0; orbits=2; else thr=0.5; orbits=6; fi
    for g in 0.1 0.3 0.5 1 2 3 5 10 20 30; do
        "$sil" "sim/scenarios/ctrl-detumble-$preset.scn" --law "$law" --gain "$g" \
            --orbits "$orbits" --out "$tmp/run" --quiet > "$tmp/summary.txt"
        awk -v thr="$thr" -v orbit="$orbit_s" -v p="$preset" -v g="$g" -F, '
            NR == 1 { next }
            { w = sqrt($13 * $13 + $14 * $14 + $15 * $15) * 57.29577951308232
              if (w >= thr) { from = -1 } else if (from < 0) { from = $1 }
              wend = w }
            BEGIN { from = -1 }
            END { if (from < 0) printf "| %s | %s | not below | - | %.3f |\n", p, g, wend
                  else printf "| %s | %s | %.0f | %.3f | %.3f |\n", p, g, from, from / orbit, wend }' \
            "$tmp/run/plant.csv"
    done
done
