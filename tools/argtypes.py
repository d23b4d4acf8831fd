"""Strict number types for the tools' argparse command lines, the Python twin of sim/cli.h:
decimal text only (no blanks, no underscores, no inf/nan), finite, inside a closed range, the
option and the value named in the error (argparse prints "argument --orbits: `1e12` is outside
[0.001, 1000]").

    ap.add_argument("--orbits", type=real(1e-3, 1e3), default=1.0)
    ap.add_argument("--jobs", type=integer(1, 2), default=2)
"""
import argparse
import math
import re

_REAL = re.compile(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?")
_INT = re.compile(r"[0-9]+")


def real(lo, hi):
    """A finite decimal number in [lo, hi]."""
    def parse(text):
        if not _REAL.fullmatch(text):
            raise argparse.ArgumentTypeError(f"`{text}` is not a decimal number")
        v = float(text)
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"`{text}` is beyond the range of a double")
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"`{text}` is outside [{lo:g}, {hi:g}]")
        return v
    parse.__name__ = "real"
    return parse


def integer(lo, hi):
    """A decimal integer without a sign in [lo, hi]."""
    def parse(text):
        if not _INT.fullmatch(text):
            raise argparse.ArgumentTypeError(f"`{text}` is not a decimal integer (digits 0-9 only)")
        v = int(text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"`{text}` is outside [{lo}, {hi}]")
        return v
    parse.__name__ = "integer"
    return parse
