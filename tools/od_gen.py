#!/usr/bin/env python3
"""The object dictionary generator: fsw/od/adcs_od.toml -> the C dictionary and the EDS.

    tools/od_gen.py [--check]        (make regenerates them when the description changes)

writes fsw/include/adcs/od_gen.h (the parameter set fsw_params_t and the entry table's type),
fsw/od/od_gen.c (the entry table, the defaults) and fsw/od/adcs_obc.eds (CiA 306 electronic
data sheet, what the Python canopen package and other CANopen tools load). Each output records
the SHA-256 of the description and of this generator (the stamp of tools/gen/stamp.py, which the Makefile's
gen_set checks on every build); --check regenerates in memory and exits 1 if a file on disk
differs (`make gen-check` runs every generator so).
"""

from __future__ import annotations

import argparse
import os
import sys
import tomllib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "gen"))
from stamp import stamp as gen_stamp  # noqa: E402

INPUTS = ["fsw/od/adcs_od.toml", "tools/od_gen.py"]
SRC = os.path.join(ROOT, "fsw", "od", "adcs_od.toml")
OUT_H = os.path.join(ROOT, "fsw", "include", "adcs", "od_gen.h")
OUT_C = os.path.join(ROOT, "fsw", "od", "od_gen.c")
OUT_EDS = os.path.join(ROOT, "fsw", "od", "adcs_obc.eds")

# name: (CiA 301 data type code, size in bytes, signed, C type)
TYPES = {
    "BOOLEAN": (0x0001, 1, False, "uint8_t"),
    "INTEGER8": (0x0002, 1, True, "int8_t"),
    "INTEGER16": (0x0003, 2, True, "int16_t"),
    "INTEGER32": (0x0004, 4, True, "int32_t"),
    "UNSIGNED8": (0x0005, 1, False, "uint8_t"),
    "UNSIGNED16": (0x0006, 2, False, "uint16_t"),
    "UNSIGNED32": (0x0007, 4, False, "uint32_t"),
    "INTEGER64": (0x0015, 8, True, "int64_t"),
    "UNSIGNED64": (0x001B, 8, False, "uint64_t"),
    "DOMAIN": (0x000F, 0, False, None),
}
ACCESS = {"const": "OD_ACC_CONST", "ro": "OD_ACC_RO", "wo": "OD_ACC_WO", "rw": "OD_ACC_RW"}
WHEN = {"preop": "OD_WHEN_PREOP", "any": "OD_WHEN_ANY"}
# Node variables an object may show instead of a parameter ("value = NAME").
VALUES = ["device_type", "error_register", "store", "vendor_number", "product_number",
          "revision_number", "serial_number", "commit", "commits", "refusal", "active_crc"]


class OdError(Exception):
    pass


