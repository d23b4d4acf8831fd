"""Campaign files (TOML): what to run, what to disperse and how; strict validation, every error
naming its key; per-run draws from the campaign seed alone.

    [campaign]
    name = "smoke"                 # results go to build/campaign/<name>/
    scenario = "sim/scenarios/mc-1u.scn"   # the nominal run, relative to the repository root
    runs = 32                      # run ids 0 .. runs-1
    seed = 20261216                # the campaign seed: every draw of every run follows from it
    duration_s = 2400              # or orbits = 1.5 (one of the two)
    law = "adcs"                   # adcs | adcs-float | bdot | bdot-float
    mode = "sil"                   # sil (adcs-sil) | hil (a lock-step HIL session per run)
    timeout_s = 120                # a run still going after this is stopped, recorded "timeout"
    timeseries = false             # also write timeseries.parquet (plant.csv of every run)
    flight = "nominal"             # flight parameters of the nominal scenario (see below) | "truth"
    sets = { "mode.rate_enter_deg_s" = 1.0 }   # flight parameters (adcs-sil --print-params)
    faults = ["mag-silent@1500-2500"]          # fault specs (hil/fault.h)
    ideal_boards = false

    [dispersions]
    NAME = { dist = "uniform", low = L, high = H }
    NAME = { dist = "normal", mean = M, sigma = S }
    NAME = { dist = "truncated", mean = M, sigma = S, low = L, high = H }  # normal, cut to [L, H]
    attitude = { dist = "uniform_so3" }

A vector dispersion draws each component from its distribution; a parameter may then be one
number or a list of three (one per component). An angle dispersion (the misalignments) draws
the angle and turns about a direction uniform on the sphere; the initial rate draws its
magnitude and a uniform direction. The dispersions (DISPERSIONS below: name -> shape, unit,
what it sets) are applied to the nominal scenario by tools/campaign/scenario.py.

flight = "nominal": the flight software is loaded with the parameters of the nominal scenario
(inertia and the gains derived from it), as a team loads its flight model, while the plant
flies the dispersed truth; only what describes the run's time (the uplinked orbit and the onboard
Sun model's time origin est.tt0_s: task.EPOCH_PARAMS) follows the dispersed epoch.

Seeds: run i draws dispersion NAME from numpy's PCG64 seeded by SeedSequence(seed,
spawn_key=(i, crc32(NAME))), and the plant's noise seed from spawn_key (i, crc32("sim_seed")):
a run's inputs depend on the campaign seed, its id and its own entry, never on the other runs,
so `cli.py run FILE --only I` reproduces run I alone, bit for bit.
"""
import math
import os
import statistics
import tomllib
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# name: (shape, unit, what it sets). shape: scalar | vector | angle | rate | so3 | diodes (six
# independent scalars, one per sun sensor photodiode) | diode_angles (six angles, each about its
# own uniform axis)
DIODES = 6
DISPERSIONS = {
    "inertia_rel": ("vector", "-", "principal moments x (1 + d), per axis"),
    "inertia_products_kgm2": ("vector", "kg m^2", "products of inertia Ixy Ixz Iyz added in the nominal principal frame"),
    "com_offset_m": ("vector", "m", "centre of mass offset, body frame: every plate's centre of pressure moves by -d"),
    "residual_dipole_Am2": ("vector", "A m^2", "residual dipole, body frame (residual_dipole_b_Am2)"),
    "mag_bias_nT": ("vector", "nT", "magnetometer bias (board key)"),
    "mag_noise_nT": ("scalar", "nT", "magnetometer white noise, 1 sigma per sample (board key)"),
    "mag_misalign_deg": ("angle", "deg", "magnetometer misalignment angle, uniform axis (board key)"),
    "gyro_bias_rad_s": ("vector", "rad/s", "gyro turn-on bias (board key)"),
    "gyro_arw_rad_sqrt_s": ("scalar", "rad/sqrt(s)", "gyro angle random walk (board key)"),
    "gyro_misalign_deg": ("angle", "deg", "gyro misalignment angle, uniform axis (board key)"),
    "mtq_scale": ("vector", "-", "magnetorquer strength error per coil (board key)"),
    "mtq_misalign_deg": ("angle", "deg", "magnetorquer misalignment angle, uniform axis (board key)"),
    "css_scale": ("diodes", "-", "sun sensor gain error per photodiode, 0.01 = +1 % (board key; the flight keeps the board's calibration)"),
    "css_misalign_deg": ("diode_angles", "deg", "sun sensor boresight misalignment per photodiode, uniform axis each (board key; the flight keeps the board's calibration)"),
    "attitude": ("so3", "-", "initial attitude q_po, uniform on SO(3)"),
    "rate_deg_s": ("rate", "deg/s", "initial rate magnitude, uniform direction (att_w_po_p_rad_s)"),
    "epoch_offset_days": ("scalar", "day", "epoch after the nominal epoch_utc"),
    "f107_sfu": ("scalar", "sfu", "F10.7 and its 81-day mean (env_f107_sfu, env_f107a_sfu)"),
    "kp": ("scalar", "-", "geomagnetic Kp (env_kp)"),
}

