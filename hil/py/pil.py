"""Processor in the loop: a Cortex-M3 image under QEMU as a node on a SocketCAN bus.

The image's CAN link is the slcan line protocol on its UART 0 (fsw/port/mcu). Here:

    qemu-system-arm -M BOARD -icount shift=N -S        UART 0 on a chardev (see HostCm3 for the
                                                       ways), a QMP monitor, paused
    the guest's end of the line, raw, with Linux's     -> canN (the kernel's slcan.ko; Debian's
    slcan discipline (TIOCSETD N_SLCAN), bit rate      6.1 names it canN), monitor "cont", ifup
    1 Mbit/s                                           (the driver sends C, S8, O; the image
                                                       answers and sends its CANopen boot-up
                                                       message 0x701 [00]), awaited on canN
    can-gw both ways canN <-> IFACE (-e)               every frame of the image on IFACE,
                                                       every frame on IFACE to the image

BOARD is the image's (board_of: mps2-an385 or lm3s6965evb, fsw/port/mcu/board/; the build puts
each board's images in its own directory, cm3_bin). Run it where the bus is, i.e. inside ``hil/uml/vcan-run --module slcan --module can-gw -- ...``
(or natively on a host with CAN). Inside User-Mode Linux QEMU runs on the host (HostCm3): the
guest's serial lines lead to its UART and its monitor. With ``iface=None`` no gateway is made
and the nodes of the session use ``handle.iface`` (canN) directly, a "shared interface".

    from pil import start_cm3_node
    node = start_cm3_node("build/cm3/bin/adcs-fsw-fixed.elf", iface="vcan0", icount=5)
    ...                                   # the session
    node.stats()                          # the image's loop, port and node counters (monitor)
    node.stop()                           # gateway rules deleted, QEMU quit, slcan detached

From outside the bus: ``run_on_bus(image, argv, icount=5, timeout=...)`` brings the bus up
(hil/uml/vcanrun) the fastest way for the image and runs argv there.

As a session's flight node (hil/session --flight-node cm3, hil/py/hil_session.py):
``python3 hil/py/pil.py IMAGE [--iface vcan0] [--icount N] [--stats FILE] [-- CMD...]`` starts
the node, says "pil: ready" on standard error, runs CMD (or waits for SIGTERM/SIGINT), writes
the image's counters and the target's figures to FILE (session_stats), stops it.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import select
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import termios
import time
import tty
from typing import Optional, Sequence

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
from cm3_layout import LAYOUTS  # noqa: E402  (generated from the C: tools/gen-cm3-layout.py)
from elf32 import ElfError, image_size, symbols  # noqa: E402
from qmp import Monitor, QmpError  # noqa: E402
sys.path.append(os.path.join(ROOT, "tools"))
from adcs_consts import CYCLE_S  # noqa: E402  (the control cycle: fsw/od/adcs_od.toml)

QEMU = "qemu-system-arm"

N_SLCAN = 17                 # <linux/tty.h>
TIOCSETD = termios.TIOCSETD  # 0x5423
SIOCGIFNAME = 0x8910
BOOTUP_ID = icd.ID.OBC_HEARTBEAT  # the CANopen boot-up message of the onboard computer
CAN_FRAME = struct.Struct("=IB3x8s")  # Linux's struct can_frame

# The C structs read from the image's RAM, by their layouts (hil/py/cm3_layout.py): the loop's
# account (image_loop_stats_t), the link's and the port's counters (adcs_port_mcu_counters_t,
# adcs_can_counters_t).
LOOP_STRUCT, LINK_STRUCT, PORT_STRUCT = ("image_loop_stats_t", "adcs_port_mcu_counters_t",
                                         "adcs_can_counters_t")


def fields(struct_name: str) -> tuple:
    return tuple(f for f, _, _ in LAYOUTS[struct_name][0])


def _drv_names(board: str, field: str) -> str:
    """fsw_node_report's name of a driver counter (fsw/node/node_report.c): "rejected_mag_dlc",
    "missed_mag"."""
    return f"rejected_{board}_{field[9:]}" if field.startswith("rejected_") else f"{field}_{board}"


# The records of the image's node map (image_loop.h image_node_map), in its order: the struct
# each record holds (None: one value) and the names its fields get in fsw-stats.txt, those of
# fsw_node_report where it has them. A one-value record of fewer than 4 bytes is a byte.
NODE_MAP = (
    ("fsw_node_counters_t", tuple("core_errors" if f == "step_errors" else "node_" + f
                                  for f in fields("fsw_node_counters_t"))),
    ("sdo_counters_t", tuple("sdo_" + f for f in fields("sdo_counters_t"))),
    *((None, (n,)) for n in ("nmt_state", "node_refusal", "node_active_crc", "fsw_cycles",
                             "fsw_mode_end", "fsw_transitions", "law_errors", "cmd_saturated")),
    *(("drv_counters_t", tuple(_drv_names(b, f) for f in fields("drv_counters_t")))
      for b in ("mag", "mtq", "asb", "mode_cmd", "other")))
SYSTICK_NS = 40              # the port's SysTick: 25 MHz
CPU_HZ = 48_000_000          # the Cortex-M3 the load is quoted for (one instruction a cycle)


# The boards of the mcu port (fsw/port/mcu/board/) and where the build puts their images
# (make CROSS_COMPILE=arm-none-eabi- BOARD=...): the default board's in build/cm3.
BOARDS = ("mps2-an385", "lm3s6965evb")
DEFAULT_BOARD = "mps2-an385"


class PilError(RuntimeError):
    pass


# what a node's operations may raise: its own errors, the monitor's and the ELF reader's
ERRORS = (PilError, QmpError, ElfError)


def cm3_bin(board: str = DEFAULT_BOARD) -> str:
    """The directory of the board's Cortex-M3 images."""
    if board not in BOARDS:
        raise PilError(f"board {board!r}: one of {', '.join(BOARDS)}")
    suffix = "" if board == DEFAULT_BOARD else f"-{board}"
    return os.path.join(ROOT, "build", f"cm3{suffix}", "bin")


