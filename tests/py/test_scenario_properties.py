"""The scenario parser (sim/scenario.h, sim_scenario_parse_buf) as properties (hypothesis), the C
loaded with ctypes from a shared object built here:

- drawn valid files parse to their values: the 3U preset with a drawn subset of numeric keys
  (scalars and vectors, each drawn inside its limit of sim/include/sim/scenario.h) set to drawn
  values is accepted, and each key's doubles in the parsed scenario are the drawn values exactly
  (the field of each key found by parsing two reference files that differ only in it: no C
  layout is copied here); the same values spelled otherwise (exponent form) parse to the same
  bytes;
- drawn invalid files are refused with a message naming the key and its line, the output left
  untouched: a value outside its limit, a key left out, a key given twice, an unknown key;
- any one line of the preset replaced by drawn text is refused with the key named, or accepted.

The seed is printed (ADCS_PROPERTY_SEED=N draws the same cases again; no example database),
and so is every case drawn. Negative controls: the same properties on a copy of scenario.c with
one defect (a limit loosened; a value kept in single precision) find a counterexample.
"""
import ctypes
import math
import os
import random
import re
import struct
import subprocess

import pytest
from hypothesis import find, given, seed, settings
from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCN_C = os.path.join(ROOT, "sim", "scenario", "scenario.c")
PRESET = open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn"), encoding="utf-8").read()
SEED = int(os.environ.get("ADCS_PROPERTY_SEED", random.SystemRandom().randrange(2 ** 32)))
EXAMPLES = int(os.environ.get("ADCS_PROPERTY_EXAMPLES", "300"))
print(f"test_scenario_properties: seed {SEED} (ADCS_PROPERTY_SEED={SEED} draws these cases again)")
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, database=None)
HDR = open(os.path.join(ROOT, "sim", "include", "sim", "scenario.h"), encoding="utf-8").read()


def limit(name):
    return float(re.search(rf"#define {name} ([0-9.e+-]+)", HDR).group(1))


# key -> (components, lo, hi, open interval): the limits of the scenario's key table
KEYS = {
    "mass_kg": (1, 0.0, limit("SIM_SCENARIO_MASS_MAX_KG"), "lo"),
    "drag_area_m2": (1, 0.0, limit("SIM_SCENARIO_AREA_MAX_M2"), ""),
    "mag_noise_nT": (1, 0.0, limit("SIM_SCENARIO_MAG_NOISE_MAX_NT"), ""),
    "gyro_arw_rad_sqrt_s": (1, 0.0, limit("SIM_SCENARIO_GYRO_ARW_MAX"), ""),
    "mag_bias_nT": (3, -limit("SIM_SCENARIO_MAG_BIAS_MAX_NT"), limit("SIM_SCENARIO_MAG_BIAS_MAX_NT"), ""),
    "gyro_bias_rad_s": (3, -limit("SIM_SCENARIO_GYRO_BIAS_MAX_RAD_S"), limit("SIM_SCENARIO_GYRO_BIAS_MAX_RAD_S"), ""),
    "mtq_scale": (3, -limit("SIM_SCENARIO_MTQ_SCALE_MAX"), limit("SIM_SCENARIO_MTQ_SCALE_MAX"), "both"),
}
REQUIRED = [m.group(1) for m in re.finditer(r"^(\w+)\s*=", PRESET, re.M) if m.group(1) not in ("plate", "css_albedo")]  # css_albedo: optional


