#!/usr/bin/env python3
"""Generate the C tables of the IGRF-14 field model from data/igrf/IGRF14.shc.

Every table carries, for a maximum degree N (1..13):
  * the Gauss coefficients g_n^m, h_n^m [nT] at K equally spaced epochs (nodes), in the order
    g10 g11 h11 g20 g21 h21 g22 h22 ... (index n^2 - 1 + (m == 0 ? 0 : 2m - 1), h one after g);
    the field at a decimal year t is interpolated linearly in t between the two nodes around it
    (the official synthesis convention; the 2030 node is 2025 + 5 SV, see data/igrf/README.md);
  * the recursion constants of the Schmidt semi-normalised Legendre functions, three per (n, m),
    index (n - 1)(n + 2)/2 + m (see fsw/igrf/README.md for the recursion):
        m <  n: k1 = (2n - 1)/sqrt(n^2 - m^2), k2 = sqrt((n - 1)^2 - m^2)/sqrt(n^2 - m^2),
                k3 = sqrt(n^2 - m^2)          (m >= 1)
                k3 = sqrt(n (n + 1) / 2)      (m == 0)
        m == n: k1 = sqrt((2n - 1)/(2n)) (1 for n = 1), k2 = 0, k3 = 0.
    The float and double tables hold k1 k2 k3; the fixed tables hold the fixed kernel's form
    k1 [Q4.27], -k2 [Q5.26], -k3 [Q4.27] (the signs let every recursion step be one
    multiply-accumulate chain, the Q26 matches the high word of a Q31 x Q27 product).

Outputs (all committed; regenerating must change nothing, tests/py/test_igrf_gen.py checks it):
  fsw/igrf/gen/igrf_tab_nNN_fixed.c, _float.c   N = 1..13, nodes 2025.0 and 2030.0 (flight)
  fsw/igrf/gen/igrf_tab_full_fixed.c, _float.c  N = 13, every node 1900.0..2030.0 (host only)
  sim/igrf/igrf_tab_double.c                    N = 13, every node, double (plant)

Usage: tools/igrf_gen.py [--out ROOT] [--degree N]
  ROOT defaults to the repository; --degree N writes only the flight tables of degree N.
"""

import argparse
import decimal
import functools
import hashlib
import os
import struct
import sys
from fractions import Fraction

NMAX = 13
COEF_FRAC = 16  # Gauss coefficients [nT]: Q15.16 (IGRF_COEF_FRAC)
LEG_FRAC = 27   # Legendre values and recursion constants: Q4.27 (IGRF_LEG_FRAC)
FLIGHT_FIRST_EPOCH = 2025
SHC_REL = "data/igrf/IGRF14.shc"
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "gen"))
from stamp import stamp  # noqa: E402

# What every table is generated from (the order tools/gen/check.sh gets them in the Makefile);
# the first line of each output is their stamp (tools/gen/stamp.py).
INPUTS = [SHC_REL, "tools/igrf_gen.py"]


def read_shc(path):
    """Returns (epochs [int], {(n, m): [Fraction per epoch]}, {(n, m): [decimal str]}).
    m < 0 keys are h_n^|m|."""
    epochs = None
    coef = {}
    text = {}
    header_done = False
    with open(path, "r", encoding="ascii") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if not header_done:
                nmin, nmax, ntimes = int(fields[0]), int(fields[1]), int(fields[2])
                if (nmin, nmax) != (1, NMAX):
                    raise SystemExit(f"{path}: degrees {nmin}..{nmax}, expected 1..{NMAX}")
                header_done = True
                continue
            if epochs is None:
                epochs_f = [Fraction(x) for x in fields]
                if len(epochs_f) != ntimes or any(e.denominator != 1 for e in epochs_f):
                    raise SystemExit(f"{path}: epochs must be {ntimes} whole years")
                epochs = [int(e) for e in epochs_f]
                continue
            n, m = int(fields[0]), int(fields[1])
            vals = fields[2:]
            if len(vals) != len(epochs):
                raise SystemExit(f"{path}: ({n},{m}) has {len(vals)} values")
            coef[(n, m)] = [Fraction(v) for v in vals]
            text[(n, m)] = vals
    steps = {b - a for a, b in zip(epochs, epochs[1:])}
    if len(steps) != 1:
        raise SystemExit(f"{path}: epochs are not equally spaced")
    for n in range(1, NMAX + 1):
        for m in range(-n, n + 1):
            if (n, m) not in coef:
                raise SystemExit(f"{path}: missing ({n},{m})")
    return epochs, coef, text


