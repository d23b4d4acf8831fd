"""The session's progress bar (hil/py/progress.py Progress) on a terminal: one rate, the
plant's own "Nx real time", with the time left computed from it; 100 % once the session ran to
its end, though the plant's last progress line falls short of the end."""
import io
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "hil", "py"))
import progress  # noqa: E402


class Tty(io.StringIO):
    def isatty(self):
        return True


def feed(total_s, speed, every_s=60, done=True):
    out = Tty()
    p = progress.Progress(out, total_s)
    for t in range(every_s, int(total_s), every_s):
        p.write(f"adcs-plant: t = {t} / {total_s:.0f} s simulated, {t / speed:.1f} s wall, "
                f"{speed:.1f}x real time, {t * 120} frames, 0 misses\n")
    p.write("adcs-plant: a line that is not progress\n")
    if done:
        p.done()
    p.close()
    return [s for s in re.split(r"[\r\n]", out.getvalue()) if s.strip()]


def test_one_rate_and_the_time_left_from_it():
    shown = feed(17568.0, 35.0)
    assert "adcs-plant: a line that is not progress" in shown
    bars = [s for s in shown if "s simulated" in s]
    rates, lefts = set(), []
    for s in bars:
        rates.update(re.findall(r"([0-9.]+)x real time", s))
        m = re.search(r" (\d+)/17568 s simulated .* (\d+) s left", s)
        if m:
            lefts.append((int(m[1]), int(m[2])))
        # no second rate (tqdm's own it/s or sim s/s) anywhere on the bar
        assert "/s" not in s.replace("s simulated", ""), s
    assert rates == {"35.0"}
    assert lefts and all(abs(left - (17568 - n) / 35.0) <= 0.5 for n, left in lefts), lefts


def test_reaches_100_percent_at_the_end():
    last = feed(17568.0, 35.0)[-1]
    assert last.startswith("100%") and " 17568/17568 s simulated" in last, last
    # negative control: without done() the bar stays at the plant's last line, short of the end
    last = feed(17568.0, 35.0, done=False)[-1]
    assert " 17520/17568 s simulated" in last, last
