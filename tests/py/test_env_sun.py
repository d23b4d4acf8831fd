"""Sun ephemeris (sim/env/sun.c, Astronomical Almanac low-precision formula) against ERFA.

Reference: ERFA's eraEpv00 (the Earth's heliocentric and barycentric position and velocity,
a fit to VSOP2000 accurate to a few km; Debian liberfa, called through ctypes). The geocentric
apparent direction of the Sun is -p_helio(Earth) displaced by the annual aberration v_bary/c
(first order; the Sun's own light-time motion, ~1e-3 arcsec, is neglected). ERFA's axes are
ICRS; the model's are mean J2000, 0.02 arcsec apart.

Measured (printed with -s), 2000-2050: direction error rms 0.0045 deg, max 0.0117 deg (42
arcsec), distance within 9e-5 relative. The Almanac quotes 0.01 deg; the excess is what the
formula leaves out: nutation (up to 17 arcsec, the formula is of the mean equinox), the
Earth's monthly motion about the Earth-Moon barycentre (6 arcsec) and the secular change of
the equation of centre (~9 arcsec by 2050). Bounds: max 0.015 deg, rms 0.006 deg.
"""
import ctypes
import ctypes.util

import numpy as np

from envtool import query

AU_M = 1.495978707e11
C_AU_DAY = 299792458.0 * 86400.0 / AU_M


def erfa():
    name = ctypes.util.find_library("erfa") or "liberfa.so.1"
    lib = ctypes.CDLL(name)
    lib.eraEpv00.argtypes = [ctypes.c_double, ctypes.c_double,
                             ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
    lib.eraEpv00.restype = ctypes.c_int
    return lib


def sun_apparent_erfa(lib, days_tt):
    """Unit vector and distance [m] of the geocentric apparent Sun, ICRS axes."""
    pvh = (ctypes.c_double * 6)()
    pvb = (ctypes.c_double * 6)()
    st = lib.eraEpv00(2451545.0, days_tt, pvh, pvb)   # TDB ~ TT (< 2 ms)
    assert st in (0, 1)  # 1: date outside 1900-2100 warning; not used here
    p = -np.array(pvh[0:3])
    u = p / np.linalg.norm(p) + np.array(pvb[3:6]) / C_AU_DAY
    return u / np.linalg.norm(u), np.linalg.norm(p) * AU_M


def test_sun_direction_and_distance_vs_erfa():
    lib = erfa()
    days = np.linspace(0.0, 50 * 365.25, 4001) + 0.123
    got = np.array(query([f"sun {d:.9f}" for d in days]))
    ang = []
    rel = []
    for d, s in zip(days, got):
        u, r = sun_apparent_erfa(lib, d)
        n = np.linalg.norm(s)
        ang.append(np.degrees(np.arccos(np.clip(np.dot(s / n, u), -1.0, 1.0))))
        rel.append(abs(n / r - 1.0))
    ang = np.array(ang)
    rel = np.array(rel)
    print("\nSun vs ERFA eraEpv00, 2000-2050, %d dates: direction max %.4f deg (rms %.4f deg, "
          "%.1f arcsec max), distance max rel %.1e" % (len(days), ang.max(),
                                                       np.sqrt(np.mean(ang ** 2)),
                                                       ang.max() * 3600, rel.max()))
    assert ang.max() < 0.015
    assert np.sqrt(np.mean(ang ** 2)) < 0.006
    # the distance at its claimed size (sim/env/README.md: within 9e-5; measured 8.6e-5):
    # 1.5x worse fails
    assert rel.max() < 1.25e-4


def test_reference_is_sane():
    """The reference itself: distance within perihelion/aphelion, aberration ~20.5 arcsec."""
    lib = erfa()
    pvh = (ctypes.c_double * 6)()
    pvb = (ctypes.c_double * 6)()
    lib.eraEpv00(2451545.0, 9000.0, pvh, pvb)
    r = np.linalg.norm(pvh[0:3])
    assert 0.983 < r < 1.017
    v = np.linalg.norm(pvb[3:6]) / C_AU_DAY
    assert 19.5 < np.degrees(v) * 3600 < 21.5
