"""Refusals a user can act on. Every refusal a new user can meet in docs/your-satellite.md (its
"Refusals you may meet" table) is run as the table says: the program stops at once with the
message of the table, and a set the flight software refuses names its object, the rule of that
object's check and what to change (fsw/od/adcs_od.toml [[refusal]], tools/adcs_od.py REFUSALS).
Every code the flight's checks (fsw/node) can give has its rule. Negative controls: the
message of a refusal without its rule (the words before the table existed) fails the check,
a table that lacks one of the flight's codes is found, and a hil/session whose scenario does
not exist stops before any bus or User-Mode Linux starts."""

import os
import re
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import adcs_od  # noqa: E402

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
SCN = os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")
GUIDE = os.path.join(ROOT, "docs", "your-satellite.md")
FLIGHT = re.compile(r"\(object 0x([0-9A-F]{4}):([0-9]+)\)")


def table_rows():
    """[(you gave, message, what to change)] of the guide's table of refusals."""
    text = open(GUIDE, encoding="utf-8").read()
    part = text[text.index("## Refusals you may meet"):]
    rows = []
    for line in part.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0].startswith("`") and cells[1].startswith("`"):
            rows.append((cells[0].split("`")[1], cells[1].split("`")[1], cells[2]))
    return rows


def acts_on(stderr):
    """The refusal's code, rule and fix when stderr reports a set the flight software refused
    with its rule and what to change; None when it names no rule (or no refusal)."""
    m = FLIGHT.search(stderr)
    if not m:
        return None
    code = int(m.group(1), 16) << 8 | int(m.group(2))
    if code not in adcs_od.REFUSALS:
        return None
    rule, fix = adcs_od.REFUSALS[code]
    return (code, rule, fix) if rule in stderr and fix in stderr else None


def run_row(tmp_path, gave):
    """Run what the row gave; (returncode, stderr, seconds, out folder)."""
    out = tmp_path / "out"
    if gave.startswith("hil/session"):
        missing = tmp_path / "my-6u.scn"
        t0 = time.monotonic()
        p = subprocess.run([os.path.join(ROOT, "hil", "session"), str(missing), "--duration-s", "20",
                            "--out", str(out)], capture_output=True, text=True, timeout=120, cwd=ROOT)
        return p.returncode, p.stderr, time.monotonic() - t0, out
    scn, args = SCN, []
    if gave.startswith("--set "):
        args = ["--set", gave.split(None, 1)[1]]
    else:
        key, value = (x.strip() for x in gave.split("=", 1))
        lines = open(SCN, encoding="utf-8").read().splitlines()
        assert any(ln.split("=")[0].strip() == key for ln in lines), key
        scn = str(tmp_path / "my.scn")
        with open(scn, "w", encoding="utf-8") as f:
            f.write("\n".join(f"{key} = {value}" if ln.split("=")[0].strip() == key else ln
                              for ln in lines) + "\n")
    t0 = time.monotonic()
    p = subprocess.run([SIL, scn, "--law", "adcs", "--duration-s", "60", "--out", str(out), *args],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr, time.monotonic() - t0, out


def test_the_guide_lists_the_refusals():
    rows = table_rows()
    print("\n".join(" | ".join(r) for r in rows))
    assert len(rows) >= 7, rows
    assert sum(1 for _, msg, _ in rows if FLIGHT.search(msg)) >= 3


@pytest.mark.parametrize("row", table_rows(), ids=lambda r: r[0])
def test_each_refusal_of_the_guide_says_what_to_change(tmp_path, row):
    gave, message, _ = row
    rc, err, secs, out = run_row(tmp_path, gave)
    print(gave, rc, f"{secs:.2f} s", err)
    assert rc != 0, err
    # the table's message, as printed ("..." stands for the words the table leaves out)
    for piece in (x.strip() for x in message.split("...")):
        assert piece in err, (piece, err)
    if FLIGHT.search(message):
        got = acts_on(err)
        assert got is not None, err                      # object, rule and fix, in words
    # stopped before anything ran: no plant output, no session
    assert secs < 10.0, secs
    assert not (out / "plant.csv").exists() and not (out / "session.json").exists()


def test_negative_control_a_refusal_without_its_rule_fails():
    old = "adcs-sil: point.inertia_x_kgm2: the flight software refuses the set (object 0x2200:0)"
    assert acts_on(old) is None
    rule, fix = adcs_od.REFUSALS[0x220000]
    assert acts_on(old + ": " + rule) is None              # the rule without the fix
    assert acts_on(old + ": " + rule + "; " + fix) == (0x220000, rule, fix)


def flight_codes():
    """Every refusal code the flight's parameter checks (fsw/node) can give with sub-index 0:
    the literal ones and those built from a record's OD_IX_ name."""
    codes = {}
    src_dir = os.path.join(ROOT, "fsw", "node")
    for name in sorted(os.listdir(src_dir)):
        if not name.endswith(".c"):
            continue
        text = open(os.path.join(src_dir, name), encoding="utf-8").read()
        for m in re.finditer(r"\*refusal = 0x([0-9A-Fa-f]+)u;", text):
            codes[int(m.group(1), 16)] = name
        for m in re.finditer(r"\*refusal = \(\(?uint32_t\)OD_IX_(\w+) << 8\)?(?: \| OD_SUB_(\w+))?;",
                             text):
            ix = getattr(adcs_od, m.group(1), None)
            index = ix[0] if isinstance(ix, tuple) else getattr(adcs_od, "IX_" + m.group(1), None)
            if index is None:
                index = adcs_od.PARAMS[m.group(1).lower()].index
            sub = adcs_od.PARAMS[m.group(2).lower()].sub if m.group(2) else 0
            codes[index << 8 | sub] = name
    return codes


def missing_rules(codes, table):
    return sorted(c for c in codes if c & 0xFF == 0 and c not in table)


def test_every_record_check_of_the_flight_has_its_rule():
    codes = flight_codes()
    print({f"0x{c:06X}": n for c, n in codes.items()})
    assert len(codes) >= 10, codes                          # the scan saw the checks
    assert missing_rules(codes, adcs_od.REFUSALS) == []
    # negative control: a table without the pointing law's rule is found wanting
    short = dict(adcs_od.REFUSALS)
    del short[0x220000]
    assert missing_rules(codes, short) == [0x220000]


def test_hil_session_refuses_a_set_before_the_bus_starts(tmp_path, monkeypatch):
    """hil/session's preflight: a refused set stops main() before run_session (the bus, User-Mode
    Linux) is called. Negative control: with the preflight made a no-op, run_session is reached
    with the same arguments."""
    sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
    import hil_session  # noqa: E402
    naive = tmp_path / "naive.scn"
    naive.write_text("\n".join("inertia_p_kgm2 = 0.11 0.08 0.05" if ln.startswith("inertia_p_kgm2")
                               else ln for ln in open(SCN, encoding="utf-8").read().splitlines()) + "\n")
    reached = []
    monkeypatch.setattr(hil_session, "run_session", lambda *a, **k: reached.append(a) or {})
    argv = [str(naive), "--duration-s", "5", "--out", str(tmp_path / "out")]
    with pytest.raises(SystemExit) as e:
        hil_session.main(argv)
    print(e.value)
    rule, fix = adcs_od.REFUSALS[0x220000]
    assert rule in str(e.value) and fix in str(e.value) and reached == []
    assert not (tmp_path / "out").exists()
    monkeypatch.setattr(hil_session, "preflight", lambda *a, **k: None)
    with pytest.raises(Exception):
        hil_session.main(argv)                  # the stand-in's {} has no verdict: it was reached
    assert len(reached) == 1
