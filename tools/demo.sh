#!/usr/bin/env bash
# The attitude demo (make demo): a tumbling body propagated by the flight routines, Euler angles
# of the three sequences over time. Until the HIL session exists this is the main job.
set -eu
cd "$(dirname "$0")/.."
exec build/host/bin/adcs-att-demo
