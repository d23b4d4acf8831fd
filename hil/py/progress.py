"""The progress of a HIL session on its terminal: the plant's progress lines ("adcs-plant: t =
... s simulated, ... x real time") as one updating bar (tqdm), everything else passed through
(tests/py/test_progress.py).
"""

from __future__ import annotations

import re

PROGRESS = re.compile(r"adcs-plant: t = ([0-9.]+) / ([0-9.]+) s simulated, ([0-9.]+) s wall, "
                      r"([0-9.]+)x real time, (\d+) frames, (\d+) misses")


class Progress:
    """Follows the plant's progress lines: one updating bar on a terminal (tqdm), plain lines
    otherwise. Everything else passes through. The bar's one rate is the plant's own (simulated
    seconds over the plant's wall seconds, "Nx real time"); the time left is computed from that
    figure, not from tqdm's count since the bar was made (which includes the boot and the
    upload and so disagreed with it). A session that ran to its end shows 100 %: the plant
    reports every progress_s, so its last line falls short of the end (done())."""

    FORMAT = "{l_bar}{bar}| {n_fmt}/{total_fmt} s simulated [{elapsed} wall{postfix}]"

    def __init__(self, stream, total_s: float) -> None:
        self.stream, self.total, self.buf, self.bar = stream, total_s, "", None
        self.speed, self.misses = None, None
        if getattr(stream, "isatty", lambda: False)():
            from tqdm import tqdm
            self.bar = tqdm(total=round(total_s), unit="sim s", file=stream, dynamic_ncols=True,
                            bar_format=self.FORMAT)

    def _postfix(self, sim_s: float) -> str:
        left = f", {(self.total - sim_s) / self.speed:.0f} s left" \
            if self.speed and sim_s < self.total else ""
        return f"{self.speed:.1f}x real time{left}, {self.misses} misses"

    def write(self, text: str) -> None:
        self.buf += text
        while "\n" in self.buf:
            line, self.buf = self.buf.split("\n", 1)
            m = PROGRESS.search(line)
            if m and self.bar is not None:
                self.speed, self.misses = float(m[4]), m[6]
                self.bar.n = min(round(float(m[1])), self.bar.total)
                self.bar.set_postfix_str(self._postfix(float(m[1])))
            else:
                if self.bar is not None:
                    self.bar.clear()
                self.stream.write(line + "\n")
                if self.bar is not None:
                    self.bar.refresh()

    def done(self) -> None:
        """The session ran to its end: the bar at 100 %, the plant's last rate beside it."""
        if self.bar is not None:
            self.bar.n = self.bar.total
            if self.speed is not None:
                self.bar.set_postfix_str(self._postfix(self.total))
            else:
                self.bar.refresh()

    def flush(self) -> None:
        self.stream.flush()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
