"""Scenario files (sim/scenarios/README.md) as Python reads them: "key = value" lines, "#" to
the end of a line a comment. The plant's own parser (sim/) validates a scenario; this one only
reads the keys a tool needs and writes a changed copy, the same way for every Python caller
(the HIL session's --orbits, the campaign's dispersed runs, the drawn test cases, the mission
tools).
"""

from __future__ import annotations


def parse(text: str) -> list:
    """[(key, value) or (None, raw line)] in file order; comments and blank lines kept raw."""
    out = []
    for line in text.splitlines():
        body = line.split("#", 1)[0].strip()
        if not body or "=" not in body:
            out.append((None, line))
            continue
        k, v = body.split("=", 1)
        out.append((k.strip(), v.strip()))
    return out


def values(lines: list) -> dict:
    """{key: value} of parsed lines (plates, the one repeated key, as a list under "plate")."""
    d = {}
    for k, v in lines:
        if k == "plate":
            d.setdefault("plate", []).append(v)
        elif k is not None:
            d[k] = v
    return d


def read(path: str) -> dict:
    """values() of a scenario file."""
    with open(path, encoding="utf-8") as f:
        return values(parse(f.read()))


def replace(text: str, keys: dict) -> str:
    """The scenario text with the value of every key of keys that it sets replaced (the line
    becomes "key = value", its comment dropped); every other line as it was."""
    out = []
    for line, (k, _) in zip(text.splitlines(keepends=True), parse(text)):
        out.append(f"{k} = {keys[k]}\n" if k is not None and k in keys else line)
    return "".join(out)
