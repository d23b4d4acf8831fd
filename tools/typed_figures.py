#!/usr/bin/env python3
"""Typed measurement figures in the folder READMEs: lines outside any figure block
(tools/figures.py) that state a measured number, so that no run rewrites or checks them.

    tools/typed_figures.py [--list] [--root DIR]

The READMEs looked at: every README.md under fsw/, sim/ and tools/ (SCOPE, less EXCLUDED).
A line counts when, outside a `<!-- fig:NAME -->` block, a code fence and inline code:
  - it says "measured N", or it has a number with a unit of measurement (instructions, nT, deg, rad, %, s, ms, B, KiB,
    km, m, A m^2, N m, times real time, ...) and a word that makes it a result (measured,
    max, worst, median, mean, RMS, p90, within, error, took, speed, ratio, agree, settles,
    reaches, "N of M", ...), or
  - it is a row of a Markdown table whose header or first cell names a result (the same
    words, or a unit in brackets: "[s]", "[deg]", "instructions") and the row has a number.
A parameter (a default, a range of a key, a budget) rarely has a result word beside it; the
test of this check (tests/py/test_typed_figures.py) holds what it finds in each README to the
ratchet in tools/typed-figures-ratchet.txt ("PATH COUNT"): never more, and the ratchet lowered
when a README gets fewer, until every figure is in a block or gone.
Exit status: 0 when every README is at or below its ratchet, 1 if one is above it (named), 2 if
a ratchet is above what its README has (lower it).
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCOPE = ("fsw", "sim", "tools")
EXCLUDED = {"fsw/ctrl/README.md"}  # the pointing law's own README keeps its figures elsewhere
RATCHET = os.path.join(ROOT, "tools", "typed-figures-ratchet.txt")

NUMBER = r"(?<![\w.#/+-])(?<!\+-)(?<!\u00b1)[0-9][0-9,]*(?:\.[0-9]+)?(?:e[-+]?[0-9]+)?"
UNIT = (r"(?:instructions?|nT|uT|deg(?:/s)?|arcsec|[mu]?rad(?:/s)?|%|x real time|times real time"
        r"|x(?![\w])|s(?![\w])|ms|us|ns|B(?![\w])|KiB|MiB|km|m(?![\w])|A m\^2|N m|sim s/s|runs?"
        r"|frames|cycles|steps|points|epochs|mutants|seeds|orbits?)")
FIGURE = re.compile(NUMBER + r"\s*" + UNIT)
RESULT = re.compile(
    r"\b(measured|measures|max(?:imum)?|worst|median|mean|rms|p9[05]|within|agrees?|error"
    r"|took|takes|speed|ratio|settles?|reach(?:es|ed)?|spread|high-water|real time"
    r"|killed|survived|coverage|score|faster|slower|[0-9]+ of [0-9]+|[0-9]+/[0-9]+ (?:runs|seeds))\b",
    re.I)
HEADER_RESULT = re.compile(RESULT.pattern + r"|\[(?:s|deg|nT|%|B|m|ms|us)\]|instructions|\bfigure\b",
                           re.I)
# "measured 1.02", "(measured 0.83)": a result without a unit
MEASURED = re.compile(r"\bmeasured:? (?:about |at most )?" + NUMBER, re.I)
TABLE_NUMBER = re.compile(r"\|\s*[-+]?[0-9][0-9.,]*(?:e[-+]?[0-9]+)?\b")
FENCE = re.compile(r"^\s*```")


def readmes(root=ROOT):
    out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others",
                          "--exclude-standard", *[f"{d}/*README.md" for d in SCOPE]],
                         capture_output=True, text=True)
    if out.returncode == 0 and out.stdout.strip():
        files = out.stdout.split()
    else:  # a scratch copy without git (the test's negative controls)
        files = []
        for d in SCOPE:
            for dp, _, fs in os.walk(os.path.join(root, d)):
                files += [os.path.relpath(os.path.join(dp, f), root) for f in fs
                          if f == "README.md"]
    return sorted(f for f in set(files) if f not in EXCLUDED
                  and os.path.exists(os.path.join(root, f)))


def typed_lines(text):
    """[(line number, line)] of the typed measurement figures of one README's text."""
    hits, in_block, in_fence, header = [], False, False, None
    for n, line in enumerate(text.splitlines(), 1):
        if line.startswith("<!-- fig:"):
            in_block = True
            continue
        if line.startswith("<!-- /fig"):
            in_block = False
            continue
        if FENCE.match(line):
            in_fence = not in_fence
            continue
        if in_block or in_fence:
            continue
        bare = re.sub(r"`[^`]*`", "", line)
        bare = re.sub(r"\]\([^)]*\)", "]", bare)  # link targets
        if bare.lstrip().startswith("|"):
            if re.fullmatch(r"\s*\|[-:| ]+\|\s*", bare):
                continue  # the separator row
            if header is None:
                header = bare
                continue
            first = bare.strip().strip("|").split("|", 1)[0]
            if ((HEADER_RESULT.search(header) or HEADER_RESULT.search(first))
                    and TABLE_NUMBER.search(bare)) or (FIGURE.search(bare) and RESULT.search(bare)):
                hits.append((n, line))
            continue
        header = None
        if (FIGURE.search(bare) and RESULT.search(bare)) or MEASURED.search(bare):
            hits.append((n, line))
    return hits


def count(root=ROOT):
    return {rel: typed_lines(open(os.path.join(root, rel), encoding="utf-8").read())
            for rel in readmes(root)}


def load_ratchet(path=RATCHET):
    r = {}
    for line in open(path, encoding="utf-8"):
        line = line.split("#", 1)[0].strip()
        if line:
            rel, n = line.split()
            r[rel] = int(n)
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=ROOT)
    ap.add_argument("--ratchet", default=None, help="default: ROOT/tools/typed-figures-ratchet.txt")
    ap.add_argument("--list", action="store_true", help="print every line found")
    a = ap.parse_args(argv)
    found = count(a.root)
    ratchet = load_ratchet(a.ratchet or os.path.join(a.root, "tools", "typed-figures-ratchet.txt"))
    above, below = [], []
    for rel, hits in found.items():
        allowed = ratchet.get(rel, 0)
        if a.list:
            for n, line in hits:
                print(f"{rel}:{n}: {line.strip()[:160]}")
        if len(hits) > allowed:
            above.append(f"{rel}: {len(hits)} typed figure lines, {allowed} allowed "
                         f"(tools/typed-figures-ratchet.txt): put them in a figure block "
                         f"(tools/figures.py) or take them out")
        elif len(hits) < allowed:
            below.append(f"{rel}: {len(hits)} typed figure lines, the ratchet allows {allowed}: "
                         f"lower it")
    total = sum(len(h) for h in found.values())
    print(f"typed figures: {total} lines in {sum(1 for h in found.values() if h)} of "
          f"{len(found)} READMEs (ratchet {sum(ratchet.values())})")
    for p in above + below:
        print(f"typed figures: {p}", file=sys.stderr)
    return 1 if above else 2 if below else 0


if __name__ == "__main__":
    sys.exit(main())
