"""The link's figures measured ON the bus (tools/bench/pil/bench.py runs it through
pil.run_on_bus: in User-Mode Linux the image's QEMU is on the host, pil.HostCm3, the way
$ADCS_PIL_WAY). Writes them as JSON.

    inside.py CANPORT IMAGE OUT.json N

1. The reference of this boot: C <-> C round trips through the Linux port on vcan0
   (adcs-canport ping / echo).
2. With the node pre-operational (nothing of a session runs): N SDO round trips (an expedited
   upload of 0x1000: one frame to the image, its reply back, one at a time), then N frames in
   one burst (frames the pre-operational node takes and drops, counted), timed until the
   image has taken them all (its loop account, read over the monitor).
"""

import json
import os
import re
import subprocess
import sys
import time

import can

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import pil  # noqa: E402

SDO_RX, SDO_TX = icd.ID.OBC_SDO_RX, icd.ID.OBC_SDO_TX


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


def main(canport, image, out_path, n):
    k = 2000
    echo = start([canport, "-q", "echo", "vcan0", str(k), "2000"])
    ping = start([canport, "ping", "vcan0", str(k), "2000"])
    done, t = summary(ping)
    summary(echo)
    c_rt = done / t
    node = pil.start_cm3_node(image, iface="vcan0", icount=5)
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    upload = bytes([0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0])  # read 0x1000:00, the device type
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
        # MAG_MEAS-like frames: the pre-operational node drops them (counted)
        base = node.loop_stats()["frames_in"]
        msg = can.Message(arbitration_id=icd.ID.MAG_MEAS, data=bytes(range(8)), is_extended_id=False)
        t0 = time.monotonic()
        for _ in range(n):
            bus.send(msg)
        deadline = time.monotonic() + 60.0
        while node.loop_stats()["frames_in"] - base < n and time.monotonic() < deadline:
            time.sleep(0.002)
        t_burst = time.monotonic() - t0
        s2 = node.stats()
    finally:
        bus.shutdown()
        node.stop()
    lost = {k: s2[k] - s0[k] for k in ("node_errors", "tx_failed", "port_rx_drops",
                                       "link_lines_malformed")}
    lost["not_taken"] = n - (s2["frames_in"] - base)
    res = {"n": n, "round_trip_s": t_rt / n, "burst_frame_s": t_burst / n, "c_rt_per_s": c_rt,
           "where": node.where, "way": os.environ.get("ADCS_PIL_WAY", ""), "lost": lost,
           "preop_frames": s2.get("node_preop_frames", 0) - s0.get("node_preop_frames", 0)}
    with open(out_path, "w") as f:
        json.dump(res, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])))
