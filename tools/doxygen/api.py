#!/usr/bin/env python3
"""The API reference of the public flight headers: Doxygen (Debian's doxygen) over
fsw/include/adcs with tools/doxygen/Doxyfile, HTML into build/docs/api/html (`make docs`).

    tools/doxygen/api.py [--headers DIR] [--out DIR]

Every public function, type, member, enumeration and macro is documented, so a warning (an
undocumented declaration, a malformed comment) is an error: the Doxyfile sets WARN_AS_ERROR =
FAIL_ON_WARNINGS (Doxygen reports them all, into OUT/warnings.log, and fails). Exit 1 when
there is a warning, printing each; 2 when doxygen is missing or fails otherwise
(tests/py/test_api_docs.py).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DOXYFILE = os.path.join(ROOT, "tools", "doxygen", "Doxyfile")
WARNING = re.compile(r"^(.*?):(\d+): (?:warning|error): ", re.M)


def run(headers: str, out: str) -> list[tuple[str, str, str]]:
    """[(file, line, text)] of every warning Doxygen gives on the headers."""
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
    log = os.path.join(out, "warnings.log")
    text = ""
    if os.path.exists(log):
        with open(log, encoding="utf-8") as f:
            text = f.read()
    found = [(os.path.relpath(m.group(1), headers), m.group(2),
              text[m.end():text.find("\n", m.end())]) for m in WARNING.finditer(text)]
    # FAIL_ON_WARNINGS: a non-zero exit with warnings is the warnings' verdict; without any, or
    # without the HTML, doxygen itself failed
    if (p.returncode != 0 and not found) or not os.path.exists(os.path.join(out, "html", "index.html")):
        raise RuntimeError(f"doxygen failed ({p.returncode}): {p.stderr[-2000:]}")
    return found


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--headers", default=os.path.join(ROOT, "fsw", "include", "adcs"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "docs", "api"))
    a = ap.parse_args()
    try:
        w = run(os.path.abspath(a.headers), os.path.abspath(a.out))
    except (OSError, RuntimeError) as e:
        print(f"api: {e}", file=sys.stderr)
        return 2
    print(f"api: {os.path.relpath(a.out, ROOT)}/html/index.html; {len(w)} warnings, "
          f"in {os.path.relpath(a.out, ROOT)}/warnings.log")
    if w:
        for f, line, text in w[:40]:
            print(f"{f}:{line}: {text}", file=sys.stderr)
        print(f"api: {len(w)} warnings: every public declaration needs its comment (what it "
              f"does, units and frames, what it returns; CONTRIBUTING.md)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
