"""Properties of the C parsers and codecs over many drawn inputs (hypothesis, thousands of
examples: each costs microseconds), the C code loaded with ctypes from shared objects built here:

- the ICD codec (fsw/icd/adcs_icd.c, generated from fsw/icd/adcs.dbc): for ANY payload of a
  message's length, the C unpack gives cantools' raw decode on every signal, and packing that
  back gives the payload with the bits outside every signal cleared (tests/py/test_icd.py holds
  pack against cantools for values drawn inside each signal's range);
- the fault grammar's strict parser (hil/fault/fault.c, hil/include/hil/fault.h): every spec
  drawn from the grammar parses, its canonical text (hil_fault_format) parses back to the same
  fault and is a fixed point; a spec with one argument just outside its range is refused with
  the spec quoted; any text at all is either refused or round-trips.

- the Q-format helpers of the fixed-point flight code (fsw/include/adcs/qformat.h: fx_mul,
  fx_convert, fx_add, fx_sub, fx_sat32): for any operands and shifts, exactly the integer
  arithmetic they document (round half up, saturate to int32, the flag set iff clipped),
  computed here with Python's unbounded integers.

Each property has a negative control: the same check on a copy of the C source with one
injected defect (a mask, a bound, a field off by one) must find a counterexample.
"""
import ctypes
import os
import sys
import subprocess

import pytest
from hypothesis import HealthCheck, find, given, settings
from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd as ICD  # noqa: E402  (the ICD: hil/py/icd.py; `icd` is a fixture here)
DB = ICD.db()
ICD_C = os.path.join(ROOT, "fsw", "icd", "adcs_icd.c")
FAULT_C = os.path.join(ROOT, "hil", "fault", "fault.c")
EXAMPLES = int(os.environ.get("ADCS_PROPERTY_EXAMPLES", "500"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


def build(tmp, name, sources, mutate=None):
    """A shared object of the sources; mutate (path, old, new) injects a defect into a copy."""
    srcs = list(sources)
    if mutate is not None:
        path, old, new = mutate
        text = open(path, encoding="utf-8").read()
        assert text.count(old) >= 1, old
        copy = os.path.join(tmp, os.path.basename(path))
        with open(copy, "w", encoding="utf-8") as f:
            f.write(text.replace(old, new, 1))
        srcs = [copy if s == path else s for s in srcs]
    so = os.path.join(tmp, f"lib{name}.so")
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-D_DEFAULT_SOURCE",
                    "-I", os.path.join(ROOT, "fsw", "include"),
                    "-I", os.path.join(ROOT, "sim", "include"),
                    "-I", os.path.join(ROOT, "hil", "include")] + srcs + ["-o", so], check=True)
    return ctypes.CDLL(so)


# ---- the ICD codec on arbitrary payloads ----

def _ctype(sig):
    for bits, (s, u) in ((8, (ctypes.c_int8, ctypes.c_uint8)),
                         (16, (ctypes.c_int16, ctypes.c_uint16)),
                         (32, (ctypes.c_int32, ctypes.c_uint32)),
                         (64, (ctypes.c_int64, ctypes.c_uint64))):
        if sig.length <= bits:
            return s if sig.is_signed else u
    raise AssertionError(sig.name)


STRUCTS = {m.name: type(m.name, (ctypes.Structure,),
                        {"_fields_": [(s.name.lower(), _ctype(s)) for s in m.signals]})
           for m in DB.messages}


def _mask(msg):
    """The payload bits some signal of the message covers (Intel byte order throughout)."""
    m = 0
    for s in msg.signals:
        m |= ((1 << s.length) - 1) << s.start
    return m.to_bytes(8, "little")[:msg.length]


def codec_mismatch(lib, msg, data):
    """None if the C codec agrees with cantools on this payload, else what differs."""
    base = "adcs_icd_" + msg.name.lower()
    back = STRUCTS[msg.name]()
    if getattr(lib, base + "_unpack")(ctypes.byref(back), bytes(data),
                                      ctypes.c_size_t(msg.length)) != 0:
        return "unpack refused"
    dec = msg.decode(bytes(data), decode_choices=False, scaling=False)
    for s in msg.signals:
        if getattr(back, s.name.lower()) != dec[s.name]:
            return f"{s.name}: C {getattr(back, s.name.lower())} cantools {dec[s.name]}"
    buf = (ctypes.c_uint8 * 8)()
    n = getattr(lib, base + "_pack")(buf, ctypes.byref(back), ctypes.c_size_t(8))
    want = bytes(a & b for a, b in zip(data, _mask(msg)))
    if n != msg.length or bytes(buf)[:n] != want:
        return f"pack {bytes(buf)[:max(n, 0)].hex()} want {want.hex()}"
    return None


