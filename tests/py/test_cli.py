"""The strict number parser of every C command line and scenario file (sim/cli.h), held against
Python's own parsers with hypothesis: any text the C parser accepts gives the value Python's
int() / float() / fractions.Fraction give, and it rejects every text Python rejects.

"Strict" in Python's terms: the text is ASCII, has no blanks and no underscores (int() and
float() accept both), is finite (float() accepts inf and nan), integers carry no sign, durations
are not negative and are whole microseconds exactly, and the value is inside the caller's range.

Driven through build/host/bin/adcs-numparse (sim/app/numparse), one persistent process.
"""

import fractions
import math
import os
import re
import subprocess

import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "build", "host", "bin", "adcs-numparse")

ADCS_E_PARAM = -7
ADCS_E_RANGE = -4
U64_MAX = 2**64 - 1
I64_MAX = 2**63 - 1
DBL_MAX = 1.7976931348623157e308


class Driver:
    def __init__(self):
        if not os.path.exists(TOOL):
            pytest.fail(f"{TOOL} missing: run make")
        self.p = subprocess.Popen([TOOL], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  text=True, bufsize=1)

    def ask(self, kind, lo, hi, text):
        h = text.encode("utf-8").hex() or "-"
        self.p.stdin.write(f"{kind} {lo} {hi} {h}\n")
        self.p.stdin.flush()
        out = self.p.stdout.readline().rstrip("\n")
        assert out, "adcs-numparse stopped"
        word, rest = out.split(" ", 1)
        if word == "ok":
            return "ok", rest
        status, msg = rest.split(" ", 1)
        return int(status), msg


_driver = None


def driver():
    global _driver
    if _driver is None:
        _driver = Driver()
    return _driver


def python_strict(text):
    """What every strict form refuses before Python's parser sees it."""
    return text.isascii() and not any(c.isspace() for c in text) and "_" not in text


def ref_u64(text, lo, hi):
    if not python_strict(text) or text[:1] in "+-":
        return "err", ADCS_E_PARAM
    try:
        v = int(text, 10)
    except ValueError:
        return "err", ADCS_E_PARAM
    return ("ok", v) if lo <= v <= hi else ("err", ADCS_E_RANGE)


def ref_double(text, lo, hi):
    if not python_strict(text):
        return "err", ADCS_E_PARAM
    try:
        v = float(text)
    except ValueError:
        return "err", ADCS_E_PARAM
    if not math.isfinite(v):
        return "err", ADCS_E_PARAM
    return ("ok", v) if lo <= v <= hi else ("err", ADCS_E_RANGE)


def ref_duration(text, lo, hi):
    # Fraction also reads "1/3": a ratio is not a number of seconds.
    if not python_strict(text) or text[:1] == "-" or "/" in text:
        return "err", ADCS_E_PARAM
    try:
        x = fractions.Fraction(text) * 10**6
    except (ValueError, ZeroDivisionError):
        return "err", ADCS_E_PARAM
    if x.denominator != 1:
        return "err", ADCS_E_PARAM
    v = int(x)
    return ("ok", v) if lo <= v <= hi and v <= I64_MAX else ("err", ADCS_E_RANGE)


def check(kind, text, lo, hi, ref):
    want, wval = ref(text, lo, hi)
    if kind == "double":
        got, val = driver().ask(kind, lo.hex(), hi.hex(), text)
    else:
        got, val = driver().ask(kind, lo, hi, text)
    if want == "err":
        assert got == wval, (text, got, val, wval)
        assert val.startswith("--x: "), val
        return
    assert got == "ok", (text, wval, val)
    if kind == "double":
        assert float.fromhex(val) == wval, (text, val, wval)
    else:
        assert int(val) == wval, (text, val, wval)


# Texts near the grammar: numbers Python prints, decimal texts with many digits, and noise.
digits = st.text(alphabet="0123456789", min_size=1, max_size=30)
real_text = st.builds(
    lambda sign, i, dot, f, e: sign + i + dot + f + e,
    st.sampled_from(["", "+", "-"]), st.one_of(st.just(""), digits),
    st.sampled_from(["", "."]), st.one_of(st.just(""), digits),
    st.one_of(st.just(""), st.builds(lambda c, s, d: c + s + d, st.sampled_from("eE"),
                                     st.sampled_from(["", "+", "-"]),
                                     st.text(alphabet="0123456789", min_size=0, max_size=4))))
noise = st.text(alphabet=st.characters(blacklist_characters="\x00\n\r",
                                       blacklist_categories=("Cs",)), max_size=24)
mixed = st.text(alphabet="0123456789+-.eExXabfinINFAN_ \t/", max_size=24)
texts = st.one_of(real_text, noise, mixed,
                  st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  st.integers(min_value=-2**70, max_value=2**70).map(str))


