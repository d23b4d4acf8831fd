#!/usr/bin/env python3
"""Doxygen input filter for the public flight headers (tools/doxygen/Doxyfile, `make docs`): the
headers are written with plain C comments, which Doxygen does not read; this filter shows it
each as a documentation comment without touching the files. The first comment of a header
becomes the file's description (the text shown as written: `<`, `>`, `@` and backslashes
escaped), a comment after code on its line documents that member
(`int x; /* [nT] */`), every other comment documents the declaration that follows it; a comment
over a run of two or more #define lines documents each of them (a Doxygen member group with
DISTRIBUTE_GROUP_DOC, as the header means it: "node ids" over the five node ids).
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
        i += 1
    return "\n".join(lines)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write(grouped(filtered(f.read())))
