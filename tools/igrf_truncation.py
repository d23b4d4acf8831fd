#!/usr/bin/env python3
"""Truncation table of the flight IGRF: for N = 1..13, the RMS and maximum vector error
|B_N - B_13| over a shell (default 500 km geodetic altitude, 2025.0) and the Cortex-M3 flash of
the degree-N fixed-point table.

  * field: build/host/bin/adcs-igrf (plant double, --degree N) on an equal-area Fibonacci grid
    of --points points (default 20,000), geodetic altitude --alt-km, date --year;
  * flash: each fsw/igrf/gen/igrf_tab_nNN_fixed.c compiled with the project's Cortex-M3 flags
    (arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb -O2) and measured with arm-none-eabi-size
    (text + data: the table is const, all of it is flash); plus the fixed routine itself
    (fsw/num/fixed/igrf.c, likewise), which every degree needs once.

Prints a Markdown table. Usage: tools/igrf_truncation.py [--points N] [--alt-km H] [--year T]
(make -C . igrf-table runs it with the defaults; needs `make` first).
"""

import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from argtypes import integer, real  # noqa: E402
import figures  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
TOOL = os.path.join(ROOT, "build", "host", "bin", "adcs-igrf")
CM3_FLAGS = ["-std=c11", "-O2", "-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft",
             "-ffunction-sections", "-fdata-sections", "-I" + os.path.join(ROOT, "fsw", "include")]


def fibonacci_grid(n):
    golden = math.pi * (3.0 - math.sqrt(5.0))
    pts = []
    for i in range(n):
        z = 1.0 - (2.0 * i + 1.0) / n
        lat = math.degrees(math.asin(z))
        lon = math.degrees(math.remainder(golden * i, 2.0 * math.pi))
        pts.append((lat, lon))
    return pts


def field(points, alt_km, year, degree):
    text = "".join(f"{year:.6f} {lat:.9f} {lon:.9f} {alt_km:.3f}\n" for lat, lon in points)
    p = subprocess.run([TOOL, "--degree", str(degree)], input=text, capture_output=True,
                       text=True, check=True)
    return [tuple(float(v) for v in line.split()) for line in p.stdout.splitlines()]


def cm3_size(src):
    cc = shutil.which("arm-none-eabi-gcc")
    if cc is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        obj = os.path.join(tmp, "t.o")
        subprocess.run([cc, *CM3_FLAGS, "-c", src, "-o", obj], check=True)
        out = subprocess.run(["arm-none-eabi-size", obj], capture_output=True, text=True,
                             check=True).stdout.splitlines()[1].split()
        return int(out[0]) + int(out[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=integer(1, 10**7), default=20000)
    ap.add_argument("--alt-km", type=real(-1.0, 90000.0), default=500.0)
    ap.add_argument("--year", type=real(1900.0, 2030.0), default=2025.0)
    args = ap.parse_args()
    if not os.path.exists(TOOL):
        print(f"{TOOL} missing: run make", file=sys.stderr)
        return 1
    pts = fibonacci_grid(args.points)
    ref = field(pts, args.alt_km, args.year, 13)
    mean_b = sum(math.sqrt(sum(c * c for c in b)) for b in ref) / len(ref)
    routine = cm3_size(os.path.join(ROOT, "fsw", "num", "fixed", "igrf.c"))
    print(f"Truncation error against degree 13, {args.points} equal-area points, geodetic altitude "
          f"{args.alt_km:g} km, {args.year:g} (mean |B| {mean_b:.0f} nT); Cortex-M3 flash of the "
          f"degree-N fixed table (arm-none-eabi-gcc -O2; the fixed routine adds "
          f"{routine if routine is not None else 'n/a'} bytes once):\n")
    print("| N | RMS error [nT] | max error [nT] | table flash [bytes] |")
    print("|---|---|---|---|")
    res = {"points": args.points, "alt_km": args.alt_km, "year": args.year,
           "routine_B": routine if routine is not None else "n/a"}
    for n in range(1, 14):
        b = field(pts, args.alt_km, args.year, n) if n < 13 else ref
        err = [math.sqrt(sum((x - y) ** 2 for x, y in zip(u, v))) for u, v in zip(b, ref)]
        rms = math.sqrt(sum(e * e for e in err) / len(err))
        size = cm3_size(os.path.join(ROOT, "fsw", "igrf", "gen", f"igrf_tab_n{n:02d}_fixed.c"))
        print(f"| {n} | {rms:.1f} | {max(err):.1f} | {size if size is not None else 'n/a'} |")
        res.update({f"rms_{n}_nT": rms, f"max_{n}_nT": max(err),
                    f"flash_{n}_B": size if size is not None else "n/a"})
    # the results of tools/figures.py (README "Geomagnetic field": `tools/figures.py update`)
    figures.record("igrf-truncation", res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
