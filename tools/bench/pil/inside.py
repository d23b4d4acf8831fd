"""Processor-in-the-loop figures measured ON the bus (run by tools/bench/85-pil.sh through
hil/uml/vcan-run, the flight image's QEMU outside as pil.HostCm3 sets up when the bus is in
User-Mode Linux). Prints one line per figure.

    inside.py CANPORT SEQUENCE.log ICOUNT_SHIFT
"""

import os
import re
import subprocess
import sys
import time

import can

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import pil  # noqa: E402

CANPORT, SEQ, SHIFT = sys.argv[1], sys.argv[2], int(sys.argv[3])
IMAGE = os.path.join(ROOT, "build", "cm3", "bin", "adcs-fsw-fixed.elf")
SYNC_ID = 0x080


def start(argv):
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.stderr.readline().strip() != "ready":
        raise SystemExit(f"{argv[1:]} did not start")
    return p


def summary(p):
    _, err = p.communicate(timeout=120)
    m = re.search(r"(\d+)/(\d+) frames in ([0-9.]+) s", err)
    if not m:
        raise SystemExit(f"no summary: {err}")
    return int(m[1]), float(m[3])


# 1. The reference of this run: C <-> C round trips through the Linux port on vcan0.
n = 5000
echo = start([CANPORT, "-q", "echo", "vcan0", str(n), "2000"])
ping = start([CANPORT, "ping", "vcan0", str(n), "2000"])
done, t = summary(ping)
summary(echo)
c_rt = done / t
print(f"C<->C round trips on vcan0 (Linux port, same run): {c_rt:,.0f} per second")

node = pil.start_cm3_node(IMAGE, iface="vcan0", icount=SHIFT)
print(f"flight image on vcan0: QEMU {'on the host, UART on the guest serial line' if node.where == 'host' else 'inside the bus'}, "
      f"-icount shift={SHIFT}; up (boot-up message seen) {node.boot_s:.2f} s after start")
bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)


def wait_sync(timeout=5.0):
    got = 0
    while True:
        m = bus.recv(timeout=timeout)
        if m is None:
            raise SystemExit("no SYNC from the image")
        got += 1
        if m.arbitration_id == SYNC_ID:
            return got


try:
    # 2. Round trips through the plumbing: HARNESS_TIME(t_k) in, the cycle's SYNC out.
    k0, n_rt = 0, 300
    t0 = time.monotonic()
    for k in range(n_rt):
        bus.send(can.Message(arbitration_id=pil.HARNESS_TIME_ID, is_extended_id=False,
                             data=pil.harness_time(k, k * 100000)))
        wait_sync()
    t_rt = time.monotonic() - t0
    print(f"PIL round trips (HARNESS_TIME in -> SYNC out, through can-gw, slcan, UART): "
          f"{n_rt / t_rt:,.0f} per second, {c_rt * t_rt / n_rt:,.0f} times slower than C<->C")
    k0 = n_rt

    # 3. The recorded lock-step session, paced per cycle (the cycle's SYNC as the barrier).
    seq = [(i, d) for _, i, d in pil.read_candump(SEQ)]
    # Shift the session's time after the round trips' (the clock never goes back).
    off = k0 * 100000
    seq2 = []
    for can_id, data in seq:
        if can_id == pil.HARNESS_TIME_ID:
            v = int.from_bytes(data, "little")
            data = pil.harness_time((v & 0xFFFFFF) + k0, (v >> 24) + off)
        seq2.append((can_id, data))
    s0 = node.stats()
    n_in = n_out = 0
    t0 = time.monotonic()
    for can_id, data in seq2:
        bus.send(can.Message(arbitration_id=can_id, data=data, is_extended_id=False))
        n_in += 1
        if can_id == pil.HARNESS_TIME_ID and (int.from_bytes(data, "little") >> 24) % 100000 == 0:
            n_out += wait_sync()
    t_seq = time.monotonic() - t0
    while bus.recv(timeout=0.3) is not None:
        n_out += 1
    s1 = node.stats()
    cycles = sum(1 for i, d in seq2 if i == pil.HARNESS_TIME_ID
                 and (int.from_bytes(d, "little") >> 24) % 100000 == 0)
    steps = s1["steps"] - s0["steps"]
    ticks = s1["step_ticks_sum"] - s0["step_ticks_sum"]
    ins_per_tick = 40 / 2 ** SHIFT  # 25 MHz SysTick, 2^SHIFT ns per instruction
    print(f"lock-step session replayed ({cycles} cycles = {cycles / 10:.0f} s simulated, adcs-sil --law bdot "
          f"sequence): {t_seq:.2f} s wall, {cycles / 10 / t_seq:.1f} x real time, "
          f"{(n_in + n_out) / t_seq:,.0f} frames per wall second ({n_in} in, {n_out} out)")
    lost = {k: s1[k] - s0[k] for k in ("in_dropped", "tx_failed", "link_rx_ring_full",
                                       "link_lines_malformed", "port_rx_drops", "port_tx_drops")}
    print(f"  frames lost: image {lost}, driver {node.link_stats()}")
    print(f"instructions per fsw_core_step on the image: {ticks * ins_per_tick / steps:,.0f} mean over "
          f"{steps} steps, max {s1['step_ticks_max'] * ins_per_tick:,.0f}; per 100 ms control cycle "
          f"{ticks * ins_per_tick / cycles:,.0f} (B-dot law, drivers, core; SysTick at -icount "
          f"shift={SHIFT}: {ins_per_tick} instructions a tick); CPU load at 48 MHz, 10 Hz, one cycle an "
          f"instruction: {ticks * ins_per_tick / cycles * 10 / 48e6 * 100:.3f} %")
    print(f"stack high-water mark: {s1['stack_high_water_B']} B; watchdog: starts {s1['starts']}, "
          f"last fault cause {s1['last_cause']} (0: none, the watchdog never fired)")
finally:
    bus.shutdown()
    node.stop()