@pytest.fixture(scope="module")
def icd(tmp_path_factory):
    return build(str(tmp_path_factory.mktemp("icd")), "icd", [ICD_C])


def payloads():
    return st.sampled_from(DB.messages).flatmap(
        lambda m: st.tuples(st.just(m), st.binary(min_size=m.length, max_size=m.length)))


@SETTINGS
@given(case=payloads())
def test_c_unpack_and_pack_agree_with_cantools_on_any_payload(icd, case):
    msg, data = case
    assert codec_mismatch(icd, msg, data) is None, (msg.name, data.hex())


def test_the_codec_property_catches_a_wrong_mask(tmp_path):
    """One mask of the generated unpack narrowed (MAG_MEAS_COUNTER 4 -> 3 bits): found."""
    bad = build(str(tmp_path), "icdbad", [ICD_C], mutate=(
        ICD_C, "dst_p->mag_meas_counter = unpack_right_shift_u8(src_p[7], 0u, 0x0fu);",
        "dst_p->mag_meas_counter = unpack_right_shift_u8(src_p[7], 0u, 0x07u);"))
    mag = DB.get_message_by_name("MAG_MEAS")
    found = find(st.binary(min_size=8, max_size=8), lambda d: codec_mismatch(bad, mag, d) is not None,
                 settings=settings(max_examples=EXAMPLES, database=None))
    assert found[7] & 0x08, found.hex()


# ---- the fault grammar's parser ----

class Fault(ctypes.Structure):
    """hil_fault_t (hil/include/hil/fault.h), field for field."""
    _fields_ = [("kind", ctypes.c_int), ("id", ctypes.c_uint16), ("arg", ctypes.c_uint32),
                ("t0_us", ctypes.c_uint64), ("t1_us", ctypes.c_uint64),
                ("frames", ctypes.c_uint64), ("spec", ctypes.c_char * 64)]


FAULT_SRC = [FAULT_C, os.path.join(ROOT, "sim", "cli", "cli.c"), ICD_C]
BOARD_IDS = sorted(ICD.ids_from("MAG", "MTQ", "ASB", "CSS"))
T_MAX_US = 315576000000000


def parse(lib, spec):
    f, err = Fault(), ctypes.create_string_buffer(512)
    rc = lib.hil_fault_parse(ctypes.byref(f), spec.encode(), err, ctypes.c_size_t(512))
    return rc, f, err.value.decode()


def fmt(lib, f):
    buf = ctypes.create_string_buffer(128)
    assert lib.hil_fault_format(ctypes.byref(f), buf, ctypes.c_size_t(128)) == 0
    return buf.value.decode()


def key(f):
    return (f.kind, f.id, f.arg, f.t0_us, f.t1_us)


def ident():
    """An identifier as the grammar writes it: 0x + 1-3 hex digits in either case, or decimal."""
    return st.sampled_from(BOARD_IDS).flatmap(lambda i: st.sampled_from(
        [f"0x{i:x}", f"0x{i:X}", f"0X{i:03x}", f"{i}"]))


def seconds(lo_us, hi_us):
    return st.integers(lo_us, hi_us).map(
        lambda us: f"{us // 1000000}" if us % 1000000 == 0 else f"{us / 1e6:.6f}")


@st.composite
def specs(draw):
    kind = draw(st.sampled_from(["drop", "dup", "corrupt", "delay", "mag-stuck", "mag-silent",
                                 "mag-invalid", "mag-coils-on", "asb-silent", "css-silent",
                                 "coil-dead", "time-drop", "babble", "busoff"]))
    if kind in ("drop", "dup", "corrupt"):
        spec = f"{kind}:{draw(ident())}"
    elif kind == "delay":
        spec = f"delay:{draw(ident())}:{draw(st.integers(1, 1000000))}"
    elif kind == "coil-dead":
        spec = f"coil-dead:{draw(st.integers(0, 2))}"
    elif kind == "babble":
        spec = f"babble:0x{draw(st.integers(0, 0x7FF)):X}:{draw(st.integers(111, 1000000))}"
    elif kind == "busoff":
        spec = f"busoff:{draw(st.sampled_from(['mag', 'mtq', 'asb']))}"
    else:
        spec = kind
    w = draw(st.sampled_from(["none", "open", "closed"]))
    if w == "open":
        spec += f"@{draw(seconds(0, 10 ** 9))}" + draw(st.sampled_from(["", "-"]))
    elif w == "closed":
        t0 = draw(st.integers(0, 10 ** 9))
        spec += f"@{draw(seconds(t0, t0))}-{draw(seconds(t0 + 1, t0 + 10 ** 9))}"
    return spec


