#!/usr/bin/env python3
"""Mutation score of the flight code by the host unit tests (make mutation).

Mutants: universalmutator's regular-expression rules for C (universal.rules + c_like.rules, the
set `mutate FILE c` uses; one changed line per mutant, block-comment lines left alone, see mutator_view) over every
flight source and local header of the folders given (default: num/fixed num/float igrf ctrl est od slcan drv
mode core of fsw/), generated files (an "adcs-gen:" stamp: the IGRF tables, the dictionary)
excepted: their source is the generator, held by `make gen-check`. A mutant's id is a hash of its
file, the original line, the mutated line and its rank among equal ones, so it survives edits
elsewhere in the file.

Sample: --sample mutants drawn with random.Random(--seed) per folder, in proportion to the
folder's mutants and at least --min-per-folder each; the same seed and sources give the same
sample and the same score.

Each mutant is compiled into the unit it belongs to, with the flags of build/host (`make -n`:
the same -O2 -Werror ... ; -g dropped), once per number system for a *_num.c, into every unit of
the folder that includes it for a header. It is then
  - not compiled: the compiler (with -Werror) refuses it; excluded from the score, counted;
  - equivalent (TCE): every object it changes is byte-identical to the original's (trivial
    compiler equivalence: the compiler proved the change changes nothing); excluded, counted;
  - otherwise linked, in place of the original member of the flight library, into each unit-test
    binary of build/host whose link pulls that member, and those binaries are run (fastest first,
    each with a timeout of max(--timeout-min, --timeout-factor x its own time on the original),
    from the top of the tree, as make unit-test runs them): killed at the first one that fails,
    crashes or times out; survived if all pass.
Score = killed / (killed + survived), per folder and overall; mutants listed in
tools/mutation/equivalent.txt ("ID reason") count as equivalent, not as survivors (a listed
mutant the tests kill is reported: the listing is wrong).

Writes build/results/mutation.json (see write_results) and build/results/mutation-survivors.txt
(each survivor: id, file:line, the original and the mutated line). Exit status 0 when the score
of the kernels reaches --goal, 1 otherwise, 2 on a broken run (a test that fails unmutated).

Sanitizer build: --san asan builds and runs the mutants in build/host-asan (make SAN=asan first):
an out-of-bounds access or undefined behaviour the mutant adds then fails the test binary; the
compiler of that build also refuses some out-of-bounds constants the host build accepts (not compiled).

Reproduce one mutant: mutate.py --only ID [--keep] (--keep leaves its sources and binaries in
build/mutation/slot-*). Negative control: --skip-tests NAME,... runs without those binaries.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import random
import re
import shlex
import shutil
import subprocess
import sys
import threading
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT_FOLDERS = "num/fixed num/float igrf ctrl est od slcan drv mode core"
# The folders the goal is on: the numerical kernels of the control step.
KERNELS = ("num", "igrf", "ctrl", "est")
RULES = ["universal.rules", "c_like.rules"]
EQUIV_FILE = os.path.join(ROOT, "tools", "mutation", "equivalent.txt")
# make as the runs call it: --san adds SAN=... (the sanitizer build, build/host-SAN).
MAKE = ["make", "--no-print-directory"]


def sh(cmd, **kw):
    return subprocess.run(cmd, cwd=kw.pop("cwd", ROOT), capture_output=True, text=True, **kw)


# ------------------------------------------------------------------------------------------
# The build: how each flight object is compiled, and what each test binary links.

def make_vars(build):
    """Each unit-test binary with its link command, as make would run it (make -n -B)."""
    r = sh(MAKE + ["-s", "mutation-manifest"])
    if r.returncode != 0:
        sys.exit("mutation: make mutation-manifest failed:\n" + r.stderr)
    bins = r.stdout.split()
    r = sh(MAKE + ["-n", "-B"] + bins)
    if r.returncode != 0:
        sys.exit("mutation: make -n failed:\n" + r.stderr)
    links = {}
    for line in r.stdout.splitlines():
        words = shlex.split(line)
        if words and "-o" in words and "-c" not in words:
            out = words[words.index("-o") + 1]
            if out in bins:
                links[out] = words
    missing = [b for b in bins if b not in links]
    if missing:
        sys.exit("mutation: no link command for %s" % missing)
    return [{"bin": b, "link": links[b]} for b in bins]


def relink(test, out, extra_objs=(), trace=False, replace=None):
    """The test's link command, writing out, with extra_objs ahead of everything it links and
    each object of replace (its own test objects) swapped for its mutated build."""
    w = [(replace or {}).get(x, x) for x in test["link"]]
    i = w.index("-o")
    w[i + 1] = out
    w[i + 2:i + 2] = list(extra_objs)
    if trace:
        w.insert(1, "-Wl,-t,-t")
    return sh(w)


def compile_commands(objs):
    """The compile command of each object, as make would run it (make -n -B)."""
    r = sh(MAKE + ["-n", "-B"] + objs)
    if r.returncode != 0:
        sys.exit("mutation: make -n failed:\n" + r.stderr)
    cmds = {}
    for line in r.stdout.splitlines():
        words = shlex.split(line)
        if not words or "-c" not in words or "-o" not in words:
            continue
        out = words[words.index("-o") + 1]
        cmds[out] = words
    missing = [o for o in objs if o not in cmds]
    if missing:
        sys.exit("mutation: no compile command for %s" % missing)
    return cmds


def archive_members(libs):
    """(library, member) -> object path, for the flight libraries (members are basenames)."""
    out = {}
    for lib in libs:
        r = sh(["ar", "t", lib])
        for m in r.stdout.split():
            out.setdefault((lib, m), None)
    return out


def pulled_members(test, tmp):
    """Archive members the link of this test pulls in (ld -t -t names them)."""
    r = relink(test, tmp, trace=True)
    if r.returncode != 0:
        sys.exit("mutation: relinking %s failed:\n%s" % (test["bin"], r.stderr))
    pulled = set()
    for line in r.stdout.splitlines():
        m = re.match(r"^\((\S+\.a)\)(\S+\.o)$", line.strip())
        if m:
            pulled.add((m.group(1), m.group(2)))
    return pulled


# ------------------------------------------------------------------------------------------
# Mutants.

def is_generated(path):
    with open(os.path.join(ROOT, path), errors="replace") as f:
        return "adcs-gen:" in f.read(2000)


def flight_files(folders):
    files = []
    for d in folders:
        for name in sorted(os.listdir(os.path.join(ROOT, "fsw", d))):
            p = "fsw/%s/%s" % (d, name)
            if name.endswith((".c", ".h")) and os.path.isfile(os.path.join(ROOT, p)) \
                    and not is_generated(p):
                files.append(p)
    return files


# What the mutator is shown of each line. universalmutator's comment tracking (mutator.py,
# mutants_regexp) skips every line that contains "/*", code before a trailing comment included,
# and takes "{-" for the start of a Haskell block comment that runs to "-}": one C initialiser
# such as {-os->r_hat_i.x, ...} hid the rest of its file from mutation (fsw/adcs/est_num.c from
# line 46: the albedo prediction and gate; fsw/est/mekf_num.c from 260, fsw/adcs/know_num.c,
# orb_num.c, fsw/num/float/mat3.c, fsw/ephem/sun_float.h, fsw/est/mekf_float.h). So a trailing
# comment that closes on its line is left out of what the mutator sees (the mutant line then has
# no comment; the code is the same), and "{-" is shown as "{" GUARD "-" (GUARD removed from every
# mutant). Whole-comment lines and block comments are still left alone.
GUARD = "\x01"
TRAILING = re.compile(r"^(?P<code>.*?\S.*?)\s*/\*.*?\*/(?P<rest>.*)$")


def mutator_view(line):
    m = TRAILING.match(line.rstrip("\n"))
    if m and "/*" not in m.group("rest") and not m.group("code").lstrip().startswith(("*", "//")):
        line = m.group("code") + m.group("rest") + "\n"
    return line.replace("{-", "{" + GUARD + "-")


def generate(path):
    from universalmutator import mutator
    import contextlib
    import io
    with open(os.path.join(ROOT, path)) as f:
        source = f.readlines()
    seen_by = [mutator_view(l) for l in source]
    with contextlib.redirect_stdout(io.StringIO()):  # the library narrates on stdout
        raw = mutator.mutants_regexp(seen_by, ruleFiles=RULES, ignorePatterns=[],
                                     ignoreStringOnly=True)
    out, seen = [], {}
    for (lineno, new, rule, _) in raw:
        orig = source[lineno - 1]
        new = new.replace(GUARD, "")
        if new == seen_by[lineno - 1].replace(GUARD, ""):
            continue    # the change fell on the guard alone
        key = (path, orig, new)
        rank = seen.get(key, 0)
        seen[key] = rank + 1
        mid = hashlib.sha1(("%s\0%s\0%s\0%d" % (path, orig, new, rank)).encode()).hexdigest()[:10]
        out.append({"id": mid, "file": path, "line": lineno, "original": orig.rstrip("\n"),
                    "mutant": new.rstrip("\n"), "rule": rule})
    return out


def sample(all_mutants, n, seed, min_per_folder):
    by_folder = {}
    for m in all_mutants:
        by_folder.setdefault(m["file"].split("/")[1], []).append(m)
    total = len(all_mutants)
    rng = random.Random(seed)
    picked = []
    for folder in sorted(by_folder):
        ms = sorted(by_folder[folder], key=lambda m: m["id"])
        k = min(len(ms), max(min_per_folder, round(n * len(ms) / total)))
        picked += rng.sample(ms, k)
    return sorted(picked, key=lambda m: (m["file"], m["line"], m["id"]))


def select_files(mutants, spec):
    """The mutants of the files (and line ranges) of spec: "FILE[:FROM-TO],..."; an entry that
    selects no mutant is an error (a misspelt file or range would otherwise score nothing)."""
    keep = []
    for part in spec.split(","):
        path, _, rng = part.strip().partition(":")
        lo, hi = 1, 1 << 30
        if rng:
            m = re.match(r"^(\d+)-(\d+)$", rng)
            if not m:
                sys.exit("mutation: --files: %r is not FILE:FROM-TO" % part)
            lo, hi = int(m.group(1)), int(m.group(2))
        sel = [m for m in mutants if m["file"] == path and lo <= m["line"] <= hi]
        if not sel:
            sys.exit("mutation: --files: no mutant of %s (is its folder in --folders?)" % part)
        keep += [m for m in sel if m not in keep]
    return keep


def load_equivalents():
    eq = {}
    if os.path.exists(EQUIV_FILE):
        for line in open(EQUIV_FILE):
            line = line.strip()
            if line and not line.startswith("#"):
                mid, _, reason = line.partition(" ")
                eq[mid] = reason.strip()
    return eq


# ------------------------------------------------------------------------------------------
# Running one mutant.

class Runner:
    def __init__(self, a, build):
        self.a = a
        self.build = build
        self.work = os.path.join(ROOT, a.work)
        self.tests = make_vars(build)
        dirs = tuple(os.path.join(build, "bin", d.rstrip("/")) + "/" for d in a.test_dirs.split())
        self.tests = [t for t in self.tests if t["bin"].startswith(dirs)]
        if a.skip_tests:
            skip = set(a.skip_tests.split(","))
            self.tests = [t for t in self.tests if os.path.basename(t["bin"]) not in skip]
        os.makedirs(self.work, exist_ok=True)
        self.slots = {}
        self.lock = threading.Lock()

    def prepare(self, files):
        """Units (objects + compile commands) of each file, tests per object, baselines."""
        objdir = os.path.join(self.build, "obj")
        # Every flight object of the folders, with the sources (headers) it depends on.
        units = {}      # source .c -> [object, ...]
        for f in files:
            if not f.endswith(".c"):
                continue
            stem = os.path.join(objdir, f[:-2])
            objs = [o for o in (stem + ".o", stem + ".fixed.o", stem + ".float.o")
                    if os.path.exists(os.path.join(ROOT, o))]
            if not objs:
                sys.exit("mutation: no object of %s in %s (make first)" % (f, objdir))
            units[f] = objs
        # A local header: the units of its folder that include it (their .d files).
        self.file_units = {}
        for f in files:
            if f.endswith(".c"):
                self.file_units[f] = [f]
                continue
            inc = []
            folder = os.path.dirname(f)
            for c in sorted(os.listdir(os.path.join(ROOT, folder))):
                if not c.endswith(".c"):
                    continue
                cpath = folder + "/" + c
                for o in units.get(cpath, []):
                    d = os.path.join(ROOT, o[:-2] + ".d")
                    if os.path.exists(d) and re.search(r"(^|\s)%s(\s|\\|$)" % re.escape(f), open(d).read()):
                        inc.append(cpath)
                        break
            self.file_units[f] = inc
        self.units = units
        # A test that includes a private header itself (tests/fsw/test_mekf_recip.c: a static
        # inline no public function reaches alone): its own object is rebuilt with the mutated
        # header too, and swapped into its link.
        self.header_tests = {}  # header -> [(test object, its source), ...]
        tobjs = sorted({w for t in self.tests for w in t["link"]
                        if w.endswith(".o") and w.startswith(os.path.join(self.build, "obj", "tests") + "/")})
        for o in tobjs:
            d = os.path.join(ROOT, o[:-2] + ".d")
            if not os.path.exists(d):
                continue
            deps = {os.path.normpath(w) for w in open(d).read().replace("\\\n", " ").split()}
            for f in files:
                if f.endswith(".h") and f in deps:
                    self.header_tests.setdefault(f, []).append(o)
        test_objs = sorted({o for os_ in self.header_tests.values() for o in os_})
        allobjs = sorted({o for os_ in units.values() for o in os_})
        self.cmds = compile_commands(allobjs + test_objs)
        self.test_src = {}
        for o in test_objs:
            w = self.cmds[o]
            self.test_src[o] = w[w.index("-c") + 1]
        for t in self.tests:
            t["own"] = {w for w in t["link"] if w in self.test_src}
        # Which archive member is which object: libraries hold basenames, and two objects may
        # share one (fsw/num/fixed/quat.o, fsw/num/float/quat.o, in different libraries): the
        # member is the object whose bytes it holds.
        self.member = {}
        libs = {w for t in self.tests for w in t["link"] if w.endswith(".a")}
        for lib in sorted(libs):
            for o in allobjs:
                name = os.path.basename(o)
                r = subprocess.run(["ar", "p", lib, name], cwd=ROOT, capture_output=True)
                if r.returncode == 0 and r.stdout == open(os.path.join(ROOT, o), "rb").read():
                    self.member[(lib, name)] = o
        # Tests per object, and each test's time on the unmutated code.
        self.obj_tests = {o: [] for o in allobjs}
        tmp = os.path.join(self.work, "trace.bin")
        for t in self.tests:
            t["pulled"] = set()
            for key in pulled_members(t, tmp):
                o = self.member.get(key)
                if o is not None:
                    t["pulled"].add(o)
                    self.obj_tests[o].append(t)
        self.baseline()
        # The reference objects: each unit compiled unmutated, the way mutants are.
        self.ref = {}
        slot = self.slot_dir("ref")
        for f, objs in units.items():
            os.makedirs(os.path.join(slot, os.path.dirname(f)), exist_ok=True)
            shutil.copy(os.path.join(ROOT, f), os.path.join(slot, f))
            for o in objs:
                out = os.path.join(slot, "ref", o.replace("/", "_"))
                ok, err = self.compile_obj(slot, f, o, out)
                if not ok:
                    sys.exit("mutation: the unmutated %s does not compile here:\n%s" % (f, err))
                self.ref[o] = open(out, "rb").read()
        for o, src in self.test_src.items():
            os.makedirs(os.path.join(slot, os.path.dirname(src)), exist_ok=True)
            shutil.copy(os.path.join(ROOT, src), os.path.join(slot, src))
            out = os.path.join(slot, "ref", o.replace("/", "_"))
            ok, err = self.compile_obj(slot, src, o, out)
            if not ok:
                sys.exit("mutation: the unmutated %s does not compile here:\n%s" % (src, err))
            self.ref[o] = open(out, "rb").read()

    def baseline(self):
        for t in self.tests:
            if not t["pulled"] and not t["own"]:
                t["time"] = None
                continue
            s = time.monotonic()
            r = subprocess.run([os.path.join(ROOT, t["bin"])], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300)
            t["time"] = time.monotonic() - s
            if r.returncode != 0:
                print("mutation: %s fails on the unmutated code" % t["bin"], file=sys.stderr)
                sys.exit(2)

    def slot_dir(self, name):
        d = os.path.join(self.work, "slot-%s" % name)
        return d

    def compile_obj(self, slot, src, obj, out):
        """Compile the copy of src under slot (with its folder's headers from slot first)."""
        words = list(self.cmds[obj])
        cmd = []
        skip = False
        for i, w in enumerate(words):
            if skip:
                skip = False
                continue
            if w in ("-MMD", "-MP") or w == "-g":
                continue
            if w in ("-MF", "-MT", "-MQ"):
                skip = True
                continue
            if w == "-o":
                cmd += ["-o", out]
                skip = True
                continue
            if w.startswith("-I") and not os.path.isabs(w[2:]):
                cmd.append("-I" + os.path.join(ROOT, w[2:]))
                continue
            cmd.append(w)
        cmd += ["-g0", "-iquote", os.path.join(ROOT, os.path.dirname(src))]
        os.makedirs(os.path.dirname(out), exist_ok=True)
        r = subprocess.run(cmd, cwd=slot, capture_output=True, text=True)
        return r.returncode == 0, r.stderr

    def run(self, m):
        tid = threading.get_ident()
        with self.lock:
            if tid not in self.slots:
                self.slots[tid] = self.slot_dir(str(len(self.slots)))
        slot = self.slots[tid]
        if os.path.isdir(slot):
            shutil.rmtree(slot)
        f = m["file"]
        units = self.file_units[f]
        res = dict(m)
        t0 = time.monotonic()
        tobjs = self.header_tests.get(f, [])
        if not units and not tobjs:
            res.update(status="not compiled", detail="no unit includes this header")
            return res
        # The mutated file, and for a header the sources that include it, under the slot.
        for u in set(units) | {f} | {self.test_src[o] for o in tobjs}:
            os.makedirs(os.path.join(slot, os.path.dirname(u)), exist_ok=True)
            shutil.copy(os.path.join(ROOT, u), os.path.join(slot, u))
        with open(os.path.join(ROOT, f)) as fh:
            lines = fh.readlines()
        lines[m["line"] - 1] = m["mutant"] + "\n"
        with open(os.path.join(slot, f), "w") as fh:
            fh.writelines(lines)
        changed = {}    # object -> mutated object file
        for u in units:
            for o in self.units[u]:
                out = os.path.join(slot, "obj", o.replace("/", "_"))
                ok, err = self.compile_obj(slot, u, o, out)
                if not ok:
                    first = next((l for l in err.splitlines() if "error" in l), err[:200])
                    res.update(status="not compiled", detail=first.strip()[:300])
                    return res
                if open(out, "rb").read() != self.ref[o]:
                    changed[o] = out
        own = {}        # a test's own object that includes the header -> its mutated build
        for o in tobjs:
            out = os.path.join(slot, "obj", o.replace("/", "_"))
            ok, err = self.compile_obj(slot, self.test_src[o], o, out)
            if not ok:
                first = next((l for l in err.splitlines() if "error" in l), err[:200])
                res.update(status="not compiled", detail=first.strip()[:300])
                return res
            if open(out, "rb").read() != self.ref[o]:
                own[o] = out
        if not changed and not own:
            res.update(status="equivalent (TCE)", detail="objects byte-identical to the original")
            return res
        # Tests that link a changed object, fastest first.
        tests = sorted(({id(t): t for o in changed for t in self.obj_tests[o]} |
                        {id(t): t for t in self.tests if t.get("own", set()) & set(own)}).values(),
                       key=lambda t: t["time"] or 0.0)
        res["tests"] = len(tests)
        if not tests:
            res.update(status="survived", detail="no unit test links this object")
            return res
        for t in tests:
            binary = os.path.join(slot, "bin", os.path.basename(t["bin"]))
            os.makedirs(os.path.dirname(binary), exist_ok=True)
            mine = [changed[o] for o in sorted(changed) if o in t["pulled"]]
            r = relink(t, binary, mine, replace={o: own[o] for o in t.get("own", ()) if o in own})
            if r.returncode != 0:
                first = next((l for l in r.stderr.splitlines() if "error" in l or "multiple" in l),
                             r.stderr[:200])
                res.update(status="not compiled", detail="link: " + first.strip()[:300])
                return res
            limit = max(self.a.timeout_min, self.a.timeout_factor * t["time"])
            try:
                p = subprocess.run([binary], cwd=ROOT, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL, timeout=limit)
                rc = p.returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
            if rc != 0:
                res.update(status="killed", killed_by=os.path.basename(t["bin"]),
                           detail="timeout %.1f s" % limit if rc == "timeout" else "exit %s" % rc)
                res["seconds"] = round(time.monotonic() - t0, 2)
                return res
        res.update(status="survived", detail="%d test binaries pass" % len(tests))
        res["seconds"] = round(time.monotonic() - t0, 2)
        return res


# ------------------------------------------------------------------------------------------

def tally(results):
    t = {"sampled": len(results), "not_compiled": 0, "equivalent_tce": 0, "equivalent_listed": 0,
         "killed": 0, "survived": 0}
    for r in results:
        s = r["status"]
        if s == "not compiled":
            t["not_compiled"] += 1
        elif s == "equivalent (TCE)":
            t["equivalent_tce"] += 1
        elif s == "equivalent (listed)":
            t["equivalent_listed"] += 1
        elif s == "killed":
            t["killed"] += 1
        elif s == "survived":
            t["survived"] += 1
    t["compiled"] = t["sampled"] - t["not_compiled"]
    scored = t["killed"] + t["survived"]
    t["score_percent"] = round(100.0 * t["killed"] / scored, 1) if scored else None
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--folders", default=DEFAULT_FOLDERS)
    ap.add_argument("--sample", type=int, default=600)
    ap.add_argument("--min-per-folder", type=int, default=30)
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout-factor", type=float, default=10.0)
    ap.add_argument("--timeout-min", type=float, default=3.0)
    ap.add_argument("--goal", type=float, default=80.0, help="kernel score goal, per cent")
    ap.add_argument("--only", default=None, help="comma-separated mutant ids (no sampling)")
    ap.add_argument("--files", default=None, metavar="FILE[:FROM-TO],...",
                    help="only the mutants of these files of the folders (each optionally only "
                         "lines FROM..TO); sampled as usual, every one when --sample exceeds them")
    ap.add_argument("--test-dirs", default="tests/fsw tests/hil",
                    help="the unit tests run: those of the flight code and of the harness "
                         "(tests/sim tests the plant; its closed-loop tests run for minutes)")
    ap.add_argument("--skip-tests", default=None, help="negative control: leave out binaries")
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--san", default=None, choices=["asan"],
                    help="mutants built and tested in the sanitizer build (make SAN=asan first): an "
                         "out-of-bounds access or undefined behaviour a mutant adds kills it")
    ap.add_argument("--build", default=None, help="default build/host, build/host-SAN with --san")
    ap.add_argument("--work", default="build/mutation")
    ap.add_argument("--out", default="build/results/mutation.json")
    ap.add_argument("--survivors", default="build/results/mutation-survivors.txt")
    ap.add_argument("--list", action="store_true", help="print the sample and stop")
    ap.add_argument("--retest", default=None, metavar="PREV_JSON",
                    help="after adding tests (flight code unchanged): keep PREV's killed, "
                         "not-compiled and TCE verdicts, run the rest again")
    a = ap.parse_args()
    if a.san:
        MAKE.append("SAN=" + a.san)
    if a.build is None:
        a.build = "build/host-" + a.san if a.san else "build/host"

    import universalmutator
    from importlib.metadata import version
    t_start = time.monotonic()
    load0 = os.getloadavg()
    folders = a.folders.split()
    files = flight_files(folders)
    all_mutants = [m for f in files for m in generate(f)]
    gen_per_folder = {}
    for m in all_mutants:
        k = m["file"].split("/")[1]
        gen_per_folder[k] = gen_per_folder.get(k, 0) + 1
    if a.files:
        all_mutants = select_files(all_mutants, a.files)
    if a.only:
        want = set(a.only.split(","))
        picked = [m for m in all_mutants if m["id"] in want]
        if len(picked) != len(want):
            sys.exit("mutation: unknown ids %s" % sorted(want - {m["id"] for m in picked}))
    else:
        picked = sample(all_mutants, a.sample, a.seed, a.min_per_folder)
    print("mutation: universalmutator %s rules %s: %d mutants of %d files in fsw/{%s}; "
          "%d drawn (seed %d)" % (version("universalmutator"), "+".join(RULES), len(all_mutants),
                                  len(files), ",".join(folders), len(picked), a.seed))
    if a.list:
        for m in picked:
            print("%s %s:%d  %s  ->  %s" % (m["id"], m["file"], m["line"], m["original"].strip(),
                                            m["mutant"].strip()))
        return 0

    reuse = {}
    if a.retest:
        prev = json.load(open(os.path.join(ROOT, a.retest)))
        tree = sh(["git", "rev-parse", "HEAD:fsw"]).stdout.strip()
        if prev.get("fsw_tree") not in (None, tree) or prev.get("fsw_dirty"):
            sys.exit("mutation: --retest: fsw/ changed since %s; run in full" % a.retest)
        byid = {m["id"]: m for m in prev["mutants"]}
        if {m["id"] for m in picked} != set(byid) or prev["seed"] != a.seed:
            sys.exit("mutation: --retest: %s has another sample (seed %s)" % (a.retest, prev["seed"]))
        for m in picked:
            p = byid[m["id"]]
            if p["original"] != m["original"] or p["line"] != m["line"]:
                sys.exit("mutation: --retest: %s no longer matches the source" % m["id"])
            if p["status"] in ("killed", "not compiled", "equivalent (TCE)"):
                reuse[m["id"]] = dict(p, reused=True)
        print("mutation: --retest %s: %d verdicts kept, %d mutants run again" % (
            a.retest, len(reuse), len(picked) - len(reuse)))

    runner = Runner(a, a.build)
    runner.prepare(files)
    t_prep = time.monotonic() - t_start
    equiv = load_equivalents()
    results = []
    done = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        pending = [m for m in picked if m["id"] not in reuse]
        for r in list(reuse.values()) + list(ex.map(runner.run, pending)):
            if r["id"] in equiv:
                if r["status"] == "survived":
                    r["status"] = "equivalent (listed)"
                    r["detail"] = equiv[r["id"]]
                elif r["status"] == "killed":
                    r["listed_equivalent_but_killed"] = True
            results.append(r)
            done += 1
            if done % 50 == 0 or done == len(picked):
                t = tally(results)
                print("  %4d/%d  killed %d survived %d not compiled %d equivalent %d  (%.0f s)" % (
                    done, len(picked), t["killed"], t["survived"], t["not_compiled"],
                    t["equivalent_tce"] + t["equivalent_listed"], time.monotonic() - t_start),
                    flush=True)
    if not a.keep:
        for s in runner.slots.values():
            shutil.rmtree(s, ignore_errors=True)
    wall = time.monotonic() - t_start

    per_folder = {}
    for f in folders:
        rs = [r for r in results if r["file"].split("/")[1] == f]
        per_folder["fsw/" + f] = dict(tally(rs), generated=gen_per_folder.get(f, 0))
    kern = tally([r for r in results if r["file"].split("/")[1] in KERNELS])
    total = dict(tally(results), generated=len(all_mutants))
    wrong = [r["id"] for r in results if r.get("listed_equivalent_but_killed")]
    out = {
        "tool": "universalmutator %s (%s)" % (version("universalmutator"), "+".join(RULES)),
        "fsw_tree": sh(["git", "rev-parse", "HEAD:fsw"]).stdout.strip(),
        "fsw_dirty": bool(sh(["git", "status", "--porcelain", "--", "fsw"]).stdout.strip()),
        "seed": a.seed, "sample": a.sample, "min_per_folder": a.min_per_folder, "san": a.san,
        "only": a.only, "files": a.files, "skip_tests": a.skip_tests, "retest_of": a.retest, "test_dirs": a.test_dirs.split(),
        "tests": len(runner.tests),
        "total": total, "kernels": dict(kern, folders=["fsw/" + k for k in KERNELS]),
        "folders": per_folder,
        "goal": {"kernel_score_percent": a.goal,
                 "met": kern["score_percent"] is not None and kern["score_percent"] >= a.goal},
        "listed_equivalent_but_killed": wrong,
        "run": {"wall_s": round(wall, 1), "prepare_s": round(t_prep, 1), "jobs": a.jobs,
                "loadavg_start": [round(x, 2) for x in load0],
                "loadavg_end": [round(x, 2) for x in os.getloadavg()]},
        "mutants": results,
    }
    for p in (a.out, a.survivors):
        os.makedirs(os.path.dirname(os.path.join(ROOT, p)), exist_ok=True)
    with open(os.path.join(ROOT, a.out), "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    with open(os.path.join(ROOT, a.survivors), "w") as fh:
        fh.write("# Surviving mutants (%s): id file:line, original, mutated (%s)\n"
                 % (out["tool"], a.out))
        for r in results:
            if r["status"] == "survived":
                fh.write("%s %s:%d (%s)\n  - %s\n  + %s\n" % (
                    r["id"], r["file"], r["line"], r.get("detail", ""), r["original"].strip(),
                    r["mutant"].strip()))

    print("%-11s %6s %6s %8s %6s %6s %6s %7s" % ("folder", "drawn", "built", "not-comp", "equiv",
                                              "killed", "surv", "score %"))
    for k, t in list(per_folder.items()) + [("kernels", kern), ("all", total)]:
        print("%-11s %6d %6d %8d %6d %6d %6d %7s" % (
            k, t["sampled"], t["compiled"], t["not_compiled"],
            t["equivalent_tce"] + t["equivalent_listed"], t["killed"], t["survived"],
            "-" if t["score_percent"] is None else "%.1f" % t["score_percent"]))
    print("mutation: kernels %s %% (goal >= %g), all %s %%; %d survivors in %s; %.0f s wall "
          "(-j%d, load %.2f -> %.2f)" % (kern["score_percent"], a.goal, total["score_percent"],
                                         total["survived"], a.survivors, wall, a.jobs, load0[0],
                                         os.getloadavg()[0]))
    if wrong:
        print("mutation: listed as equivalent but killed (fix equivalent.txt): %s" % " ".join(wrong))
    return 0 if out["goal"]["met"] and not wrong else 1


if __name__ == "__main__":
    sys.exit(main())