def _entries(desc: dict) -> list[dict]:
    """Flatten the description into entries (index, sub), checked."""
    out = []
    seen = set()
    fields = set()
    for obj in desc["object"]:
        idx = obj["index"]
        if obj["type"] == "RECORD":
            subs = obj.get("sub", [])
            if not subs:
                raise OdError(f"record 0x{idx:04X} has no sub-object")
            out.append({"index": idx, "sub": 0, "name": "Highest sub-index supported",
                        "type": "UNSIGNED8", "access": "const", "value_const": max(s["sub"] for s in subs),
                        "record": obj, "is_count": True})
            for s in subs:
                e = dict(s)
                e["index"] = idx
                e["record"] = obj
                out.append(e)
            if "packed" in obj:
                size = sum(TYPES[s["type"]][1] for s in subs)
                out.append({"index": obj["packed"], "sub": 0, "name": obj.get("packed_name", obj["name"]),
                            "type": "DOMAIN", "access": "rw", "size": size, "packs": idx,
                            "desc": f"sub-objects 1..{len(subs)} of 0x{idx:04X} in order, little-endian"})
        else:
            e = dict(obj)
            e["sub"] = 0
            out.append(e)
    for e in out:
        key = (e["index"], e["sub"])
        if key in seen:
            raise OdError(f"0x{key[0]:04X}:{key[1]} defined twice")
        seen.add(key)
        if e["type"] not in TYPES:
            raise OdError(f"0x{key[0]:04X}:{key[1]}: unknown type {e['type']}")
        if "field" in e:
            if e["field"] in fields:
                raise OdError(f"field {e['field']} used twice")
            fields.add(e["field"])
            e.setdefault("access", "rw")
            e.setdefault("when", "any")
            _, size, signed, _ = TYPES[e["type"]]
            lo = -(1 << (8 * size - 1)) if signed else 0
            hi = (1 << (8 * size - 1)) - 1 if signed else (1 << (8 * size)) - 1
            if not (lo <= e["min"] <= e["default"] <= e["max"] <= hi):
                raise OdError(f"0x{key[0]:04X}:{key[1]} {e['field']}: need "
                              f"{lo} <= min <= default <= max <= {hi}")
        elif "value" in e:
            if e["value"] not in VALUES:
                raise OdError(f"0x{key[0]:04X}:{key[1]}: unknown value {e['value']}")
        elif not e.get("is_count") and "packs" not in e:
            raise OdError(f"0x{key[0]:04X}:{key[1]}: needs field, value or packs")
    out.sort(key=lambda e: (e["index"], e["sub"]))
    return out


def _c_int(v: int, t: str) -> str:
    if TYPES[t][2]:
        if v == -(1 << 63):
            return "INT64_MIN"
        return f"{v}LL" if abs(v) > 2**31 - 1 else str(v)
    return f"{v}ULL" if v > 2**32 - 1 else f"{v}u"


def _stamp(src: bytes) -> str:
    return gen_stamp(INPUTS, ROOT)


def gen_h(desc: dict, ents: list[dict], stamp: str) -> str:
    L = ["/*",
         " * The object dictionary's parameter set and entry table (fsw/od/adcs_od.toml).",
         f" * Generated by tools/od_gen.py: do not edit. {stamp}",
         " */",
         "#ifndef ADCS_OD_GEN_H", "#define ADCS_OD_GEN_H", "", "#include <stdint.h>", "",
         "/* Every flight parameter in its flight format (fixed-point build), one field per",
         " * object of the dictionary. */", "typedef struct {"]
    for e in ents:
        if "field" in e:
            ctype = TYPES[e["type"]][3]
            unit = f" [{e['unit']}]" if e.get("unit") else ""
            L.append(f"    {ctype} {e['field']}; /* 0x{e['index']:04X}:{e['sub']} {e['name']}{unit} */")
    L += ["} fsw_params_t;", ""]
    L += ["/* Node variables an object shows (fsw/od/od.c). */", "typedef enum {"]
    L += [f"    OD_VAL_{v.upper()} = {i + 1}," for i, v in enumerate(VALUES)]
    L += ["} od_value_t;", ""]
    L += [f"#define OD_NODE_ID {desc['device']['node_id']}u",
          f"#define OD_DEVICE_TYPE 0x{desc['device']['device_type']:08X}u",
          f"#define OD_VENDOR_NUMBER 0x{desc['device']['vendor_number']:08X}u",
          f"#define OD_PRODUCT_NUMBER 0x{desc['device']['product_number']:08X}u",
          f"#define OD_REVISION_NUMBER 0x{desc['device']['revision_number']:08X}u",
          f"#define OD_N_ENTRIES {len(ents)}u",
          f"#define OD_N_RANGES {len(_ranges(ents, False))}u",
          f"#define OD_N_RANGES64 {len(_ranges(ents, True))}u",
          f"#define OD_DOMAIN_MAX {max([e.get('size', 0) for e in ents] + [8])}u", "",
          "#endif /* ADCS_OD_GEN_H */", ""]
    return "\n".join(L)