def coef_order(nmax):
    """(n, m) keys in table order; m < 0 is h_n^|m|."""
    keys = []
    for n in range(1, nmax + 1):
        keys.append((n, 0))
        for m in range(1, n + 1):
            keys.append((n, m))
            keys.append((n, -m))
    assert len(keys) == nmax * (nmax + 2)
    return keys


def dsqrt(x):
    """sqrt of a Fraction to 50 significant digits, as a Decimal."""
    with decimal.localcontext() as ctx:
        ctx.prec = 50
        return (decimal.Decimal(x.numerator) / decimal.Decimal(x.denominator)).sqrt()


def recursion_constants(nmax):
    """[(n, m, k1, k2, k3)] with Decimal values, in table order."""
    out = []
    with decimal.localcontext() as ctx:
        ctx.prec = 50
        for n in range(1, nmax + 1):
            for m in range(0, n + 1):
                if m < n:
                    root = dsqrt(Fraction(n * n - m * m))
                    k1 = decimal.Decimal(2 * n - 1) / root
                    k2 = dsqrt(Fraction((n - 1) ** 2 - m * m)) / root
                    k3 = root if m >= 1 else dsqrt(Fraction(n * (n + 1), 2))
                else:
                    k1 = decimal.Decimal(1) if n == 1 else dsqrt(Fraction(2 * n - 1, 2 * n))
                    k2 = decimal.Decimal(0)
                    k3 = decimal.Decimal(0)
                out.append((n, m, k1, k2, k3))
    assert len(out) == nmax * (nmax + 3) // 2
    return out


def q_round(x, frac):
    """round(x * 2^frac) to the nearest integer (ties away from zero), x a Fraction or Decimal."""
    v = Fraction(x) * (1 << frac)
    r = abs(v)
    q = int(r)
    if r - q >= Fraction(1, 2):
        q += 1
    q = q if v >= 0 else -q
    if not -(1 << 31) <= q < (1 << 31):
        raise SystemExit(f"value {float(x)} does not fit Q{31 - frac}.{frac}")
    return q


@functools.lru_cache(maxsize=None)
def legendre_maxima(nmax, n_theta=3601):
    """{(n, m): max over theta of max(|P_n^m|, |dP_n^m/dtheta|, m |P_n^m / sin theta|)},
    Schmidt semi-normalised, on a grid of n_theta colatitudes including both poles (the
    functions are trigonometric polynomials of degree <= 13: the grid step 0.05 deg misses a
    maximum by less than 1e-4 relative; bounds() adds 1 %)."""
    import math
    best = {}
    for j in range(n_theta):
        th = math.pi * j / (n_theta - 1)
        c, s = math.cos(th), math.sin(th)
        # S = P / sin for m >= 1, P for m = 0, by the recursion of fsw/igrf/README.md in double
        S = {(0, 0): 1.0}
        for m in range(0, nmax + 1):
            if m == 1:
                S[(1, 1)] = 1.0
            elif m >= 2:
                S[(m, m)] = math.sqrt((2 * m - 1) / (2 * m)) * s * S[(m - 1, m - 1)]
            for n in range(max(m, 1), nmax + 1):
                if n == m:
                    continue
                k1 = (2 * n - 1) / math.sqrt(n * n - m * m)
                k2 = math.sqrt((n - 1) ** 2 - m * m) / math.sqrt(n * n - m * m)
                S[(n, m)] = k1 * c * S.get((n - 1, m), 0.0) - k2 * S.get((n - 2, m), 0.0)
        for n in range(1, nmax + 1):
            for m in range(0, n + 1):
                if m == 0:
                    p = S[(n, 0)]
                    dp = -math.sqrt(n * (n + 1) / 2) * s * S[(n, 1)]
                    v = max(abs(p), abs(dp))
                else:
                    sn = S[(n, m)]
                    k3 = math.sqrt(n * n - m * m)
                    dp = n * c * sn - k3 * S.get((n - 1, m), 0.0)
                    v = max(abs(s * sn), abs(dp), m * abs(sn))
                best[(n, m)] = max(best.get((n, m), 0.0), v)
    return best


