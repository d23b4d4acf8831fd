#!/usr/bin/env python3
"""The API reference of the public flight headers: Doxygen (Debian's doxygen) over
fsw/include/adcs with tools/doxygen/Doxyfile, HTML into build/docs/api/html (`make docs`).

    tools/doxygen/api.py [--headers DIR] [--out DIR] [--allowed N]

Every warning (an undocumented function, type, member or macro; a malformed comment) is
written to OUT/warnings.log and counted. The public headers do not yet document every struct
member and macro, so warnings are not errors yet: the count may not exceed the committed
figure (tools/doxygen/warnings-allowed, which only goes down as members are documented; at 0
the Doxyfile's WARN_AS_ERROR can be set). Exit 1 when it is exceeded, naming the new warnings'
files; 2 when doxygen is missing or fails (tests/py/test_api_docs.py).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DOXYFILE = os.path.join(ROOT, "tools", "doxygen", "Doxyfile")
ALLOWED = os.path.join(ROOT, "tools", "doxygen", "warnings-allowed")
WARNING = re.compile(r"^(.*?):(\d+): warning: ", re.M)


def run(headers: str, out: str) -> list[tuple[str, str]]:
    """[(file, line)] of every warning Doxygen gives on the headers."""
    if shutil.which("doxygen") is None:
        raise FileNotFoundError("doxygen is not installed (make setup installs it)")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    with open(DOXYFILE, encoding="utf-8") as f:
        conf = f.read()
    excl = " ".join(os.path.join(headers, n) for n in ("od_gen.h", "adcs_icd.h", "consts.h", "adcs_icd_scale.h"))
    conf += (f"\nINPUT = {headers}\nEXCLUDE = {excl}\nOUTPUT_DIRECTORY = {out}\n"
             f"WARN_LOGFILE = {out}/warnings.log\n"
             f"INPUT_FILTER = \"{sys.executable} {ROOT}/tools/doxygen/c_comments.py\"\n")
    p = subprocess.run(["doxygen", "-"], input=conf, text=True, capture_output=True, cwd=ROOT)
    if p.returncode != 0 or not os.path.exists(os.path.join(out, "html", "index.html")):
        raise RuntimeError(f"doxygen failed ({p.returncode}): {p.stderr[-2000:]}")
    with open(os.path.join(out, "warnings.log"), encoding="utf-8") as f:
        return [(os.path.relpath(m.group(1), headers), m.group(2)) for m in WARNING.finditer(f.read())]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--headers", default=os.path.join(ROOT, "fsw", "include", "adcs"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "docs", "api"))
    ap.add_argument("--allowed", type=int, default=None, help="(default: tools/doxygen/warnings-allowed)")
    a = ap.parse_args()
    allowed = a.allowed
    if allowed is None:
        with open(ALLOWED, encoding="utf-8") as f:
            allowed = int(f.read().split()[0])
    try:
        w = run(os.path.abspath(a.headers), os.path.abspath(a.out))
    except (OSError, RuntimeError) as e:
        print(f"api: {e}", file=sys.stderr)
        return 2
    per = {}
    for f, _ in w:
        per[f] = per.get(f, 0) + 1
    print(f"api: {os.path.relpath(a.out, ROOT)}/html/index.html; {len(w)} warnings "
          f"(allowed {allowed}), in {os.path.relpath(a.out, ROOT)}/warnings.log")
    if len(w) > allowed:
        worst = ", ".join(f"{f} {n}" for f, n in sorted(per.items(), key=lambda x: -x[1])[:8])
        print(f"api: {len(w)} warnings, more than the {allowed} allowed: document what was added "
              f"(warnings per header: {worst})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