DISTS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "sigma"),
    "truncated": ("mean", "sigma", "low", "high"),
    "uniform_so3": (),
}

LAWS = ("adcs", "adcs-float", "bdot", "bdot-float")


class SpecError(ValueError):
    """A campaign file that cannot run; str() starts with the key: "dispersions.kp.sigma: ..."."""

    def __init__(self, key, msg):
        super().__init__(f"{key}: {msg}")
        self.key = key


def _num(key, v, positive=False, integer=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        raise SpecError(key, f"expected {'an integer' if integer else 'a number'}, got {v!r}")
    if not math.isfinite(v):
        raise SpecError(key, f"must be finite, got {v!r}")
    if positive and not v > 0:
        raise SpecError(key, f"must be > 0, got {v!r}")
    return v


def _params(key, shape, v):
    """A distribution parameter: a number, or for a vector dispersion a list of three."""
    if shape == "vector" and isinstance(v, list):
        if len(v) != 3:
            raise SpecError(key, f"expected one number or three, got {len(v)}")
        return [float(_num(f"{key}[{i}]", x)) for i, x in enumerate(v)]
    return float(_num(key, v))


def _check_dist(key, name, shape, d):
    if not isinstance(d, dict):
        raise SpecError(key, "expected a table { dist = ..., ... }")
    dist = d.get("dist")
    if dist not in DISTS:
        raise SpecError(f"{key}.dist", f"expected one of {', '.join(DISTS)}, got {dist!r}")
    if (shape == "so3") != (dist == "uniform_so3"):
        raise SpecError(f"{key}.dist", "attitude takes uniform_so3 and only it" if shape == "so3"
                        else "uniform_so3 is for attitude only")
    want = DISTS[dist]
    for k in d:
        if k != "dist" and k not in want:
            raise SpecError(f"{key}.{k}", f"not a parameter of {dist} (it takes {', '.join(want) or 'none'})")
    out = {"dist": dist}
    for k in want:
        if k not in d:
            raise SpecError(f"{key}.{k}", f"missing ({dist} takes {', '.join(want)})")
        out[k] = _params(f"{key}.{k}", shape, d[k])
    def comp(v, i):
        return v[i] if isinstance(v, list) else v
    for i in range(3 if shape == "vector" else 1):
        if "sigma" in out and not comp(out["sigma"], i) > 0:
            raise SpecError(f"{key}.sigma", "must be > 0")
        if "low" in out and not comp(out["low"], i) < comp(out["high"], i):
            raise SpecError(f"{key}.low", "must be below high")
        if dist == "truncated":
            lo, hi, m, s = (comp(out[k], i) for k in ("low", "high", "mean", "sigma"))
            if statistics.NormalDist(m, s).cdf(hi) - statistics.NormalDist(m, s).cdf(lo) < 1e-9:
                raise SpecError(f"{key}.low", "[low, high] holds less than 1e-9 of the normal")
    if shape in ("angle", "rate", "diode_angles") and dist != "normal":
        if comp(out["low"], 0) < 0:
            raise SpecError(f"{key}.low", "an angle or a rate magnitude is >= 0")
    if shape in ("angle", "rate", "diode_angles") and dist == "normal":
        raise SpecError(f"{key}.dist", "a magnitude takes uniform or truncated (low >= 0)")
    return out


CAMPAIGN_KEYS = {
    "name": str, "scenario": str, "runs": int, "seed": int, "duration_s": float, "orbits": float,
    "law": str, "mode": str, "timeout_s": float, "timeseries": bool, "flight": str, "sets": dict,
    "faults": list, "ideal_boards": bool, "description": str,
}


def check(doc, base_dir=ROOT):
    """The validated campaign: {"campaign": {...}, "dispersions": {name: dist}}; SpecError
    naming the key otherwise."""
    if not isinstance(doc, dict):
        raise SpecError("(file)", "not a TOML table")
    for k in doc:
        if k not in ("campaign", "dispersions"):
            raise SpecError(k, "unknown section (campaign, dispersions)")
    c = doc.get("campaign")
    if not isinstance(c, dict):
        raise SpecError("campaign", "missing section")
    for k, v in c.items():
        if k not in CAMPAIGN_KEYS:
            raise SpecError(f"campaign.{k}", f"unknown key (known: {', '.join(CAMPAIGN_KEYS)})")
        t = CAMPAIGN_KEYS[k]
        ok = isinstance(v, t) and not (t is int and isinstance(v, bool))
        if t is float:
            ok = isinstance(v, (int, float)) and not isinstance(v, bool)
        if not ok:
            raise SpecError(f"campaign.{k}", f"expected {t.__name__}, got {v!r}")
    for k in ("name", "scenario", "runs", "seed"):
        if k not in c:
            raise SpecError(f"campaign.{k}", "missing key")
    out = {"name": c["name"], "runs": c["runs"], "seed": c["seed"], "law": c.get("law", "adcs"),
           "mode": c.get("mode", "sil"), "timeout_s": float(c.get("timeout_s", 600.0)),
           "timeseries": c.get("timeseries", False), "flight": c.get("flight", "nominal"),
           "ideal_boards": c.get("ideal_boards", False), "description": c.get("description", "")}
    if not out["name"] or not all(ch.isalnum() or ch in "-_." for ch in out["name"]) or out["name"][0] == ".":
        raise SpecError("campaign.name", "letters, digits, - _ . only (it names a folder)")
    if not 1 <= out["runs"] <= 1_000_000:
        raise SpecError("campaign.runs", "must be in 1 .. 1000000")
    if not 0 <= out["seed"] < 2 ** 63:
        raise SpecError("campaign.seed", "must be in 0 .. 2^63 - 1")
    scn = c["scenario"] if os.path.isabs(c["scenario"]) else os.path.join(base_dir, c["scenario"])
    if not os.path.isfile(scn):
        raise SpecError("campaign.scenario", f"no such file: {scn}")
    out["scenario"] = os.path.abspath(scn)
    if ("duration_s" in c) == ("orbits" in c):
        raise SpecError("campaign.duration_s", "give duration_s or orbits, one of the two")
    if "duration_s" in c:
        out["duration_s"] = float(_num("campaign.duration_s", c["duration_s"], positive=True))
    else:
        out["orbits"] = float(_num("campaign.orbits", c["orbits"], positive=True))
    if out["law"] not in LAWS:
        raise SpecError("campaign.law", f"expected one of {', '.join(LAWS)}, got {out['law']!r}")
    if out["mode"] not in ("sil", "hil"):
        raise SpecError("campaign.mode", f"expected sil or hil, got {out['mode']!r}")
    if out["flight"] not in ("nominal", "truth"):
        raise SpecError("campaign.flight", f"expected nominal or truth, got {out['flight']!r}")
    _num("campaign.timeout_s", out["timeout_s"], positive=True)
    out["sets"] = {}
    for k, v in c.get("sets", {}).items():
        out["sets"][k] = _num(f"campaign.sets.{k}", v)
    out["faults"] = []
    for i, f in enumerate(c.get("faults", [])):
        if not isinstance(f, str) or not f:
            raise SpecError(f"campaign.faults[{i}]", "expected a fault spec (text)")
        out["faults"].append(f)
    disp = doc.get("dispersions", {})
    if not isinstance(disp, dict):
        raise SpecError("dispersions", "expected a table")
    dd = {}
    for name, d in disp.items():
        if name not in DISPERSIONS:
            raise SpecError(f"dispersions.{name}", f"unknown dispersion (known: {', '.join(DISPERSIONS)})")
        dd[name] = _check_dist(f"dispersions.{name}", name, DISPERSIONS[name][0], d)
    return {"campaign": out, "dispersions": dd}


def load(path, base_dir=ROOT):
    """Reads and checks a campaign file (SpecError naming the key, or the TOML error's line)."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as e:
        raise SpecError("(file)", f"{path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise SpecError("(file)", f"{path}: not TOML: {e}") from None
    spec = check(doc, base_dir)
    spec["file"] = os.path.abspath(path)
    return spec


def _rng(seed, run_id, name):
    return np.random.Generator(np.random.PCG64(
        np.random.SeedSequence(seed, spawn_key=(run_id, zlib.crc32(name.encode())))))


def _one(rng, d, i=0):
    def p(k):
        v = d[k]
        return v[i] if isinstance(v, list) else v
    if d["dist"] == "uniform":
        return float(rng.uniform(p("low"), p("high")))
    if d["dist"] == "normal":
        return float(p("mean") + p("sigma") * rng.standard_normal())
    # truncated normal by the inverse CDF: one uniform draw, no rejection loop
    n = statistics.NormalDist(p("mean"), p("sigma"))
    a, b = n.cdf(p("low")), n.cdf(p("high"))
    u = float(rng.uniform(a, b))
    return min(max(n.inv_cdf(min(max(u, 1e-300), 1 - 1e-16)), p("low")), p("high"))


def _unit(rng, n):
    """A direction uniform on the sphere S^(n-1): a normalised n-dimensional Gaussian."""
    for _ in range(100):
        v = rng.standard_normal(n)
        r = float(np.linalg.norm(v))
        if r > 1e-12:
            return [float(x) / r for x in v]
    raise RuntimeError("no direction in 100 draws")  # probability 0


def sim_seed(spec, run_id):
    """The plant's noise seed of run run_id (scenario key seed), 0 .. 2^63 - 1."""
    return int(_rng(spec["campaign"]["seed"], run_id, "sim_seed").integers(0, 2 ** 63))


def draw(spec, run_id):
    """The dispersed inputs of run run_id: {name: value}; vectors as lists of three, angles
    and rates as {"angle"|"magnitude": x, "axis": [3]}, attitude as a list of four; per-photodiode
    dispersions as lists of six (numbers, or angles as above)."""
    seed = spec["campaign"]["seed"]
    out = {}
    for name, d in spec["dispersions"].items():
        shape = DISPERSIONS[name][0]
        rng = _rng(seed, run_id, name)
        if shape == "scalar":
            out[name] = _one(rng, d)
        elif shape == "vector":
            out[name] = [_one(rng, d, i) for i in range(3)]
        elif shape == "so3":
            out[name] = _unit(rng, 4)
        elif shape == "diodes":
            out[name] = [_one(rng, d) for _ in range(DIODES)]
        elif shape == "diode_angles":
            out[name] = [{"angle": _one(rng, d), "axis": _unit(rng, 3)} for _ in range(DIODES)]
        else:
            mag = _one(rng, d)
            out[name] = {"magnitude" if shape == "rate" else "angle": mag, "axis": _unit(rng, 3)}
    return out


def flat_inputs(inputs):
    """Columns of the results table: in_<name>, in_<name>_x/y/z, in_<name>_axis_x..., q0..q3."""
    row = {}
    for name, v in inputs.items():
        if isinstance(v, dict):
            k = "magnitude" if "magnitude" in v else "angle"
            row[f"in_{name}"] = v[k]
            for c, x in zip("xyz", v["axis"]):
                row[f"in_{name}_axis_{c}"] = x
        elif isinstance(v, list) and len(v) == DIODES and isinstance(v[0], dict):
            for d, a in enumerate(v):
                row[f"in_{name}_{d}"] = a["angle"]
                for c, x in zip("xyz", a["axis"]):
                    row[f"in_{name}_{d}_axis_{c}"] = x
        elif isinstance(v, list) and len(v) == DIODES:
            for d, x in enumerate(v):
                row[f"in_{name}_{d}"] = x
        elif isinstance(v, list) and len(v) == 4:
            for c, x in enumerate(v):
                row[f"in_{name}_q{c}"] = x
        elif isinstance(v, list):
            for c, x in zip("xyz", v):
                row[f"in_{name}_{c}"] = x
        else:
            row[f"in_{name}"] = v
    return row
