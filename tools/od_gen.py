#!/usr/bin/env python3
"""The object dictionary generator: fsw/od/adcs_od.toml -> every home of a flight parameter.

    tools/od_gen.py [--check]        (make regenerates them when the description changes)

writes fsw/include/adcs/od_gen.h (the parameter set fsw_params_t, the entry table's type, and
per parameter its index and sub-index OD_IX_/OD_SUB_<FIELD>, default OD_DEF_<FIELD>, range
OD_MIN_/OD_MAX_<FIELD>, Q format OD_FRAC_<FIELD> where its unit names one, the defaults of the
units' own parameter structs OD_INIT_<UNIT> where a record says c_init and OD_BIND_<UNIT>(p)
the same members from a parameter set, and the keys
OD_KEY_<VALUE> of the command objects),
fsw/od/od_gen.c (the entry table, the defaults), fsw/od/adcs_obc.eds (CiA 306 electronic data
sheet, what the Python canopen package and other CANopen tools load), hil/params/params_gen.inc
(the ground's SI descriptors: name, unit, hil_params_t member, object and SI scale of every
parameter that has "si"), hil/params/refusals_gen.inc (the [[refusal]] table: each refusal
code of a record's consistency check with its rule and fix in words), tools/adcs_od.py (the same for the Python ground tools), and from
[constants] fsw/include/adcs/consts.h and tools/adcs_consts.py (physical constants and the
control cycle, for the flight software, the plant, the harness and the Python tools alike).
Each output records
the SHA-256 of the description and of this generator (the stamp of tools/gen/stamp.py, which the Makefile's
gen_set checks on every build); --check regenerates in memory and exits 1 if a file on disk
differs (`make gen-check` runs every generator so).
"""

from __future__ import annotations

import argparse
import math
import os
import re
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
OUT_HIL = os.path.join(ROOT, "hil", "params", "params_gen.inc")
OUT_REFUSALS = os.path.join(ROOT, "hil", "params", "refusals_gen.inc")
OUT_PY = os.path.join(ROOT, "tools", "adcs_od.py")
OUT_CONSTS_H = os.path.join(ROOT, "fsw", "include", "adcs", "consts.h")
OUT_CONSTS_PY = os.path.join(ROOT, "tools", "adcs_consts.py")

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
          f"#define OD_DOMAIN_MAX {max([e.get('size', 0) for e in ents] + [8])}u", ""]
    L += gen_named_h(desc, ents)
    L += ["#endif /* ADCS_OD_GEN_H */", ""]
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


def _cname(s: str) -> str:
    """A C/Python constant name from a field, value or record name."""
    return "".join(c if c.isalnum() else "_" for c in s).upper().strip("_")


def _named(desc: dict, ents: list[dict]) -> list[tuple[str, int, int | None]]:
    """(NAME, index, sub) of every field and node variable and of every packed view (its
    record's name + _PACKED), and (NAME, index, None) of every record (its c_init name, else its
    name), in dictionary order; names are unique."""
    out = []
    for obj in desc["object"]:
        if obj["type"] == "RECORD":
            out.append((_cname(obj.get("c_init", obj["name"])), obj["index"], None))
    for e in ents:
        if "field" in e or "value" in e:
            out.append((_cname(e.get("field", e.get("value"))), e["index"], e["sub"]))
        elif "packs" in e:
            rec = next(o for o in desc["object"] if o["index"] == e["packs"])
            out.append((_cname(rec.get("c_init", rec["name"])) + "_PACKED", e["index"], 0))
    seen: dict[tuple[str, bool], int] = {}
    for n, i, s in out:
        k = (n, s is None)
        if k in seen:
            raise OdError(f"the name {n} stands for two objects")
        seen[k] = i
    return out


def _frac(e: dict) -> int | None:
    """The fraction bits of a parameter whose unit names its Q format ("Q7.24", "Q16")."""
    m = re.search(r"\bQ(?:\d+\.)?(\d+)\b", e.get("unit", ""))
    return int(m.group(1)) if m else None