def board_of(image: str) -> str:
    """The board an image was built for: the marker symbol its board file defines
    (adcs_board_<name>, fsw/port/mcu/board/<board>/); an image without one (a test image that
    links no board file) is the default board's, unless its path says otherwise."""
    syms = symbols(image)
    for b in BOARDS:
        if "adcs_board_" + b.replace("-", "_") in syms:
            return b
    for b in BOARDS:
        if b != DEFAULT_BOARD and os.sep + f"cm3-{b}" + os.sep in os.path.abspath(image):
            return b
    return DEFAULT_BOARD


def _run(argv: Sequence[str], check: bool = True) -> subprocess.CompletedProcess:
    r = subprocess.run(list(argv), capture_output=True, text=True, timeout=20)
    if check and r.returncode != 0:
        raise PilError(f"{' '.join(argv)}: {r.stderr.strip() or r.returncode}")
    return r


def qemu_argv(image: str, icount: int, uart_fd: int, monitor: Sequence[str],
              extra: Sequence[str] = (), uart_chardev: Optional[str] = None,
              mux: bool = False) -> list[str]:
    """The QEMU command of a node: paused (-S), UART 0 on the pty master uart_fd (an fd set:
    QEMU's serial backend, which sets it raw) or on the chardev options uart_chardev (id
    "can"), behind QEMU's multiplexer if mux (the UART then takes the bytes the backend has
    buffered as fast as the image reads them, instead of one per main-loop iteration: see
    HostCm3), -icount shift=icount with sleep=on (while the core sleeps in WFI the virtual
    clock follows real time, so the watchdog and the SysTick keep counting while the image
    waits for the harness)."""
    chardev = uart_chardev or "serial,id=can,path=/dev/fdset/1"
    fdset = [] if uart_chardev else ["-add-fd", f"fd={uart_fd},set=1"]
    return [QEMU, "-M", board_of(image), "-cpu", "cortex-m3", "-display", "none", "-nodefaults",
            "-nic", "none", "-icount", f"shift={icount},align=off,sleep=on", *fdset,
            "-chardev", chardev + (",mux=on" if mux else ""), "-serial", "chardev:can",
            *monitor, "-S", *extra, "-kernel", os.path.abspath(image)]


TIOCSPTLCK = 0x40045431      # _IOW('T', 0x31, int)
TIOCGPTPEER = 0x5441         # _IO('T', 0x41)
_DEVPTS = ""


def openpty() -> tuple[int, int]:
    """A pseudo-terminal pair (master, slave). Inside User-Mode Linux /dev is the host's, seen
    through hostfs, and has no devpts of the guest: a devpts instance of our own is mounted
    (once per run, in a private directory) and the pair is taken from its ptmx, the slave
    through TIOCGPTPEER, so that no path under /dev is needed."""
    global _DEVPTS
    if os.path.exists("/dev/pts/ptmx"):
        return os.openpty()
    if not _DEVPTS:
        d = os.path.join(tempfile.mkdtemp(prefix="adcs-pil-devpts."), "pts")
        os.makedirs(d)
        _run(["mount", "-t", "devpts", "-o", "newinstance,ptmxmode=0600,mode=0600", "devpts", d])
        _DEVPTS = d
    master = os.open(os.path.join(_DEVPTS, "ptmx"), os.O_RDWR | os.O_NOCTTY)
    fcntl.ioctl(master, TIOCSPTLCK, struct.pack("i", 0))
    slave = fcntl.ioctl(master, TIOCGPTPEER, os.O_RDWR | os.O_NOCTTY)
    return master, slave


# The link between the line and the bus (ADCS_PIL_LINK): "burst", adcs-pil-bridge
# (tools/pil/pil_bridge.c: the bus's frames queued when it wakes written to the line in one
# write, the image's lines read in one read and sent in one sendmmsg), or "slcan", Linux's
# slcan discipline and can-gw (one frame in flight: each waits for the line's write wake-up).
LINKS = ("burst", "slcan")
DEFAULT_LINK = "slcan"
BRIDGE = os.path.join(ROOT, "build", "host", "bin", "adcs-pil-bridge")