@pytest.fixture(scope="module")
def faultlib(tmp_path_factory):
    return build(str(tmp_path_factory.mktemp("fault")), "fault", FAULT_SRC)


def round_trip_problem(lib, spec):
    """None if spec parses and its canonical text round-trips, else what went wrong."""
    rc, f, err = parse(lib, spec)
    if rc != 0:
        return f"refused: {err}"
    canon = fmt(lib, f)
    rc2, g, err2 = parse(lib, canon)
    if rc2 != 0:
        return f"canonical {canon!r} refused: {err2}"
    if key(g) != key(f):
        return f"canonical {canon!r} parses to {key(g)}, not {key(f)}"
    if fmt(lib, g) != canon:
        return f"canonical {canon!r} is not a fixed point ({fmt(lib, g)!r})"
    return None


@SETTINGS
@given(spec=specs())
def test_every_spec_of_the_grammar_parses_and_round_trips(faultlib, spec):
    assert round_trip_problem(faultlib, spec) is None, spec


def test_the_round_trip_property_catches_a_window_off_by_one(tmp_path):
    bad = build(str(tmp_path), "faultbad", FAULT_SRC, mutate=(
        FAULT_C, "f.t1_us = (uint64_t)t1;", "f.t1_us = (uint64_t)t1 + 1u;"))
    found = find(specs(), lambda s: round_trip_problem(bad, s) is not None,
                 settings=settings(max_examples=EXAMPLES, database=None))
    assert "-" in found.split("@", 1)[-1], found


@st.composite
def bad_specs(draw):
    """A spec with exactly one argument just outside its range, and the word the refusal names."""
    def edge(v, lo, hi):  # the value at the boundary, or any beyond it
        return draw(st.one_of(st.just(v), st.integers(lo, hi)))
    which = draw(st.sampled_from(["id", "board", "axis", "period_lo", "period_hi", "delay_lo",
                                  "delay_hi", "window", "kind"]))
    if which == "id":
        i = edge(0x800, 0x800, 0xFFFF)
        return f"{draw(st.sampled_from(['drop', 'dup', 'corrupt']))}:0x{i:X}", "0x7FF"
    if which == "board":
        i = draw(st.integers(0, 0x7FF).filter(lambda v: v not in BOARD_IDS))
        return f"drop:0x{i:X}", "not a frame of the plant's boards"
    if which == "axis":
        return f"coil-dead:{edge(3, 3, 10 ** 6)}", "AXIS"
    if which == "period_lo":
        return f"babble:0x001:{edge(110, 0, 110)}", "111"
    if which == "period_hi":
        return f"babble:0x001:{edge(1000001, 1000001, 10 ** 12)}", "111"
    if which == "delay_lo":
        return "delay:0x182:0", "US"
    if which == "delay_hi":
        return f"delay:0x182:{edge(1000001, 1000001, 10 ** 12)}", "US"
    if which == "window":
        t0 = draw(st.integers(0, 10 ** 6))
        t1 = edge(t0, 0, t0)
        return f"mag-silent@{t0}-{t1}", "not before T1"
    word = draw(st.text("abcdefghijklmnopqrstuvwxyz-", min_size=1, max_size=12))
    kinds = {"drop", "dup", "corrupt", "delay", "mag-stuck", "mag-silent", "mag-invalid",
             "mag-coils-on", "asb-silent", "css-silent", "coil-dead", "time-drop", "babble",
             "busoff"}
    return (word + "x" if word in kinds else word), "unknown kind"


def refusal_problem(lib, case):
    spec, why = case
    rc, _, err = parse(lib, spec)
    if rc == 0:
        return "accepted"
    if why not in err or f"`{spec}`" not in err:
        return f"refused without the reason ({why!r}) or the spec quoted: {err}"
    return None


@SETTINGS
@given(case=bad_specs())
def test_a_spec_just_outside_the_grammar_is_refused_with_the_reason(faultlib, case):
    assert refusal_problem(faultlib, case) is None, case


def test_the_refusal_property_catches_a_loosened_bound(tmp_path):
    bad = build(str(tmp_path), "faultbad2", FAULT_SRC, mutate=(
        FAULT_C, "if (v < HIL_FAULT_BABBLE_MIN_US ||", "if (v + 1u < HIL_FAULT_BABBLE_MIN_US ||"))
    found = find(bad_specs(), lambda c: refusal_problem(bad, c) is not None,
                 settings=settings(max_examples=EXAMPLES, database=None))
    assert found[0] == "babble:0x001:110", found


