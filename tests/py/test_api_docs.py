"""The API reference (`make docs`, tools/doxygen/api.py): Doxygen builds the HTML of the public
flight headers from their own comments with no warning, and a warning is an error (the Doxyfile's
WARN_AS_ERROR). Negative controls: an undocumented function, struct member or macro added to a
header fails it; the comment filter gives each kind of comment its documentation role, and
does not document what it should not (a pair of functions that are not number-system twins)."""

import os
import re
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
API = os.path.join(ROOT, "tools", "doxygen", "api.py")
HEADERS = os.path.join(ROOT, "fsw", "include", "adcs")
sys.path.insert(0, os.path.join(ROOT, "tools", "doxygen"))
import c_comments  # noqa: E402


def api(*args):
    return subprocess.run([sys.executable, API, *args], capture_output=True, text=True, timeout=300)


def count(stdout):
    return int(stdout.split("; ")[1].split()[0])


def test_reference_builds_without_a_warning(tmp_path):
    p = api("--out", str(tmp_path / "api"))
    assert p.returncode == 0 and count(p.stdout) == 0, p.stdout + p.stderr
    assert (tmp_path / "api" / "warnings.log").read_text(encoding="utf-8") == ""
    with open(tmp_path / "api" / "html" / "port_8h.html", encoding="utf-8") as f:
        page = f.read()
    # the port contract, from the header's own comments
    assert "adcs_port_can_send" in page and "Returns ADCS_OK" in page
    assert "The port boundary" in page                     # the file's description


@pytest.mark.parametrize("name,text", [
    ("function", "\nint adcs_undocumented_probe(int x);\n"),
    ("member", "\ntypedef struct {\n    int documented; /* [nT] */\n    int adcs_undocumented_probe;\n"
               "} probe_t; /* unused */\n"),
    ("macro", "\n#define ADCS_UNDOCUMENTED_PROBE 3\n"),
])
def test_negative_control_an_undocumented_declaration_fails(tmp_path, name, text):
    hdr = tmp_path / "adcs"
    shutil.copytree(HEADERS, hdr)
    with open(hdr / "status.h", "a", encoding="utf-8") as f:
        f.write(text)
    p = api("--headers", str(hdr), "--out", str(tmp_path / "b"))
    print(name, p.stdout, p.stderr)
    assert p.returncode == 1 and count(p.stdout) >= 1, p.stdout + p.stderr
    assert "status.h" in p.stderr and "ADCS_UNDOCUMENTED_PROBE".lower() in p.stderr.lower()
    log = (tmp_path / "b" / "warnings.log").read_text(encoding="utf-8")
    assert "status.h" in log and "undocumented_probe" in log.lower()


def test_doxyfile_makes_a_warning_an_error():
    with open(os.path.join(ROOT, "tools", "doxygen", "Doxyfile"), encoding="utf-8") as f:
        conf = f.read()
    assert re.search(r"^WARN_AS_ERROR\s*=\s*FAIL_ON_WARNINGS\s*$", conf, re.M)
    assert re.search(r"^WARN_IF_UNDOCUMENTED\s*=\s*YES\s*$", conf, re.M)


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


def test_filter_documents_each_name_of_a_declaration():
    src = ("/* f */\ntypedef struct {\n    bool on, limited, timeout; /* flags */\n"
           "    float l[3][3], g[3];  /* normal\n       equations */\n    int x; /* one */\n} t;\n")
    out = c_comments.split_names(c_comments.grouped(c_comments.filtered(src)))
    assert ("bool on; /**< flags */ bool limited; /**< flags */ bool timeout; /**< flags */"
            in out), out
    assert "float l[3][3]; /**< normal equations */ float g[3];  /**< normal\n" in out
    assert "    int x; /**< one */" in out                  # one name: as it was
    assert out.count("\n") == src.count("\n")


def test_filter_twins_share_a_comment_and_nothing_else_does():
    src = ("/* f */\n\n/* Clear e. */\nvoid est_float_init(est_float_t *e);\n"
           "void est_fixed_init(est_fixed_t *e);\n\n/* Step. */\nint est_step(int a,\n"
           "             int b);\nint est_other(int a);\n\n/* Tables. */\n"
           "extern const tab_t tab_n01, tab_n02,\n    tab_n03;\n")
    out = c_comments.grouped(c_comments.filtered(src))
    assert "/** Clear e. */ /**@{*/\nvoid est_float_init(est_float_t *e);\n" in out
    assert "void est_fixed_init(est_fixed_t *e); /**@}*/\n" in out
    # not twins (names differ otherwise): no group, est_other stays undocumented
    assert "/** Step. */\nint est_step(int a,\n             int b);\nint est_other(int a);\n" in out
    assert "/** Tables. */ /**@{*/\nextern const tab_t tab_n01, tab_n02,\n    tab_n03; /**@}*/" in out
    assert out.count("\n") == src.count("\n")
