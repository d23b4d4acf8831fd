#!/usr/bin/env python3
"""Instructions per function of each case of a Cortex-M3 bench set (a profiling guide).

Usage: tools/bench/cm3-profile.py SET [--top N]
   e.g. tools/bench/cm3-profile.py adcs_fixed

Builds build/cm3/bin/bench-profile/SET.elf (the bench image of tools/bench/cases/SET.c with the
harness compiled with BENCH_PROFILE_CALLS, a few calls per case) and runs it under
qemu-system-arm with one instruction per translation block and the execution log on
(-singlestep -d exec,nochain): every executed instruction is one log line naming its function.
Instructions executed between the harness calling a case and the harness running again are the
case's; they are divided by the number of times the case was entered (setup excluded) and
printed per function, largest first. The totals agree with tools/bench/cm3-count.sh to within
the call overhead of the harness loop (a few instructions); cm3-count.sh is the measurement,
this is where the instructions go.
"""

import argparse
import collections
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
HARNESS = {"main", "report", "measure", "stack_used", "stack_paint", "bench_nop", "mcu_write",
           "mcu_write_u32", "sp_now", "bench_calib_loop2", "bench_calib_loop3"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("set", help="bench set name (tools/bench/cases/<set>.c)")
    ap.add_argument("--top", type=int, default=25, help="functions shown per case")
    ap.add_argument("--annotate", metavar="FUNCTION",
                    help="also print FUNCTION's disassembly with its executions per instruction "
                         "and per call, in the case named by --case (default: the last case)")
    ap.add_argument("--case", help="the case function for --annotate (e.g. case_igrf_fixed_n13)")
    ap.add_argument("--lines", action="store_true",
                    help="with --annotate: executions per source line (addr2line) instead of "
                         "per instruction")
    args = ap.parse_args()
    elf = f"build/cm3/bin/bench-profile/{args.set}.elf"
    subprocess.run(["make", "-s", "CROSS_COMPILE=arm-none-eabi-", elf], cwd=ROOT, check=True)
    cmd = ["qemu-system-arm", "-M", "mps2-an385", "-cpu", "cortex-m3", "-display", "none",
           "-monitor", "none", "-serial", "none", "-chardev", "null,id=semihost",
           "-semihosting-config", "enable=on,target=native,chardev=semihost", "-singlestep",
           "-d", "exec,nochain", "-D", "/dev/stdout", "-kernel", os.path.join(ROOT, elf)]
    per_case = collections.defaultdict(collections.Counter)
    per_pc = collections.Counter()
    entries = collections.Counter()
    setups = set()
    current = None
    prev = None
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, bufsize=1 << 20) as p:
        for line in p.stdout:
            if not line.startswith("Trace"):
                continue
            sym = line.rsplit(None, 1)[-1]
            if sym.split(".")[0] in HARNESS:  # GCC's clones: measure.constprop.0
                current = None
            elif current is None and prev is not None and prev.split(".")[0] in HARNESS:
                current = sym
                entries[sym] += 1
            if current is not None:
                per_case[current][sym] += 1
                if args.annotate is not None and sym == args.annotate:
                    per_pc[(current, int(line.split("[", 1)[1].split("/", 2)[1], 16))] += 1
            prev = sym
        rc = p.wait()
    if rc != 0:
        print(f"cm3-profile: qemu exited with {rc}", file=sys.stderr)
        return 1
    # A setup function is entered once and runs before its case: report cases entered more often.
    for case, counts in sorted(per_case.items()):
        n = entries[case]
        if case.startswith("setup") or n < 2:
            setups.add(case)
            continue
        # the harness measures calls + 1 runs (the timed calls and the stack-painting call)
        total = sum(counts.values()) / n
        print(f"-- {case}: {total:.1f} instructions per call ({n} calls profiled)")
        for sym, c in counts.most_common(args.top):
            print(f"  {c / n:10.1f}  {100.0 * c / n / total:5.1f} %  {sym}")
    if args.annotate is not None:
        case = args.case if args.case is not None else max(
            (c for c in per_case if c not in setups), default=None)
        if case not in entries:
            print(f"cm3-profile: no case {case}", file=sys.stderr)
            return 1
        counts = collections.Counter({pc: n for (c, pc), n in per_pc.items() if c == case})
        if args.lines:
            annotate_lines(elf, args.annotate, counts, entries[case], case)
        else:
            annotate(elf, args.annotate, counts, entries[case], case)
    return 0


def annotate(elf, func, per_pc, calls, case):
    """objdump of func with the executions of each instruction per call of case."""
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn",
                          f"--disassemble={func}", os.path.join(ROOT, elf)],
                         capture_output=True, text=True, check=True).stdout
    print(f"-- {func} in {case}: executions per instruction per call ({calls} calls)")
    for line in dis.splitlines():
        head = line.split(":", 1)[0].strip()
        try:
            pc = int(head, 16)
        except ValueError:
            continue
        n = per_pc.get(pc, 0) / calls
        print(f"{n:8.1f} {line}")


def annotate_lines(elf, func, per_pc, calls, case):
    """Instructions per call of func in case, summed per source line (inlined code counts at
    the line it came from), in source order."""
    pcs = sorted(per_pc)
    out = subprocess.run(["arm-none-eabi-addr2line", "-e", os.path.join(ROOT, elf)],
                         input="".join(f"{pc:x}\n" for pc in pcs), capture_output=True,
                         text=True, check=True).stdout.splitlines()
    out = [o.split(" (discriminator")[0].strip() for o in out]
    by_line = collections.Counter()
    for pc, where in zip(pcs, out):
        by_line[where] += per_pc[pc]
    total = sum(by_line.values())
    print(f"-- {func} in {case}: instructions per call by source line ({calls} calls, "
          f"{total / calls:.1f} in all)")
    def key(w):
        f, _, n = w.rpartition(":")
        return (f, int(n.split()[0]) if n.split()[0].isdigit() else 0)
    for where in sorted(by_line, key=key):
        print(f"{by_line[where] / calls:8.1f}  {os.path.relpath(where, ROOT) if where.startswith('/') else where}")


if __name__ == "__main__":
    sys.exit(main())
