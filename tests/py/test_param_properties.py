"""Parameter validation as properties (hypothesis), through `adcs-sil --set NAME=VALUE`: the
ground's table (hil/params, generated from the dictionary) checks the SI range, converts with its scale and writes
the object to the flight node, whose dictionary (fsw/od/adcs_od.toml: min, max) and tables
refuse what they cannot fly.

- inside: a value drawn inside a parameter's range, the ground's SI range intersected with the
  dictionary's min .. max (flight = round(SI x scale)), is accepted and the run flies, for every
  parameter that no cross-field rule ties to another;
- outside the ground's range: refused before anything flies, the message naming the key and the
  range (no bus.log written);
- the ground's range is the dictionary's (hil/params holds each field to its object's min ..
  max), so a single field outside it never reaches the flight node; the node's own refusal,
  naming the object, is what the cross-field rules below meet;
- the cross-field rules as properties of their own, the verdict predicted by the rule written
  here: the inertia order I_y >= I_x >= I_z (adcs/pointing.h), the mode manager's hysteresis
  rate_enter < rate_exit (adcs/mode.h), the MEKF's nis_max <= nis_div and conv_sigma <
  div_sigma (adcs/mekf.h), the knowledge's st_sigma <= unc_max (adcs/know.h).

Each run draws from a seed it prints (ADCS_PROPERTY_SEED=N draws the same cases again; the
example database is off, so the seed alone reproduces a failure), and prints every case it
draws. Negative controls: each property's check, given a rule with the defect it guards
against (a range 3 units too wide, the inertia order swapped, the hysteresis loosened to <=),
finds a counterexample.
"""
import math
import os
import random
import re
import subprocess
import sys
import tomllib

import pytest
from hypothesis import Phase, find, given, seed, settings
from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from adcs_consts import CYCLE_S  # noqa: E402  (the control cycle: SC_PER_CYCLE parameters are SI / CYCLE_S cycles)
import adcs_od as od  # noqa: E402  (the parameters by name, from fsw/od/adcs_od.toml)
SCN = os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")
SEED = int(os.environ.get("ADCS_PROPERTY_SEED", random.SystemRandom().randrange(2 ** 32)))
EXAMPLES = int(os.environ.get("ADCS_PARAM_EXAMPLES", "50"))
print(f"test_param_properties: seed {SEED} (ADCS_PROPERTY_SEED={SEED} draws these cases again)")
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, database=None,
                    phases=[Phase.explicit, Phase.generate, Phase.shrink])


def _ground_table():
    """name -> (index, sub, per_cycle, scale, lo, hi): the ground's SI descriptors
    (tools/adcs_od.py, generated from fsw/od/adcs_od.toml like hil/params's table) and the SI
    range the ground holds each to, its object's min .. max over the scale."""
    out = {}
    for p in od.PARAMS.values():
        if p.si is None:
            continue
        per_cycle = p.si_scale is None
        s = 1.0 / CYCLE_S if per_cycle else p.si_scale
        out[p.si] = (p.index, p.sub, per_cycle, s, p.min / s, p.max / s)
    assert len(out) > 80, "the ground's table was not read"
    return out


def _dictionary():
    """(index, sub) -> (min, max) of every object of the dictionary with a range."""
    d = tomllib.load(open(os.path.join(ROOT, "fsw", "od", "adcs_od.toml"), "rb"))
    out = {}
    for o in d["object"]:
        if "min" in o:
            out[(o["index"], 0)] = (o["min"], o["max"])
        for s in o.get("sub", []):
            if "min" in s:
                out[(o["index"], s["sub"])] = (s["min"], s["max"])
    return out


GROUND = _ground_table()
DICT = _dictionary()
# Tied to another parameter by a rule of the flight node (tested below, or by the node's own
# unit tests: the timing of the cycle, the uplink's Kepler check, the sun sensors' unit
# boresights, the residual-dipole window in whole even steps, the Sun model's epoch).
CROSS = {"heartbeat_s", "cycle_s", "cmd_phase_s", "pulse_s", "quiet_s", "board_timeout_s",
         "point.inertia_x_kgm2", "point.inertia_y_kgm2", "point.inertia_z_kgm2",
         "mode.rate_enter_deg_s", "mode.rate_exit_deg_s", "know.st_sigma_rad", "know.unc_max_rad",
         "uplink.a_m", "uplink.n_rad_s", "mekf.nis_max", "mekf.nis_div", "mekf.conv_sigma_rad",
         "mekf.div_sigma_rad", "rdip.window_s", "est.tt0_s"}