def _end(p: subprocess.Popen) -> None:
    """End a helper process of ours (its own session): SIGTERM, then SIGKILL after 5 s."""
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def _can_socket(iface: str) -> socket.socket:
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((iface,))
    return s


class Cm3Node:
    """A running image: QEMU, the terminal of its UART with the slcan discipline, the gateway
    rules. QEMU runs here (line None), or outside, on the host of the User-Mode Linux bus
    (HostCm3): then line is the guest's serial line to its UART and monitor_line the one to
    its monitor."""

    def __init__(self, image: str, iface: Optional[str], icount: int, extra_qemu: Sequence[str],
                 bitrate: int, txqueuelen: int, line: Optional[str] = None,
                 monitor_line: Optional[str] = None, link: str = DEFAULT_LINK) -> None:
        if link not in LINKS:
            raise PilError(f"link {link!r}: one of {', '.join(LINKS)}")
        self.image = os.path.abspath(image)
        self.gw_iface = iface
        # the burst link needs a bus to bridge to; a shared interface is the driver's
        self.link = link if iface else "slcan"
        self.bridge: Optional[subprocess.Popen] = None
        self.bridge_stats: dict = {}
        self.icount = icount
        self.dir = tempfile.mkdtemp(prefix="adcs-pil.")
        self.qemu: Optional[subprocess.Popen] = None
        self.mon: Optional[Monitor] = None
        self.mon_fd = -1
        self.slave_fd = -1
        self.slcan = ""
        self.rules: list[list[str]] = []
        self.t_start = time.monotonic()
        self.boot_s = 0.0
        self.where = "here" if line is None else "host"
        self.syms = symbols(self.image)
        try:
            if line is None:
                mon_path = os.path.join(self.dir, "monitor.sock")
                master, self.slave_fd = openpty()
                try:
                    self.qemu = subprocess.Popen(
                        qemu_argv(image, icount, master,
                                  ["-qmp", f"unix:{mon_path},server=on,wait=off"], extra_qemu),
                        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                        stderr=subprocess.PIPE, text=True, pass_fds=(master,),
                        start_new_session=True)
                finally:
                    os.close(master)
                try:
                    self.mon = Monitor.unix(mon_path)
                except QmpError:
                    err = self.qemu.stderr.read() if self.qemu.poll() is not None else ""
                    raise PilError(f"QEMU did not start: {err.strip()}")
            else:
                if monitor_line is None:
                    raise PilError("a node on a serial line needs its monitor line too")
                self.slave_fd = os.open(line, os.O_RDWR | os.O_NOCTTY)
                self.mon_fd = os.open(monitor_line, os.O_RDWR | os.O_NOCTTY)
                tty.setraw(self.mon_fd)
                self.mon = Monitor(self.mon_fd)
            if self.link == "burst":
                self._attach_bridge()
            else:
                self._attach(bitrate, txqueuelen)
        except BaseException:
            self.stop()
            raise

    def _attach(self, bitrate: int, txqueuelen: int) -> None:
        assert self.mon is not None
        # The slave in raw mode, held open for the session: the discipline lives as long as
        # the terminal is open.
        tty.setraw(self.slave_fd)
        fcntl.ioctl(self.slave_fd, TIOCSETD, struct.pack("i", N_SLCAN))
        name = fcntl.ioctl(self.slave_fd, SIOCGIFNAME, b"\0" * 16)
        self.slcan = name.split(b"\0", 1)[0].decode()
        watch = None
        try:
            if bitrate:
                # With a bit rate the driver sends "C\rS8\rO\r" when the interface comes up
                # and waits for each to be written: the image must run. It answers, and sends
                # its boot-up message again on the reopened channel (the first one, sent while
                # the interface was down, went nowhere).
                _run(["ip", "link", "set", self.slcan, "type", "can", "bitrate", str(bitrate)])
                _run(["ip", "link", "set", self.slcan, "txqueuelen", str(txqueuelen)])
                watch = _can_socket(self.slcan)
                self.mon.execute("cont")
                _run(["ip", "link", "set", self.slcan, "up"])
            else:
                _run(["ip", "link", "set", self.slcan, "txqueuelen", str(txqueuelen), "up"])
                watch = _can_socket(self.slcan)
                self.mon.execute("cont")
            deadline = time.monotonic() + 20.0
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise PilError(f"no boot-up message from {self.image} on {self.slcan}")
                r, _, _ = select.select([watch], [], [], left)
                if r:
                    try:
                        can_id, dlc, data = CAN_FRAME.unpack(watch.recv(16))
                    except OSError as e:  # ENETDOWN, once: bound before the interface was up
                        if e.errno != errno.ENETDOWN:
                            raise
                        continue
                    if can_id == BOOTUP_ID and dlc == 1 and data[0] == 0:
                        break
            if bitrate:
                # The one seen may be the power-on message, if it reached the driver after the
                # interface came up; the one for the driver's "O" follows. Wait until the
                # image has sent that one (its loop account), then until the line is quiet,
                # so that no boot-up message of the start reaches the session's bus.
                self._settle(watch)
        finally:
            if watch is not None:
                watch.close()
        if self.gw_iface:
            for src, dst in ((self.slcan, self.gw_iface), (self.gw_iface, self.slcan)):
                rule = ["-s", src, "-d", dst, "-e"]
                _run(["cangw", "-A", *rule])
                self.rules.append(rule)
        self.boot_s = time.monotonic() - self.t_start
        self.starts0 = self.loop_stats()["starts"]  # a reset from here on is the session's

    def _attach_bridge(self, bound_s: float = 20.0) -> None:
        """Link "burst": adcs-pil-bridge between the raw line and the bus (no discipline, no
        gateway). It opens the channel as Linux's driver would ("C", "S8", "O") and forwards
        nothing until the image's power-on boot-up message and the one for the reopened
        channel have come (so neither reaches the session's bus), then says "forwarding"."""
        assert self.mon is not None
        if not os.access(BRIDGE, os.X_OK):
            raise PilError(f"{BRIDGE} is not built: run make")
        tty.setraw(self.slave_fd)
        self._bridge_err = tempfile.TemporaryFile(mode="w+")
        self.bridge = subprocess.Popen(
            [BRIDGE, "--line-fd", str(self.slave_fd), "--iface", self.gw_iface, "--open",
             "--hold-bootups", "2"], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=self._bridge_err, pass_fds=(self.slave_fd,), start_new_session=True)
        self.slcan = "adcs-pil-bridge"
        self.mon.execute("cont")
        line = self._bridge_line(bound_s)
        if line != "pil-bridge: forwarding":
            raise PilError(f"{self.image}: the bridge did not start forwarding ({line!r}; "
                           f"{self._bridge_tail()})")
        w = self.loop_stats()
        if w["channel_opens"] < 2 or w["opens_announced"] != w["channel_opens"]:
            raise PilError(f"{self.image}: the channel's reopening not announced ({w})")
        self.boot_s = time.monotonic() - self.t_start
        self.starts0 = w["starts"]  # a reset from here on is the session's

    def _bridge_line(self, timeout_s: float) -> str:
        """The bridge's next line on standard output ("" at its end or the timeout)."""
        assert self.bridge is not None and self.bridge.stdout is not None
        fd = self.bridge.stdout.fileno()
        buf = b""
        end = time.monotonic() + timeout_s
        while not buf.endswith(b"\n"):
            r, _, _ = select.select([fd], [], [], max(0.0, end - time.monotonic()))
            if not r:
                return ""
            c = os.read(fd, 1)
            if not c:
                return ""
            buf += c
        return buf.decode("ascii", "replace").strip()

    def _bridge_tail(self) -> str:
        self._bridge_err.seek(0)
        return self._bridge_err.read()[-500:].strip()

    @staticmethod
    def _counters(line: str) -> dict:
        m = re.search(r"pil-bridge: (bus_wakes .*)", line)
        if not m:
            return {}
        parts = m.group(1).split()
        return {parts[k]: int(parts[k + 1]) for k in range(0, len(parts) - 1, 2)}

    def _settle(self, watch: socket.socket, quiet_s: float = 0.2, bound_s: float = 10.0) -> None:
        deadline = time.monotonic() + bound_s
        while True:
            w = self.loop_stats()
            if w["channel_opens"] >= 2 and w["opens_announced"] == w["channel_opens"]:
                break
            if time.monotonic() > deadline:
                raise PilError(f"{self.image}: the boot-up for the reopened channel did not go "
                               f"out ({w})")
            time.sleep(0.02)
        while time.monotonic() < deadline:
            r, _, _ = select.select([watch], [], [], quiet_s)
            if not r:
                return
            watch.recv(16)
        raise PilError(f"{self.image}: {self.slcan} did not fall quiet")

    @property
    def iface(self) -> str:
        """The interface the session's other nodes use."""
        return self.gw_iface or self.slcan

    def read_symbol(self, name: str, words: int = 1) -> list[int]:
        if self.mon is None or name not in self.syms:
            raise PilError(f"no symbol {name} in {self.image}")
        return self.mon.read_words(self.syms[name], words)

    def read_bytes(self, addr: int, n: int) -> bytes:
        assert self.mon is not None
        return bytes(self.mon.read_memory(addr, n, "b"))

    def read_struct(self, addr: int, struct_name: str) -> dict:
        """The fields of a C struct at addr (its layout: LAYOUTS), read as words."""
        layout = LAYOUTS[struct_name][0]
        n = -(-max(off + size for _, off, size in layout) // 4)
        assert self.mon is not None
        raw = b"".join(w.to_bytes(4, "little") for w in self.mon.read_words(addr, n))
        return {f: int.from_bytes(raw[off:off + size], "little") for f, off, size in layout}

    def read_symbol_struct(self, name: str, struct_name: str) -> dict:
        if self.mon is None or name not in self.syms:
            raise PilError(f"no symbol {name} in {self.image}")
        return self.read_struct(self.syms[name], struct_name)

    def loop_stats(self) -> dict:
        """The image's loop account alone (image_loop_stats_t): one read over the monitor."""
        return self.read_symbol_struct("image_loop_stats", LOOP_STRUCT)

    def stats(self) -> dict:
        """The image's loop account (image_loop_stats_t), its port counters and its node's
        counters (through image_node_map), read from RAM over the monitor, as a debugger
        would."""
        s = self.loop_stats()
        s.update({f"link_{k}": v for k, v in
                  self.read_symbol_struct("mcu_link_cnt", LINK_STRUCT).items()})
        s.update({f"port_{k}": v for k, v in
                  self.read_symbol_struct("mcu_can_cnt", PORT_STRUCT).items()})
        if "image_node_map" in self.syms:
            m = self.read_symbol("image_node_map", 2 * len(NODE_MAP))
            for k, (struct_name, names) in enumerate(NODE_MAP):
                addr, size = m[2 * k], m[2 * k + 1]
                if struct_name is None:
                    if size < 4:
                        s[names[0]] = int.from_bytes(self.read_bytes(addr, size), "little")
                    elif size == 4:
                        s[names[0]] = self.mon.read_words(addr, 1)[0]
                    else:
                        raise PilError(f"image_node_map record {k}: {size} bytes, "
                                       f"pil.NODE_MAP reads one value ({names[0]})")
                    continue
                if size != LAYOUTS[struct_name][1]:
                    raise PilError(f"image_node_map record {k}: {size} bytes, {struct_name} "
                                   f"has {LAYOUTS[struct_name][1]} (hil/py/cm3_layout.py)")
                s.update(zip(names, self.read_struct(addr, struct_name).values()))
            s["fsw_rejected"] = sum(v for k, v in s.items() if k.startswith("rejected_"))
            s["fsw_missed"] = sum(s[f"missed_{b}"] for b in ("mag", "mtq", "asb"))
            s["fsw_stale"] = sum(s[f"rejected_{b}_stale"] for b in ("mag", "mtq", "asb"))
        return s

    def link_stats(self) -> dict:
        """The slcan interface's kernel counters (ip -s link); link "burst": the bridge's
        (bridge_*), asked for with SIGUSR2."""
        if self.link == "burst":
            if self.bridge is not None and self.bridge.poll() is None:
                self.bridge.send_signal(signal.SIGUSR2)
                self.bridge_stats = self._counters(self._bridge_line(5.0)) or self.bridge_stats
            return {f"bridge_{k}": v for k, v in self.bridge_stats.items()}
        out = {}
        for k in ("rx_packets", "tx_packets", "rx_dropped", "tx_dropped", "rx_errors",
                  "tx_errors", "rx_over_errors"):
            try:
                with open(f"/sys/class/net/{self.slcan}/statistics/{k}") as f:
                    out[k] = int(f.read())
            except OSError:
                pass
        return out

    def gw_stats(self) -> str:
        return _run(["cangw", "-L"], check=False).stdout if self.rules else ""

    def stop(self) -> None:
        """Delete the gateway rules, stop QEMU, detach the discipline (closing the terminal
        unregisters slcanN). Safe to call twice."""
        for rule in self.rules:
            _run(["cangw", "-D", *rule], check=False)
        self.rules = []
        if self.bridge is not None:
            _end(self.bridge)
            self.bridge_stats = self._counters(self._bridge_tail()) or self.bridge_stats
            self.bridge.stdout.close()
            self._bridge_err.close()
            self.bridge = None
        if self.slcan and self.link == "slcan" and self.slave_fd >= 0:
            # Down while the image runs: with a bit rate the driver sends "C\r" and waits for it.
            _run(["ip", "link", "set", self.slcan, "down"], check=False)
        if self.mon is not None:
            if self.where == "host":
                # QEMU on the host is HostCm3's: left paused and reset, so that the next
                # session on this bus starts the image from power-on (HostCm3.close ends it)
                try:
                    self.mon.execute("stop")
                    self.mon.execute("system_reset")
                except QmpError:
                    pass
            else:
                self.mon.quit()
            self.mon.close()
            self.mon = None
        if self.mon_fd >= 0:
            os.close(self.mon_fd)
            self.mon_fd = -1
        if self.qemu is not None:
            try:
                self.qemu.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(self.qemu.pid, signal.SIGKILL)
                self.qemu.wait()
            self.qemu = None
        if self.slave_fd >= 0:
            if self.link == "slcan":
                try:
                    fcntl.ioctl(self.slave_fd, TIOCSETD, struct.pack("i", 0))  # back to N_TTY
                except OSError:
                    pass
            os.close(self.slave_fd)
            self.slave_fd = -1
        shutil.rmtree(self.dir, ignore_errors=True)


def start_cm3_node(image: str, iface: Optional[str] = "vcan0", icount: int = 0,
                   extra_qemu: Sequence[str] = (), bitrate: int = 1000000,
                   txqueuelen: int = 1000, line: Optional[str] = None,
                   monitor_line: Optional[str] = None, use_env: bool = True,
                   link: Optional[str] = None) -> Cm3Node:
    """Start IMAGE under QEMU (-icount shift=ICOUNT) as a node on IFACE (None: on its own
    slcan interface, handle.iface); returns once its boot-up message is on the bus.

    Where QEMU runs: here (a process beside the caller, inside the bus), unless line and
    monitor_line name serial lines to a QEMU that HostCm3 started on the host of the User-Mode
    Linux bus (the faster way there: hil/README.md "Processor in the loop"). Without arguments
    they come from ADCS_PIL_LINE and ADCS_PIL_MONITOR, which HostCm3.env() sets (use_env
    False: QEMU here whatever the environment says)."""
    if use_env:
        line = line or os.environ.get("ADCS_PIL_LINE") or None
        monitor_line = monitor_line or os.environ.get("ADCS_PIL_MONITOR") or None
        link = link or os.environ.get("ADCS_PIL_LINK") or None
    return Cm3Node(image, iface, icount, extra_qemu, bitrate, txqueuelen, line, monitor_line,
                   link or DEFAULT_LINK)


RELAY = os.path.join(ROOT, "build", "host", "bin", "adcs-pil-relay")
HOST_WAYS = ("udp", "pty-mux", "pty", "udp-direct")


class HostCm3:
    """QEMU with IMAGE on this host for a User-Mode Linux bus: its UART and its monitor become
    the guest's serial lines ssl<N> and ssl<N+1> (/dev/ttyS<N>, /dev/ttyS<N+1>). QEMU waits
    paused until the node inside attaches.

        with HostCm3(image, icount=0) as h:
            vcanrun.run(cmd, modules=["slcan", "can-gw"], env=h.env(os.environ), **h.vcan_run_args())
        # inside cmd: start_cm3_node(image) picks the lines up from the environment

    QEMU runs natively instead of as a traced process of the guest: every system call of its
    main loop (one or more per UART byte) would cost a User-Mode Linux context switch.

    The UART's way to the guest's line (way; hil/README.md "Processor in the loop" has the
    figures of each):
      "pty"      a host pseudo-terminal: QEMU's serial backend on the master, the guest's line
                 on the slave. QEMU hands the UART one byte per main-loop iteration (the CMSDK
                 UART holds one), each a round of thread hand-offs.
      "pty-mux"  the same behind QEMU's chardev multiplexer, which buffers what the backend
                 read and gives the UART its next byte within the image's read of the last.
      "udp"      (default) QEMU's UDP backend behind the multiplexer (it reads a whole
                 datagram at once) and adcs-pil-relay (tools/pil/pil_relay.c) between it and
                 the guest's line, a host stream socket pair: the relay also answers each line
                 of the guest with a CR between the image's lines, the wake-up User-Mode
                 Linux's line never gives Linux's slcan driver, so several frames are in
                 flight instead of one.
      "udp-direct" the same without the multiplexer: the UDP backend hands the UART what it
                 can take of the datagram at each main-loop round (one byte into the CMSDK UART
                 of mps2-an385, up to 16 into the PL011's FIFO of lm3s6965evb)."""

    def __init__(self, image: str, icount: int = 0, ssl: int = 0,
                 extra_qemu: Sequence[str] = (), log: Optional[str] = None,
                 way: str = "udp", link: Optional[str] = None) -> None:
        if way not in HOST_WAYS:
            raise PilError(f"way {way!r}: one of {', '.join(HOST_WAYS)}")
        link = link or os.environ.get("ADCS_PIL_LINK") or DEFAULT_LINK
        if link not in LINKS:
            raise PilError(f"link {link!r}: one of {', '.join(LINKS)}")
        self.image, self.ssl, self.way, self.link = os.path.abspath(image), ssl, way, link
        self.relay: Optional[subprocess.Popen] = None
        self.relay_stats: dict = {}
        self.qemu_cpu_s = 0.0
        self._guest_end: Optional[socket.socket] = None
        mon_m, self.mon_s = os.openpty()
        tty.setraw(self.mon_s)
        to_close = [mon_m]
        try:
            if way in ("udp", "udp-direct"):
                argv = self._start_relay(image, icount, extra_qemu, mux=way == "udp")
            else:
                uart_m, self.uart_s = os.openpty()
                tty.setraw(self.uart_s)
                to_close.append(uart_m)
                argv = qemu_argv(image, icount, uart_m, [], extra_qemu, mux=way == "pty-mux")
            argv[argv.index("-S"):argv.index("-S")] = [
                "-add-fd", f"fd={mon_m},set=2", "-chardev", "serial,id=mon,path=/dev/fdset/2",
                "-mon", "chardev=mon,mode=control"]
            # QEMU's messages: to log (a file), else discarded (a pipe nobody reads could fill)
            err = open(log, "w", encoding="utf-8") if log else subprocess.DEVNULL
            try:
                self.qemu = subprocess.Popen(argv, stdin=subprocess.DEVNULL,
                                             stdout=subprocess.DEVNULL, stderr=err,
                                             pass_fds=tuple(to_close), start_new_session=True)
            finally:
                if log:
                    err.close()
        except BaseException:
            self._stop_relay()
            raise
        finally:
            for fd in to_close:
                os.close(fd)

    def _start_relay(self, image: str, icount: int, extra_qemu: Sequence[str],
                     mux: bool = True) -> list:
        """The guest's line on a host stream socket pair, the relay between its other end
        and a UDP socket connected to QEMU's UDP chardev; returns QEMU's command."""
        guest_end, relay_end = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            if not os.access(RELAY, os.X_OK):
                raise PilError(f"{RELAY} is not built: run make")
            udp.bind(("127.0.0.1", 0))
            probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            probe.bind(("127.0.0.1", 0))
            qemu_port = probe.getsockname()[1]
            probe.close()  # QEMU binds it next (a port taken in between fails QEMU's start)
            udp.connect(("127.0.0.1", qemu_port))
            self._relay_err = tempfile.TemporaryFile(mode="w+")
            self.relay = subprocess.Popen(
                [RELAY, "--line-fd", str(relay_end.fileno()), "--udp-fd", str(udp.fileno()),
                 *(["--no-crs"] if self.link == "burst" else [])],
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._relay_err,
                pass_fds=(relay_end.fileno(), udp.fileno()), start_new_session=True)
            chardev = (f"udp,id=can,host=127.0.0.1,port={udp.getsockname()[1]},"
                       f"localaddr=127.0.0.1,localport={qemu_port}")
        except BaseException:
            guest_end.close()
            raise
        finally:
            relay_end.close()
            udp.close()
        self._guest_end = guest_end
        self.uart_s = guest_end.fileno()
        return qemu_argv(image, icount, -1, [], extra_qemu, uart_chardev=chardev, mux=mux)

    def _stop_relay(self) -> None:
        if self.relay is None:
            return
        _end(self.relay)
        self._relay_err.seek(0)
        m = re.search(r"pil-relay: (.*)", self._relay_err.read())
        if m:
            parts = m.group(1).split()
            self.relay_stats = {parts[k]: int(parts[k + 1]) for k in range(0, len(parts) - 1, 2)}
        self._relay_err.close()
        self.relay = None

    def vcan_run_args(self) -> dict:
        return {"uml_args": [f"ssl{self.ssl}=fd:{self.uart_s}", f"ssl{self.ssl + 1}=fd:{self.mon_s}"],
                "pass_fds": (self.uart_s, self.mon_s)}

    def env(self, base=None) -> dict:
        e = dict(os.environ if base is None else base)
        e["ADCS_PIL_LINE"] = f"/dev/ttyS{self.ssl}"
        e["ADCS_PIL_MONITOR"] = f"/dev/ttyS{self.ssl + 1}"
        e["ADCS_PIL_WAY"] = self.way
        e["ADCS_PIL_LINK"] = self.link
        return e

    def cpu_s(self) -> float:
        """QEMU's CPU time so far (user + system, /proc), 0 once it has ended."""
        try:
            with open(f"/proc/{self.qemu.pid}/stat") as f:
                v = f.read().rsplit(")", 1)[1].split()
            return (int(v[11]) + int(v[12])) / os.sysconf("SC_CLK_TCK")
        except (OSError, IndexError, ValueError):
            return 0.0

    def close(self) -> None:
        if self.qemu.poll() is None:
            self.qemu_cpu_s = self.cpu_s()  # its whole run's, read before it ends
            self.qemu.terminate()  # the node inside left it paused (Cm3Node.stop)
            try:
                self.qemu.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(self.qemu.pid, signal.SIGKILL)
                self.qemu.wait()
        self._stop_relay()
        if self._guest_end is not None:
            self._guest_end.close()
            self._guest_end = None
        else:
            try:
                os.close(self.uart_s)
            except OSError:
                pass
        try:
            os.close(self.mon_s)
        except OSError:
            pass

    def __enter__(self) -> "HostCm3":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_on_bus(image: str, argv: Sequence[str], icount: int = 0, env=None,
               way: Optional[str] = None, **kw):
    """Run argv on a bus (hil/uml/vcanrun.run, with the slcan and can-gw modules) where
    start_cm3_node(image) finds the fastest way to the image: in User-Mode Linux QEMU runs on
    the host (HostCm3, its UART the way way: HOST_WAYS, default $ADCS_PIL_WAY or "udp") and
    argv gets its serial lines in the environment; natively QEMU runs beside argv. Returns
    vcanrun's Result."""
    sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
    import vcanrun
    mods = list(kw.pop("modules", ()))
    mods += [m for m in ("slcan", "can-gw") if m not in mods]
    if vcanrun.probe().mode == "uml":
        with HostCm3(image, icount=icount,
                     way=way or os.environ.get("ADCS_PIL_WAY") or "udp") as h:
            return vcanrun.run(argv, env=h.env(env), modules=mods, **kw, **h.vcan_run_args())
    return vcanrun.run(argv, env=env, modules=mods, **kw)


def session_stats(node: Cm3Node) -> dict:
    """What a session keeps of the image (fsw-stats.txt): the node's counters under
    fsw_node_report's names, the port's as adcs-fsw names them, and the target's figures:
    instructions per control cycle and per tick (SysTick at -icount shift=N: 40 / 2^N
    instructions a tick), the CPU load they mean at 48 MHz and 10 Hz, the stack high-water
    mark, flash and RAM, the watchdog's kicks and the starts (1: it never reset)."""
    s = node.stats()
    out = {"num": "float" if "fsw_node_binding_float" in node.syms else "fixed",
           "frames_in": s["frames_in"], "frames_out": s["frames_out"],
           "tx_failed": s["tx_failed"], "node_errors": s["node_errors"]}
    loop = fields(LOOP_STRUCT)
    out.update({k: v for k, v in s.items() if not k.startswith(("link_", "port_"))
                and k not in out and k not in loop})
    for k in fields(PORT_STRUCT):
        if k != "err_class":  # the last error's class, not a count
            out[f"port_{k}"] = s[f"port_{k}"]
    out.update({f"cm3_{k}": s[k] for k in loop if k != "step_ticks_sum"})
    out["cm3_step_ticks_sum"] = s["step_ticks_sum"]
    out.update({f"cm3_link_{k}": s[f"link_{k}"] for k in fields(LINK_STRUCT)})
    out["cm3_icount_shift"] = node.icount
    ins_per_tick = SYSTICK_NS / 2 ** node.icount
    if s["cycles"]:
        per_cycle = s["step_ticks_sum"] * ins_per_tick / s["cycles"]
        out["cm3_instructions_per_cycle"] = round(per_cycle)
        out["cm3_instructions_cycle_max"] = round(s["cycle_ticks_max"] * ins_per_tick)
        out["cm3_instructions_tick_max"] = round(s["step_ticks_max"] * ins_per_tick)
        # parts per million of a 48 MHz core at one instruction a cycle, 10 cycles a second
        out["cm3_load_48MHz_ppm"] = round(per_cycle / CYCLE_S / CPU_HZ * 1e6)
        out["cm3_load_max_48MHz_ppm"] = round(s["cycle_ticks_max"] * ins_per_tick / CYCLE_S
                                              / CPU_HZ * 1e6)
    out.update({f"cm3_{k}": v for k, v in image_size(node.image).items()})
    out["cm3_stack_free_B"] = out["cm3_stack_B"] - s["stack_high_water_B"]
    # starts since the node came up: a watchdog's or a fault's reset during the session
    out["cm3_resets"] = s["starts"] - node.starts0
    out["cm3_where"] = node.where
    out["cm3_board"] = board_of(node.image)
    out["cm3_link"] = node.link
    for k, v in node.link_stats().items():
        out[f"slcan_{k}"] = v
    return out


def harness_time(tick: int, t_us: int) -> bytes:
    """HARNESS_TIME data of a tick (no grant), encoded with the DBC."""
    return icd.encode("HARNESS_TIME", {"HARNESS_TIME_TICK": tick, "HARNESS_TIME_GRANT": 0,
                                       "HARNESS_TIME_T": t_us})


def write_stats(path: str, stats: dict) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="ascii") as f:
        for k, v in stats.items():
            f.write(f"{k} {v}\n")
    os.replace(tmp, path)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The image as a flight node process (hil/py/hil_session.py --flight-node cm3): it says
    "ready" on its first line of standard error once the image is on the bus, runs until
    SIGTERM or SIGINT (or CMD ends), then writes the image's counters to --stats and stops."""
    import argparse
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("image")
    p.add_argument("--iface", default="vcan0", help="bus to join ('' for the slcan interface)")
    p.add_argument("--icount", type=int, default=0, help="QEMU -icount shift (default 0)")
    p.add_argument("--stats", help="write the image's counters here ('name value' lines)")
    p.add_argument("command", nargs="*")
    a = p.parse_args(argv)
    stop = {"sig": None}

    def on_signal(signum, _frame):
        stop["sig"] = signum
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, on_signal)
    node = start_cm3_node(a.image, iface=a.iface or None, icount=a.icount)
    print(f"pil: ready: {a.image} on {node.iface} (via {node.slcan}, QEMU {node.where}), "
          f"boot {node.boot_s:.2f} s", file=sys.stderr, flush=True)
    rc = 0
    try:
        if a.command:
            rc = subprocess.run(a.command).returncode
        else:
            while stop["sig"] is None:
                time.sleep(0.1)
    finally:
        try:
            st = session_stats(node)
            if a.stats:
                write_stats(a.stats, st)
            else:
                print("pil: " + " ".join(f"{k}={v}" for k, v in st.items()), file=sys.stderr)
        except ERRORS as e:
            print(f"pil: no stats: {e}", file=sys.stderr)
            rc = rc or 1
        node.stop()
    return rc


if __name__ == "__main__":
    sys.exit(main())
