#!/usr/bin/env python3
"""Generates hil/py/cm3_layout.py, the layouts of the C structs that hil/py/pil.py reads from
the Cortex-M3 image's RAM over QEMU's monitor (the loop's account, the link's and the port's
counters, the node's, the SDO server's and the drivers' counters), from the C itself: the
headers are compiled for the Cortex-M3 (arm-none-eabi-gcc -g) and the layouts read from the
object's DWARF (pyelftools), so that the Python side is never a hand copy of a struct.

    tools/gen-cm3-layout.py            write hil/py/cm3_layout.py
    tools/gen-cm3-layout.py --check    exit 1 (saying what differs) if it is not current
    tools/gen-cm3-layout.py --elf IMG  read the layouts from a built image instead
    [-I DIR]...                        include directories searched first (tests: a changed
                                       header)

tests/py/test_cm3_layout.py holds the committed table to the C.
"""

from __future__ import annotations

import argparse
import glob
import os
import pprint
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "hil", "py", "cm3_layout.py")
CC = "arm-none-eabi-gcc"
CFLAGS = ["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft", "-std=c11", "-g", "-O0", "-c"]
# The structs, and the header that declares each (the image's loop header is found where the
# port keeps it: its folder is on the include path).
STRUCTS = ("image_loop_stats_t", "adcs_port_mcu_counters_t", "adcs_can_counters_t",
           "fsw_node_counters_t", "sdo_counters_t", "drv_counters_t")
HEADERS = ("image_loop.h", "adcs/port_mcu.h", "adcs/port.h", "adcs/fsw_node.h", "adcs/sdo.h",
           "adcs/drv.h")
# An array member's elements are named by an enum: its enumerators, lowercased, without the
# prefix (and without the count enumerator *_N): drv_counters_t.rejected[DRV_REJ_ID] is
# "rejected_id".
ARRAY_NAMES = {("drv_counters_t", "rejected"): ("drv_reject_t", "DRV_REJ_")}


def image_loop_dir() -> str:
    hits = sorted(glob.glob(os.path.join(ROOT, "fsw", "**", "image_loop.h"), recursive=True))
    if len(hits) != 1:
        raise SystemExit(f"gen-cm3-layout: image_loop.h: {len(hits)} found under fsw/")
    return os.path.dirname(hits[0])


def probe_object(workdir: str, includes=()) -> str:
    """An object file whose DWARF holds every struct of STRUCTS, compiled from the headers."""
    src = os.path.join(workdir, "cm3_layout_probe.c")
    with open(src, "w", encoding="ascii") as f:
        f.writelines(f'#include "{h}"\n' for h in HEADERS)
        f.writelines(f"{t} probe_{k};\n" for k, t in enumerate(STRUCTS))
        # the enums that name array elements
        f.writelines(f"{e} probe_enum_{k};\n" for k, (e, _) in enumerate(ARRAY_NAMES.values()))
    obj = os.path.join(workdir, "cm3_layout_probe.o")
    inc = [f"-I{d}" for d in includes] + ["-I" + os.path.join(ROOT, "fsw", "include"),
                                          "-I" + os.path.join(ROOT, "fsw", "port", "mcu", "include"),
                                          "-I" + image_loop_dir()]
    subprocess.run([CC, *inc, *CFLAGS, src, "-o", obj], check=True)
    return obj


def _die_name(die):
    a = die.attributes.get("DW_AT_name")
    return a.value.decode() if a is not None else None


def _strip(die):
    """The type behind typedefs and qualifiers."""
    while die.tag in ("DW_TAG_typedef", "DW_TAG_volatile_type", "DW_TAG_const_type"):
        die = die.get_DIE_from_attribute("DW_AT_type")
    return die


