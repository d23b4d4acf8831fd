"""What flies and what the units use are the dictionary description's defaults.

fsw/od/adcs_od.toml is the one home of every flight parameter's default. The flight node flies
fsw_params_default (fsw/od/od_gen.c); the units' own defaults (mekf_params_default,
rdip_params_default, css_params_default, know_params_default, adcs_est_params_default), which
the unit tests and the bench cases measure, are built from the generated OD_DEF_/OD_INIT_
macros. This test links a small program against the built flight
libraries, prints every default as compiled (the dictionary's through its own entry table, the
units' field by field) and compares each with the description's value, read with tomllib. The
negative controls change one default of the description, in memory, and see the comparison
name it.
"""
import os
import subprocess
import tomllib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIBS = [os.path.join(ROOT, "build", "host", "lib", f"libadcs_fsw_{k}.a") for k in ("fixed", "float", "common")]

# the units' default structs built from each record's OD_INIT_<c_init> (adcs/od_gen.h)
UNITS = {"mekf": ["mekf_params_default", "adcs_est_params_default.mekf"],
         "rdip": ["rdip_params_default", "adcs_est_params_default.rdip"],
         "css": ["css_params_default", "adcs_est_params_default.css"],
         "know": ["know_params_default"], "est": ["adcs_est_params_default"],
         "fdir": ["fdir_params_default"]}
# and the fields they take from other records (C expression -> the description's field)
OTHERS = {f"{s}.j_b_q20[{i}][{i}]": f"point_inertia_{'xyz'[i]}"
          for s in ("rdip_params_default", "adcs_est_params_default.rdip") for i in range(3)}
OTHERS.update({"adcs_est_params_default.cycle_us": "cycle_us",
               "adcs_est_params_default.pulse_us / 1000u": "duration_ms"})


def _desc():
    with open(os.path.join(ROOT, "fsw", "od", "adcs_od.toml"), "rb") as f:
        return tomllib.load(f)


def _fields(desc):
    """field -> (index, sub, default) of every parameter of the description."""
    out = {}
    for o in desc["object"]:
        for s in (o.get("sub", []) if o["type"] == "RECORD" else [dict(o, sub=0)]):
            if "field" in s:
                out[s["field"]] = (o["index"], s["sub"], s["default"])
    return out


def _unit_map(desc):
    """(C expression, field) of every unit default tied to the description."""
    pairs = []
    for o in desc["object"]:
        if "c_init" in o:
            pre = o["c_init"] + "_"
            for s in o["sub"]:
                m = s.get("c_member", s["field"][len(pre):])
                pairs += [(f"{u}.{m}", s["field"]) for u in UNITS[o["c_init"]]]
    assert {o["c_init"] for o in desc["object"] if "c_init" in o} == set(UNITS)
    return pairs + list(OTHERS.items())


def _key(expr):
    return expr.replace(" ", "")


PROG = r"""
#include <stdio.h>
#include <string.h>
#include "adcs/adcs_est.h"
#include "adcs/drv_css.h"
#include "adcs/fdir.h"
#include "adcs/know.h"
#include "adcs/mekf.h"
#include "adcs/rdip.h"
#include "adcs/od.h"

static long long get(const od_entry_t *e)
{
    const unsigned char *f = (const unsigned char *)&fsw_params_default + e->ref;
    unsigned long long u = 0;
    memcpy(&u, f, e->size); /* little-endian host */
    if (e->is_signed && e->size < 8u && (u >> (8u * e->size - 1u)) != 0u) {
        u |= ~0ULL << (8u * e->size);
    }
    return (long long)u;
}

int main(void)
{
    for (unsigned k = 0; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        if (e->src == OD_SRC_PARAM) {
            printf("od 0x%04X %u %lld\n", e->index, e->sub, get(e));
        }
    }
%UNITS%
    return 0;
}
"""


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """The defaults as compiled: {("od", index, sub): v} and {("unit", expr): v}."""
    missing = [p for p in LIBS if not os.path.exists(p)]
    assert not missing, f"build the flight libraries first (make): {missing}"
    units = "\n".join(f'    printf("unit %s %lld\\n", "{_key(e)}", (long long)({e}));' for e, _ in _unit_map(_desc()))
    d = tmp_path_factory.mktemp("od_defaults")
    src, exe = d / "defaults.c", d / "defaults"
    src.write_text(PROG.replace("%UNITS%", units))
    subprocess.run(["gcc", "-std=c11", "-I", os.path.join(ROOT, "fsw", "include"), str(src), *LIBS,
                    "-lm", "-o", str(exe)], check=True, capture_output=True, text=True)
    out = {}
    for ln in subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines():
        w = ln.split()
        if w[0] == "od":
            out[("od", int(w[1], 16), int(w[2]))] = int(w[3])
        else:
            out[("unit", w[1])] = int(w[2])  # the expression without spaces
    return out


def mismatches(desc, compiled):
    """Every compiled default that is not the description's, as text (empty: all agree)."""
    fields = _fields(desc)
    bad = []
    keys = {(i, s): (f, dv) for f, (i, s, dv) in fields.items()}
    flown = {k[1:]: v for k, v in compiled.items() if k[0] == "od"}
    if set(flown) != set(keys):
        bad.append(f"objects flown {sorted(set(flown) ^ set(keys))} differ from the description's")
    for k, v in flown.items():
        if k in keys and v != keys[k][1]:
            bad.append(f"flies {keys[k][0]} = {v}, the description says {keys[k][1]}")
    for expr, f in _unit_map(desc):
        v = compiled[("unit", _key(expr))]
        if v != fields[f][2]:
            bad.append(f"{expr} = {v}, the description's {f} is {fields[f][2]}")
    return bad


def test_what_flies_and_the_unit_defaults_are_the_description(compiled):
    desc = _desc()
    n_units = len(_unit_map(desc))
    assert n_units >= 113, n_units  # every MEKF, residual-dipole, sun sensor, knowledge, estimation default
    assert mismatches(desc, compiled) == []


@pytest.mark.parametrize("field", ["mekf_gate_nis_q16", "rdip_window_steps", "css_n3_y", "know_gate_urad", "point_inertia_y", "heartbeat_ms"])
def test_negative_control_a_changed_default_is_seen(compiled, field):
    desc = _desc()
    for o in desc["object"]:
        for s in (o.get("sub", []) if o["type"] == "RECORD" else [o]):
            if s.get("field") == field:
                s["default"] += 1
    bad = mismatches(desc, compiled)
    assert bad and all(field in b for b in bad), bad