def _si_scale(e: dict) -> float | None:
    """flight = SI x scale: "si.scale" (an expression of pi and deg), else 2^frac of its Q
    format, else 1; None for a time counted in control cycles ("cycle")."""
    s = e["si"].get("scale")
    if s == "cycle":
        return None
    if s is None:
        f = _frac(e)
        return float(1 << f) if f is not None else 1.0
    v = eval(s, {"__builtins__": {}}, {"pi": math.pi, "deg": math.pi / 180.0})  # noqa: S307
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise OdError(f"{e['field']}: si.scale {s!r} is not a positive number")
    return float(v)


def gen_named_h(desc: dict, ents: list[dict]) -> list[str]:
    """The named objects, the defaults, the Q formats and the record initialisers (od_gen.h)."""
    L = ["/* Every object by name: OD_IX_<NAME> its index, OD_SUB_<NAME> its sub-index (a record:",
         " * OD_IX_<NAME> alone). */"]
    for n, i, s in _named(desc, ents):
        L.append(f"#define OD_IX_{n} 0x{i:04X}u")
        if s is not None:
            L.append(f"#define OD_SUB_{n} {s}u")
    L += ["", '/* The keys the command objects take ("cmit", "save": ASCII, little-endian). */']
    for e in ents:
        if "key" in e:
            L.append(f"#define OD_KEY_{_cname(e['value'])} 0x{e['key']:08X}u")
    L += ["", "/* Every parameter's default and range in its flight format, and the fraction bits of",
          " * those whose unit is a Q format. */"]
    for e in ents:
        if "field" in e:
            n = _cname(e["field"])
            L.append(f"#define OD_DEF_{n} {_c_int(e['default'], e['type'])}")
            L.append(f"#define OD_MIN_{n} {_c_int(e['min'], e['type'])}")
            L.append(f"#define OD_MAX_{n} {_c_int(e['max'], e['type'])}")
            if _frac(e) is not None:
                L.append(f"#define OD_FRAC_{_cname(e['field'])} {_frac(e)}")
    L += ["", "/* The defaults of a unit's own parameter struct (a record with c_init = 'x': its",
          " * fields x_<member> are the struct's <member>s, or say c_member), as designated",
          " * initialisers: OD_INIT_<UNIT>; and OD_BIND_<UNIT>(p), the same members from the",
          " * parameter set *p (fsw_params_t), which the node binds the units to. */"]
    for obj in desc["object"]:
        if "c_init" in obj:
            pre = obj["c_init"] + "_"
            init, bind = [], []
            for s in obj["sub"]:
                if "c_member" not in s and not s["field"].startswith(pre):
                    raise OdError(f"0x{obj['index']:04X}:{s['sub']}: {s['field']} lacks the prefix {pre}")
                m = s.get("c_member", s["field"][len(pre):])
                init.append(f".{m} = OD_DEF_{_cname(s['field'])}")
                bind.append(f".{m} = (p)->{s['field']}")
            for name, mem in ((f"OD_INIT_{_cname(obj['c_init'])}", init),
                              (f"OD_BIND_{_cname(obj['c_init'])}(p)", bind)):
                L.append(f"#define {name} \\")
                L += [f"    {m}, \\" for m in mem[:-1]] + [f"    {mem[-1]}"]
    return L + [""]


def gen_hil(desc: dict, ents: list[dict], stamp: str) -> str:
    """The rows of the ground's descriptor table (hil/params/params.c includes them)."""
    L = ["/*", " * The ground's SI descriptors of the flight parameters (fsw/od/adcs_od.toml 'si'):",
         " * name, unit, hil_params_t member, object, scale kind and flight = SI x scale.",
         f" * Generated by tools/od_gen.py: do not edit. {stamp}", " */"]
    for e in ents:
        if "si" not in e:
            continue
        si, sc = e["si"], _si_scale(e)
        kind, val = ("SC_PER_CYCLE", "1.0") if sc is None else ("SC_FIXED", repr(sc))
        L.append(f'{{"{si["name"]}", "{si.get("unit", "")}", F({si["member"]}), '
                 f'OD_IX_{_cname(e["field"])}, OD_SUB_{_cname(e["field"])}, {kind}, {val}}},')
    return "\n".join(L) + "\n"


# A refusal's rule and fix together, at most [characters]: with the parameter's name and the
# object they make the ground's one-line message, which its programs hold in 300 bytes.
REFUSAL_MAX = 180


