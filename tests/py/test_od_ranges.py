"""The validators' single-field ranges are the dictionary description's.

fsw/od/adcs_od.toml gives each flight parameter's min and max; the generator emits them as
OD_MIN_<NAME> / OD_MAX_<NAME> (adcs/od_gen.h) and the validators (mekf_params_validate,
rdip_params_validate, bdot_{fixed,float}_params_validate, fsw_core_config_check,
fdir_params_validate) compare with
those, keeping their cross-field rules. This test links a probe against the built flight
libraries that starts from a valid parameter set, puts each probed field at the description's
min and max (accepted) and one step outside (refused), and compares every verdict with the
TOML read by tomllib. Its negative controls compile a validator again with one generated bound
replaced by a typed literal one step off, link that object ahead of the libraries, and see the
comparison name the field.
"""
import os
import subprocess
import tomllib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIBS = [os.path.join(ROOT, "build", "host", "lib", f"libadcs_fsw_{k}.a") for k in ("fixed", "float", "common")]
CFLAGS = ["-std=c11", "-D_DEFAULT_SOURCE", "-DFSW_IGRF_DEGREE_2D=08", "-I", os.path.join(ROOT, "fsw", "include")]

# a valid set per validator: (C declaration of p, the call)
SETS = {
    "mekf": ("mekf_params_t p = mekf_params_default;", "mekf_params_validate(&p)"),
    "rdip": ("rdip_params_t p = rdip_params_default;", "rdip_params_validate(&p)"),
    "bdot_fixed": ("bdot_fixed_params_t p = {.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 100000u,"
                   " .m_max_Am2 = {3355443, 3355443, 3355443}, .b_min_nT = 1000, .dt_max_us = 1000000u};",
                   "bdot_fixed_params_validate(&p)"),
    "bdot_float": ("bdot_float_params_t p = {.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = 1e-4f,"
                   " .m_max_Am2 = {0.2f, 0.2f, 0.2f}, .b_min_nT = 1000.0f, .dt_max_us = 1000000u};",
                   "bdot_float_params_validate(&p)"),
    # a cycle at either end of its range with a deadline, quiet time and board timeout that fit it
    "fdir": ("fdir_params_t p = fdir_params_default;", "fdir_params_validate(&p)"),
    "core": ("fsw_core_config_t p; fsw_core_config_default(&p); p.deadline_us = 1u; p.quiet_us = 0u;",
             "(p.board_timeout_us = p.cycle_us, fsw_core_config_check(&p))"),
}