def _ranges(ents: list[dict], wide: bool) -> list[tuple[int, int, str]]:
    """The distinct (min, max) of the parameters, in order of first use: the range tables that
    od_entries[].range points into, od_ranges64[] for the 64-bit types (wide), od_ranges[] (32-bit
    bounds) for the others. One row per distinct range, not per entry: the bounds are most of an
    entry's size, and most parameters share a few ranges."""
    out, seen = [], set()
    for e in ents:
        if "field" in e and (TYPES[e["type"]][1] == 8) == wide and (e["min"], e["max"]) not in seen:
            seen.add((e["min"], e["max"]))
            out.append((e["min"], e["max"], e["type"]))
    if len(out) > 256:
        raise OdError(f"{len(out)} distinct ranges: od_entry_t.range is 8 bits")
    return out


def gen_c(desc: dict, ents: list[dict], stamp: str) -> str:
    ranges, ranges64 = _ranges(ents, False), _ranges(ents, True)
    rix = {(lo, hi): k for k, (lo, hi, _) in enumerate(ranges)}
    rix64 = {(lo, hi): k for k, (lo, hi, _) in enumerate(ranges64)}
    L = ["/*", " * The object dictionary's entries and defaults (fsw/od/adcs_od.toml).",
         f" * Generated by tools/od_gen.py: do not edit. {stamp}",
         " * The entries carry no names (the flight node never shows one): the EDS has them, and",
         " * each row's comment here.", " */",
         "#include <stddef.h>", "", '#include "adcs/od.h"', "",
         "const od_range_t od_ranges[OD_N_RANGES] = {"]
    for lo, hi, t in ranges:
        L.append(f"    {{{_c_int(lo, t)}, {_c_int(hi, t)}}},")
    L += ["};", "", "const od_range64_t od_ranges64[OD_N_RANGES64] = {"]
    for lo, hi, t in ranges64:
        L.append(f"    {{{_c_int(lo, t)}, {_c_int(hi, t)}}},")
    L += ["};", "", "const od_entry_t od_entries[OD_N_ENTRIES] = {"]
    for e in ents:
        t = e["type"]
        code, size, signed, _ = TYPES[t]
        acc = ACCESS[e.get("access", "ro")]
        when = WHEN[e.get("when", "any")]
        rng = 0
        if "field" in e:
            src, ref = "OD_SRC_PARAM", f"offsetof(fsw_params_t, {e['field']})"
            rng = (rix64 if size == 8 else rix)[(e["min"], e["max"])]
        elif "value" in e:
            src, ref = "OD_SRC_VALUE", f"OD_VAL_{e['value'].upper()}"
        elif "packs" in e:
            src, ref = "OD_SRC_PACKED", f"0x{e['packs']:04X}u"
            size = e["size"]
        else:
            src, ref = "OD_SRC_CONST", f"{e['value_const']}u"
        name = e["name"].replace("*/", "* /")
        # in the order of od_entry_t's fields (adcs/od.h)
        L.append(f"    {{0x{e['index']:04X}u, 0x{code:04X}u, {ref}, {e['sub']}u, {size}u, {rng}u, "
                 f"{'1' if signed else '0'}, {acc}, {when}, {src}}}, /* {name} */")
    L += ["};", "", "const fsw_params_t fsw_params_default = {"]
    for e in ents:
        if "field" in e:
            L.append(f"    .{e['field']} = {_c_int(e['default'], e['type'])},")
    L += ["};", ""]
    return "\n".join(L)


