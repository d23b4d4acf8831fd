#!/usr/bin/env python3
"""The README figures, written from results: one committed table of figures, rendered into the
READMEs between marker comments, and checked so that a README never drifts from its results.

    <!-- fig:NAME -->
    ...written by tools/figures.py from figures.json "NAME"; edit the template, not this...
    <!-- /fig -->

figures.json (next to the top-level README) holds, per figure NAME:
    "command":  the command whose run produces the values (bench script, test, campaign)
    "template": the Markdown of the block, Python format fields over the values
                ("{double_max_nT:.4f}"); a list of strings is joined with newlines
    "values":   {key: number or text}
    "from":     optional {key: "RESULTS/KEY"}: where `update` takes each value (else from
                build/results/NAME.json, all of its values)
    "measure":  the runs that produce the values, each {"run": shell command (from the
                repository root), "deterministic": true if a rerun must give the same values
                (instruction counts, sizes, seeded accuracies), "record": the results name
                (default NAME), "parse": {result key: regex with one group, over the
                command's stdout + stderr}, "derive": {key: arithmetic over the parsed
                keys, e.g. "sim_s / wall_s"}}; without "parse" the command records its own
                results (tools/figures.py record). A command that exits non-zero, or a regex
                that matches nothing, is an error.
    "derive":   optional {key: arithmetic over the figure's values}, computed by update after the
                values are taken (a difference of two sizes, a share)
    "ranges":   optional [key, ...]: machine-dependent absolute figures (a wall time); update
                keeps KEY (the last run) and widens KEY_min / KEY_max and counts KEY_n over
                every recorded run, so a README states the range, never one run's "about"

Results: a bench script or a test that measures a figure writes build/results/NAME.json
({"values": {...}}) with `tools/figures.py record NAME key=value ...` (shell) or
record(NAME, {...}) (Python, import this file); a measurement never edits a README by itself.

    tools/figures.py measure [--deterministic] [NAME...]
                                              run the figures' measure commands (make figures:
                                              all of them, then update)
    tools/figures.py verify [NAME...]         rerun the deterministic measurements into a
                                              scratch results folder and exit 1 (naming each
                                              value) if a value differs from figures.json
                                              (make test, tests/py/test_figures.py)
    tools/figures.py update [--results DIR]   merge the results into figures.json and render
    tools/figures.py render                   render figures.json into the READMEs
    tools/figures.py --check                  exit 1 (and say where) if a README block differs
                                              from its rendering, a block has no figure, or a
                                              figure no block
    tools/figures.py record NAME key=value... write/merge build/results/NAME.json
    tools/figures.py value NAME KEY           print one committed value (for tests)
"""
import argparse
import difflib
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIGURES = os.path.join(ROOT, "figures.json")
# ADCS_FIGURE_RESULTS: where record() writes (verify points its reruns at a scratch folder)
RESULTS = os.environ.get("ADCS_FIGURE_RESULTS") or os.path.join(ROOT, "build", "results")
BLOCK = re.compile(r"^(<!-- fig:([A-Za-z0-9_.-]+) -->\n)(.*?)^(<!-- /fig -->)", re.S | re.M)
OPEN = re.compile(r"^<!-- fig:", re.M)
NUM = re.compile(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?")


def load(path=FIGURES):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def save(figs, path=FIGURES):
    with open(path + ".part", "w", encoding="utf-8") as f:
        json.dump(figs, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".part", path)


def render_one(name, fig):
    tpl = fig["template"]
    if isinstance(tpl, list):
        tpl = "\n".join(tpl)
    try:
        text = tpl.format(**fig["values"])
    except (KeyError, ValueError, IndexError) as e:
        raise SystemExit(f"figures: {name}: template does not fit its values: {e!r}")
    return text if text.endswith("\n") else text + "\n"


def readmes(root=ROOT):
    """Markdown files of the repository (git's list when there is one)."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others",
                              "--exclude-standard", "*.md"], capture_output=True, text=True,
                             check=True).stdout.split()
        files = sorted(set(out))
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, _, fs in os.walk(root):
            if "/build" in d or "/.venv" in d or "/.git" in d:
                continue
            files += [os.path.relpath(os.path.join(d, f), root) for f in fs if f.endswith(".md")]
    return [f for f in files if os.path.exists(os.path.join(root, f))]


def rendered(figs, root=ROOT):
    """{path: (old text, new text)} for every Markdown file with a figure block, and the
    problems (blocks without a figure, figures without a block)."""
    out, problems, used = {}, [], set()
    for rel in readmes(root):
        path = os.path.join(root, rel)
        old = open(path, encoding="utf-8").read()
        if not OPEN.search(old):
            continue

        def sub(m):
            name = m.group(2)
            if name not in figs["figures"]:
                problems.append(f"{rel}: block fig:{name} has no figure in figures.json")
                return m.group(0)
            used.add(name)
            return m.group(1) + render_one(name, figs["figures"][name]) + m.group(4)

        new = BLOCK.sub(sub, old)
        if len(OPEN.findall(old)) != len(BLOCK.findall(old)):
            problems.append(f"{rel}: a <!-- fig:NAME --> marker without its <!-- /fig -->")
        out[path] = (old, new)
    for name in sorted(set(figs["figures"]) - used):
        problems.append(f"figures.json: figure {name} has no block in any README")
    return out, problems


def check(figs, root=ROOT):
    """Returns the list of differences (empty: the READMEs are what the figures render)."""
    out, problems = rendered(figs, root)
    for path, (old, new) in out.items():
        if old != new:
            rel = os.path.relpath(path, root)
            diff = "".join(difflib.unified_diff(old.splitlines(True), new.splitlines(True),
                                                f"{rel} (README)", f"{rel} (from figures.json)",
                                                n=1))
            problems.append(f"{rel}: differs from figures.json (tools/figures.py render):\n{diff}")
    return problems


def render(figs, root=ROOT):
    out, problems = rendered(figs, root)
    for path, (old, new) in out.items():
        if old != new:
            with open(path + ".part", "w", encoding="utf-8") as f:
                f.write(new)
            os.replace(path + ".part", path)
            print(f"figures: wrote {os.path.relpath(path, root)}")
    return problems


def parse_value(text):
    return (float(text) if any(c in text for c in ".eE") else int(text)) \
        if NUM.fullmatch(text) else text


def record(name, values, results=RESULTS):
    """Merges values into results/NAME.json (what a bench or test measured)."""
    os.makedirs(results, exist_ok=True)
    path = os.path.join(results, f"{name}.json")
    data = {"values": {}}
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    data["values"].update(values)
    # when: update widens a figure's ranges once per recorded run, not once per update
    data["recorded_at"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()) + f"/{os.getpid()}"
    with open(path + ".part", "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".part", path)
    return path


def update(figs, results=RESULTS):
    """Takes the measured values: a figure's "from" map names them ({"key": "RESULTS/KEY"}:
    the value KEY of build/results/RESULTS.json); a results file named like a figure gives it
    all its values. Values not measured in this run keep their committed value."""
    changed = []
    if not os.path.isdir(results):
        return changed
    found, stamps = {}, {}
    for fn in sorted(os.listdir(results)):
        if fn.endswith(".json"):
            with open(os.path.join(results, fn), encoding="utf-8") as f:
                data = json.load(f)
            if "values" not in data:
                continue  # not a figure's results (make coverage's, make mutation's)
            found[fn[:-5]] = data["values"]
            stamps[fn[:-5]] = data.get("recorded_at", fn)

    def take(name, key, v, stamp=None):
        fig = figs["figures"][name]
        if fig["values"].get(key) != v:
            changed.append(f"{name}.{key}: {fig['values'].get(key)} -> {v}")
            fig["values"][key] = v
        vals = fig["values"]
        if key in fig.get("ranges", []) and isinstance(v, (int, float)) \
                and vals.get(key + "_at") != stamp:
            vals[key + "_at"] = stamp
            lo, hi = vals.get(key + "_min", v), vals.get(key + "_max", v)
            vals[key + "_min"], vals[key + "_max"] = min(lo, v), max(hi, v)
            vals[key + "_n"] = vals.get(key + "_n", 0) + 1
            changed.append(f"{name}.{key}: range {vals[key + '_min']}-{vals[key + '_max']} over "
                           f"{vals[key + '_n']} runs")

    for name, fig in sorted(figs["figures"].items()):
        for key, src in sorted(fig.get("from", {}).items()):
            rname, _, rkey = src.partition("/")
            if rkey in found.get(rname, {}):
                take(name, key, found[rname][rkey], stamps[rname])
        if "from" not in fig:
            for key, v in sorted(found.get(name, {}).items()):
                take(name, key, v, stamps[name])
        for key, expr in sorted(fig.get("derive", {}).items()):
            try:
                take(name, key, round(eval(expr, {"__builtins__": {}}, dict(fig["values"])), 6))
            except Exception as e:  # a value not recorded yet
                changed.append(f"{name}.{key}: derive {expr}: {e!r}")
    return changed


def measure(figs, names=None, deterministic=False, results=RESULTS, root=ROOT, log=sys.stderr):
    """Runs the measure commands of the named figures (all: None), the deterministic ones only
    if asked; returns the problems (a failed command, a regex without a match)."""
    problems = []
    for name, fig in sorted(figs["figures"].items()):
        if names and name not in names:
            continue
        for m in fig.get("measure", []):
            if deterministic and not m.get("deterministic"):
                continue
            print(f"figures: {name}: {m['run']}", file=log, flush=True)
            p = subprocess.run(m["run"], shell=True, cwd=root, capture_output=True, text=True,
                               env={**os.environ, "ADCS_FIGURE_RESULTS": results})
            if p.returncode != 0:
                problems.append(f"{name}: `{m['run']}` exited {p.returncode}:\n"
                                f"{(p.stdout + p.stderr)[-2000:]}")
                continue
            if "parse" in m:
                vals = {}
                for key, rx in m["parse"].items():
                    hit = re.search(rx, p.stdout + p.stderr, re.M)
                    if hit is None:
                        problems.append(f"{name}: `{m['run']}` printed nothing matching "
                                        f"{key}: /{rx}/")
                    else:
                        vals[key] = parse_value(hit.group(1).replace(",", ""))
                for key, expr in m.get("derive", {}).items():
                    try:
                        vals[key] = round(eval(expr, {"__builtins__": {}}, dict(vals)), 6)
                    except Exception as e:  # a missing key or a division by zero
                        problems.append(f"{name}: derive {key} = {expr}: {e!r}")
                if vals:
                    record(m.get("record", name), vals, results)
    return problems


def verify(figs, names=None, root=ROOT, scratch=None):
    """Reruns the deterministic measurements into a scratch folder; returns the differences
    from figures.json (and the problems of the runs)."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        res = scratch or tmp
        problems = measure(figs, names, deterministic=True, results=res, root=root)
        again = json.loads(json.dumps(figs))
        changed = update(again, res)
    if names:
        changed = [c for c in changed if c.split(".", 1)[0] in names]
    return problems + [f"a rerun differs from figures.json: {c}" for c in changed]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if a README drifted")
    ap.add_argument("--figures", default=FIGURES, help="the figures file (default: figures.json)")
    ap.add_argument("--root", default=ROOT, help="repository root whose READMEs are meant")
    sub = ap.add_subparsers(dest="cmd")
    up = sub.add_parser("update")
    up.add_argument("--results", default=RESULTS)
    sub.add_parser("render")
    me = sub.add_parser("measure")
    me.add_argument("--deterministic", action="store_true")
    me.add_argument("names", nargs="*")
    ve = sub.add_parser("verify")
    ve.add_argument("names", nargs="*")
    rec = sub.add_parser("record")
    rec.add_argument("name")
    rec.add_argument("pairs", nargs="+", metavar="key=value")
    rec.add_argument("--results", default=RESULTS)
    val = sub.add_parser("value")
    val.add_argument("name")
    val.add_argument("key")
    a = ap.parse_args(argv)
    if a.cmd == "record":
        vals = {}
        for p in a.pairs:
            k, sep, v = p.partition("=")
            if not sep or not k:
                ap.error(f"`{p}` is not key=value")
            vals[k] = parse_value(v)
        print(f"figures: recorded {record(a.name, vals, a.results)}")
        return 0
    figs = load(a.figures)
    if a.cmd == "value":
        print(figs["figures"][a.name]["values"][a.key])
        return 0
    if a.cmd == "measure":
        problems = measure(figs, a.names or None, a.deterministic)
        for p in problems:
            print(f"figures: {p}", file=sys.stderr)
        return 1 if problems else 0
    if a.cmd == "verify":
        problems = verify(figs, a.names or None, a.root)
        for p in problems:
            print(f"figures: {p}", file=sys.stderr)
        if not problems:
            print("figures: every deterministic figure reproduced")
        return 1 if problems else 0
    if a.check:
        problems = check(figs, a.root)
        for p in problems:
            print(f"figures: {p}", file=sys.stderr)
        return 1 if problems else 0
    if a.cmd == "update":
        for c in update(figs, a.results):
            print(f"figures: {c}")
        save(figs, a.figures)
    if a.cmd in ("update", "render"):
        problems = render(figs, a.root)
        for p in problems:
            print(f"figures: {p}", file=sys.stderr)
        return 1 if problems else 0
    ap.print_usage(sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
