"""The guest's side of the link alone (tools/bench/pil/bench.py runs it inside User-Mode Linux,
its /dev/ttyS0 a stream socket to adcs-pil-relay --sink on the host, which answers every line
with a CR at once and drops it): Linux's slcan discipline on the line, interface up at 1 Mbit/s,
then N frames sent at once on it, timed until the driver has written them all (tx_packets).
Prints "guest_frame_us X".

    guest.py N
"""

import fcntl
import os
import socket
import struct
import subprocess
import sys
import termios
import time
import tty

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)

N_SLCAN, SIOCGIFNAME = 17, 0x8910


def main(n: int) -> int:
    fd = os.open("/dev/ttyS0", os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd)
    fcntl.ioctl(fd, termios.TIOCSETD, struct.pack("i", N_SLCAN))
    name = fcntl.ioctl(fd, SIOCGIFNAME, b"\0" * 16).split(b"\0", 1)[0].decode()
    subprocess.run(["ip", "link", "set", name, "type", "can", "bitrate", "1000000"], check=True)
    subprocess.run(["ip", "link", "set", name, "txqueuelen", "1000", "up"], check=True)
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((name,))
    path = f"/sys/class/net/{name}/statistics/tx_packets"

    def sent():
        with open(path) as f:
            return int(f.read())
    frame = struct.pack("=IB3x8s", icd.ID.MAG_MEAS, 8, bytes(range(8)))
    base = sent()
    t0 = time.monotonic()
    for _ in range(n):
        s.send(frame)
    while sent() - base < n and time.monotonic() - t0 < 60:
        time.sleep(0.001)
    t = time.monotonic() - t0
    print(f"guest_frame_us {t / n * 1e6:.1f} sent {sent() - base}")
    return 0


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1])))
