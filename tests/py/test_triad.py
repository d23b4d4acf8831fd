"""The MEKF's initialiser, TRIAD (fsw/est, adcs/triad.h), float and fixed point, against the
`ahrs` package (PyPI): its TRIAD on the same vector pairs, and its QUEST (Shuster's optimal
solution) on noise-free pairs, where every method must return the true attitude.

Inputs are drawn by hypothesis: the attitude uniform on the sphere of quaternions, the two
reference directions anywhere at least 10 deg apart, the body observations with direction
noise up to 3 deg (TRIAD and ahrs's TRIAD then agree on the same wrong answer), in any scale.
The flight sources are compiled into a shared library and called through ctypes.
"""
import ctypes
import os
import subprocess

import numpy as np
import pytest
from ahrs import Quaternion
from ahrs.filters import QUEST, TRIAD
from hypothesis import assume, example, given, settings, strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# one-source units, compiled once per number system (Makefile, adcs/num.h)
NUM_SRCS = ["fsw/est/triad_num.c"]
SRCS = ["fsw/num/fixed/scalar.c", "fsw/num/isqrt.c"] + [
    f"fsw/num/{k}/{u}.c" for k in ("float", "fixed") for u in ("vec3", "mat3", "quat")]


class Vf(ctypes.Structure):
    _fields_ = [("x", ctypes.c_float), ("y", ctypes.c_float), ("z", ctypes.c_float)]


class Vx(ctypes.Structure):
    _fields_ = [("x", ctypes.c_int32), ("y", ctypes.c_int32), ("z", ctypes.c_int32)]


class Qf(ctypes.Structure):
    _fields_ = [("q0", ctypes.c_float), ("q1", ctypes.c_float), ("q2", ctypes.c_float),
                ("q3", ctypes.c_float)]


class Qx(ctypes.Structure):
    _fields_ = [("q0", ctypes.c_int32), ("q1", ctypes.c_int32), ("q2", ctypes.c_int32),
                ("q3", ctypes.c_int32)]


_LIB = None


def lib():
    global _LIB
    if _LIB is None:
        out = os.path.join(ROOT, "build", "host", "py-triad")
        os.makedirs(out, exist_ok=True)
        so = os.path.join(out, "libtriad.so")
        cc = ["gcc", "-fPIC", "-O2", "-std=c11", "-I", os.path.join(ROOT, "fsw", "include")]
        objs = []
        for s in NUM_SRCS:
            for num in ("FIXED", "FLOAT"):
                o = os.path.join(out, os.path.basename(s)[:-2] + "." + num.lower() + ".o")
                subprocess.run(cc + ["-DADCS_NUM_" + num, "-c", os.path.join(ROOT, s), "-o", o], check=True)
                objs.append(o)
        subprocess.run(cc + ["-shared"] + [os.path.join(ROOT, s) for s in SRCS] + objs + ["-o", so, "-lm"],
                       check=True)
        _LIB = ctypes.CDLL(so)
    return _LIB


def a_of(q):
    """A(q) of eq. (3.32), v_b = A v_i."""
    q0, v = q[0], np.asarray(q[1:])
    s = np.array([[0, v[2], -v[1]], [-v[2], 0, v[0]], [v[1], -v[0], 0]])  # S(v) of eq. (4.9)
    return (q0 * q0 - v @ v) * np.eye(3) + 2 * np.outer(v, v) + 2 * q0 * s


def ours(b1, b2, r1, r2, scale, fx_lsb=2.0**29):
    """float TRIAD on the vectors times scale; fixed TRIAD on them in units of 1 / fx_lsb."""
    f = lambda v: Vf(*[float(x * scale) for x in v])
    x = lambda v: Vx(*[int(round(c * fx_lsb)) for c in v])
    qf, qx = Qf(), Qx()
    L = lib()
    sf = L.fl_triad(ctypes.byref(qf), ctypes.byref(f(b1)), ctypes.byref(f(b2)), ctypes.byref(f(r1)),
                    ctypes.byref(f(r2)))
    sx = L.fx_triad(ctypes.byref(qx), ctypes.byref(x(b1)), ctypes.byref(x(b2)), ctypes.byref(x(r1)),
                    ctypes.byref(x(r2)))
    assert sf == 0 and sx == 0
    return a_of([qf.q0, qf.q1, qf.q2, qf.q3]), a_of(np.array([qx.q0, qx.q1, qx.q2, qx.q3]) / 2.0**30)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


