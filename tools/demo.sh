#!/usr/bin/env bash
# The main job ("make demo"). Until the HIL session exists it runs the attitude demo,
# build/host/bin/adcs-att-demo (tools/att/demo, built by "make"): a tumbling body propagated by
# the flight software's float and fixed-point attitude routines, its Euler angles printed in the
# three sequences. Arguments are passed on to the demo.
set -eu
cd "$(dirname "$0")/.."
demo=build/host/bin/adcs-att-demo
[ -x "$demo" ] || { echo "demo: $demo not built (it comes with the attitude math, tools/att/demo)" >&2; exit 1; }
exec "$demo" "$@"
