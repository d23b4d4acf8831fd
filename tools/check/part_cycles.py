#!/usr/bin/env python3
"""No include cycle and no call cycle between the parts of the host build.

    .venv/bin/python tools/check/part_cycles.py [--root DIR] [--obj DIR]

A part is a folder of sources: fsw/port/<p>, sim/<unit>, hil/<unit>, <part>/app/<program>; the
harness is in parts, so each file of hil/harness is a part of its own (the engine harness.c,
its clocks lockstep.c and realtime.c, the links, score.c, plant_log.c, session.c, runopts.c,
rtprep.c). A header belongs to the part whose objects define the functions it declares (most
of them; a header that declares none is a part of its own). The rest of fsw/ is read to
resolve symbols but is not checked here: it depends on nothing of these parts
(tools/check/fsw-includes.sh) and its own layering is the number-system layer's.

The graph has an edge from part A to part B when a source of A includes a header of B
(#include "..." resolved against the source's folder, then fsw/include, sim/include,
hil/include) or an object of A refers to a symbol an object of B defines (`nm`: undefined
against defined globals, in the objects of OBJ, default build/host/obj, tests and tools
excluded). A call through a function pointer is no edge: that is how a part is given work by
one below it (the harness's clock, the boards' transmit callbacks).

Prints every strongly connected set of two or more parts with the file-level edges inside it
and exits 1; exits 0 when there is none (a line saying how many parts, files and edges were
read), 2 on a usage error or a missing build. The negative controls are in
tests/py/test_part_cycles.py (a file pair that includes, or calls, each other across parts).
"""
import argparse
import os
import re
import subprocess
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
INCLUDE_DIRS = ["fsw/include", "sim/include", "hil/include"]
SCOPE = ("hil/", "sim/", "fsw/")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
COMMENT_RE = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)
NAME_RE = re.compile(r"\b([A-Za-z_]\w*)\s*\(")


def part_of_source(rel):
    """The part of a source file (a path relative to the root)."""
    d = rel.split("/")
    if rel.startswith("hil/harness/"):
        return "hil/harness/" + os.path.splitext(d[2])[0]
    if len(d) >= 4 and d[1] == "app":
        return "/".join(d[:3])
    if rel.startswith("fsw/port/") and len(d) >= 4:
        return "/".join(d[:3])
    return "/".join(d[:2])


def object_source(obj_rel):
    """build/host/obj/X.o (or a one-source file's X.fixed.o, X.float.o) -> X.c."""
    base = obj_rel[:-2]
    for suffix in (".fixed", ".float"):
        if base.endswith(suffix):
            base = base[: -len(suffix)]
    return base + ".c"


def nm_symbols(path):
    """(defined globals, undefined) of one object."""
    out = subprocess.run(["nm", path], check=True, capture_output=True, text=True).stdout
    defined, undefined = set(), set()
    for line in out.splitlines():
        f = line.split()
        if len(f) == 2 and f[0] == "U":
            undefined.add(f[1])
        elif len(f) == 3 and f[1] in "TDBRGSVW" and f[1].isupper():
            defined.add(f[2])
    return defined, undefined


def sources(root):
    out = []
    for top in SCOPE:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in files:
                if f.endswith((".c", ".h")):
                    out.append(os.path.relpath(os.path.join(dirpath, f), root))
    return sorted(out)


