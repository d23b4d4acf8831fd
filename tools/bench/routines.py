#!/usr/bin/env python3
"""Cost of the flight routines on the Cortex-M3, fixed point against the soft-float build of the
same source: instructions per call and stack (tools/bench/cm3-count.sh on the bench images) and
flash (tools/bench/size/<probe>.c images less size/empty.c, arm-none-eabi-size).

Usage:
  tools/bench/routines.py                  prints the table (make bench: 35-routines.sh)
  tools/bench/routines.py --check FILE     asserts the budgets of FILE (make target-test);
                                           exit 1 and names every figure over its budget

Needs the Cortex-M3 bench and probe images (make CROSS_COMPILE=arm-none-eabi- bench-images).
Instruction counts under QEMU -icount are deterministic (tools/bench/README.md), so a budget
on them is a regression test, not a timing test; so are the stack high-water marks (the code
path is fixed) and the flash sizes (one compiler, one set of flags).
"""

import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BENCH = "build/cm3/bin/bench"
PROBES = "build/cm3/bin/bench-size"

# (label, (bench set, case, flash probe) fixed, the same float)
ROUTINES = [
    ("IGRF, degree 8 (Earth-fixed entry, flight table)",
     ("igrf_fixed", "igrf_fixed_n08", "igrf_fixed_n08"),
     ("igrf_float", "igrf_float_n08", "igrf_float_n08")),
    ("IGRF, degree 13",
     ("igrf_fixed", "igrf_fixed_n13", "igrf_fixed_n13"),
     ("igrf_float", "igrf_float_n13", "igrf_float_n13")),
    ("propagation step, exponential map (0.1 s)",
     ("prop_fixed", "fx_att_prop_exp", "prop_exp_fixed"),
     ("prop_float", "fl_att_prop_exp", "prop_exp_float")),
    ("propagation step, first order + renormalisation",
     ("prop_fixed", "fx_att_prop_first_order", None),
     ("prop_float", "fl_att_prop_first_order", None)),
    ("control step, DETUMBLE (IGRF degree 8 every step)",
     ("adcs_fixed", "control_step_detumble", "control_step_fixed"),
     ("adcs_float", "control_step_detumble", "control_step_float")),
    ("control step, POINTING",
     ("adcs_fixed", "control_step_pointing", None),
     ("adcs_float", "control_step_pointing", None)),
]

LINE = re.compile(r"^(\S+): ([0-9.]+) instructions per call(?:, (>= )?(\d+) B stack)?")


def count(bench_set, cache):
    if bench_set not in cache:
        img = os.path.join(ROOT, BENCH, bench_set + ".elf")
        if not os.path.exists(img):
            sys.exit(f"routines: {img} missing (make CROSS_COMPILE=arm-none-eabi- bench-images)")
        out = subprocess.run(["bash", os.path.join(ROOT, "tools/bench/cm3-count.sh"), img],
                             capture_output=True, text=True, check=True).stdout
        cases = {}
        for line in out.splitlines():
            m = LINE.match(line)
            if m:
                cases[m.group(1)] = (float(m.group(2)), int(m.group(4)) if m.group(4) else None)
        cache[bench_set] = cases
    return cache[bench_set]


def flash(probe, cache):
    """text + data of the probe image less that of the empty probe [bytes]."""
    def size(name):
        img = os.path.join(ROOT, PROBES, name + ".elf")
        if not os.path.exists(img):
            sys.exit(f"routines: {img} missing (make CROSS_COMPILE=arm-none-eabi- bench-images)")
        out = subprocess.run(["arm-none-eabi-size", img], capture_output=True, text=True,
                             check=True).stdout.splitlines()[1].split()
        return int(out[0]) + int(out[1])
    if probe is None:
        return None
    if "empty" not in cache:
        cache["empty"] = size("empty")
    if probe not in cache:
        cache[probe] = size(probe) - cache["empty"]
    return cache[probe]


def measure():
    counts, sizes, rows = {}, {}, []
    for label, fx, fl in ROUTINES:
        row = {"label": label}
        for kind, (bench_set, case, probe) in (("fixed", fx), ("float", fl)):
            cases = count(bench_set, counts)
            if case not in cases:
                sys.exit(f"routines: case {case} not printed by {bench_set}")
            row[kind] = {"set": bench_set, "case": case, "instructions": cases[case][0],
                         "stack": cases[case][1], "probe": probe, "flash": flash(probe, sizes)}
        rows.append(row)
    return rows


def table(rows):
    def f(v, fmt="{:,.0f}"):
        return "" if v is None else fmt.format(v)
    out = ["| routine | fixed: instructions | stack [B] | flash [B] | soft float: instructions "
           "| stack [B] | flash [B] | float / fixed instructions |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        x, y = r["fixed"], r["float"]
        out.append(f"| {r['label']} | {f(x['instructions'])} | {f(x['stack'])} | {f(x['flash'])} "
                   f"| {f(y['instructions'])} | {f(y['stack'])} | {f(y['flash'])} "
                   f"| {y['instructions'] / x['instructions']:.1f} |")
    return "\n".join(out)


def check(rows, path):
    """Budget lines: <set> <case-or-probe> <instructions|stack|flash> <max>."""
    figures = {}
    for r in rows:
        for kind in ("fixed", "float"):
            c = r[kind]
            figures[(c["set"], c["case"], "instructions")] = c["instructions"]
            figures[(c["set"], c["case"], "stack")] = c["stack"]
            if c["probe"] is not None:
                figures[(c["set"], c["probe"], "flash")] = c["flash"]
    bad, n = [], 0
    with open(path, encoding="ascii") as fh:
        for lineno, line in enumerate(fh, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            bench_set, name, what, limit = line.split()
            key = (bench_set, name, what)
            if key not in figures or figures[key] is None:
                bad.append(f"{path}:{lineno}: no figure {bench_set} {name} {what}")
                continue
            n += 1
            v = figures[key]
            status = "ok" if v <= float(limit) else "OVER BUDGET"
            print(f"budget {bench_set} {name} {what}: {v:g} <= {limit}: {status}")
            if v > float(limit):
                bad.append(f"{bench_set} {name} {what} = {v:g}, budget {limit}")
    for b in bad:
        print(f"routines: {b}", file=sys.stderr)
    print(f"Cortex-M3 budgets: {n - len([b for b in bad if 'budget' in b])} of {n} within")
    return 1 if bad or n == 0 else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", metavar="FILE", help="assert the budgets of FILE")
    args = ap.parse_args()
    rows = measure()
    if args.check:
        return check(rows, args.check)
    print("Cortex-M3 (QEMU -icount; flash: tools/bench/size probes less the empty image):")
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
