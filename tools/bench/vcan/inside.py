"""Bus figures measured ON the vcan bus (run by tools/bench/60-vcan.sh through hil/uml/vcan-run):
C-to-C flood and round trips through the Linux port, cangen to candump, python-can round trips
against the C port. Prints one line per figure."""

import re
import subprocess
import sys
import time

import can

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)

CANPORT = sys.argv[1]
DEV = "vcan0"


def start(argv):
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.stderr.readline().strip() != "ready":
        raise SystemExit(f"{argv[1:]} did not start")
    return p


def summary(p):
    _, err = p.communicate(timeout=120)
    m = re.search(r"(\d+)/(\d+) frames in ([0-9.]+) s.*rx_drops (\d+)", err)
    if not m:
        raise SystemExit(f"no summary: {err}")
    return int(m[1]), int(m[2]), float(m[3]), int(m[4])


n = 100000
rx = start([CANPORT, "-q", "-r", str(64 << 20), "count", DEV, str(n), "1000"])
tx = start([CANPORT, "flood", DEV, str(n)])
sent, _, t_tx, _ = summary(tx)
got, _, t_rx, drops = summary(rx)
print(f"C->C flood, Linux port: {sent} frames sent in {t_tx:.2f} s ({sent / t_tx:,.0f} frames/s); "
      f"received {got} ({got / t_rx:,.0f} frames/s), counted as dropped {drops}")

n = 20000
echo = start([CANPORT, "-q", "echo", DEV, str(n), "2000"])
ping = start([CANPORT, "ping", DEV, str(n), "2000"])
done, _, t, _ = summary(ping)
summary(echo)
print(f"C<->C round trips (request 0x601, reply 0x581), Linux port: {done} in {t:.2f} s "
      f"({done / t:,.0f} round trips/s, {2 * done / t:,.0f} frames/s)")

n = 100000
dump = subprocess.Popen(["candump", "-n", str(n), "-r", str(64 << 20), DEV],
                        stdout=subprocess.DEVNULL)
time.sleep(0.3)
t0 = time.monotonic()
subprocess.run(["cangen", DEV, "-g", "0", "-n", str(n), "-I", "i", "-L", "8", "-D", "i"],
               check=True, timeout=120)
t_gen = time.monotonic() - t0
try:
    dump.wait(timeout=60)
    t = time.monotonic() - t0
    print(f"cangen -> candump (-n {n}, output discarded): all {n} frames in {t:.2f} s "
          f"({n / t:,.0f} frames/s; cangen done after {t_gen:.2f} s)")
except subprocess.TimeoutExpired:
    dump.kill()
    dump.wait()
    print(f"cangen -> candump: candump had not received all {n} frames 60 s after cangen "
          f"ended (frames were lost)")

n = 2000
echo = start([CANPORT, "-q", "echo", DEV, str(n), "2000"])
bus = can.Bus(interface="socketcan", channel=DEV)
ok = 0
t0 = time.perf_counter()
for k in range(n):
    req = can.Message(arbitration_id=icd.ID.OBC_SDO_RX, is_extended_id=False, data=k.to_bytes(8, "little"))
    bus.send(req, timeout=1.0)
    while True:
        rep = bus.recv(1.0)
        if rep is None or rep.arbitration_id == icd.ID.OBC_SDO_TX:
            break
    ok += rep is not None and bytes(rep.data) == bytes(req.data)
t = time.perf_counter() - t0
bus.shutdown()
summary(echo)
print(f"python-can <-> C port round trips: {ok} of {n} in {t:.2f} s ({ok / t:,.0f} round trips/s)")
