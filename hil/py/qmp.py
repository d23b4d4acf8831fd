"""QEMU's machine protocol (QMP) client of the processor-in-the-loop node (hil/py/pil.py): a
monitor over a unix socket or a serial line, commands, human-monitor commands and reads of the
guest's memory.
"""

from __future__ import annotations

import json
import os
import select
import socket
import time
from typing import Optional


class QmpError(RuntimeError):
    pass


class Monitor:
    """QEMU's machine protocol (QMP) over a file descriptor: a unix socket (QEMU on this
    machine) or a serial line (QEMU on the host of a User-Mode Linux bus, QMP on the guest's
    /dev/ttyS<n>). One JSON object per line each way; events are skipped."""

    def __init__(self, fd: int, timeout: float = 10.0, owned: Optional[socket.socket] = None) -> None:
        self.fd, self.timeout, self._owned = fd, timeout, owned
        self.buf = b""
        # The greeting may have gone before the line was open (a serial line): not awaited;
        # execute() skips it when it comes. On a serial line the monitor may have been
        # negotiated by an earlier session of the same QEMU: that is no error.
        try:
            self.execute("qmp_capabilities")
        except QmpError as e:
            if "already" not in str(e):
                raise

    @classmethod
    def unix(cls, path: str, timeout: float = 10.0) -> "Monitor":
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        deadline = time.monotonic() + timeout
        while True:
            try:
                sock.connect(path)
                break
            except (FileNotFoundError, ConnectionRefusedError):
                if time.monotonic() > deadline:
                    raise QmpError(f"QEMU monitor {path} did not come up")
                time.sleep(0.02)
        return cls(sock.fileno(), timeout, owned=sock)

    def _next(self) -> dict:
        deadline = time.monotonic() + self.timeout
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            r, _, _ = select.select([self.fd], [], [], max(left, 0.0))
            if not r:
                raise QmpError("QEMU monitor: no answer")
            chunk = os.read(self.fd, 65536)
            if not chunk:
                raise QmpError("QEMU monitor closed")
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        line = line.strip()
        return json.loads(line) if line else {}

    def execute(self, command: str, **arguments) -> object:
        msg = {"execute": command}
        if arguments:
            msg["arguments"] = arguments
        os.write(self.fd, json.dumps(msg).encode() + b"\n")
        while True:
            r = self._next()
            if "return" in r:
                return r["return"]
            if "error" in r:
                raise QmpError(f"QEMU monitor: {command}: {r['error']}")

    def cmd(self, line: str) -> str:
        """A human monitor command (e.g. "xp /4wx 0x20000000") and its text."""
        return str(self.execute("human-monitor-command", **{"command-line": line}))

    def read_memory(self, addr: int, n: int, unit: str = "w") -> list[int]:
        """n units of guest physical memory from addr: "w" words, "b" bytes (HMP xp)."""
        out = self.cmd(f"xp /{n}{unit}x {addr:#x}")
        vals = []
        for line in out.splitlines():
            if ":" in line:
                vals += [int(w, 16) for w in line.split(":", 1)[1].split()]
        if len(vals) != n:
            raise QmpError(f"monitor: xp /{n}{unit}x {addr:#x} gave {out!r}")
        return vals

    def read_words(self, addr: int, n: int) -> list[int]:
        return self.read_memory(addr, n, "w")

    def quit(self) -> None:
        try:
            os.write(self.fd, b'{"execute": "quit"}\n')
        except OSError:
            pass

    def close(self) -> None:
        if self._owned is not None:
            self._owned.close()