def kernel_bounds(nmax, epochs, coef):
    """The bounds the fixed kernel's formats rest on (fsw/igrf/README.md), over every node of
    the table; raises SystemExit when one does not hold:
      gh:  max over m >= 1 of |g| + |h| [nT] < 32768 (partial sums of A, B below 2^62)
      mb:  max of m sqrt(g^2 + h^2) [nT] < 65536 (m B in Q15 fits int32)
      deg: max over degrees of sum_m sqrt(g^2+h^2) max(|P|, |dP|, m |S|), plus 1 % [nT] < 131072
           (every degree sum in Q14 fits int32)."""
    import math
    lm = legendre_maxima(NMAX)  # the same values for every degree up to N
    gh = mb = deg = 0.0
    for i in range(len(epochs)):
        for n in range(1, nmax + 1):
            tot = 0.0
            for m in range(0, n + 1):
                g = float(coef[(n, m)][i])
                h = float(coef[(n, -m)][i]) if m > 0 else 0.0
                a = math.hypot(g, h)
                if m > 0:
                    gh = max(gh, abs(g) + abs(h))
                    mb = max(mb, m * a)
                tot += a * lm[(n, m)]
            deg = max(deg, 1.01 * tot)
    for name, v, lim in (("gh", gh, 32768.0), ("mb", mb, 65536.0), ("deg", deg, 131072.0)):
        if v >= lim:
            raise SystemExit(f"fixed IGRF kernel bound {name} = {v:.1f} nT is not below {lim}")
    return {"gh": gh, "mb": mb, "deg": deg}


def c_float(x):
    """The float32 nearest to x, printed so that a C compiler reads back the same float."""
    f = struct.unpack("<f", struct.pack("<f", float(x)))[0]
    s = f"{f:.9g}"
    if "e" not in s and "." not in s:
        s += ".0"
    return s + "f"


def c_double(x):
    s = repr(float(x))
    if "e" not in s and "." not in s:
        s += ".0"
    return s