def read_layouts(elf_path: str) -> dict:
    """{struct: ((field, byte offset, bytes), ...)} with arrays expanded, read from DWARF."""
    from elftools.elf.elffile import ELFFile
    typedefs, enums, size_of = {}, {}, {}
    with open(elf_path, "rb") as f:
        dwarf = ELFFile(f).get_dwarf_info()
        for cu in dwarf.iter_CUs():
            for die in cu.iter_DIEs():
                name = _die_name(die)
                if die.tag == "DW_TAG_typedef" and name in STRUCTS and name not in typedefs:
                    typedefs[name], size_of[name] = _members(_strip(die))
                if die.tag == "DW_TAG_typedef" and name in {e for e, _ in ARRAY_NAMES.values()}:
                    t = _strip(die)
                    enums[name] = [(_die_name(c), c.attributes["DW_AT_const_value"].value)
                                   for c in t.iter_children()]
    missing = [s for s in STRUCTS if s not in typedefs]
    if missing:
        raise SystemExit(f"gen-cm3-layout: {elf_path}: no DWARF for {', '.join(missing)}")
    out = {}
    for struct, members in typedefs.items():
        fields = []
        for name, off, size, count in members:
            if count is None:
                fields.append((name, off, size))
                continue
            enum, prefix = ARRAY_NAMES[(struct, name)]
            labels = [n[len(prefix):].lower() for n, v in sorted(enums[enum], key=lambda x: x[1])
                      if n != prefix + "N"]
            if len(labels) != count:
                raise SystemExit(f"gen-cm3-layout: {struct}.{name}[{count}] but {enum} names "
                                 f"{len(labels)}")
            esize = size // count
            fields += [(f"{name}_{lab}", off + k * esize, esize) for k, lab in enumerate(labels)]
        out[struct] = (tuple(fields), size_of[struct])
    return {s: out[s] for s in STRUCTS}


def _members(struct_die):
    """[(name, byte offset, bytes, element count or None)] and the struct's bytes."""
    ms = []
    for m in struct_die.iter_children():
        if m.tag != "DW_TAG_member":
            continue
        t = _strip(m.get_DIE_from_attribute("DW_AT_type"))
        count = None
        if t.tag == "DW_TAG_array_type":
            sub = next(t.iter_children())
            count = sub.attributes["DW_AT_upper_bound"].value + 1
            elem = _strip(t.get_DIE_from_attribute("DW_AT_type"))
            size = count * elem.attributes["DW_AT_byte_size"].value
        else:
            size = t.attributes["DW_AT_byte_size"].value
        ms.append((_die_name(m), m.attributes["DW_AT_data_member_location"].value, size, count))
    return ms, struct_die.attributes["DW_AT_byte_size"].value


def render(layouts: dict) -> str:
    body = pprint.pformat(layouts, width=100, sort_dicts=False)
    return (
        '"""The layouts of the C structs hil/py/pil.py reads from the Cortex-M3 image (generated by\n'
        'tools/gen-cm3-layout.py from the DWARF of the headers compiled for the Cortex-M3; do not\n'
        'edit: regenerate, tests/py/test_cm3_layout.py fails when this is not the C\'s).\n\n'
        'LAYOUTS[struct] = (((field, byte offset, bytes), ...), struct bytes); an array member is\n'
        'one field per element, named by its enum (drv_counters_t.rejected[DRV_REJ_DLC]:\n'
        '"rejected_dlc").\n"""\n\n'
        f"LAYOUTS = {body}\n")


def generate(elf=None, includes=()) -> str:
    if elf:
        return render(read_layouts(elf))
    with tempfile.TemporaryDirectory(prefix="adcs-cm3-layout.") as d:
        return render(read_layouts(probe_object(d, includes)))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--check", action="store_true")
    p.add_argument("--elf")
    p.add_argument("-I", dest="includes", action="append", default=[])
    p.add_argument("--out", default=OUT)
    a = p.parse_args(argv)
    text = generate(a.elf, a.includes)
    if a.check:
        with open(a.out, encoding="utf-8") as f:
            have = f.read()
        if have != text:
            import difflib
            sys.stdout.writelines(difflib.unified_diff(have.splitlines(True), text.splitlines(True),
                                                       a.out, "from the C"))
            print(f"gen-cm3-layout: {os.path.relpath(a.out, ROOT)} is not the C's layout: "
                  "run tools/gen-cm3-layout.py", file=sys.stderr)
            return 1
        return 0
    with open(a.out + ".part", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(a.out + ".part", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