class Parser:
    def __init__(self, tmp, name, mutate=None):
        src = SCN_C
        if mutate is not None:
            old, new = mutate
            text = open(SCN_C, encoding="utf-8").read()
            assert text.count(old) == 1, old
            src = os.path.join(tmp, "scenario.c")
            open(src, "w", encoding="utf-8").write(text.replace(old, new))
        probe = os.path.join(tmp, "probe.c")
        open(probe, "w").write('#include "sim/scenario.h"\nsize_t scn_size(void);\n'
                               "size_t scn_size(void) { return sizeof(sim_scenario_t); }\n")
        so = os.path.join(tmp, f"lib{name}.so")
        sim = os.path.join(ROOT, "sim")
        subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-D_DEFAULT_SOURCE", "-I", os.path.join(ROOT, "fsw", "include"),
                        "-I", os.path.join(sim, "include"), src, os.path.join(sim, "cli", "cli.c"),
                        os.path.join(sim, "time", "time.c"), os.path.join(sim, "igrf", "igrf.c"),
                        os.path.join(sim, "igrf", "igrf_tab_double.c"), os.path.join(sim, "orbit", "orbit.c"),
                        os.path.join(sim, "math", "quat.c"), probe, "-o", so, "-lerfa", "-lm"], check=True)
        self.lib = ctypes.CDLL(so)
        self.lib.scn_size.restype = ctypes.c_size_t
        self.size = self.lib.scn_size()
        self.lib.sim_scenario_parse_buf.restype = ctypes.c_int
        self.lib.sim_scenario_parse_buf.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t,
                                                    ctypes.c_char_p, ctypes.c_size_t]

    def parse(self, text):
        """(status, the scenario's bytes, the message); the buffer starts as 0xA5 bytes."""
        sc = ctypes.create_string_buffer(b"\xa5" * self.size, self.size)
        err = ctypes.create_string_buffer(256)
        data = text.encode()
        rc = self.lib.sim_scenario_parse_buf(sc, data, len(data), err, 256)
        return rc, sc.raw, err.value.decode(errors="replace")


def with_keys(sets, spell=repr):
    """The preset with the keys of sets replaced (or appended, for the optional board keys)."""
    text = PRESET
    for k, vals in sets.items():
        line = f"{k} = " + " ".join(spell(v) for v in vals)
        text, n = re.subn(rf"^{k}\s*=.*$", line, text, flags=re.M)
        if n == 0:
            text += "\n" + line + "\n"
    return text


def offset_of(p, key):
    """Where the parser stores key's doubles: the offset at which two reference files that
    differ only in key hold their two values."""
    n, lo, hi, _ = KEYS[key]
    # inside the limits, exact in binary (so in float too)
    a = [lo + (hi - lo) * (0.25 + 0.125 * i) for i in range(n)]
    b = [lo + (hi - lo) * (0.5 + 0.125 * i) for i in range(n)]
    ra, sa, ea = p.parse(with_keys({key: a}))
    rb, sb, eb = p.parse(with_keys({key: b}))
    assert ra == 0 and rb == 0, (ea, eb)
    fmt = f"<{n}d"
    offs = [o for o in range(0, p.size - 8 * n + 1, 8)
            if list(struct.unpack_from(fmt, sa, o)) == a and list(struct.unpack_from(fmt, sb, o)) == b]
    assert len(offs) == 1, f"{key}: stored at {offs}"
    return offs[0]


@pytest.fixture(scope="module")
def parser(tmp_path_factory):
    p = Parser(str(tmp_path_factory.mktemp("scn")), "scn")
    p.offsets = {k: offset_of(p, k) for k in KEYS}
    return p


def value(draw, key):
    n, lo, hi, open_ = KEYS[key]
    return [draw(st.floats(lo, hi, exclude_min=open_ in ("lo", "both"), exclude_max=open_ == "both",
                           allow_subnormal=False)) for _ in range(n)]


@st.composite
def valid_sets(draw):
    keys = draw(st.lists(st.sampled_from(sorted(KEYS)), min_size=1, max_size=4, unique=True))
    return {k: value(draw, k) for k in keys}


def valid_problem(p, sets):
    rc, raw, err = p.parse(with_keys(sets))
    print("  valid:", sets, "->", "ok" if rc == 0 else err)
    if rc != 0:
        return f"refused (seed {SEED}): {err}"
    for k, vals in sets.items():
        got = list(struct.unpack_from(f"<{len(vals)}d", raw, p.offsets[k]))
        if got != vals:
            return f"{k}: parsed {got}, written {vals} (seed {SEED})"
    rc2, raw2, err2 = p.parse(with_keys(sets, spell=lambda v: f"{v:.17e}"))
    if rc2 != 0 or raw2 != raw:
        return f"the exponent spelling parses otherwise (seed {SEED}): {err2}"
    return None


@seed(SEED)
@SETTINGS
@given(sets=valid_sets())
def test_a_drawn_valid_file_parses_to_its_values(parser, sets):
    p = valid_problem(parser, sets)
    assert p is None, p