# (set, C member, the description's field, sides probed, step): a side is left out only where the
# validator holds the field to another field there (a cross-field rule) or the type ends at it
PROBES = [
    ("mekf", "arw_nrad_sqrt_s", "mekf_arw_nrad_sqrt_s", "lo hi", 1),
    ("mekf", "rrw_prad_s_sqrt_s", "mekf_rrw_prad_s_sqrt_s", "lo hi", 1),
    ("mekf", "att0_sigma_urad", "mekf_att0_sigma_urad", "lo hi", 1),
    ("mekf", "bias0_sigma_nrad_s", "mekf_bias0_sigma_nrad_s", "lo hi", 1),
    ("mekf", "q_period_us", "mekf_q_period_us", "lo hi", 1),
    ("mekf", "gate_nis_q16", "mekf_gate_nis_q16", "lo hi", 1),
    ("mekf", "nis_shift", "mekf_nis_shift", "lo hi", 1),
    ("mekf", "nis_div_q16", "mekf_nis_div_q16", "hi", 1),        # min: nis_max <= nis_div
    ("mekf", "conv_sigma_urad", "mekf_conv_sigma_urad", "lo", 1),  # max: conv < div
    ("mekf", "div_sigma_urad", "mekf_div_sigma_urad", "hi", 1),    # min: conv < div
    ("mekf", "gated_max", "mekf_gated_max", "lo", 1),
    ("rdip", "window_steps", "rdip_window_steps", "lo hi", 2),     # the window is even
    ("rdip", "min_intervals", "rdip_min_intervals", "lo", 1),
    ("rdip", "sigma_y_fnms", "rdip_sigma_y_fnms", "lo hi", 1),
    ("rdip", "sigma_valid_uAm2", "rdip_sigma_valid_uAm2", "lo", 1),
    ("rdip", "w_max_urad_s", "rdip_w_max_urad_s", "lo hi", 1),
    ("bdot_fixed", "k_nNms", "bdot_k_nNms", "hi", 1),              # min 0: the type ends there
    ("bdot_fixed", "tau_us", "bdot_tau_us", "hi", 1),              # min 0: the type ends there
    ("bdot_fixed", "m_max_Am2.x", "bdot_m_max_x", "lo hi", 1),
    ("bdot_fixed", "m_max_Am2.y", "bdot_m_max_y", "lo hi", 1),
    ("bdot_fixed", "m_max_Am2.z", "bdot_m_max_z", "lo hi", 1),
    ("bdot_fixed", "b_min_nT", "bdot_b_min_nT", "lo hi", 1),
    ("bdot_fixed", "deadband_nT_s", "bdot_deadband", "lo hi", 1),
    ("bdot_fixed", "dt_max_us", "bdot_dt_max_us", "lo hi", 1),
    ("bdot_float", "b_min_nT", "bdot_b_min_nT", "lo hi", 1),
    ("bdot_float", "dt_max_us", "bdot_dt_max_us", "lo hi", 1),     # [us] in both systems
    ("core", "cycle_us", "cycle_us", "lo hi", 1),
    ("fdir", "silent_n", "fdir_silent_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "stuck_n", "fdir_stuck_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "mag_norm_pct", "fdir_mag_norm_pct", "hi", 1),               # min 0: the type ends there
    ("fdir", "mag_norm_n", "fdir_mag_norm_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "nis_q16", "fdir_nis_q16", "hi", 1),               # min 0: the type ends there
    ("fdir", "nis_n", "fdir_nis_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "star_urad", "fdir_star_urad", "hi", 1),               # min 0: the type ends there
    ("fdir", "star_n", "fdir_star_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "coil_na_cm2", "fdir_coil_na_cm2", "lo hi", 1),
    ("fdir", "coil_tol_uA", "fdir_coil_tol_uA", "hi", 1),               # min 0: the type ends there
    ("fdir", "coil_pct", "fdir_coil_pct", "hi", 1),               # min 0: the type ends there
    ("fdir", "coil_n", "fdir_coil_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "recover_cycles", "fdir_recover_cycles", "lo hi", 1),
    ("fdir", "xchk_urad_s", "fdir_xchk_urad_s", "hi", 1),               # min 0: the type ends there
    ("fdir", "xchk_n", "fdir_xchk_n", "hi", 1),               # min 0: the type ends there
    ("fdir", "xchk_q0_pm", "fdir_xchk_q0_pm", "hi", 1),               # min 0: the type ends there
]

PROG = r"""
#include <stdio.h>
#include "adcs/bdot.h"
#include "adcs/fdir.h"
#include "adcs/fsw_core.h"
#include "adcs/mekf.h"
#include "adcs/rdip.h"

int main(void)
{
%CASES%
    return 0;
}
"""


def _ranges():
    """field -> (min, max) of every parameter of the description."""
    with open(os.path.join(ROOT, "fsw", "od", "adcs_od.toml"), "rb") as f:
        desc = tomllib.load(f)
    out = {}
    for o in desc["object"]:
        for s in (o.get("sub", []) if o["type"] == "RECORD" else [o]):
            if "field" in s:
                out[s["field"]] = (s["min"], s["max"])
    return out


def _cases(ranges):
    """(label, set, member, value, accepted?) of every probe."""
    out = []
    for unit, member, field, sides, step in PROBES:
        lo, hi = ranges[field]
        if "lo" in sides:
            out += [(f"{unit}.{member}={lo}", unit, member, lo, True),
                    (f"{unit}.{member}={lo - step}", unit, member, lo - step, False)]
        if "hi" in sides:
            out += [(f"{unit}.{member}={hi}", unit, member, hi, True),
                    (f"{unit}.{member}={hi + step}", unit, member, hi + step, False)]
    return out


def _build(tmp, extra_objs=()):
    missing = [p for p in LIBS if not os.path.exists(p)]
    assert not missing, f"build the flight libraries first (make): {missing}"
    lines = []
    for label, unit, member, value, _ in _cases(_ranges()):
        decl, call = SETS[unit]
        lines.append(f'    {{ {decl} p.{member} = {value}; printf("{label} %d\\n", {call} == ADCS_OK); }}')
    src, exe = tmp / "ranges.c", tmp / "ranges"
    src.write_text(PROG.replace("%CASES%", "\n".join(lines)))
    subprocess.run(["gcc", *CFLAGS, str(src), *extra_objs, *LIBS, "-lm", "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    run = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    return dict((w[0], w[1] == "1") for w in (ln.split() for ln in run.splitlines()))


def wrong(verdicts):
    """Every probe whose verdict is not the description's (empty: all agree)."""
    bad = []
    for label, _, _, _, ok in _cases(_ranges()):
        if verdicts.get(label) is not ok:
            bad.append(f"{label}: {'accepted' if verdicts.get(label) else 'refused'}, the description says "
                       f"{'accept' if ok else 'refuse'}")
    return bad


def test_validators_hold_each_field_to_the_description(tmp_path):
    verdicts = _build(tmp_path)
    assert len(verdicts) == len(_cases(_ranges())) >= 60
    assert wrong(verdicts) == []


# (source, its number-system define, the generated bound, the typed bound that replaces it, the
# probed member it must show up at); a private header is compiled through the file that includes it
INCLUDED_BY = {"fsw/ctrl/ctrl_fixed.h": "fsw/ctrl/bdot_num.c"}
CONTROLS = [
    ("fsw/est/mekf.c", None, "OD_MAX_MEKF_ARW_NRAD_SQRT_S", "999999u", "mekf.arw_nrad_sqrt_s"),
    ("fsw/est/mekf.c", None, "OD_MIN_MEKF_GATE_NIS_Q16", "65537u", "mekf.gate_nis_q16"),
    ("fsw/est/rdip.c", None, "OD_MAX_RDIP_W_MAX_URAD_S", "200001u", "rdip.w_max_urad_s"),
    ("fsw/ctrl/bdot_num.c", "ADCS_NUM_FIXED", "OD_MIN_BDOT_B_MIN_NT", "99", "bdot_fixed.b_min_nT"),
    ("fsw/ctrl/bdot_num.c", "ADCS_NUM_FLOAT", "OD_MAX_BDOT_B_MIN_NT", "20001", "bdot_float.b_min_nT"),
    ("fsw/ctrl/bdot_num.c", "ADCS_NUM_FIXED", "OD_MAX_BDOT_DT_MAX_US", "60000001u", "bdot_fixed.dt_max_us"),
    ("fsw/ctrl/bdot_num.c", "ADCS_NUM_FLOAT", "OD_MIN_BDOT_DT_MAX_US", "999u", "bdot_float.dt_max_us"),
    ("fsw/ctrl/ctrl_fixed.h", "ADCS_NUM_FIXED", "<= OD_MAX_BDOT_K_NNMS;", "<= 1073741825u;", "bdot_fixed.k_nNms"),
    ("fsw/ctrl/ctrl_fixed.h", "ADCS_NUM_FIXED", "OD_MAX_BDOT_TAU_US;", "100000001u;", "bdot_fixed.tau_us"),
    ("fsw/ctrl/ctrl_fixed.h", "ADCS_NUM_FIXED", "OD_MIN_BDOT_DEADBAND\n", "(-1)\n", "bdot_fixed.deadband_nT_s"),
    ("fsw/core/fsw_core.c", None, "OD_MIN_CYCLE_US", "10001u", "core.cycle_us"),
    ("fsw/fdir/fdir.c", None, "IN(p->xchk_n, FDIR_XCHK_N)", "in_range(p->xchk_n, 0u, 10001u)", "fdir.xchk_n"),
    ("fsw/fdir/fdir.c", None, "IN(p->recover_cycles, FDIR_RECOVER_CYCLES)",
     "in_range(p->recover_cycles, 2u, 1000000u)", "fdir.recover_cycles"),
]


@pytest.mark.parametrize("path,define,macro,typed,member", CONTROLS,
                         ids=[c[2].strip("<=;\n ") for c in CONTROLS])
def test_negative_control_a_typed_bound_that_differs_is_named(tmp_path, path, define, macro, typed, member):
    text = open(os.path.join(ROOT, path)).read()
    assert text.count(macro) == 1, (path, macro)
    (tmp_path / os.path.basename(path)).write_text(text.replace(macro, typed))
    user = INCLUDED_BY.get(path, path)  # its own includes ("x.h") are then found beside it in tmp
    src = tmp_path / os.path.basename(user)
    if user != path:
        src.write_text(open(os.path.join(ROOT, user)).read())
    obj = tmp_path / "validator.o"
    subprocess.run(["gcc", *CFLAGS, "-I", os.path.join(ROOT, os.path.dirname(path)),
                    *([f"-D{define}"] if define else []), "-c", str(src), "-o", str(obj)],
                   check=True, capture_output=True, text=True)
    bad = wrong(_build(tmp_path, [str(obj)]))
    assert bad and all(b.startswith(member + "=") for b in bad), bad
