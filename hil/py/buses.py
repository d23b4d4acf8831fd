"""Where a HIL session's bus is (hil/py/hil_session.py runs its nodes there): a vcan bus that
hil/uml/vcanrun brings up (native vcan0, or inside User-Mode Linux, chosen and reported), the
same with the Cortex-M3 image's way onto it (hil/py/pil.py), or a physical interface on this
host. Each runs argv (the session's inside run) there and returns (bus, interrupted): bus is
session.json's "bus" (mode, reason, return code, boot and wall time).
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time

import supervise

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))


@contextlib.contextmanager
def signals_interrupt():
    """SIGINT, SIGTERM and SIGHUP raise KeyboardInterrupt while the bus runs (SIGINT too: a
    session started in the background inherits SIGINT ignored, and Python then installs no
    handler of its own); the handlers before are restored after."""
    def stop(signum, _frame):
        raise KeyboardInterrupt(f"signal {signum}")
    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def vcan(argv: list, vcan_mode: str, timeout_s: float, stderr, **bus_kw) -> tuple:
    """argv inside the vcan bus; SIGINT, SIGTERM and SIGHUP stop it like Ctrl-C (vcanrun stops
    the UML kernel and everything in it on its way out). bus_kw: more arguments of vcanrun.run
    (the cm3 flight node's modules, serial lines and environment)."""
    import vcanrun
    with signals_interrupt():
        try:
            res = vcanrun.run(argv, mode=vcan_mode, timeout=timeout_s, cwd=ROOT,
                              stdout=sys.stdout, stderr=stderr, **bus_kw)
            return {"mode": res.mode, "reason": res.reason, "returncode": res.returncode,
                    "boot_s": res.boot_s, "wall_s": res.wall_s,
                    "host_rt": getattr(res, "host_rt", None)}, False
        except KeyboardInterrupt:
            return {"mode": "?", "returncode": 130}, True


def vcan_cm3(image: str, icount: int, qemu_log: str, argv: list, vcan_mode: str,
             timeout_s: float, stderr) -> tuple:
    """The vcan bus with the Cortex-M3 image's way onto it (hil/py/pil.py): in User-Mode Linux
    QEMU runs on this host (pil.HostCm3: its UART and monitor on the guest's serial lines, the
    slcan discipline and can-gw inside); natively QEMU runs inside, beside the nodes. QEMU's
    messages go to qemu_log."""
    import vcanrun
    import pil
    mods = ["slcan", "can-gw"]
    if vcanrun.probe(vcan_mode).mode != "uml":
        return vcan(argv, vcan_mode, timeout_s, stderr, modules=mods)
    # ADCS_PIL_WAY: the UART's way to the guest's line (pil.HOST_WAYS; the bench compares them)
    with pil.HostCm3(image, icount=icount, log=qemu_log,
                     way=os.environ.get("ADCS_PIL_WAY", "udp")) as h:
        bus, interrupted = vcan(argv, vcan_mode, timeout_s, stderr, modules=mods,
                                env=h.env(), **h.vcan_run_args())
    if isinstance(bus, dict):
        bus["qemu_cpu_s"] = h.qemu_cpu_s  # QEMU's CPU over the run (the boot included)
    return bus, interrupted


def native(argv: list, iface: str, timeout_s: float, stderr) -> tuple:
    """A physical interface on this host (a USB adapter, a board's can0): it must exist and be
    up; nothing is set up or torn down here (hil/README.md "Real hardware in the loop")."""
    st = supervise.iface_state(iface)
    if st.get("error") or not st.get("up"):
        raise SystemExit(f"hil-session: interface {iface} is missing or down ({st}); set it up "
                         f"first, e.g. ip link set {iface} type can bitrate 1000000 && "
                         f"ip link set {iface} up")
    t0 = time.monotonic()
    p = subprocess.Popen(argv, cwd=ROOT, stderr=subprocess.PIPE, text=True)
    with signals_interrupt():
        try:
            for line in p.stderr:
                stderr.write(line)
            rc = p.wait(timeout=timeout_s)
            return {"mode": "native", "reason": f"physical interface {iface}", "returncode": rc,
                    "boot_s": 0.0, "wall_s": time.monotonic() - t0}, False
        except (KeyboardInterrupt, subprocess.TimeoutExpired):
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
            return {"mode": "native", "returncode": 130}, True