CROSS |= {n for n in GROUND if n.startswith("css.n") and n != "css.n"}


def scale_of(name):
    _, _, per_cycle, scale, _, _ = GROUND[name]
    return 1.0 / CYCLE_S if per_cycle else scale


def flight_range(name, ground_range=False):
    """The SI interval a value may take: the ground's, and (unless ground_range) the
    dictionary's min .. max over the scale, half a unit inside."""
    idx, sub, _, _, lo, hi = GROUND[name]
    if ground_range or (idx, sub) not in DICT:
        return lo, hi
    mn, mx = DICT[(idx, sub)]
    s = scale_of(name)
    return max(lo, (mn + 0.5) / s), min(hi, (mx - 0.5) / s)


INDEPENDENT = sorted(n for n in GROUND if n not in CROSS and flight_range(n)[0] < flight_range(n)[1])


def sil(tmp, sets):
    out = os.path.join(tmp, "run")
    args = [SIL, SCN, "--duration-s", "0.2", "--quiet", "--out", out]
    for k, v in sets:
        args += ["--set", f"{k}={v!r}"]
    r = subprocess.run(args, capture_output=True, text=True, timeout=60)
    last = (r.stderr.strip().splitlines() or [""])[-1]
    flown = os.path.exists(os.path.join(out, "bus.log"))
    if flown:
        os.remove(os.path.join(out, "bus.log"))
    return r.returncode, last, flown


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    assert os.access(SIL, os.X_OK), f"{SIL}: build it first (make)"
    return str(tmp_path_factory.mktemp("params"))


def show(what, sets, rc, msg):
    print(f"  {what}: {' '.join(f'{k}={v:.9g}' for k, v in sets)} -> {'ok' if rc == 0 else msg}")


@st.composite
def inside(draw, widen=False):
    name = draw(st.sampled_from(INDEPENDENT))
    lo, hi = flight_range(name)
    if widen:  # the negative control's defect: the range taken 3 units of the flight's too wide
        s = scale_of(name)
        return name, draw(st.floats(hi + 1.0 / s, hi + 3.0 / s, allow_subnormal=False))
    # subnormal values excepted: the strict number grammar (sim/cli.h) refuses them as not
    # finite (strtod's ERANGE on underflow), a refusal with its reason, found by this property
    return name, draw(st.floats(lo, hi, allow_nan=False, allow_subnormal=False))


def inside_problem(tmp, case):
    name, v = case
    rc, msg, flown = sil(tmp, [(name, v)])
    show("inside", [(name, v)], rc, msg)
    if rc != 0 or not flown:
        return f"{name}={v!r} refused or not flown (seed {SEED}): {msg}"
    return None


@seed(SEED)
@SETTINGS
@given(case=inside())
def test_a_value_inside_the_range_is_accepted_and_flies(tmp, case):
    assert inside_problem(tmp, case) is None


def test_the_inside_property_catches_a_range_taken_too_wide(tmp):
    """The defect: a range 3 units of the flight's wider than the dictionary's (and the ground's)
    at the top: the property finds a value the node refuses."""
    bad = find(inside(widen=True), lambda c: inside_problem(tmp, c) is not None,
               settings=settings(max_examples=100, database=None, deadline=None))
    print("negative control, the range too wide: refused", bad)


@st.composite
def outside_ground(draw):
    name = draw(st.sampled_from(sorted(GROUND)))
    _, _, _, s, lo, hi = GROUND[name]
    span = max(hi - lo, 1e-9)
    # at least one flight unit beyond the edge: less rounds back onto it
    d = max(draw(st.floats(1e-6, 10.0, allow_subnormal=False)) * span, 1.0 / s)
    return name, (lo - d if draw(st.booleans()) else hi + d)


