"""The nodes' statistics files ("name value" lines: plant-stats.txt, fsw-stats.txt), read one
way for every Python reader (the verdict, the report, the benches, the tests): integers as
int, anything else as its text; numbers() also takes decimal fractions as float.
"""

from __future__ import annotations


def values(path: str) -> dict:
    """A "name value" statistics file ({} when it is missing; read says which)."""
    s = read(path)
    return s["values"] if s["values"] is not None else {}


def read(path: str) -> dict:
    """{"values": {name: int or str} or None when the file is missing, "bad": [lines that are
    not "name value"], "dup": [names written twice]}."""
    vals, bad, dup = {}, [], []
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError:
        return {"values": None, "bad": [], "dup": []}
    for line in lines:
        k, sep, v = line.strip().partition(" ")
        if not sep or not k or not v or " " in v.strip():
            bad.append(line[:80])
            continue
        if k in vals:
            dup.append(k)
        try:
            vals[k] = int(v)
        except ValueError:
            vals[k] = v
    return {"values": vals, "bad": bad, "dup": dup}


def numbers(path: str) -> dict:
    """values(), its decimal fractions as float."""
    out = values(path)
    for k, v in out.items():
        if isinstance(v, str):
            try:
                out[k] = float(v)
            except ValueError:
                pass
    return out
