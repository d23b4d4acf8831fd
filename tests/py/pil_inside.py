"""Inside the bus of tests/py/test_pil.py (and tools/bench/85-pil.sh): the Cortex-M3 images as
nodes through hil/py/pil.py, driven with python-can. Writes its findings as JSON.

    pil_inside.py replay IMAGE SEQUENCE.log OUT.json [--iface vcan0|''] [--here]
        the lock-step sequence into the image, every frame the image sends recorded; paced per
        control cycle: after each cycle's first time frame (t a multiple of 100 ms) it waits
        for that cycle's SYNC, the frame that shows the image has stepped on everything before
    pil_inside.py fault IMAGE KIND OUT.json        (KIND hardfault | watchdog; QEMU here,
                                                    -icount shift=5)
        time frames until the image faults; its EMCY, then its boot-up after the reset
"""

import json
import os
import sys
import time

import can

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import pil  # noqa: E402

SYNC_ID, EMCY_ID = 0x080, 0x081


def frames_of(msgs):
    return [[m.arbitration_id, m.data.hex().upper()] for m in msgs]


def replay(image, seq_path, out_path, iface, here):
    seq = [(i, d) for _, i, d in pil.read_candump(seq_path)]
    t0 = time.monotonic()
    node = pil.start_cm3_node(image, iface=iface or None, icount=0, use_env=not here)
    boot_s = time.monotonic() - t0
    bus = can.Bus(interface="socketcan", channel=node.iface, receive_own_messages=False)
    got, timeouts = [], 0
    t1 = time.monotonic()
    try:
        for can_id, data in seq:
            bus.send(can.Message(arbitration_id=can_id, data=data, is_extended_id=False))
            cycle_start = can_id == pil.HARNESS_TIME_ID and (
                int.from_bytes(data, "little") >> 24) % 100000 == 0
            while True:
                m = bus.recv(timeout=0.0 if not cycle_start else 5.0)
                if m is None:
                    if cycle_start:
                        timeouts += 1
                    break
                got.append(m)
                if cycle_start and m.arbitration_id == SYNC_ID:
                    break
        wall = time.monotonic() - t1
        while True:  # what is still on its way
            m = bus.recv(timeout=0.5)
            if m is None:
                break
            got.append(m)
        stats = node.stats()
        link = node.link_stats()
        gw = node.gw_stats()
    finally:
        bus.shutdown()
        node.stop()
    res = {"frames": frames_of(got), "wall_s": wall, "boot_s": boot_s, "timeouts": timeouts,
           "sent": len(seq), "stats": stats, "link": link, "gw": gw, "where": node.where,
           "iface": iface}
    with open(out_path, "w") as f:
        json.dump(res, f)
    return 0


def fault(image, kind, out_path):
    # -icount shift=5: 32 ns of virtual time per instruction (a 31 MHz core, near the board's
    # 25 MHz), so that the watchdog's 500 ms stage is 16 million instructions of the dead lock,
    # not the 500 million of shift=0.
    node = pil.start_cm3_node(image, iface="vcan0", icount=5, use_env=False)
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    events = []
    t_last = None
    try:
        t0 = time.monotonic()
        for k in range(8):
            t_last = time.monotonic()
            bus.send(can.Message(arbitration_id=pil.HARNESS_TIME_ID, is_extended_id=False,
                                 data=pil.harness_time(k, k * 100000)))
            end = time.monotonic() + 0.3
            while time.monotonic() < end:
                m = bus.recv(timeout=0.05)
                if m is not None:
                    events.append([time.monotonic() - t0, m.arbitration_id, m.data.hex().upper()])
            if any(e[1] == EMCY_ID for e in events):
                break
        t_hang = t_last - t0
        end = time.monotonic() + 10.0
        while time.monotonic() < end:  # the EMCY, then the boot-up after the reset
            m = bus.recv(timeout=0.1)
            if m is not None:
                events.append([time.monotonic() - t0, m.arbitration_id, m.data.hex().upper()])
                if m.arbitration_id == pil.BOOTUP_ID and m.data == b"\x00":
                    break
        stats = node.stats()
    finally:
        bus.shutdown()
        node.stop()
    sym = pil.symbols(image)
    res = {"kind": kind, "events": events, "t_hang": t_hang, "stats": stats,
           "fault_here": sym.get("pil_fault_here")}
    with open(out_path, "w") as f:
        json.dump(res, f)
    return 0


if __name__ == "__main__":
    a = sys.argv[1:]
    if a[0] == "replay":
        iface = "vcan0"
        if "--iface" in a:
            iface = a[a.index("--iface") + 1]
        sys.exit(replay(a[1], a[2], a[3], iface, "--here" in a))
    sys.exit(fault(a[1], a[2], a[3]))