def gen_eds(desc: dict, ents: list[dict], stamp: str) -> str:
    dev = desc["device"]
    by_index: dict[int, list[dict]] = {}
    for e in ents:
        by_index.setdefault(e["index"], []).append(e)
    mandatory = [i for i in sorted(by_index) if i in (0x1000, 0x1001, 0x1018)]
    optional = [i for i in sorted(by_index) if 0x1000 <= i < 0x2000 and i not in mandatory]
    manuf = [i for i in sorted(by_index) if 0x2000 <= i < 0x6000]
    L = ["; Electronic data sheet of the ADCS onboard computer (CiA 306).",
         f"; Generated by tools/od_gen.py from fsw/od/adcs_od.toml: do not edit. {stamp}", "",
         "[FileInfo]", f"FileName={dev['eds_file']}", "FileVersion=1", "FileRevision=0",
         "EDSVersion=4.0", "Description=ADCS onboard computer, node 1", "CreatedBy=tools/od_gen.py", "",
         "[DeviceInfo]", f"VendorName={dev['vendor_name']}", f"VendorNumber=0x{dev['vendor_number']:08X}",
         f"ProductName={dev['product_name']}", f"ProductNumber=0x{dev['product_number']:08X}",
         f"RevisionNumber=0x{dev['revision_number']:08X}",
         "BaudRate_10=0", "BaudRate_20=0", "BaudRate_50=0", "BaudRate_125=0", "BaudRate_250=0",
         "BaudRate_500=0", "BaudRate_800=0", "BaudRate_1000=1", "SimpleBootUpMaster=0",
         "SimpleBootUpSlave=1", "Granularity=0", "DynamicChannelsSupported=0", "GroupMessaging=0",
         "NrOfRXPDO=0", "NrOfTXPDO=0", "LSS_Supported=0", "", "[DummyUsage]"]
    L += [f"Dummy000{i}=0" for i in range(1, 8)]
    L.append("")
    for sect, idxs in (("MandatoryObjects", mandatory), ("OptionalObjects", optional),
                       ("ManufacturerObjects", manuf)):
        L.append(f"[{sect}]")
        L.append(f"SupportedObjects={len(idxs)}")
        L += [f"{n + 1}=0x{i:04X}" for n, i in enumerate(idxs)]
        L.append("")

    def var(sec: str, e: dict) -> list[str]:
        code = TYPES[e["type"]][0]
        acc = e.get("access", "ro")
        out = [f"[{sec}]", f"ParameterName={e['name']}", "ObjectType=0x7",
               f"DataType=0x{code:04X}", f"AccessType={acc}", "PDOMapping=0"]
        if "field" in e:
            out += [f"LowLimit={e['min']}", f"HighLimit={e['max']}", f"DefaultValue={e['default']}"]
        elif e.get("is_count"):
            out.append(f"DefaultValue={e['value_const']}")
        elif "value" in e and e["value"] in dev:
            out.append(f"DefaultValue=0x{dev[e['value']]:08X}")
        elif "value" in e:
            out.append("DefaultValue=0")
        return out + [""]

    for i in sorted(by_index):
        es = by_index[i]
        if len(es) == 1 and es[0]["sub"] == 0:
            L += var(f"{i:04X}", es[0])
        else:
            rec = es[1]["record"]
            L += [f"[{i:04X}]", f"ParameterName={rec['name']}", "ObjectType=0x9",
                  f"SubNumber={len(es)}", ""]
            for e in es:
                L += var(f"{i:04X}sub{e['sub']:X}", e)
    return "\n".join(L)


def generate() -> dict[str, str]:
    src = open(SRC, "rb").read()
    desc = tomllib.loads(src.decode("utf-8"))
    ents = _entries(desc)
    stamp = _stamp(src)
    return {OUT_H: gen_h(desc, ents, stamp), OUT_C: gen_c(desc, ents, stamp),
            OUT_EDS: gen_eds(desc, ents, stamp)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a generated file is stale")
    a = ap.parse_args()
    try:
        out = generate()
    except (OdError, KeyError, tomllib.TOMLDecodeError) as e:
        print(f"od_gen: {SRC}: {e}", file=sys.stderr)
        return 2
    stale = []
    for path, text in out.items():
        old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        if old != text:
            stale.append(os.path.relpath(path, ROOT))
            if not a.check:
                with open(path + ".part", "w", encoding="utf-8") as f:
                    f.write(text)
                os.replace(path + ".part", path)
    if a.check and stale:
        print("od_gen: stale: " + ", ".join(stale) + " (run tools/od_gen.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
