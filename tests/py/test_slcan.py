"""The slcan line codec (fsw/slcan, adcs/slcan.h) against an independent encoder written here
from the protocol's statement (LAWICEL CANUSB manual, Linux drivers/net/can/slcan: "t" + 3 hex
digits of the 11-bit id, "T" + 8 of the 29-bit id, "r"/"R" for remote frames, the DLC digit,
two upper-case hex digits per data byte, CR), for every frame hypothesis draws; and decoding for
every line, in either case of hex digit. The C codec is compiled into a shared object here.
"""

import ctypes
import os
import subprocess

import pytest
from hypothesis import given, settings, strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Frame(ctypes.Structure):
    _fields_ = [("id", ctypes.c_uint32), ("ext", ctypes.c_bool), ("rtr", ctypes.c_bool),
                ("dlc", ctypes.c_uint8), ("data", ctypes.c_uint8 * 8)]


class Line(ctypes.Structure):
    _fields_ = [("kind", ctypes.c_int), ("err", ctypes.c_int), ("arg", ctypes.c_uint16),
                ("frame", Frame)]


SLCAN_LINE_FRAME, SLCAN_LINE_BAD = 0, 11


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    so = tmp_path_factory.mktemp("slcan") / "libslcan.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-I", os.path.join(ROOT, "fsw", "include"),
                    os.path.join(ROOT, "fsw", "slcan", "slcan.c"), "-o", str(so)], check=True)
    return ctypes.CDLL(str(so))


def reference_line(can_id, ext, rtr, dlc, data):
    kind = ("R" if ext else "r") if rtr else ("T" if ext else "t")
    ident = f"{can_id:08X}" if ext else f"{can_id:03X}"
    return kind + ident + str(dlc) + ("" if rtr else bytes(data[:dlc]).hex().upper()) + "\r"


frames = st.builds(
    lambda ext, rtr, i11, i29, dlc, data: (i29 if ext else i11, ext, rtr, dlc, data),
    st.booleans(), st.booleans(), st.integers(0, 0x7FF), st.integers(0, 0x1FFFFFFF),
    st.integers(0, 8), st.binary(min_size=8, max_size=8))


@settings(max_examples=800, deadline=None)
@given(frames)
def test_encode_is_the_protocol_and_decodes_back(lib, fr):
    can_id, ext, rtr, dlc, data = fr
    f = Frame(can_id, ext, rtr, dlc, (ctypes.c_uint8 * 8)(*(data if not rtr else bytes(8))))
    buf = ctypes.create_string_buffer(27)
    n = ctypes.c_size_t(0)
    assert lib.slcan_encode_frame(buf, 27, ctypes.byref(f), ctypes.byref(n)) == 0
    line = buf.raw[:n.value].decode("ascii")
    assert line == reference_line(can_id, ext, rtr, dlc, data)
    out = Line()
    assert lib.slcan_decode(line.encode(), n.value - 1, ctypes.byref(out)) == 0
    assert out.kind == SLCAN_LINE_FRAME
    assert (out.frame.id, out.frame.ext, out.frame.rtr, out.frame.dlc) == (can_id, ext, rtr, dlc)
    if not rtr:
        assert bytes(out.frame.data)[:dlc] == data[:dlc]


@settings(max_examples=400, deadline=None)
@given(frames, st.booleans())
def test_decode_reads_lower_case_too(lib, fr, lower):
    can_id, ext, rtr, dlc, data = fr
    line = reference_line(can_id, ext, rtr, dlc, data)[:-1]
    if lower:
        line = line[0] + line[1:].lower()
    out = Line()
    assert lib.slcan_decode(line.encode(), len(line), ctypes.byref(out)) == 0
    assert (out.frame.id, out.frame.dlc) == (can_id, dlc)


@settings(max_examples=800, deadline=None)
@given(st.binary(max_size=40))
def test_any_line_is_a_frame_only_if_the_protocol_says_so(lib, raw):
    out = Line()
    lib.slcan_decode(raw, len(raw), ctypes.byref(out))
    if out.kind == SLCAN_LINE_FRAME:
        f = out.frame
        ref = reference_line(f.id, f.ext, f.rtr, f.dlc, bytes(f.data))[:-1]
        text = raw.decode("ascii")
        # the line is the reference line, up to the case of its hex digits and a 4-digit
        # time stamp after the data
        assert text[0] == ref[0] and text[1:len(ref)].upper() == ref[1:]
        assert len(text) in (len(ref), len(ref) + 4)
