#!/usr/bin/env bash
# Software-in-the-loop speed: adcs-sil (plant + boards + flight core on the in-process bus,
# lock-step, 10 Hz) over one orbit of the 3U scenario, candump log and plant CSV written.
# Prints simulated seconds per wall second and bus frames per wall second.
set -eu
cd "$(dirname "$0")/../.."
sil=build/host/bin/adcs-sil
[ -x "$sil" ] || { echo "no $sil: run 'make'" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
t0=$(date +%s.%N)
summary=$("$sil" sim/scenarios/cubesat-3u.scn --orbits 1 --out "$out" --quiet)
t1=$(date +%s.%N)
cycles=$(awk '$1 == "cycles" {print $2}' <<<"$summary")
frames=$(awk '$1 == "frames" {print $2}' <<<"$summary")
load=$(awk '$1 == "bus_load" {print $2}' <<<"$summary")
awk -v c="$cycles" -v f="$frames" -v a="$t0" -v b="$t1" -v l="$load" 'BEGIN {
    w = b - a; s = c * 0.1;
    printf "sil 1 orbit (3U, 10 Hz): %.0f s simulated in %.2f s wall: %.0f x real time\n", s, w, s / w;
    printf "sil bus: %d frames, %.0f frames per wall second, bus load %.2f %% at 1 Mbit/s\n", f, f / w, 100 * l;
}'
