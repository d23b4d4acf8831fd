#!/usr/bin/env bash
# Virtual CAN bus figures: how the bus is brought up here (native or User-Mode Linux) and how
# long that takes, then frames per second and round trips per second on it (C port to C port,
# cangen to candump, python-can to the C port). Wall-clock figures on a shared 2-core machine:
# indicative only, never a pass/fail criterion; fails only if the bus cannot be brought up.
set -eu
cd "$(dirname "$0")/../.."
[ -x build/host/bin/adcs-canport ] || { echo "build/host/bin/adcs-canport missing: run make" >&2; exit 1; }
.venv/bin/python - <<'PY'
import statistics, sys
sys.path.insert(0, "hil/uml")
import vcanrun
c = vcanrun.probe()
print(f"vcan: mode {c.mode or 'none'} ({c.reason})")
if c.mode is None:
    sys.exit(1)
boots, walls = [], []
for _ in range(3):
    r = vcanrun.run(["true"], timeout=30)
    if r.returncode != 0:
        sys.exit(f"vcan-run true failed: {r.note}")
    boots.append(r.boot_s); walls.append(r.wall_s)
if c.mode == "uml":
    print(f"User-Mode Linux boot to vcan0 up: median {statistics.median(boots):.2f} s "
          f"(min {min(boots):.2f}); whole 'vcan-run true': median {statistics.median(walls):.2f} s")
else:
    print(f"native vcan: 'vcan-run true' median {statistics.median(walls):.3f} s")
PY
hil/uml/vcan-run -q -t 300 -- .venv/bin/python tools/bench/vcan/inside.py build/host/bin/adcs-canport
