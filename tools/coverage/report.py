#!/usr/bin/env python3
"""Line and branch coverage of fsw/ by the host unit tests, per folder (make coverage).

Runs gcovr over the .gcda files the unit tests left in the coverage build (--obj), keeps the
flight sources (fsw/, without the ports: fsw/port/ is the platform, tested by the HIL suites),
and sums lines and branches per folder of fsw/ (fsw/math, fsw/att, ...). A source compiled twice
(the *_num.c files, once per number system) is one file to gcovr: a line counts as covered if
either object ran it.

Writes --out (build/results/coverage.json), for tools/figures.py:

  {"tool": "gcovr 8.9", "build": "-O0 --coverage", "tests": <unit test binaries run>,
   "total":   {"lines": {"covered": C, "total": T, "percent": P},
               "branches": {"covered": C, "total": T, "percent": P}},
   "folders": {"fsw/math": {"lines": {...}, "branches": {...}, "files": N}, ...},
   "files":   {"fsw/math/quat_fixed.c": {"lines": {...}, "branches": {...}}, ...},
   "goals":   {"line_percent": 95, "branch_percent": 85, "met": true|false}}

Percentages are 100 * covered / total, rounded to 0.1. Exit status 1 if a goal is missed
(--min-line / --min-branch), 2 if gcovr found no flight source (a broken run).
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# Flight sources covered here: every fsw/ source except the platform ports.
FILTER = r"fsw/"
EXCLUDE = r"fsw/port/"


def pct(c, t):
    return round(100.0 * c / t, 1) if t else 100.0


def figure(c, t):
    return {"covered": c, "total": t, "percent": pct(c, t)}


def folder_of(path):
    parts = path.split("/")
    return "/".join(parts[:2]) if len(parts) > 2 else parts[0]


def run_gcovr(obj, html):
    gcovr = os.path.join(os.path.dirname(sys.executable), "gcovr")
    summary = os.path.join(obj, "..", "gcovr-summary.json")
    cmd = [gcovr, "--root", ROOT, "--object-directory", obj,
           "--filter", FILTER, "--exclude", EXCLUDE,
           # a static inline of a shared header defined once per number system under #ifdef
           # (adcs/orb.h num_orb_w_o at two lines) is two functions of one name: kept apart
           # (gcovr's default, strict, stops with a merge error)
           "--merge-mode-functions", "separate",
           "--json-summary", summary, "--json-summary-pretty"]
    if html:
        os.makedirs(html, exist_ok=True)
        cmd += ["--html-details", os.path.join(html, "index.html")]
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    with open(summary) as f:
        data = json.load(f)
    version = subprocess.run([gcovr, "--version"], capture_output=True, text=True).stdout.split("\n")[0]
    return data, version.strip()


def summarise(data):
    files = {}
    for f in data["files"]:
        name = f["filename"]
        files[name] = {"lines": figure(f["line_covered"], f["line_total"]),
                       "branches": figure(f["branch_covered"], f["branch_total"])}
    folders = {}
    for name, fig in sorted(files.items()):
        d = folders.setdefault(folder_of(name), {"lc": 0, "lt": 0, "bc": 0, "bt": 0, "files": 0})
        d["lc"] += fig["lines"]["covered"]
        d["lt"] += fig["lines"]["total"]
        d["bc"] += fig["branches"]["covered"]
        d["bt"] += fig["branches"]["total"]
        d["files"] += 1
    lc = sum(d["lc"] for d in folders.values())
    lt = sum(d["lt"] for d in folders.values())
    bc = sum(d["bc"] for d in folders.values())
    bt = sum(d["bt"] for d in folders.values())
    return {
        "total": {"lines": figure(lc, lt), "branches": figure(bc, bt)},
        "folders": {k: {"lines": figure(d["lc"], d["lt"]), "branches": figure(d["bc"], d["bt"]),
                        "files": d["files"]} for k, d in sorted(folders.items())},
        "files": files,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--obj", required=True, help="object directory of the coverage build")
    ap.add_argument("--out", required=True)
    ap.add_argument("--html", default=None)
    ap.add_argument("--tests", type=int, default=None, help="number of test binaries run")
    ap.add_argument("--min-line", type=float, default=95.0)
    ap.add_argument("--min-branch", type=float, default=85.0)
    a = ap.parse_args()

    data, version = run_gcovr(a.obj, a.html)
    res = summarise(data)
    if not res["files"] or res["total"]["lines"]["total"] == 0:
        print("coverage: gcovr found no flight source under %s (no .gcda?)" % a.obj, file=sys.stderr)
        return 2
    t = res["total"]
    met = t["lines"]["percent"] >= a.min_line and t["branches"]["percent"] >= a.min_branch
    out = {"tool": version, "build": "-O0 --coverage", "tests": a.tests, **res,
           "goals": {"line_percent": a.min_line, "branch_percent": a.min_branch, "met": met}}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")

    print("%-12s %6s %14s %8s %14s %8s" % ("folder", "files", "lines", "line %", "branches", "branch %"))
    for k, d in res["folders"].items():
        print("%-12s %6d %7d/%-6d %7.1f  %7d/%-6d %7.1f" % (
            k, d["files"], d["lines"]["covered"], d["lines"]["total"], d["lines"]["percent"],
            d["branches"]["covered"], d["branches"]["total"], d["branches"]["percent"]))
    print("%-12s %6d %7d/%-6d %7.1f  %7d/%-6d %7.1f" % (
        "fsw (all)", len(res["files"]), t["lines"]["covered"], t["lines"]["total"],
        t["lines"]["percent"], t["branches"]["covered"], t["branches"]["total"],
        t["branches"]["percent"]))
    print("coverage: fsw/ lines %.1f %% (goal >= %g), branches %.1f %% (goal >= %g): %s; %s" % (
        t["lines"]["percent"], a.min_line, t["branches"]["percent"], a.min_branch,
        "goals met" if met else "GOAL MISSED", os.path.relpath(a.out, ROOT)))
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
