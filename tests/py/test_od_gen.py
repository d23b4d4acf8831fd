"""The dictionary generator's outputs beyond the C dictionary and the EDS (tools/od_gen.py): the
named objects, defaults, ranges and unit initialisers of od_gen.h, the ground's SI descriptors,
tools/adcs_od.py and the constants. Each check has its negative control."""
import copy
import os
import re
import subprocess
import sys
import tomllib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import adcs_consts  # noqa: E402
import adcs_od  # noqa: E402
import od_gen  # noqa: E402

PY = os.path.join(ROOT, ".venv", "bin", "python")


def _desc():
    with open(od_gen.SRC, "rb") as f:
        return tomllib.load(f)


def _generate(desc):
    ents = od_gen._entries(desc)
    return {"h": "\n".join(od_gen.gen_named_h(desc, ents)), "hil": od_gen.gen_hil(desc, ents, ""),
            "py": od_gen.gen_py(desc, ents, ""), "consts_h": od_gen.gen_consts_h(desc, ents, "")}


def _sub(desc, field):
    for o in desc["object"]:
        for s in (o.get("sub", []) if o["type"] == "RECORD" else [o]):
            if s.get("field") == field:
                return s
    raise KeyError(field)


def test_every_output_is_current_and_a_changed_description_is_seen(tmp_path):
    assert subprocess.run([PY, os.path.join(ROOT, "tools", "od_gen.py"), "--check"]).returncode == 0
    text = open(od_gen.SRC, encoding="utf-8").read()
    changed = tmp_path / "adcs_od.toml"
    changed.write_text(text.replace("default = 43633", "default = 43634", 1), encoding="utf-8")
    old = od_gen.SRC
    try:
        od_gen.SRC = str(changed)
        out = od_gen.generate()
    finally:
        od_gen.SRC = old
    stale = [p for p, t in out.items() if open(p, encoding="utf-8").read() != t]
    assert {os.path.relpath(p, ROOT) for p in stale} >= {
        "fsw/include/adcs/od_gen.h", "fsw/od/od_gen.c", "fsw/od/adcs_obc.eds", "tools/adcs_od.py"}


def test_python_module_is_the_description():
    desc = _desc()
    fields = {}
    for o in desc["object"]:
        for s in (o.get("sub", []) if o["type"] == "RECORD" else [dict(o, sub=0)]):
            if "field" in s:
                fields[s["field"]] = (o["index"], s["sub"], s["min"], s["max"], s["default"])
    got = {f: (p.index, p.sub, p.min, p.max, p.default) for f, p in adcs_od.PARAMS.items()}
    # every `field =` line of the description's text is a parameter (a count read apart from the
    # TOML parser, so a record the parse skipped would show)
    text = open(od_gen.SRC, encoding="utf-8").read()
    assert got == fields and len(got) == len(re.findall(r"^\s*field\s*=", text, re.M))
    assert adcs_od.COMMIT == (0x2F00, 1) and adcs_od.KEY_COMMIT == int.from_bytes(b"cmit", "little")
    assert adcs_od.KEY_STORE == int.from_bytes(b"save", "little")
    # the SI scale from the unit's Q format, an expression, or the control cycle
    assert adcs_od.BY_SI["bdot.m_max_x_Am2"].si_scale == 2.0 ** 24
    assert adcs_od.BY_SI["magcal.c11"].si_scale == 2.0 ** 29
    assert adcs_od.BY_SI["mode.rate_enter_deg_s"].si_scale == 0.017453292519943295 * 1e6
    assert adcs_od.BY_SI["mode.enter_dwell_s"].si_scale is None
    # negative control: a changed default reaches the module
    d = _desc()
    _sub(d, "mekf_gated_max")["default"] = 51
    assert "'mekf_gated_max': Param('mekf_gated_max', 0x2810, 13, 'UNSIGNED32', 1, 1000000, 51," in _generate(d)["py"]


def test_descriptor_rows_and_named_objects():
    hil = open(od_gen.OUT_HIL, encoding="utf-8").read()
    rows = [ln for ln in hil.splitlines() if ln.startswith("{")]
    assert len(rows) == len(adcs_od.BY_SI) == sum(p.si is not None for p in adcs_od.PARAMS.values())
    assert '{"bdot.b_min_nT", "nT", F(bdot_b_min_nT), OD_IX_BDOT_B_MIN_NT, OD_SUB_BDOT_B_MIN_NT, SC_FIXED, 1.0},' in rows
    h = open(od_gen.OUT_H, encoding="utf-8").read()
    assert "#define OD_IX_COMMIT 0x2F00u" in h and "#define OD_SUB_REFUSAL 3u" in h
    assert "#define OD_MIN_BDOT_B_MIN_NT 100" in h and "#define OD_FRAC_MAGCAL_C11 29" in h
    d = _desc()
    _sub(d, "bdot_b_min_nT")["si"]["scale"] = "1e3"
    assert "F(bdot_b_min_nT), OD_IX_BDOT_B_MIN_NT, OD_SUB_BDOT_B_MIN_NT, SC_FIXED, 1000.0}" in _generate(d)["hil"]


@pytest.mark.parametrize("defect", ["scale", "name", "prefix"])
def test_the_generator_refuses_a_bad_description(defect):
    d = _desc()
    if defect == "scale":
        _sub(d, "bdot_k_nNms")["si"]["scale"] = "-1e9"
    elif defect == "name":
        _sub(d, "mekf_gated_max")["field"] = "rdip_min_intervals"  # two objects, one name
    else:
        _sub(d, "mekf_gated_max")["field"] = "gated_max"  # not mekf_<member>
    with pytest.raises(od_gen.OdError):
        _generate(d)


def test_constants_in_c_and_python_are_one():
    h = open(od_gen.OUT_CONSTS_H, encoding="utf-8").read()
    defs = dict(re.findall(r"#define (ADCS_\w+) (\S+)", h))
    assert float(defs["ADCS_MU_EARTH_M3_S2"]) == adcs_consts.MU_EARTH_M3_S2 == 3.986004418e14
    assert float(defs["ADCS_R_EARTH_M"]) == adcs_consts.R_EARTH_M == 6378137.0
    assert int(defs["ADCS_CYCLE_US"].rstrip("u")) == adcs_consts.CYCLE_US == adcs_od.PARAMS["cycle_us"].default
    # the flight orbit model's integer mu, as it was typed before it had a home
    assert int(defs["ADCS_MU_EARTH_KM3_S2_Q40"].rstrip("L")) == 438265820595750720
    d = copy.deepcopy(_desc())
    d["constants"]["mu_earth_m3_s2"] = 3.986004415e14
    assert "#define ADCS_MU_EARTH_M3_S2 398600441500000.0" in _generate(d)["consts_h"]
    d["constants"]["r_earth_m"] = 6378137.5
    with pytest.raises(od_gen.OdError):
        _generate(d)
