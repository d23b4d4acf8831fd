#!/usr/bin/env bash
# Processor in the loop (issue 12): the Cortex-M3 flight image build/cm3/bin/adcs-fsw-fixed.elf
# - flash and RAM from the ELF (arm-none-eabi-size; RAM = .data + .bss + .noinit + the main
#   stack the linker script reserves) against the budget of 64 KiB flash, 16 KiB RAM;
# - on the bus through hil/py/pil.py (QEMU -icount shift=5 on the host of the User-Mode Linux
#   bus, its UART on the guest's serial line, slcan, can-gw): round trips per second beside C<->C
#   round trips of the same run, a recorded adcs-sil --law bdot session replayed in lock-step
#   (frames per wall second, times real time), instructions per control step (SysTick), the
#   stack high-water mark, the watchdog.
# Then the other ways, on the same recorded session (PIL_OTHER_S simulated seconds of it, default
# 10; 0 skips): QEMU inside User-Mode Linux (a guest pty), and the host way with a shared
# interface (the nodes on canN, no can-gw).
# Wall-clock figures on a shared machine: indicative; fails only if it cannot measure.
set -eu
cd "$(dirname "$0")/../.."
img=build/cm3/bin/adcs-fsw-fixed.elf
for f in "$img" build/host/bin/adcs-sil build/host/bin/adcs-canport; do
    [ -f "$f" ] || { echo "$f missing: run 'make bench'" >&2; exit 1; }
done
read -r text data bss < <(arm-none-eabi-size -A "$img" | awk '$1 == ".text" || $1 == ".ARM.exidx" { t += $2 } $1 == ".data" { d = $2 } $1 == ".bss" || $1 == ".noinit" { b += $2 } END { print t + 0, d + 0, b + 0 }')
top=$(arm-none-eabi-nm "$img" | awk '$3 == "__StackTop" { print $1 }')
lim=$(arm-none-eabi-nm "$img" | awk '$3 == "__StackLimit" { print $1 }')
stack=$((0x$top - 0x$lim))
flash=$((text + data)); ram=$((data + bss + stack))
echo "flight image adcs-fsw-fixed.elf: flash $flash B of 65536 ($((flash * 100 / 65536)) %), RAM $ram B of 16384 ($((ram * 100 / 16384)) %: .data $data + .bss/.noinit $bss + stack $stack)"
[ "$flash" -le 65536 ] && [ "$ram" -le 16384 ] || echo "flight image OVER BUDGET"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
build/host/bin/adcs-sil sim/scenarios/ctrl-detumble-3u.scn --law bdot --duration-s 60 --out "$tmp/sil" >/dev/null 2>&1
.venv/bin/python - "$tmp" <<'PY'
import os, sys
sys.path.insert(0, "hil/uml"); sys.path.insert(0, "hil/py")
import vcanrun, pil
tmp = sys.argv[1]
pil.write_candump(f"{tmp}/seq.log", pil.lockstep_sequence(f"{tmp}/sil/bus.log"))
choice = vcanrun.probe()
print(f"bus: {choice.mode} ({choice.reason})")
if choice.mode is None:
    sys.exit(1)
argv = [".venv/bin/python", "tools/bench/pil/inside.py", "build/host/bin/adcs-canport", f"{tmp}/seq.log", "5"]
r = pil.run_on_bus("build/cm3/bin/adcs-fsw-fixed.elf", argv, icount=5, timeout=600,
                   stdout=sys.stdout, stderr=sys.stderr)
sys.stderr.write(r.note)
if r.returncode != 0:
    sys.exit(r.returncode)
other_s = int(os.environ.get("PIL_OTHER_S", "10"))
if other_s > 0 and choice.mode == "uml":
    import json
    seq = [f for f in pil.lockstep_sequence(f"{tmp}/sil/bus.log")]
    cut = next((k for k, (i, d) in enumerate(seq) if i == pil.HARNESS_TIME_ID
                and (int.from_bytes(d, "little") >> 24) >= other_s * 1000000), len(seq))
    pil.write_candump(f"{tmp}/seq-other.log", seq[:cut])
    inside = [".venv/bin/python", "tests/py/pil_inside.py", "replay", "build/cm3/bin/adcs-fsw-fixed.elf",
              f"{tmp}/seq-other.log", f"{tmp}/other.json"]
    kw2 = dict(timeout=900, modules=["slcan", "can-gw"])
    for label, extra, host in (("host QEMU, can-gw", [], True),
                               ("host QEMU, shared interface (no can-gw)", ["--iface", ""], True),
                               ("QEMU inside User-Mode Linux (guest pty), can-gw", ["--here"], False)):
        if host:
            with pil.HostCm3("build/cm3/bin/adcs-fsw-fixed.elf", icount=0) as h:
                r = vcanrun.run(inside + extra, env=h.env(), **kw2, **h.vcan_run_args())
        else:
            r = vcanrun.run(inside + extra, **kw2)
        if r.returncode != 0:
            sys.exit(f"{label}: {r.note}{r.stderr}")
        j = json.load(open(f"{tmp}/other.json"))
        s = j["stats"]
        lost = s["in_dropped"] + s["tx_failed"] + s["link_rx_ring_full"] + s["port_rx_drops"]
        print(f"{label}: {other_s} s session ({j['sent']} frames in, {len(j['frames'])} out) in "
              f"{j['wall_s']:.2f} s wall, {other_s / j['wall_s']:.1f} x real time, "
              f"{(j['sent'] + len(j['frames'])) / j['wall_s']:,.0f} frames/s, lost {lost}")
PY
