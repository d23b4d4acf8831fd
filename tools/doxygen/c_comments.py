#!/usr/bin/env python3
"""Doxygen input filter for the public flight headers (tools/doxygen/Doxyfile, `make docs`): the
headers are written with plain C comments, which Doxygen does not read; this filter shows it
each as a documentation comment without touching the files. The first comment of a header
becomes the file's description (the text shown as written: `<`, `>`, `@` and backslashes
escaped), a comment after code on its line documents that member
(`int x; /* [nT] */`), every other comment documents the declaration that follows it; a comment
over a run of two or more #define lines documents each of them (a Doxygen member group with
DISTRIBUTE_GROUP_DOC, as the header means it: "node ids" over the five node ids), and so does
a comment over the float and fixed-point twins of one function declared one after the other
(adcs_app_float_init, adcs_app_fixed_init: one API in two number systems), and a comment over
a declaration of several names (`extern const igrf_tab_fixed_t igrf_tab_fixed_n01, ...;`); a
comment
after a declaration of several names (`bool on, limited, timeout; /* ... */`) documents each
of them (Doxygen alone gives it to the last name only).
Comments inside a function body (static inline helpers) are left as they are. Line numbers are
kept (Doxygen's warnings point at the real lines).

    tools/doxygen/c_comments.py FILE      prints the filtered FILE on stdout
"""
import re
import sys


def filtered(text: str) -> str:
    out, i, first, depth = [], 0, True, 0
    n = len(text)
    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            body = text[i + 2:j - 2]
            # the comments are plain text: "<dd>" and "x@sha256" are not Doxygen markup
            body = re.sub(r"([<>@\\])", r"\\\1", body) if not body.startswith(("*", "!")) else body
            line_start = text.rfind("\n", 0, i) + 1
            before = text[line_start:i].strip()
            if depth > 0 or body.startswith(("*", "!")):
                out.append(text[i:j])
            elif first and not before:
                out.append("/** @file" + (body if body.startswith("\n") else " " + body) + "*/")
            elif before and not before.startswith("#"):
                out.append("/**<" + body + "*/")
            elif before.startswith("#"):
                out.append("/**<" + body + "*/" if before.startswith("#define") else text[i:j])
            else:
                out.append("/**" + body + "*/")
            first = False
            i = j
            continue
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(text[i:j])
            i = j
            continue
        if c == '"' or c == "'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
            continue
        if c == "{":
            # a function body (after a ')' ) is not documented inside; a struct/enum body is
            prev = text[:i].rstrip()
            if depth > 0 or prev.endswith(")"):
                depth += 1
        elif c == "}" and depth > 0:
            depth -= 1
        out.append(c)
        i += 1
    return "".join(out)


_FUNC = re.compile(r"([A-Za-z_]\w*)\s*\(")


def _prototype(lines: list[str], k: int) -> tuple[str, int] | None:
    """The function name and the last line of the prototype starting at line k (None if
    line k does not start one)."""
    if k >= len(lines) or not lines[k].strip() or lines[k].lstrip().startswith(("#", "/", "}")):
        return None
    e = k
    while e < len(lines) and ";" not in lines[e] and "{" not in lines[e]:
        e += 1
    if e >= len(lines) or "{" in lines[e]:
        return None
    m = _FUNC.search(" ".join(lines[k:e + 1]))
    return (m.group(1), e) if m else None


def twin_end(lines: list[str], k: int) -> int | None:
    """The float and fixed-point twins of one operation (the same API in two number systems,
    names differing only in float/fixed, e.g. adcs_app_float_init, adcs_app_fixed_init) declared
    one after the other under one comment: the last line of the second (the comment documents
    both), else None."""
    a = _prototype(lines, k)
    if a is None:
        return None
    b = _prototype(lines, a[1] + 1)
    if b is None:
        return None
    swap = {"float": "fixed", "fixed": "float"}
    twin = re.sub(r"float|fixed", lambda m: swap[m.group(0)], a[0])
    return b[1] if twin != a[0] and b[0] == twin else None


def names_end(lines: list[str], k: int) -> int | None:
    """A declaration of several names (`extern const T a, b, c;`, over one line or more) under
    one comment: its last line (the comment documents each name), else None."""
    if k >= len(lines) or not re.match(r"\s*(extern\s+)?(const\s+)?[A-Za-z_]\w*\s+\**\s*[A-Za-z_]",
                                       lines[k]):
        return None
    e = k
    while e < len(lines) and ";" not in lines[e]:
        e += 1
    stmt = " ".join(lines[k:e + 1])
    if e >= len(lines) or any(c in stmt for c in "({=") or "," not in stmt.split(";")[0]:
        return None
    return e


def grouped(text: str) -> str:
    """A documentation comment alone on its lines, followed at once by two or more #define
    lines: the run becomes one member group (the comment documents each define)."""
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        ln = lines[i]
        if ln.rstrip().endswith("*/") and not ln.rstrip().endswith("/**@}*/"):
            # the comment's first line: back to the line holding its "/**"
            j = i
            while j >= 0 and "/**" not in lines[j]:
                j -= 1
            standalone = (j >= 0 and lines[j].lstrip().startswith("/**") and "/**<" not in lines[j]
                          and "@file" not in lines[j])
            k = i + 1
            while k < len(lines) and lines[k].startswith("#define"):
                k += 1
            if standalone and k - (i + 1) >= 2 and k < len(lines):
                lines[i] = ln + " /**@{*/"
                lines[k] = "/**@}*/ " + lines[k]
                i = k
                continue
            end = (twin_end(lines, i + 1) or names_end(lines, i + 1)) if standalone else None
            if end is not None:
                lines[i] = ln + " /**@{*/"
                lines[end] = lines[end] + " /**@}*/"
                i = end + 1
                continue
        i += 1
    return "\n".join(lines)


# "    bool on, limited, timeout; /**< ..." : a type, two or more names (pointers, arrays), ';'
_NAME = r"\**\s*[A-Za-z_]\w*(?:\[[^\]]*\])*"
_MULTI = re.compile(r"^(\s*)((?:const\s+)?[A-Za-z_]\w*\s+)(" + _NAME + r"(?:\s*,\s*" + _NAME
                    + r")+)\s*;(\s*)(/\*\*<.*)$")


def split_names(text: str) -> str:
    """A member comment after a declaration of several names documents each name: the
    declaration is written as one per name on the same line, each with the comment (its
    continuation lines, if any, stay after the last name, so line numbers are kept)."""
    lines = text.split("\n")
    for i, ln in enumerate(lines):
        m = _MULTI.match(ln)
        if not m:
            continue
        indent, typ, names, gap, comment = m.groups()
        if comment.rstrip().endswith("*/"):
            one = comment.rstrip()
        else:                                           # the comment goes on below
            j = i + 1
            while j < len(lines) and "*/" not in lines[j]:
                j += 1
            rest = " ".join(x.strip() for x in lines[i + 1:j + 1]) if j < len(lines) else ""
            one = comment.rstrip() + " " + rest[:rest.find("*/") + 2]
        parts = [n.strip() for n in names.split(",")]
        head = " ".join(f"{typ}{n}; {one}" for n in parts[:-1])
        lines[i] = f"{indent}{head} {typ}{parts[-1]};{gap}{comment}"
    return "\n".join(lines)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write(split_names(grouped(filtered(f.read()))))
