"""Inside the bus of tests/py/test_pil.py (and tools/bench/85-pil.sh): the Cortex-M3 images as
nodes through hil/py/pil.py, driven with python-can. Writes its findings as JSON.

    pil_inside.py fault IMAGE KIND OUT.json [LINE MONITOR] [IMAGE KIND OUT.json LINE MONITOR]...
        (KIND hardfault | watchdog; -icount shift=5; QEMU on the host behind the guest's serial
        lines LINE and MONITOR, else where start_cm3_node puts it; one image after the other)
        time frames until the image faults; its EMCY, then its boot-up after the reset
"""

import json
import os
import sys
import time

import can

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import elf32  # noqa: E402
import pil  # noqa: E402

EMCY_ID = icd.ID.OBC_EMCY


def fault(image, kind, out_path, line=None, monitor=None):
    # -icount shift=5: 32 ns of virtual time per instruction (a 31 MHz core, near the board's
    # 25 MHz), so that the watchdog's 500 ms stage is 16 million instructions of the dead lock,
    # not the 500 million of shift=0.
    node = pil.start_cm3_node(image, iface="vcan0", icount=5, line=line, monitor_line=monitor)
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    events = []
    t_last = None
    ticks_sent = 0
    try:
        t0 = time.monotonic()
        for k in range(8):
            t_last = time.monotonic()
            ticks_sent = k + 1
            bus.send(can.Message(arbitration_id=icd.ID.HARNESS_TIME, is_extended_id=False,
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
                if (m.arbitration_id == pil.BOOTUP_ID and m.data == b"\x00"
                        and any(e[1] == EMCY_ID for e in events)):
                    break
        stats = node.stats()
    finally:
        bus.shutdown()
        node.stop()
    sym = elf32.symbols(image)
    # ticks_sent: the harness time frames sent when the EMCY came (the loop stops at it)
    res = {"kind": kind, "events": events, "t_hang": t_hang, "ticks_sent": ticks_sent,
           "stats": stats,
           "fault_here": sym.get("pil_fault_here")}
    with open(out_path, "w") as f:
        json.dump(res, f)
    return 0


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) <= 6:
        sys.exit(fault(a[1], a[2], a[3], *a[4:6]))
    rc = 0
    for k in range(1, len(a), 5):
        rc |= fault(*a[k:k + 5])
    sys.exit(rc)