vec = st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.1)
quat = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1)


def rotate_small(v, rvec):
    th = np.linalg.norm(rvec)
    if th == 0:
        return v
    k = rvec / th
    return v * np.cos(th) + np.cross(k, v) * np.sin(th) + k * (k @ v) * (1 - np.cos(th))


@settings(max_examples=300, deadline=None)
@given(quat, vec, vec, st.lists(st.floats(-0.03, 0.03), min_size=6, max_size=6),
       st.sampled_from([(1.0, 2.0**29), (1e-3, 2.0**24), (3e4, 2.0**26)]))
def test_triad_matches_ahrs_triad(q, r1, r2, noise, scale):
    r1, r2 = unit(r1), unit(r2)
    if np.linalg.norm(np.cross(r1, r2)) < np.sin(np.radians(10)):
        return
    a = a_of(unit(q))
    b1 = rotate_small(a @ r1, np.array(noise[:3]))
    b2 = rotate_small(a @ r2, np.array(noise[3:]))
    if np.linalg.norm(np.cross(b1, b2)) < np.sin(np.radians(8)):
        return
    ref = TRIAD(v1=r1, v2=r2).estimate(b1, b2)
    fl, fx = ours(b1, b2, r1, r2, scale[0], scale[1])
    assert np.abs(fl - ref).max() < 2e-5
    # the fixed inputs' own resolution (2^-24 at the coarsest), amplified by 1/sin(8 deg)
    assert np.abs(fx - ref).max() < 2e-6 + 20.0 / scale[1] / np.sin(np.radians(8))


@settings(max_examples=200, deadline=None)
@given(quat, vec, vec)
@example(q=[1.0, 0.0, 0.0, 0.0], r1=[0.0, 0.0, 1.0], r2=[0.0, 1.0, 0.0])  # ahrs's QUEST fails
def test_noise_free_pairs_give_the_true_attitude_like_quest(q, r1, r2):
    r1, r2 = unit(r1), unit(r2)
    if np.linalg.norm(np.cross(r1, r2)) < np.sin(np.radians(10)):
        return
    q = unit(q)
    # ahrs's QUEST solves for the Gibbs vector, which is infinite at a rotation of 180 deg
    # (QUEST's known singularity; Shuster's sequential rotations avoid it, ahrs does not):
    # compare away from it. TRIAD has no such point (test_triad_matches_ahrs_triad).
    assume(abs(q[0]) > 0.1)
    a = a_of(q)
    b1, b2 = a @ r1, a @ r2
    est = QUEST()
    est.g_q, est.m_q = r1, r2
    # ahrs forms adj(S) as det(S) inv(S) (S = B + B^T), undefined where S is singular, e.g.
    # the identity with the references on two axes: the truth alone is the reference there
    with np.errstate(all="ignore"):
        try:
            aq = Quaternion(est.estimate(b1, b2)).to_DCM().T  # ahrs's quaternion: the inverse map
        except np.linalg.LinAlgError:
            aq = None
    if aq is not None and np.all(np.isfinite(aq)):
        assert np.abs(aq - a).max() < 1e-6
    fl, fx = ours(b1, b2, r1, r2, 1.0)
    assert np.abs(fl - a).max() < 2e-5
    assert np.abs(fx - a).max() < 2e-6


def test_parallel_vectors_are_refused():
    L = lib()
    qf = Qf()
    v = Vf(1.0, 0.0, 0.0)
    w = Vf(1.0, 0.05, 0.0)  # 2.9 deg apart: below TRIAD_MIN_SIN
    ADCS_E_SINGULAR = -6
    assert L.fl_triad(ctypes.byref(qf), ctypes.byref(v), ctypes.byref(w), ctypes.byref(v),
                      ctypes.byref(Vf(0.0, 1.0, 0.0))) == ADCS_E_SINGULAR