def build_graph(root=ROOT, obj=None, extra_files=None, extra_objects=None):
    """The part graph: (edges {(part_a, part_b): [evidence]}, files read, parts).

    extra_files: {rel_path: text} read as if they were in the tree; extra_objects: {rel_path
    of the source: object path}: objects read as if they were compiled from that source (the
    negative controls)."""
    obj = obj or os.path.join(root, "build", "host", "obj")
    if not os.path.isdir(obj):
        raise FileNotFoundError(f"{obj}: no build (make -j2 first)")
    texts = {}
    for rel in sources(root):
        with open(os.path.join(root, rel), errors="replace") as f:
            texts[rel] = f.read()
    texts.update(extra_files or {})

    def exists(rel):
        return rel in texts

    # objects: source -> (defined, undefined)
    objects = defaultdict(lambda: (set(), set()))
    for dirpath, _, files in os.walk(obj):
        for f in files:
            if not f.endswith(".o"):
                continue
            p = os.path.join(dirpath, f)
            rel = object_source(os.path.relpath(p, obj))
            if not rel.startswith(SCOPE):
                continue
            d, u = nm_symbols(p)
            objects[rel][0].update(d)
            objects[rel][1].update(u)
    for rel, p in (extra_objects or {}).items():
        d, u = nm_symbols(p)
        objects[rel][0].update(d)
        objects[rel][1].update(u)
    definer = defaultdict(set)
    for rel, (d, _) in objects.items():
        for s in d:
            definer[s].add(rel)

    # a header's part: the part defining most of the functions it declares
    part = {}
    for rel, text in texts.items():
        if rel.endswith(".c"):
            part[rel] = part_of_source(rel)
            continue
        votes = defaultdict(int)
        for name in set(NAME_RE.findall(COMMENT_RE.sub(" ", text))):
            for src in definer.get(name, ()):
                votes[part_of_source(src)] += 1
        part[rel] = max(sorted(votes), key=lambda k: votes[k]) if votes else "header " + rel

    edges = defaultdict(list)

    def edge(a_file, b_file, why):
        pa, pb = part[a_file], part[b_file]
        if pa != pb:
            edges[(pa, pb)].append(f"{a_file} -> {b_file} ({why})")

    def resolve_in(src_rel, inc):
        for base in [os.path.dirname(src_rel)] + INCLUDE_DIRS:
            cand = os.path.normpath(os.path.join(base, inc))
            if exists(cand):
                return cand
        return None

    for rel, text in texts.items():
        for inc in INCLUDE_RE.findall(COMMENT_RE.sub(" ", text)):
            target = resolve_in(rel, inc)
            if target is not None:
                edge(rel, target, "#include")
    for rel, (_, undefined) in objects.items():
        if rel not in part:
            part[rel] = part_of_source(rel)
        for s in sorted(undefined):
            for target in sorted(definer.get(s, ())):
                if target not in part:
                    part[target] = part_of_source(target)
                edge(rel, target, s)
    return edges, len(texts) + len(objects), set(part.values())


def in_scope(part):
    """Parts this check holds: hil/, sim/, fsw/port/ (and headers of their own there)."""
    name = part[len("header "):] if part.startswith("header ") else part
    return name.startswith(("hil/", "sim/", "fsw/port/"))


def strong_sets(edges):
    """Tarjan's strongly connected components of the part graph between the parts in scope,
    those of 2 or more parts."""
    succ = defaultdict(set)
    nodes = set()
    for a, b in edges:
        if not (in_scope(a) and in_scope(b)):
            continue
        succ[a].add(b)
        nodes.update((a, b))
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    sys.setrecursionlimit(max(10000, 4 * len(nodes)))

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(succ[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return sorted(out)


def report(edges, sets, out):
    for comp in sets:
        members = set(comp)
        print("cycle between parts: " + ", ".join(comp), file=out)
        for (a, b), why in sorted(edges.items()):
            if a in members and b in members:
                print(f"  {a} -> {b}: " + "; ".join(why[:3]) + (" ..." if len(why) > 3 else ""), file=out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=ROOT)
    ap.add_argument("--obj", default=None)
    a = ap.parse_args(argv)
    try:
        edges, n_files, parts = build_graph(a.root, a.obj)
    except FileNotFoundError as e:
        print(f"part cycles: {e}", file=sys.stderr)
        return 2
    sets = strong_sets(edges)
    if sets:
        report(edges, sets, sys.stderr)
        return 1
    held = [p for p in parts if in_scope(p)]
    n_edges = sum(1 for a, b in edges if in_scope(a) and in_scope(b))
    print(f"part cycles: none ({len(held)} parts, {n_edges} edges between them; {n_files} files and objects read)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