def _refusals(desc: dict, ents: list[dict]) -> list[dict]:
    """The [[refusal]] table, checked: each code names a record of the dictionary (sub 0: its
    consistency check) or one of its entries, once, with a rule and a fix."""
    objs = {o["index"] for o in desc["object"]}
    keys = {(e["index"], e["sub"]) for e in ents}
    out, seen = [], set()
    for r in desc.get("refusal", []):
        code = r["code"]
        idx, sub = code >> 8, code & 0xFF
        if code in seen:
            raise OdError(f"refusal 0x{code:06X} given twice")
        if idx not in objs or (sub != 0 and (idx, sub) not in keys):
            raise OdError(f"refusal 0x{code:06X}: no object 0x{idx:04X}:{sub}")
        for k in ("rule", "fix"):
            if not r.get(k) or '"' in r[k] or "\\" in r[k]:
                raise OdError(f"refusal 0x{code:06X}: '{k}' missing, or with a quote or backslash")
        if len(r["rule"]) + len(r["fix"]) > REFUSAL_MAX:
            raise OdError(f"refusal 0x{code:06X}: rule and fix longer than {REFUSAL_MAX} characters "
                          "(the ground's messages are held in 300-byte buffers)")
        seen.add(code)
        out.append(r)
    return out


def gen_refusals(desc: dict, ents: list[dict], stamp: str) -> str:
    """The rows of the ground's refusal table (hil/params/params.c includes them)."""
    L = ["/*", " * Why the flight software refuses a parameter set (fsw/od/adcs_od.toml [[refusal]]):",
         " * refusal code (0x2F00:3, index << 8 | sub), the rule broken, what to change.",
         f" * Generated by tools/od_gen.py: do not edit. {stamp}", " */"]
    for r in _refusals(desc, ents):
        L.append(f'{{0x{r["code"]:06X}u, "{r["rule"]}", "{r["fix"]}"}},')
    return "\n".join(L) + "\n"


def gen_py(desc: dict, ents: list[dict], stamp: str) -> str:
    L = ['"""The flight object dictionary for the Python ground tools (fsw/od/adcs_od.toml).', "",
         f"Generated by tools/od_gen.py: do not edit. {stamp}", "",
         "PARAMS[field] (and BY_SI[SI name]) gives each flight parameter's object, type, range and",
         "default in its flight format, unit, and SI name, unit and scale (flight = SI x si_scale;",
         "si_scale None: a time counted in control cycles, flight = SI / cycle_s). NAME = (index,",
         "sub) names every object as od_gen.h's OD_IX_/OD_SUB_ do, IX_<RECORD> a record's index,",
         'KEY_<VALUE> the key a command object takes, REFUSALS[code] the (rule, fix) of a',
         'refusal code (0x2F00:3) of a record\'s consistency check.', '"""', "",
         "from typing import NamedTuple", "", "",
         "class Param(NamedTuple):",
         "    field: str", "    index: int", "    sub: int", "    type: str", "    min: int",
         "    max: int", "    default: int", "    unit: str", "    si: str | None",
         "    si_unit: str", "    si_scale: float | None", "", ""]
    for n, i, s in _named(desc, ents):
        L.append(f"IX_{n} = 0x{i:04X}" if s is None else f"{n} = (0x{i:04X}, {s})")
    L.append("")
    for e in ents:
        if "key" in e:
            L.append(f"KEY_{_cname(e['value'])} = 0x{e['key']:08X}")
    L += ["", "PARAMS = {"]
    for e in ents:
        if "field" in e:
            si = e.get("si")
            sc = _si_scale(e) if si else None
            L.append(f"    {e['field']!r}: Param({e['field']!r}, 0x{e['index']:04X}, {e['sub']}, "
                     f"{e['type']!r}, {e['min']}, {e['max']}, {e['default']}, {e.get('unit', '')!r}, "
                     f"{si['name'] if si else None!r}, {si.get('unit', '') if si else ''!r}, {sc!r}),")
    L += ["}", "BY_SI = {p.si: p for p in PARAMS.values() if p.si is not None}", "", "REFUSALS = {"]
    for r in _refusals(desc, ents):
        L.append(f"    0x{r['code']:06X}: ({r['rule']!r}, {r['fix']!r}),")
    L += ["}", ""]
    return "\n".join(L)


