"""Inside the bus of tests/py/test_pil.py (and tools/bench/85-pil.sh): the Cortex-M3 images as
nodes through hil/py/pil.py, driven with python-can. Writes its findings as JSON.

    pil_inside.py fault IMAGE KIND OUT.json [LINE MONITOR] [IMAGE KIND OUT.json LINE MONITOR]...
        (KIND hardfault | watchdog; -icount shift=5; QEMU on the host behind the guest's serial
        lines LINE and MONITOR, else where start_cm3_node puts it; one image after the other)
        time frames until the image faults; its EMCY, then its boot-up after the reset
    pil_inside.py link IMAGE OUT.json [N]          (QEMU where pil.start_cm3_node puts it)
        the link's two figures, with the node pre-operational (nothing of a session runs):
        N SDO round trips (an expedited upload of 0x1000: one frame to the image, its reply
        back, one at a time), and N frames sent in one burst (frames the pre-operational node
        takes and drops, counted), timed until the image has taken them all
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
SDO_RX, SDO_TX = 0x601, 0x581


def fault(image, kind, out_path, line=None, monitor=None):
    # -icount shift=5: 32 ns of virtual time per instruction (a 31 MHz core, near the board's
    # 25 MHz), so that the watchdog's 500 ms stage is 16 million instructions of the dead lock,
    # not the 500 million of shift=0.
    node = pil.start_cm3_node(image, iface="vcan0", icount=5, line=line, monitor_line=monitor)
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
                if (m.arbitration_id == pil.BOOTUP_ID and m.data == b"\x00"
                        and any(e[1] == EMCY_ID for e in events)):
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


def link(image, out_path, n):
    node = pil.start_cm3_node(image, iface="vcan0", icount=5)
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    upload = bytes([0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0])  # read 0x1000:00, device type
    try:
        s0 = node.stats()
        t0 = time.monotonic()
        for _ in range(n):
            bus.send(can.Message(arbitration_id=SDO_RX, data=upload, is_extended_id=False))
            while True:
                m = bus.recv(timeout=5.0)
                if m is None:
                    raise SystemExit("no SDO reply from the image")
                if m.arbitration_id == SDO_TX:
                    break
        t_rt = time.monotonic() - t0
        # A burst: MAG_MEAS-like frames, which the pre-operational node drops (counted); the
        # image has taken them all when its frames_in has grown by n.
        s1 = node.stats()
        msg = can.Message(arbitration_id=0x182, data=bytes(range(8)), is_extended_id=False)
        t0 = time.monotonic()
        for _ in range(n):
            bus.send(msg)
        deadline = time.monotonic() + 60.0
        while True:
            taken = node.loop_stats()["frames_in"] - s1["frames_in"]
            if taken >= n or time.monotonic() > deadline:
                break
            time.sleep(0.002)
        t_burst = time.monotonic() - t0
        s2 = node.stats()
        lost = {k: s2[k] - s0[k] for k in ("node_errors", "tx_failed", "port_rx_drops",
                                           "link_lines_malformed", "link_rx_ring_full")}
        lost["not_taken"] = n - (s2["frames_in"] - s1["frames_in"])
    finally:
        bus.shutdown()
        node.stop()
    res = {"n": n, "round_trip_s": t_rt / n, "burst_frame_s": t_burst / n, "where": node.where,
           "way": os.environ.get("ADCS_PIL_WAY", ""), "lost": lost,
           "preop_frames": s2.get("node_preop_frames", 0) - s1.get("node_preop_frames", 0)}
    with open(out_path, "w") as f:
        json.dump(res, f)
    return 0


if __name__ == "__main__":
    a = sys.argv[1:]
    if a[0] == "link":
        sys.exit(link(a[1], a[2], int(a[3]) if len(a) > 3 else 300))
    if len(a) <= 6:
        sys.exit(fault(a[1], a[2], a[3], *a[4:6]))
    rc = 0
    for k in range(1, len(a), 5):
        rc |= fault(*a[k:k + 5])
    sys.exit(rc)
