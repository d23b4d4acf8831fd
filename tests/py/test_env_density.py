"""Jacchia 1971 (sim/env/atmos.c) against NRLMSIS 2.1 (pymsis) at a grid of points.

J71 is a 1971 model fitted to satellite drag; NRLMSIS 2.1 (2022) is fitted to far more data.
They are not expected to agree closely: the test states the differences (printed with -s) and
bounds them: every point within a factor 3, and the median ratio per height within 0.8 .. 1.6.
The printed table is the README's figure. Measured: J71 is denser than NRLMSIS 2.1 by a median
25 %; the largest ratios (up to 2.9) are at 800 km with F10.7 = 250, where J71's exospheric
temperature, linear in F10.7, is 150-270 K above NRLMSIS's (whose flux response saturates),
and the smallest (0.6) at 800 km, F10.7 = 70, winter high latitude (helium).
"""
import numpy as np
import pymsis
import pytest

from envtool import query

# Bartels' Kp -> ap (the same conversion the C model documents)
AP_OF_KP = {1.0: 4.0, 3.0: 15.0, 5.0: 48.0}

DATES = ["2025-09-23T12:00", "2026-06-21T00:00"]
LATS = [0.0, 45.0, -60.0]
LONS = [0.0, 180.0]
ALTS = [200.0, 400.0, 600.0, 800.0]
FLUX = [70.0, 150.0, 250.0]
KPS = [1.0, 5.0]


def mjd_of(date):
    return (np.datetime64(date) - np.datetime64("1858-11-17T00:00")) / np.timedelta64(1, "D")


@pytest.fixture(scope="module")
def ratios():
    cases = [(d, la, lo, h, f, k) for d in DATES for la in LATS for lo in LONS for h in ALTS
             for f in FLUX for k in KPS]
    lines = [f"rho {h} {la} {lo} {mjd_of(d)} {f} {f} {k}" for d, la, lo, h, f, k in cases]
    j71 = np.array([a[0] for a in query(lines)])
    msis = []
    for d, la, lo, h, f, k in cases:
        out = pymsis.calculate(np.array([np.datetime64(d)]), np.array([lo]), np.array([la]),
                               np.array([h]), f107s=[f], f107as=[f],
                               aps=[[AP_OF_KP[k]] * 7], version=2.1)
        msis.append(float(np.squeeze(out)[pymsis.Variable.MASS_DENSITY]))
    return cases, j71 / np.array(msis)


def test_density_vs_nrlmsis(ratios):
    cases, r = ratios
    print("\nJ71 / NRLMSIS 2.1 mass density, %d points" % len(r))
    print("height km | median | min  | max  | by F10.7 70/150/250 (median)")
    for h in ALTS:
        sel = np.array([c[3] == h for c in cases])
        byf = [np.median(r[sel & np.array([c[4] == f for c in cases])]) for f in FLUX]
        print("%9.0f | %6.2f | %4.2f | %4.2f | %s" % (h, np.median(r[sel]), r[sel].min(),
              r[sel].max(), " / ".join("%.2f" % x for x in byf)))
        assert 0.8 < np.median(r[sel]) < 1.6, h
    print("all: median %.2f, 5%%..95%% %.2f..%.2f, min %.2f, max %.2f" % (
        np.median(r), np.percentile(r, 5), np.percentile(r, 95), r.min(), r.max()))
    assert r.min() > 1 / 3.0 and r.max() < 3.0


def test_both_models_respond_alike(ratios):
    """Doubling the flux at 400 km raises both models' density by a similar factor."""
    lines = [f"rho 400 0 0 {mjd_of(DATES[0])} {f} {f} 2" for f in (75.0, 150.0)]
    lo, hi = (a[0] for a in query(lines))
    m = []
    for f in (75.0, 150.0):
        out = pymsis.calculate(np.array([np.datetime64(DATES[0])]), np.array([0.0]),
                               np.array([0.0]), np.array([400.0]), f107s=[f], f107as=[f],
                               aps=[[7.0] * 7], version=2.1)
        m.append(float(np.squeeze(out)[pymsis.Variable.MASS_DENSITY]))
    print("\nF10.7 75 -> 150 at 400 km: J71 x%.2f, NRLMSIS 2.1 x%.2f" % (hi / lo, m[1] / m[0]))
    assert 0.7 < (hi / lo) / (m[1] / m[0]) < 1.4
