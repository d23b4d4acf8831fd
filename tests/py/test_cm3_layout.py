"""The C struct layouts that hil/py/pil.py reads from the Cortex-M3 image's RAM
(hil/py/cm3_layout.py) are the C's: generated from the DWARF of the headers compiled for the
Cortex-M3 (tools/gen-cm3-layout.py), the committed table is current, it is the built image's
too, and a changed struct (a field added, two fields swapped) makes the check fail. pil reads a
struct by that layout, and names the node's counters as fsw_node_report does. About 2 s.
"""

import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import cm3_layout  # noqa: E402
import pil  # noqa: E402

GEN = [sys.executable, os.path.join(ROOT, "tools", "gen-cm3-layout.py")]
IMAGE = os.path.join(ROOT, "build", "cm3", "bin", "adcs-fsw-fixed.elf")


def check(*args):
    return subprocess.run(GEN + ["--check", *args], capture_output=True, text=True)


def test_committed_layouts_are_the_headers():
    r = check()
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.skipif(not os.path.exists(IMAGE), reason="no Cortex-M3 image: make "
                    "CROSS_COMPILE=arm-none-eabi-")
def test_committed_layouts_are_the_built_images():
    r = check("--elf", IMAGE)
    assert r.returncode == 0, r.stdout + r.stderr


def _changed_header(tmp_path, rel, edit):
    src = os.path.join(ROOT, "fsw", "include", rel) if rel.startswith("adcs/") else \
        next(os.path.join(d, rel) for d, _, fs in os.walk(os.path.join(ROOT, "fsw")) if rel in fs)
    dst = tmp_path / rel
    dst.parent.mkdir(parents=True, exist_ok=True)
    text = open(src, encoding="utf-8").read()
    changed = edit(text)
    assert changed != text
    dst.write_text(changed, encoding="utf-8")
    return str(tmp_path)


def test_a_changed_struct_fails_the_check(tmp_path):
    # a counter added to the port's counters
    inc = _changed_header(tmp_path / "a", "adcs/port.h", lambda t: t.replace(
        "    uint32_t err_class;", "    uint32_t new_counter;\n    uint32_t err_class;", 1))
    r = check("-I", inc)
    assert r.returncode == 1 and "new_counter" in r.stdout and "not the C's" in r.stderr
    # two fields of the loop's account swapped: same names, other offsets
    inc = _changed_header(tmp_path / "b", "image_loop.h", lambda t: re.sub(
        r"(    uint32_t ticks;[^\n]*\n)(    uint32_t node_errors;[^\n]*\n)", r"\2\1", t, count=1))
    r = check("-I", inc)
    assert r.returncode == 1 and "('node_errors', 0, 4)" in r.stdout


class Memory:
    """A monitor whose RAM holds at each byte address a the byte (a * 7 + 3) & 0xFF."""

    @staticmethod
    def byte(a):
        return (a * 7 + 3) & 0xFF

    def read_words(self, addr, n):
        return [int.from_bytes(bytes(self.byte(a) for a in range(addr + 4 * k, addr + 4 * k + 4)),
                               "little") for k in range(n)]


def test_pil_reads_a_struct_by_its_layout(monkeypatch):
    node = object.__new__(pil.Cm3Node)
    node.mon = Memory()
    addr = 0x20000100
    s = node.read_struct(addr, pil.LOOP_STRUCT)
    fields, size = cm3_layout.LAYOUTS[pil.LOOP_STRUCT]
    assert list(s) == [f for f, _, _ in fields]
    for f, off, n in fields:
        assert s[f] == int.from_bytes(bytes(Memory.byte(addr + off + k) for k in range(n)),
                                      "little"), f
    assert [n for f, _, n in fields if f == "step_ticks_sum"] == [8]  # uint64_t: one value
    # negative control: a layout one field off reads other values
    shifted = ((fields[0][0], fields[0][1] + 4, 4),) + fields[1:]
    monkeypatch.setitem(cm3_layout.LAYOUTS, pil.LOOP_STRUCT, (shifted, size))
    assert node.read_struct(addr, pil.LOOP_STRUCT)["ticks"] != s["ticks"]


def test_node_map_names_are_fsw_node_reports():
    """The names pil gives the node's and the SDO server's counters and the one-value records
    are those fsw_node_report writes (fsw/node/node_report.c), so that a cm3 session's
    fsw-stats.txt and a Linux node's agree; a name it does not write is caught."""
    src = open(os.path.join(ROOT, "fsw", "node", "node_report.c"), encoding="utf-8").read()
    written = set(re.findall(r'fn\(ctx, "([a-z_]+)"', src))
    names = [n for struct, ns in pil.NODE_MAP if struct != "drv_counters_t" for n in ns]
    # what the image reports beyond fsw_node_report (the whole of its structs)
    extra = {"sdo_aborts_rx", "sdo_timeouts", "sdo_bad_frames", "node_stores", "node_stores_failed"}
    missing = [n for n in names if n not in written and n not in extra]
    assert missing == [], missing
    assert "core_errors" in names and "node_step_errors" not in written
    # drivers: rejected_<board>_<reason> as node_report.c builds them
    drv = [ns for struct, ns in pil.NODE_MAP if struct == "drv_counters_t"]
    assert drv[0][:4] == ("received_mag", "accepted_mag", "rejected_mag_id", "rejected_mag_dlc")
    reasons = re.search(r'reason\[DRV_REJ_N\] = \{([^}]*)\}', src)[1]
    assert [n[len("rejected_mag_"):] for n in drv[0] if n.startswith("rejected_")] == \
        re.findall(r'"([a-z]+)"', reasons)
