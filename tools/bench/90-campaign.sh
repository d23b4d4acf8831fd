#!/usr/bin/env bash
# Monte Carlo campaigns on Dask (tools/campaign): task overhead against a one-orbit SIL run, and
# the speed-up from one worker to two, measured side by side in one run (tools/campaign/bench.py).
# CAMPAIGN_BENCH_ROUNDS=N rounds of 4 runs each way (default 3).
set -eu
cd "$(dirname "$0")/../.."
[ -x build/host/bin/adcs-sil ] || { echo "no build/host/bin/adcs-sil: run 'make'" >&2; exit 1; }
.venv/bin/python tools/campaign/bench.py --rounds "${CAMPAIGN_BENCH_ROUNDS:-3}" --record campaign-bench