def shc_hash():
    with open(os.path.join(ROOT, SHC_REL), "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def header(desc, kind, nmax, epochs):
    return (
        f"/* {stamp(INPUTS, ROOT)} */\n"
        f"/* GENERATED by tools/igrf_gen.py from {SHC_REL} (sha256 {shc_hash()[:16]}...).\n"
        f" * Do not edit: change the generator and run it; tests/py/test_igrf_gen.py checks that\n"
        f" * regenerating changes nothing.\n"
        f" * {desc}: degree N = {nmax}, {kind}, nodes {epochs[0]}.0..{epochs[-1]}.0 every "
        f"{epochs[1] - epochs[0]} yr.\n */\n"
    )


def emit_table(kind, nmax, epochs, coef, text, symbol, desc):
    """C source of one table. kind: fixed | float | double."""
    keys = coef_order(nmax)
    rcs = recursion_constants(nmax)
    ncoef = len(keys)
    lines = [header(desc, kind, nmax, epochs)]
    if kind == "double":
        lines.append('#include "sim/igrf.h"\n\n')
        ctype, ttype = "double", "sim_igrf_tab_t"
    elif kind == "float":
        lines.append('#include "adcs/igrf.h"\n\n')
        ctype, ttype = "float", "igrf_tab_float_t"
    else:
        lines.append('#include "adcs/igrf.h"\n\n')
        ctype, ttype = "int32_t", "igrf_tab_fixed_t"
    base = symbol

    if kind == "fixed":
        cmax = max(abs(coef[k][i]) for k in keys for i in range(len(epochs)))
        kmax = max(max(abs(r[2]), abs(r[3]), abs(r[4])) for r in rcs)
        b = kernel_bounds(nmax, epochs, coef)
        lines.append(
            f"/* Headroom: max |coefficient| {float(cmax):.2f} nT of Q15.16's 32768; "
            f"max |recursion constant| {float(kmax):.4f} of Q4.27's 16.\n"
            f" * Kernel bounds (fsw/igrf/README.md): max |g|+|h| (m >= 1) {b['gh']:.1f} nT of "
            f"32768; max m sqrt(g^2+h^2) {b['mb']:.1f} nT of 65536;\n"
            f" * max per-degree sum {b['deg']:.1f} nT of 131072. */\n"
        )
    lines.append(f"static const {ctype} {base}_coef[{len(epochs)}][{ncoef}] = {{\n")
    for i, ep in enumerate(epochs):
        lines.append(f"    {{ /* {ep}.0 */\n")
        for n in range(1, nmax + 1):
            row = [k for k in keys if k[0] == n]
            cells = []
            for k in row:
                if kind == "fixed":
                    cells.append(str(q_round(coef[k][i], COEF_FRAC)))
                elif kind == "float":
                    cells.append(c_float(coef[k][i]))
                else:
                    t = text[k][i]
                    cells.append(t if ("." in t or "e" in t) else t + ".0")
            lines.append(f"        /* n={n:2d} */ " + ", ".join(cells) + ",\n")
        lines.append("    },\n")
    lines.append("};\n\n")
    lines.append(f"static const {ctype} {base}_rc[{len(rcs)}][3] = {{\n")
    for (n, m, k1, k2, k3) in rcs:
        if kind == "fixed":
            # the fixed kernel's form (fsw/igrf/README.md): k1 [Q27], -k2 [Q26], -k3 [Q27]
            cells = [str(q_round(k1, LEG_FRAC)), str(q_round(-k2, LEG_FRAC - 1)),
                     str(q_round(-k3, LEG_FRAC))]
        elif kind == "float":
            cells = [c_float(k) for k in (k1, k2, k3)]
        else:
            cells = [c_double(k) for k in (k1, k2, k3)]
        lines.append(f"    {{{', '.join(cells)}}}, /* n={n} m={m} */\n")
    lines.append("};\n\n")
    lines.append(f"const {ttype} {symbol} = {{\n")
    lines.append(f"    .nmax = {nmax}u,\n")
    lines.append(f"    .n_epochs = {len(epochs)}u,\n")
    lines.append(f"    .epoch0_yr = {epochs[0]},\n")
    lines.append(f"    .step_yr = {epochs[1] - epochs[0]},\n")
    lines.append(f"    .coef = &{base}_coef[0][0],\n")
    lines.append(f"    .rc = &{base}_rc[0][0],\n")
    lines.append("};\n")
    return "".join(lines)


def generate(out_root, only_degree=None):
    epochs, coef, text = read_shc(os.path.join(ROOT, SHC_REL))
    if FLIGHT_FIRST_EPOCH not in epochs:
        raise SystemExit(f"epoch {FLIGHT_FIRST_EPOCH} missing")
    i0 = epochs.index(FLIGHT_FIRST_EPOCH)
    fl_epochs = epochs[i0:]
    fl_coef = {k: v[i0:] for k, v in coef.items()}
    fl_text = {k: v[i0:] for k, v in text.items()}
    files = {}
    for n in range(1, NMAX + 1):
        if only_degree is not None and n != only_degree:
            continue
        for kind in ("fixed", "float"):
            sym = f"igrf_tab_{kind}_n{n:02d}"
            files[f"fsw/igrf/gen/igrf_tab_n{n:02d}_{kind}.c"] = emit_table(
                kind, n, fl_epochs, fl_coef, fl_text, sym, "flight table")
    for kind in ("fixed", "float") if only_degree is None else ():
        files[f"fsw/igrf/gen/igrf_tab_full_{kind}.c"] = emit_table(
            kind, NMAX, epochs, coef, text, f"igrf_tab_{kind}_full", "host table (full span)")
    if only_degree is None:
        files["sim/igrf/igrf_tab_double.c"] = emit_table(
            "double", NMAX, epochs, coef, text, "sim_igrf_tab", "plant table")
    for rel, body in files.items():
        path = os.path.join(out_root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="ascii", newline="\n") as f:
            f.write(body)
    return sorted(files)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=ROOT, help="root directory to write into (default: repo)")
    ap.add_argument("--degree", type=int, choices=range(1, NMAX + 1), metavar="N",
                    help="write only the flight tables of degree N (1..13)")
    args = ap.parse_args()
    for rel in generate(args.out, args.degree):
        print(rel)
    return 0


if __name__ == "__main__":
    sys.exit(main())
