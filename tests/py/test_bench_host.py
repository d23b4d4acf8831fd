"""The host bench programs (tools/bench.mk, tools/bench/20-host-ns.sh) run to the end: every
case of every set prints its line and the program exits 0. No figure is judged here (host
nanoseconds are indicative, `make bench` prints them); what is judged is that the bench does not
crash, as the MEKF step sets did while the host harness called a set-up sequence 50 times longer
than the frames it had made (an out-of-bounds read, signal 11).

Negative control: a program killed by a signal, and one that exits 1 after a malformed line, are
caught by the same check.
"""
import os
import re
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASES = os.path.join(ROOT, "tools", "bench", "cases")


def sets():
    names = []
    for f in sorted(os.listdir(CASES)):
        if f.endswith("_num.c"):
            names += [f[:-6] + "_fixed", f[:-6] + "_float"]
        elif f.endswith(".c"):
            names.append(f[:-2])
    return names


LINE = re.compile(r"^[A-Za-z0-9_.-]+: [0-9.]+ ns per call \(host, best of \d+ runs of \d+ calls\)$")


def problems(argv):
    """What is wrong with a bench program's run: its exit, no case line, a line not a case's."""
    p = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    lines = p.stdout.splitlines()
    out = [f"exit {p.returncode}"] if p.returncode != 0 else []
    if not lines:
        out.append("no case line")
    out += [f"not a case line: {ln!r}" for ln in lines if not LINE.match(ln)]
    return out


def test_every_host_bench_program_runs_every_case():
    progs = [os.path.join("build", "host", "bin", "bench", s) for s in sets()]
    subprocess.run(["make", "-s", "-j2"] + progs, cwd=ROOT, check=True)
    bad = {s: problems([os.path.join(ROOT, p)]) for s, p in zip(sets(), progs)}
    bad = {s: v for s, v in bad.items() if v}
    assert not bad, bad


def test_the_check_catches_a_crash_and_a_missing_case():
    assert problems(["sh", "-c", "kill -SEGV $$"]) == ["exit -11", "no case line"]
    ok = "echo 'a: 1.0 ns per call (host, best of 7 runs of 500 calls)'"
    assert problems(["sh", "-c", ok]) == []
    assert problems(["sh", "-c", ok + "; echo 'b: 2.0 ns'; exit 1"]) == \
        ["exit 1", "not a case line: 'b: 2.0 ns'"]
