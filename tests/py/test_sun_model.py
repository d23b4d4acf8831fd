"""The onboard Sun model (fsw/ephem, adcs/sun.h), float and fixed point, against ERFA.

Reference: the geocentric apparent Sun from ERFA's eraEpv00 (as in test_env_sun.py, which holds
the plant's copy of the formula). The flight sources are compiled into a shared library and
called through ctypes. Stated accuracy of the onboard model (adcs/sun.h; a coarse sun sensor
is good to about 1 deg): below 0.02 deg over 2000-2050 in both number systems.
"""
import ctypes
import os
import subprocess

import numpy as np
import pytest

from test_env_sun import erfa, sun_apparent_erfa

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# one-source units, compiled once per number system (Makefile, adcs/num.h)
NUM_SRCS = ["fsw/ephem/sun_num.c"]
SRCS = ["fsw/ephem/sun.c",
        "fsw/num/fixed/scalar.c", "fsw/num/isqrt.c", "fsw/num/fixed/vec3.c",
        "fsw/num/float/vec3.c"]
DAY_US = 86400 * 10**6


class Vf(ctypes.Structure):
    _fields_ = [("x", ctypes.c_float), ("y", ctypes.c_float), ("z", ctypes.c_float)]


class Vx(ctypes.Structure):
    _fields_ = [("x", ctypes.c_int32), ("y", ctypes.c_int32), ("z", ctypes.c_int32)]


class Params(ctypes.Structure):
    _fields_ = [("tt_j2000_us_at_t0", ctypes.c_int64)]


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    d = tmp_path_factory.mktemp("sun")
    so = d / "libsun.so"
    cc = ["gcc", "-fPIC", "-O2", "-std=c11", "-I", os.path.join(ROOT, "fsw", "include")]
    objs = []
    for s in NUM_SRCS:
        for num in ("FIXED", "FLOAT"):
            o = str(d / (os.path.basename(s)[:-2] + "." + num.lower() + ".o"))
            subprocess.run(cc + ["-DADCS_NUM_" + num, "-c", os.path.join(ROOT, s), "-o", o], check=True)
            objs.append(o)
    subprocess.run(cc + ["-shared"] + [os.path.join(ROOT, s) for s in SRCS] + objs + ["-o", str(so), "-lm"],
                   check=True)
    return ctypes.CDLL(str(so))


def test_onboard_sun_vs_erfa_2000_2050(lib):
    e = erfa()
    # the flight clock starts at 2026-01-01 (TT); dates before it through a clock zero in 2000
    p = Params(0)
    days = np.linspace(0.0, 50 * 365.25, 2001) + 0.377
    err_f, err_x = [], []
    for d in days:
        t = ctypes.c_uint64(int(round(d * DAY_US)))
        vf, df = Vf(), ctypes.c_float()
        vx, dx = Vx(), ctypes.c_int32()
        assert lib.sun_float_eci(ctypes.byref(vf), ctypes.byref(df), ctypes.byref(p), t) == 0
        assert lib.sun_fixed_eci(ctypes.byref(vx), ctypes.byref(dx), ctypes.byref(p), t) == 0
        u, r = sun_apparent_erfa(e, d)
        for v, out in ((np.array([vf.x, vf.y, vf.z]), err_f),
                       (np.array([vx.x, vx.y, vx.z]) / 2.0**30, err_x)):
            out.append(np.degrees(np.arccos(np.clip(np.dot(v / np.linalg.norm(v), u), -1, 1))))
        assert abs(dx.value / 2.0**30 - r / 1.495978707e11) < 2e-4
    err_f, err_x = np.array(err_f), np.array(err_x)
    print("\nonboard Sun vs ERFA, 2000-2050, %d dates: float max %.4f deg rms %.4f; fixed max "
          "%.4f deg rms %.4f" % (len(days), err_f.max(), np.sqrt(np.mean(err_f**2)), err_x.max(),
                                 np.sqrt(np.mean(err_x**2))))
    # at the claimed size (fsw/ephem/README.md, fsw/est/README.md: max 0.011 deg, rms 0.0045 deg
    # in both builds; measured 0.0111 / 0.0045): 1.5x worse fails
    assert err_f.max() < 0.0165 and err_x.max() < 0.0165
    assert np.sqrt(np.mean(err_f**2)) < 0.0065 and np.sqrt(np.mean(err_x**2)) < 0.0065


def test_clock_epoch_offset_is_the_same_date(lib):
    """The uplinked epoch and the clock are interchangeable: (t0, t) and (t0 + dt, t - dt)."""
    t0 = 9500 * DAY_US + 123456789
    a, b = Vx(), Vx()
    d = ctypes.c_int32()
    assert lib.sun_fixed_eci(ctypes.byref(a), ctypes.byref(d), ctypes.byref(Params(t0)),
                             ctypes.c_uint64(5 * DAY_US)) == 0
    assert lib.sun_fixed_eci(ctypes.byref(b), ctypes.byref(d), ctypes.byref(Params(t0 + 5 * DAY_US)),
                             ctypes.c_uint64(0)) == 0
    assert (a.x, a.y, a.z) == (b.x, b.y, b.z)