def _consts(desc: dict, ents: list[dict]) -> dict:
    c = dict(desc["constants"])
    cyc = next(e for e in ents if e.get("field") == "cycle_us")["default"]
    if c["r_earth_m"] != int(c["r_earth_m"]):
        raise OdError("constants.r_earth_m: a whole number of metres (the flight's integer radius)")
    c["cycle_us"] = cyc
    # the flight orbit model's mu [km^3/s^2, Q40] as it has always been derived: in double
    c["mu_km3_q40"] = int(c["mu_earth_m3_s2"] / 1e9 * 2**40)
    return c


def gen_consts_h(desc: dict, ents: list[dict], stamp: str) -> str:
    c = _consts(desc, ents)
    return "\n".join([
        "/*", " * Physical constants and the control cycle, for the flight software, the plant and the",
        " * harness alike (fsw/od/adcs_od.toml [constants]; the cycle is 0x2010:1's default). Only",
        " * numbers: no type, no function, no flight logic, so the plant may include it.",
        f" * Generated by tools/od_gen.py: do not edit. {stamp}", " */",
        "#ifndef ADCS_CONSTS_H", "#define ADCS_CONSTS_H", "",
        f"#define ADCS_MU_EARTH_M3_S2 {c['mu_earth_m3_s2']!r} /* Earth's GM [m^3/s^2] (IERS 2010 / WGS84) */",
        f"#define ADCS_MU_EARTH_KM3_S2_Q40 {c['mu_km3_q40']}LL /* the same [km^3/s^2], Q23.40 */",
        f"#define ADCS_R_EARTH_M {c['r_earth_m']!r} /* Earth's equatorial radius [m] (WGS84 a) */",
        f"#define ADCS_R_EARTH_WHOLE_M {int(c['r_earth_m'])} /* the same, an integer [m] */",
        f"#define ADCS_CYCLE_US {c['cycle_us']}u /* the nominal control cycle [us] */", "",
        "#endif /* ADCS_CONSTS_H */", ""])


def gen_consts_py(desc: dict, ents: list[dict], stamp: str) -> str:
    c = _consts(desc, ents)
    return "\n".join([
        '"""Physical constants and the control cycle for the Python tools (fsw/od/adcs_od.toml',
        "[constants]; the C side's fsw/include/adcs/consts.h comes from the same table).", "",
        f"Generated by tools/od_gen.py: do not edit. {stamp}", '"""', "", "import math", "",
        f"MU_EARTH_M3_S2 = {c['mu_earth_m3_s2']!r}  # Earth's GM [m^3/s^2] (IERS 2010 / WGS84)",
        f"R_EARTH_M = {c['r_earth_m']!r}  # Earth's equatorial radius [m] (WGS84 a)",
        f"CYCLE_US = {c['cycle_us']}  # the nominal control cycle [us]",
        "CYCLE_S = CYCLE_US / 1e6", "", "",
        "def orbit_period_s(a_m: float, orbits: float = 1.0) -> float:",
        '    """orbits x the two-body period of an orbit of semi-major axis a_m [m], in seconds,',
        '    multiplied in that order (as sim_orbit_period_s in C: sim/include/sim/orbit.h)."""',
        "    return orbits * 2.0 * math.pi * math.sqrt(a_m ** 3 / MU_EARTH_M3_S2)", ""])


def generate() -> dict[str, str]:
    src = open(SRC, "rb").read()
    desc = tomllib.loads(src.decode("utf-8"))
    ents = _entries(desc)
    stamp = _stamp(src)
    return {OUT_H: gen_h(desc, ents, stamp), OUT_C: gen_c(desc, ents, stamp),
            OUT_EDS: gen_eds(desc, ents, stamp), OUT_HIL: gen_hil(desc, ents, stamp),
            OUT_REFUSALS: gen_refusals(desc, ents, stamp),
            OUT_PY: gen_py(desc, ents, stamp), OUT_CONSTS_H: gen_consts_h(desc, ents, stamp),
            OUT_CONSTS_PY: gen_consts_py(desc, ents, stamp)}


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
