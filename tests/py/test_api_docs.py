"""The API reference (`make docs`, tools/doxygen/api.py): Doxygen builds the HTML of the public
flight headers from their own comments, and its warnings do not grow past the committed count.
Negative controls: an undocumented function added to a header is a warning more and fails the
check at today's count; the comment filter gives each kind of comment its documentation role."""

import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
API = os.path.join(ROOT, "tools", "doxygen", "api.py")
HEADERS = os.path.join(ROOT, "fsw", "include", "adcs")
sys.path.insert(0, os.path.join(ROOT, "tools", "doxygen"))
import c_comments  # noqa: E402


def api(*args):
    return subprocess.run([sys.executable, API, *args], capture_output=True, text=True, timeout=300)


def count(stdout):
    return int(stdout.split("; ")[1].split()[0])


def test_reference_builds_and_warnings_do_not_grow(tmp_path):
    p = api("--out", str(tmp_path / "api"))
    assert p.returncode == 0, p.stdout + p.stderr
    with open(tmp_path / "api" / "html" / "port_8h.html", encoding="utf-8") as f:
        page = f.read()
    # the port contract, from the header's own comments
    assert "adcs_port_can_send" in page and "Returns ADCS_OK" in page
    assert "The port boundary" in page                     # the file's description


def test_negative_control_an_undocumented_function_fails(tmp_path):
    base = api("--out", str(tmp_path / "a"), "--allowed", "100000")
    n = count(base.stdout)
    hdr = tmp_path / "adcs"
    shutil.copytree(HEADERS, hdr)
    with open(hdr / "status.h", "a", encoding="utf-8") as f:
        f.write("\nint adcs_undocumented_probe(int x);\n")
    p = api("--headers", str(hdr), "--out", str(tmp_path / "b"), "--allowed", str(n))
    assert p.returncode == 1 and count(p.stdout) == n + 1, p.stdout + p.stderr
    assert "more than the" in p.stderr
    log = (tmp_path / "b" / "warnings.log").read_text(encoding="utf-8")
    assert "status.h" in log and "adcs_undocumented_probe" in log


def test_filter_roles():
    src = ("/*\n * File text.\n */\n#ifndef X_H\n#define X_H\n#define N 3 /* count */\n"
           "/* A type. */\ntypedef struct {\n    int a; /* [nT] */\n} t_t;\n"
           "static inline int f(void)\n{\n    /* inside */\n    return 0;\n}\n#endif /* X_H */\n")
    out = c_comments.filtered(src)
    assert out.startswith("/** @file\n * File text.\n */")
    assert "#define N 3 /**< count */" in out and "/** A type. */" in out
    assert "int a; /**< [nT] */" in out and "    /* inside */" in out
    assert "#endif /* X_H */" in out
    assert out.count("\n") == src.count("\n")            # warnings keep their line numbers


def test_filter_groups_a_run_of_defines_under_its_comment():
    src = "/* f */\n\n/* Node ids. */\n#define A 1\n#define B 2\n\n/* One. */\n#define C 3\n\n"
    out = c_comments.grouped(c_comments.filtered(src))
    assert "/** Node ids. */ /**@{*/\n#define A 1\n#define B 2\n/**@}*/ \n" in out
    assert "/** One. */\n#define C 3\n\n" in out          # a single define: no group
    assert out.count("\n") == src.count("\n")