def no_huge_exponent(text):
    return re.search(r"[eE][+-]?0*[0-9]{5,}", text) is None


SETTINGS = settings(max_examples=600, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(text=texts, lo=st.one_of(st.just(0), st.integers(0, U64_MAX)),
       hi=st.one_of(st.just(U64_MAX), st.integers(0, U64_MAX)))
@example(text="-1", lo=0, hi=U64_MAX)
@example(text="abc", lo=0, hi=U64_MAX)
@example(text="18446744073709551616", lo=0, hi=U64_MAX)
@example(text="18446744073709551615", lo=0, hi=U64_MAX)
@example(text="0x10", lo=0, hi=U64_MAX)
@example(text="10abc", lo=0, hi=U64_MAX)
def test_u64_agrees_with_python(text, lo, hi):
    lo, hi = min(lo, hi), max(lo, hi)
    check("u64", text, lo, hi, ref_u64)


@SETTINGS
@given(text=texts, lo=st.one_of(st.just(-DBL_MAX), st.floats(-DBL_MAX, DBL_MAX)),
       hi=st.one_of(st.just(DBL_MAX), st.floats(-DBL_MAX, DBL_MAX)))
@example(text="nan", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="inf", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="1e400", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="1e-400", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="0x1p3", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="1_000", lo=-DBL_MAX, hi=DBL_MAX)
@example(text=" 1", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="2.2250738585072011e-308", lo=-DBL_MAX, hi=DBL_MAX)
@example(text="1e20", lo=-180.0, hi=180.0)
def test_double_agrees_with_python(text, lo, hi):
    assume(no_huge_exponent(text))
    lo, hi = min(lo, hi), max(lo, hi)
    check("double", text, lo, hi, ref_double)


@SETTINGS
@given(text=texts, lo=st.one_of(st.just(0), st.integers(0, I64_MAX)),
       hi=st.one_of(st.just(I64_MAX), st.integers(0, I64_MAX)))
@example(text="20.0000005", lo=0, hi=I64_MAX)
@example(text="20.000001", lo=0, hi=I64_MAX)
@example(text="9.3e15", lo=0, hi=I64_MAX)
@example(text="9223372036854.775807", lo=0, hi=I64_MAX)
@example(text="9223372036854.775808", lo=0, hi=I64_MAX)
@example(text="1e-6", lo=0, hi=I64_MAX)
@example(text="1.5e-7", lo=0, hi=I64_MAX)
@example(text="-5", lo=0, hi=I64_MAX)
@example(text="1/2", lo=0, hi=I64_MAX)
@example(text="0.0000010000000000000000000000000000000000000000000000000000000000000000001",
         lo=0, hi=I64_MAX)
@example(text="1" * 70, lo=0, hi=I64_MAX)
def test_duration_agrees_with_python(text, lo, hi):
    assume(no_huge_exponent(text))
    lo, hi = min(lo, hi), max(lo, hi)
    check("duration", text, lo, hi, ref_duration)


@SETTINGS
@given(total=st.integers(0, I64_MAX), zeros=st.integers(0, 5), exp=st.integers(-8, 8))
def test_duration_exact_in_every_form(total, zeros, exp):
    """A whole number of microseconds written with trailing zeros or an exponent is that
    number; one more digit that is not zero is refused, whatever the double rounding says."""
    v, us = divmod(total, 10**6)
    text = f"{v}.{us:06d}" + "0" * zeros
    got, val = driver().ask("duration", 0, I64_MAX, text)
    assert got == "ok" and int(val) == v * 10**6 + us, (text, val)
    got, val = driver().ask("duration", 0, I64_MAX, text + "1")
    assert got == ADCS_E_PARAM and "whole number of microseconds" in val, (text, val)
    # the same value with the decimal point moved by exp and an exponent that moves it back
    mant = fractions.Fraction(total, 10**6) / fractions.Fraction(10) ** exp
    text = (f"{mant.numerator}e{exp}" if mant.denominator == 1
            else f"{float(mant)!r}e{exp}")
    check("duration", text, 0, I64_MAX, ref_duration)


def test_messages_name_option_and_value():
    got, msg = driver().ask("u64", 0, U64_MAX, "-1")
    assert got == ADCS_E_PARAM and msg == "--x: `-1` is not a decimal integer (digits 0-9 only)"
    got, msg = driver().ask("duration", 1, 10**12, "20.0000005")
    assert msg == "--x: `20.0000005` is not a whole number of microseconds"
    got, msg = driver().ask("duration", 1, 10**15, "9.3e15")
    assert got == ADCS_E_RANGE and msg == "--x: `9.3e15` s is outside [0.000001, 1000000000] s"
    got, msg = driver().ask("double", (1e-3).hex(), (1e3).hex(), "1e12")
    assert got == ADCS_E_RANGE and msg == "--x: `1e12` is outside [0.001, 1000]"
    got, msg = driver().ask("double", (-1.0).hex(), (1.0).hex(), "a\x01" + "9" * 60)
    assert got == ADCS_E_PARAM and "`a\\x01" + "9" * 38 + "...`" in msg, msg


def run(prog, *args, stdin=""):
    return subprocess.run([os.path.join(ROOT, "build", "host", "bin", prog), *args],
                          input=stdin, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("prog,args,stdin,rc,msg", [
    ("adcs-env", [], "sun 0x10\n", 1, "DAYS_TT: `0x10` is not a decimal number"),
    ("adcs-env", [], "sun 10abc\n", 1, "DAYS_TT: `10abc` is not a decimal number"),
    ("adcs-env", [], "rho 400 0 1e20 61000 150 150 3\n", 1, "LON_DEG: `1e20` is outside"),
    ("adcs-env", [], "rho 400 0 0 61000 150 150\n", 1, "rho takes 7 argument(s), got 6"),
    ("adcs-env", [], "shadow -1 1 1 1 1 1 1\n", 1, "MODEL: `-1` is not a decimal integer"),
    ("adcs-env", [], "moon 1\n", 1, "unknown query `moon`"),
    ("adcs-env", ["bench", "0"], "", 1, "N: `0` is outside [1, 100000000]"),
    ("adcs-canport", ["send", "vcan0", "-1"], "", 2, "N: `-1` is not a decimal integer"),
    ("adcs-canport", ["recv", "vcan0", "5", "abc"], "", 2, "TIMEOUT_MS: `abc` is not a decimal"),
    ("adcs-canport", ["-r", "0x100", "recv", "vcan0", "5", "9"], "", 2, "-r: `0x100` is not"),
    ("adcs-canport", ["-r", "1073741825", "recv", "vcan0", "5", "9"], "", 2,
     "-r: `1073741825` is outside [1, 1073741824]"),
    ("adcs-canport", ["--foo", "recv", "vcan0", "5", "9"], "", 2, "unknown option --foo"),
    ("adcs-canport", ["talk", "vcan0", "5", "9"], "", 2, "command: `talk` is not one of send"),
    ("adcs-sil", ["sim/scenarios/cubesat-3u.scn", "--orbits", "abc"], "", 2,
     "--orbits: `abc` is not a decimal number"),
    ("adcs-plant", ["sim/scenarios/cubesat-3u.scn", "--link-timeout-ms", "0"], "", 2,
     "--link-timeout-ms: `0` is outside [1, 60000]"),
    ("adcs-sim", ["--foo", "x.scn"], "", 1, "unknown option --foo"),
    ("adcs-igrf", ["--foo"], "", 2, "unknown option --foo"),
])
def test_programs_name_what_is_wrong(prog, args, stdin, rc, msg):
    """Every C command line refuses nonsense with the option (or argument) and value named."""
    p = run(prog, *args, stdin=stdin)
    assert p.returncode == rc and msg in p.stderr, (p.returncode, p.stderr)


def test_env_answers_stay_aligned():
    """A bad query answers "error", so answer k still belongs to query k."""
    p = run("adcs-env", stdin="sun 9000\nsun nan\nsun 9000\n" + "sun " + "1" * 600 + "\nsun 9000\n")
    out = p.stdout.splitlines()
    assert p.returncode == 1 and len(out) == 5, p.stdout
    assert out[0] == out[2] == out[4] and out[1] == out[3] == "error -7"


def _argtypes():
    import importlib.util
    spec = importlib.util.spec_from_file_location("argtypes",
                                                  os.path.join(ROOT, "tools", "argtypes.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@SETTINGS
@given(text=texts)
def test_tools_argtypes_agree_with_c(text):
    """tools/argtypes.py (the tools' argparse types) accepts what sim/cli.h accepts, same value."""
    import argparse
    assume(no_huge_exponent(text))
    at = _argtypes()
    for kind, py, lo, hi in (("double", at.real(-DBL_MAX, DBL_MAX), (-DBL_MAX).hex(),
                              DBL_MAX.hex()),
                             ("u64", at.integer(0, U64_MAX), 0, U64_MAX)):
        got, val = driver().ask(kind, lo, hi, text)
        try:
            v = py(text)
        except argparse.ArgumentTypeError:
            assert got != "ok", (kind, text, val)
            continue
        assert got == "ok", (kind, text, val)
        assert (float.fromhex(val) if kind == "double" else int(val)) == v