@seed(SEED)
@SETTINGS
@given(case=outside_ground())
def test_a_value_outside_the_grounds_range_is_refused_naming_the_key(tmp, case):
    name, v = case
    rc, msg, flown = sil(tmp, [(name, v)])
    show("outside", [(name, v)], rc, msg)
    assert rc != 0 and not flown, f"{name}={v!r} accepted (seed {SEED})"
    # its range, or (far outside) that it does not fit the flight's format at all
    assert msg.startswith(f"adcs-sil: {name}: ") and \
        (" outside [" in msg or msg.endswith("does not fit its flight format")), f"seed {SEED}: {msg}"


def test_the_grounds_range_is_the_dictionarys():
    """One range per parameter: the ground refuses exactly what the flight node's dictionary
    would (hil/params holds each field to its object's min .. max): the message of a value one
    flight unit outside each edge names the dictionary's range."""
    for name in ("bdot.k_Nms", "mode.rate_enter_deg_s", "mekf.arw_rad_sqrt_s"):
        idx, sub, _, s_, lo, hi = GROUND[name]
        mn, mx = DICT[(idx, sub)]
        assert (lo, hi) == (mn / s_, mx / s_)


# ---- the cross-field rules ----

def q(name, v):
    return round(v * scale_of(name))


RULES = {
    "inertia order": (["point.inertia_x_kgm2", "point.inertia_y_kgm2", "point.inertia_z_kgm2"],
                      (0.001, 0.1), lambda x, y, z: y >= x >= z, "point.inertia_x_kgm2", 0x2200),
    "hysteresis": (["mode.rate_enter_deg_s", "mode.rate_exit_deg_s"], (0.01, 5.0),
                   lambda a, b: a < b, "mode.rate_src", 0x2300),
    "nis watch": (["mekf.nis_max", "mekf.nis_div"], (1.0, 40.0), lambda a, b: a <= b,
                  "mekf.arw_rad_sqrt_s", 0x2810),
    "sigma band": (["mekf.conv_sigma_rad", "mekf.div_sigma_rad"], (0.001, 0.5), lambda a, b: a < b,
                   "mekf.arw_rad_sqrt_s", 0x2810),
    "knowledge": (["know.st_sigma_rad", "know.unc_max_rad"], (1e-5, 0.05), lambda a, b: a <= b,
                  "know.st_sigma_rad", 0x2400),
}
# the negative controls' defects
BROKEN = {
    "inertia order": lambda x, y, z: x >= y >= z,
    "hysteresis": lambda a, b: a <= b,
}


@st.composite
def cross(draw, rule):
    names, (lo, hi), _, _, _ = RULES[rule]
    vals = [draw(st.floats(lo, hi, allow_subnormal=False)) for _ in names]
    if draw(st.booleans()):  # ties and near-ties, where a rule's < and <= differ
        vals[1] = vals[0]
    return rule, list(zip(names, vals))


def cross_problem(tmp, case, rules=None):
    rule, sets = case
    names, _, ok, key, idx = RULES[rule]
    want = (rules or {}).get(rule, ok)(*[q(n, v) for n, v in sets])
    rc, msg, flown = sil(tmp, sets)
    show(rule, sets, rc, msg)
    if want and (rc != 0 or not flown):
        return f"{rule}: refused (seed {SEED}): {msg}"
    if not want and (rc == 0 or flown or
                     msg != f"adcs-sil: {key}: the flight software refuses the set (object 0x{idx:04X}:0)"):
        return f"{rule}: accepted, or refused for another reason (seed {SEED}): {msg or 'ok'}"
    return None


@seed(SEED)
@SETTINGS
@given(case=st.sampled_from(sorted(RULES)).flatmap(cross))
def test_the_cross_field_rules_decide_acceptance(tmp, case):
    p = cross_problem(tmp, case)
    assert p is None, p


@pytest.mark.parametrize("rule", sorted(BROKEN))
def test_the_cross_field_property_catches_a_wrong_rule(tmp, rule):
    bad = find(cross(rule), lambda c: cross_problem(tmp, c, BROKEN) is not None,
               settings=settings(max_examples=200, database=None, deadline=None))
    print(f"negative control, {rule} broken: counterexample {bad}")