@SETTINGS
@given(text=st.text(st.characters(min_codepoint=1, max_codepoint=127), max_size=70))
def test_any_text_is_refused_or_round_trips(faultlib, text):
    rc, _, err = parse(faultlib, text)
    if rc != 0:
        assert err.startswith("fault"), (text, err)
    else:
        assert round_trip_problem(faultlib, text) is None, text


# ---- the Q-format helpers ----

QFORMAT_H = os.path.join(ROOT, "fsw", "include", "adcs", "qformat.h")
QWRAP = """
#include <stdbool.h>
#include <stdint.h>
#include "adcs/qformat.h"
int32_t q_mul(int32_t a, int32_t b, unsigned s, int *sat)
{ bool f = false; int32_t r = fx_mul(a, b, s, &f); *sat = f; return r; }
int32_t q_convert(int32_t v, unsigned from, unsigned to, int *sat)
{ bool f = false; int32_t r = fx_convert(v, from, to, &f); *sat = f; return r; }
int32_t q_add(int32_t a, int32_t b, int *sat)
{ bool f = false; int32_t r = fx_add(a, b, &f); *sat = f; return r; }
int32_t q_sub(int32_t a, int32_t b, int *sat)
{ bool f = false; int32_t r = fx_sub(a, b, &f); *sat = f; return r; }
"""
I32 = st.integers(-2 ** 31, 2 ** 31 - 1)


def qlib(tmp, name, mutate=None):
    """The helpers behind exported wrappers; mutate (old, new) edits a copy of qformat.h that
    shadows the real one on the include path."""
    inc = os.path.join(tmp, "inc")
    os.makedirs(os.path.join(inc, "adcs"), exist_ok=True)
    text = open(QFORMAT_H, encoding="utf-8").read()
    if mutate is not None:
        assert mutate[0] in text, mutate[0]
        text = text.replace(mutate[0], mutate[1], 1)
    with open(os.path.join(inc, "adcs", "qformat.h"), "w", encoding="utf-8") as f:
        f.write(text)
    src = os.path.join(tmp, f"{name}.c")
    with open(src, "w", encoding="utf-8") as f:
        f.write(QWRAP)
    so = os.path.join(tmp, f"lib{name}.so")
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-I", inc, "-I",
                    os.path.join(ROOT, "fsw", "include"), src, "-o", so], check=True)
    lib = ctypes.CDLL(so)
    for fn in (lib.q_mul, lib.q_convert, lib.q_add, lib.q_sub):
        fn.restype = ctypes.c_int32
    return lib


def _sat(v):
    c = max(-2 ** 31, min(2 ** 31 - 1, v))
    return c, c != v


def _round_shift(v, s):
    return v if s == 0 else (v + (1 << (s - 1))) >> s  # Python: floor, as an arithmetic shift


def q_problem(lib, op, a, b, s, t):
    """None if the helper gives the documented exact result and flag, else what differs."""
    sat = ctypes.c_int(0)
    if op == "mul":
        got, want = lib.q_mul(a, b, s, ctypes.byref(sat)), _sat(_round_shift(a * b, s))
    elif op == "convert":
        got = lib.q_convert(a, s, t, ctypes.byref(sat))
        want = _sat(a << (t - s)) if t >= s else _sat(_round_shift(a, s - t))
    elif op == "add":
        got, want = lib.q_add(a, b, ctypes.byref(sat)), _sat(a + b)
    else:
        got, want = lib.q_sub(a, b, ctypes.byref(sat)), _sat(a - b)
    if (got, bool(sat.value)) != want:
        return f"{op}({a}, {b}, {s}, {t}) = {got} sat {sat.value}, want {want}"
    return None


def q_cases():
    # shifts 0..31 (fx_mul: products of two Q formats; fx_convert: formats Q0..Q31)
    return st.tuples(st.sampled_from(["mul", "convert", "add", "sub"]), I32, I32,
                     st.integers(0, 31), st.integers(0, 31))


@pytest.fixture(scope="module")
def qfmt(tmp_path_factory):
    return qlib(str(tmp_path_factory.mktemp("q")), "q")


@SETTINGS
@given(case=q_cases())
def test_q_format_helpers_are_the_exact_integer_arithmetic(qfmt, case):
    assert q_problem(qfmt, *case) is None, case


def test_the_q_format_property_catches_a_rounding_defect(tmp_path):
    """Rounding by half an LSB too much in fx_rshift_round: found."""
    bad = qlib(str(tmp_path), "qbad", mutate=(
        "return (v + ((int64_t)1 << (shift - 1u))) >> shift;",
        "return (v + ((int64_t)1 << shift)) >> shift;"))
    found = find(q_cases(), lambda c: q_problem(bad, *c) is not None,
                 settings=settings(max_examples=EXAMPLES, database=None))
    assert found[0] in ("mul", "convert"), found