def test_the_value_property_catches_a_value_stored_in_single_precision(tmp_path):
    """The defect: the magnetometer noise stored through a float (what a float field, or a
    parser reading with strtof, would do): the property finds a value it does not keep."""
    p = Parser(str(tmp_path), "rounded",
               ("b->mag_noise_nT = v[KEY_BK0 + SIM_BK_MAG_NOISE].num[0];",
                "b->mag_noise_nT = (float)v[KEY_BK0 + SIM_BK_MAG_NOISE].num[0];"))
    p.offsets = {"mag_noise_nT": offset_of(p, "mag_noise_nT")}
    bad = find(st.builds(lambda v: {"mag_noise_nT": [v]}, st.floats(0.0, 1000.0, allow_subnormal=False)),
               lambda s: valid_problem(p, s) is not None,
               settings=settings(max_examples=200, database=None, deadline=None))
    print("negative control, single precision:", bad)


# ---- refusals ----

@st.composite
def invalid_files(draw):
    kind = draw(st.sampled_from(["outside", "missing", "twice", "unknown"]))
    if kind == "outside":
        key = draw(st.sampled_from(sorted(KEYS)))
        n, lo, hi, open_ = KEYS[key]
        vals = value(draw, key)
        i = draw(st.integers(0, n - 1))
        span = hi - lo
        d = draw(st.floats(1e-9, 10.0)) * span
        below = draw(st.booleans())
        if below:
            vals[i] = lo - d if open_ not in ("lo", "both") or draw(st.booleans()) else lo
        else:
            vals[i] = hi + d if open_ != "both" or draw(st.booleans()) else hi
        return kind, key, with_keys({key: vals})
    if kind == "missing":
        key = draw(st.sampled_from(REQUIRED))
        return kind, key, re.sub(rf"^{key}\s*=.*$", "", PRESET, count=1, flags=re.M)
    if kind == "twice":
        key = draw(st.sampled_from(REQUIRED + sorted(k for k in KEYS if k not in REQUIRED)))
        text = with_keys({key: value(draw, key)}) if key in KEYS else PRESET
        line = re.search(rf"^{key}\s*=.*$", text, re.M).group(0)
        return kind, key, text + "\n" + line + "\n"
    # no key of the table starts with "x_"
    key = "x_" + draw(st.text("abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=20))
    return kind, key, PRESET + f"\n{key} = 1\n"


def refusal_problem(p, case):
    kind, key, text = case
    rc, raw, err = p.parse(text)
    print(f"  {kind} {key}: ->", err or "accepted")
    if rc == 0:
        return f"{kind} {key}: accepted (seed {SEED})"
    if raw != b"\xa5" * p.size:
        return f"{kind} {key}: the output was written (seed {SEED})"
    if not re.match(rf"(line \d+: )?{re.escape(key)}: ", err):
        return f"{kind} {key}: the message does not name the key (seed {SEED}): {err}"
    return None


@seed(SEED)
@SETTINGS
@given(case=invalid_files())
def test_a_drawn_invalid_file_is_refused_naming_the_key(parser, case):
    p = refusal_problem(parser, case)
    assert p is None, p


def test_the_refusal_property_catches_a_loosened_limit(tmp_path):
    """The defect: the magnetometer noise limit checked with <= 2 x its value."""
    p = Parser(str(tmp_path), "loose",
               ("b->mag_noise_nT <= SIM_SCENARIO_MAG_NOISE_MAX_NT)", "b->mag_noise_nT <= 2 * SIM_SCENARIO_MAG_NOISE_MAX_NT)"))
    bad = find(invalid_files().filter(lambda c: c[0] == "outside" and c[1] == "mag_noise_nT"),
               lambda c: refusal_problem(p, c) is not None,
               settings=settings(max_examples=300, database=None, deadline=None))
    print("negative control, loosened limit:", bad[:2])


@seed(SEED)
@SETTINGS
@given(i=st.integers(0, len(PRESET.splitlines()) - 1),
       text=st.text(st.characters(min_codepoint=32, max_codepoint=126), max_size=60))
def test_any_line_replaced_is_refused_naming_a_key_or_accepted(parser, i, text):
    lines = PRESET.splitlines()
    lines[i] = text
    rc, raw, err = parser.parse("\n".join(lines) + "\n")
    if rc != 0:
        assert raw == b"\xa5" * parser.size, f"seed {SEED}: written on a refusal"
        assert re.match(r"line \d+: \S", err) or re.match(r"\w+: ", err), f"seed {SEED}: {err!r}"
