"""Drawn scenarios for the HIL = SIL and PIL = SIL properties (tests/py/test_hil_equals_sil.py,
tests/py/test_pil.py, `make hil-soak`): a seeded generator whose batch provably covers the space.

One seed draws the whole batch (random.Random(seed)); ADCS_DRAW_SEED=N draws the batch of seed N
again, otherwise every run draws a fresh seed, printed with the cases and named in every failure
message. A batch is stratified so that it covers by construction, and `coverage` checks that it
did (the tests assert it, so that a change of the generator that loses a cell fails):

- every cell of law (B-dot, ADCS) x number system (fixed, float) x knowledge (star tracker,
  MEKF) x sun sensors' albedo (off, on) x logger (canlog, candump): the cells in a shuffled
  order, case n taking cell n mod 32 (a batch of at least 32 holds each);
- every fault kind of the grammar (hil/fault/fault.c's table, read from the source, so that a
  new kind is in the coverage at once) that leaves a session valid: a case each, the rest drawn
  with or without a fault. `time-drop` is the exception: its dropped ticks are lock-step misses,
  a session that is not ok by design (tests/py/test_hil.py holds that verdict);
- orbits across the mean altitude 350-1200 km, inclination 0-180 deg and eccentricity 0-0.05,
  each a Latin hypercube over the batch (every n-th of each range holds a case); the perigee
  stays above 250 km, so an eccentric orbit is paired with an altitude that allows it;
- a few ADCS cases of `long_s` (>= 300 s) released below the mode manager's entry rate, which
  must reach POINTING (the tests assert it from the flight telemetry).

The flight software's domain is part of the draw: the principal moments satisfy the triangle
inequality and the project's axis convention I_y >= I_x >= I_z, which the pointing law's
validation (fsw/ctrl/pointing_num.c) holds for the whole parameter set, whatever law flies (a
B-dot session with I_x > I_y is refused too); `inertia_out_of_domain` draws the other orders,
a property of its own. Moments 0.002-2 kg m^2 lie well inside the dictionary's 1e-6-2047
(hil/params/params.c).
"""

import itertools
import math
import os
import sys
import random
import re
import secrets
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
import scenario_file  # noqa: E402  (the one reader of scenario files)
TEMPLATE = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from adcs_consts import R_EARTH_M as R_E  # noqa: E402  (fsw/od/adcs_od.toml [constants])

ALT_KM = (350.0, 1200.0)
INC_DEG = (0.0, 180.0)
ECC = (0.0, 0.05)
PERIGEE_MIN_M = 250e3
LAWS, NUMS, KNOWLEDGE, ALBEDO, LOGGERS = ("bdot", "adcs"), ("fixed", "float"), \
    ("tracker", "mekf"), (False, True), ("canlog", "candump")
CELLS = list(itertools.product(LAWS, NUMS, KNOWLEDGE, ALBEDO, LOGGERS))
# kinds that end a session not ok whatever their arguments, and why
NOT_VALID = {"time-drop": "its dropped harness ticks are lock-step misses: not ok by design"}
# the mode manager's entry rate into POINTING is 0.5 deg/s held 60 s (the dictionary's
# mode.rate_enter_deg_s, mode.enter_dwell_s): a long case starts below it
LONG_RATE_DEG_S = 0.4


def fault_kinds(path=os.path.join(ROOT, "hil", "fault", "fault.c")) -> list:
    """The kinds of the fault grammar, from the parser's table in the source."""
    with open(path, encoding="utf-8") as f:
        src = f.read()
    table = src[src.index("} kinds[] = {"):src.index("#define N_KINDS")]
    kinds = re.findall(r'\{"([a-z-]+)", HIL_FAULT_[A-Z_]+, A_[A-Z_]+\}', table)
    assert kinds, "no fault kinds found in hil/fault/fault.c"
    return kinds


def valid_fault_kinds() -> list:
    return [k for k in fault_kinds() if k not in NOT_VALID]


def _dbc():
    return icd.db()


def board_frames() -> tuple:
    """(periodic frames of the plant's boards, identifiers the ICD does not use): the former
    are what drop/dup/corrupt/delay act on within a run (the others, emergencies and
    configuration replies, come at the start or never), the latter a babbler's (a babbler on a
    flight frame, SYNC or NMT would be a foreign node: tests/py/test_hil.py)."""
    db = _dbc()
    periodic = sorted(m.frame_id for m in db.messages
                      if set(m.senders) & {"MAG", "MTQ", "ASB", "CSS"} and m.cycle_time)
    used = {m.frame_id for m in db.messages}
    free = [i for i in range(0x001, 0x7FF) if i not in used]  # 0x7FF: the logger's marker
    return periodic, free


def seed_from_env(var="ADCS_DRAW_SEED") -> int:
    v = os.environ.get(var)
    return int(v, 0) if v else secrets.randbelow(2 ** 32)


def _lhs(rng, n, lo, hi):
    """n values, one in each n-th of [lo, hi], in random order."""
    v = [lo + (hi - lo) * (k + rng.random()) / n for k in range(n)]
    rng.shuffle(v)
    return v


def alt_min_km(e):
    """The lowest mean altitude whose perigee is above PERIGEE_MIN_M at eccentricity e."""
    return max(ALT_KM[0], ((R_E + PERIGEE_MIN_M) / (1.0 - e) - R_E) / 1e3)


def _orbits(rng, n):
    """Latin hypercube over altitude, inclination, eccentricity; each eccentricity (most
    constrained first) takes a random altitude of those that keep its perigee above 250 km."""
    alts, incs = _lhs(rng, n, *ALT_KM), _lhs(rng, n, *INC_DEG)
    eccs = _lhs(rng, n, *ECC)
    order = sorted(range(n), key=lambda k: -eccs[k])
    pool, alt_of = list(alts), [0.0] * n
    for k in order:
        ok = [a for a in pool if a >= alt_min_km(eccs[k])]
        a = rng.choice(ok)  # nested feasible sets: the most constrained first never runs dry
        pool.remove(a)
        alt_of[k] = a
    return [(alt_of[k], incs[k], eccs[k]) for k in range(n)]


def _triangle(rng):
    """Three moments 0.002-2 kg m^2 satisfying the triangle inequality, sorted descending."""
    while True:
        x = sorted((math.exp(rng.uniform(math.log(0.002), math.log(2.0))) for _ in range(3)),
                   reverse=True)
        if x[0] <= (x[1] + x[2]) * 0.9999 and x[0] > x[1] * 1.0001 > x[2] * 1.0002:
            return x


def inertia(rng):
    """inertia_p_kgm2 (I_x I_y I_z) inside the flight software's domain: I_y >= I_x >= I_z."""
    big, mid, small = _triangle(rng)
    return [mid, big, small]


def inertia_out_of_domain(rng):
    """Moments the ADCS law refuses: a physical body (triangle inequality) whose y axis is not
    the major one, or whose x axis is not the intermediate one."""
    big, mid, small = _triangle(rng)
    return rng.choice([[big, mid, small], [small, big, mid], [big, small, mid],
                       [mid, small, big], [small, mid, big]])


def _unit(rng, n):
    while True:
        v = [rng.gauss(0.0, 1.0) for _ in range(n)]
        r = math.sqrt(sum(x * x for x in v))
        if r > 1e-6:
            return [x / r for x in v]


def _fault(rng, kind, dur, periodic, free):
    """A spec of the kind with drawn arguments and a window inside the run."""
    arg = {"drop": lambda: f":0x{rng.choice(periodic):03X}",
           "dup": lambda: f":0x{rng.choice(periodic):03X}",
           "corrupt": lambda: f":0x{rng.choice(periodic):03X}",
           "delay": lambda: f":0x{rng.choice(periodic):03X}:"
                            f"{round(math.exp(rng.uniform(0.0, math.log(1e6))))}",
           "coil-dead": lambda: f":{rng.randrange(3)}",
           "babble": lambda: f":0x{rng.choice(free):03X}:"
                             f"{round(math.exp(rng.uniform(math.log(300), math.log(1e6))))}",
           "busoff": lambda: f":{rng.choice(['mag', 'mtq', 'asb'])}",
           # the sensor and coil faults fault management handles (fsw/fdir/README.md)
           "mag-bias": lambda: f":{rng.randrange(3)}:{rng.uniform(-5000.0, 5000.0):.0f}",
           "mag-scale": lambda: f":{rng.randrange(3)}:{rng.uniform(0.5, 1.5):.3f}",
           "mag-stuck-axis": lambda: f":{rng.randrange(3)}",
           "gyro-bias": lambda: f":{rng.randrange(3)}:{rng.uniform(-0.02, 0.02):.4f}",
           "gyro-stuck-axis": lambda: f":{rng.randrange(3)}",
           "quat-wrong": lambda: f":{rng.randrange(3)}:{rng.uniform(-0.5, 0.5):.3f}",
           "coil-stuck": lambda: f":{rng.randrange(3)}:{rng.uniform(-0.2, 0.2):.3f}",
           }.get(kind, lambda: "")()
    # a window of at least 2 s, so that the 1 s status and heartbeat frames fall in it; a
    # babbler at most 3 s (thousands of frames), the others open-ended or closed
    t0 = round(rng.uniform(1.0, dur - 2.5), 3)
    if kind == "babble" or rng.random() < 0.5:
        t1 = round(rng.uniform(t0 + 2.0, min(dur, t0 + (3.0 if kind == "babble" else dur))), 3)
        return f"{kind}{arg}@{t0:g}-{t1:g}"
    return f"{kind}{arg}@{t0:g}-"


FACTORS = ("law", "num", "knowledge", "albedo", "logger")


def _cells(laws, nums, factors):
    """The distinct cells over the factors named (the others are drawn per case)."""
    idx = [FACTORS.index(f) for f in factors]
    return sorted({tuple(c[i] for i in idx) for c in CELLS if c[0] in laws and c[1] in nums},
                  key=str)


def draw_batch(seed, n, *, laws=LAWS, nums=NUMS, n_long=3, long_s=300.0, short_s=(10.0, 20.0),
               faults=True, max_rate_deg_s=15.0, factors=FACTORS, fault_exclude=()):
    """n cases drawn from seed: dicts of scenario keys (write_scenario) and, under '_' keys,
    the run's law, number system, knowledge, albedo, logger, duration and faults. The cells of
    the factors named are stratified (case n the n-th of a shuffled list); the other factors are
    drawn freely. fault_exclude: fault kinds this flight node cannot take (named with the reason
    where the caller passes them)."""
    rng = random.Random(seed)
    cells = _cells(laws, nums, factors)
    rng.shuffle(cells)
    orbits = _orbits(rng, n)
    periodic, free = board_frames()
    cases = []
    for k in range(n):
        cell = dict(zip(factors, cells[k % len(cells)]))
        pick = {"law": laws, "num": nums, "knowledge": KNOWLEDGE, "albedo": ALBEDO,
                "logger": LOGGERS}
        law, num, know, albedo, logger = (cell[f] if f in cell else rng.choice(pick[f])
                                          for f in FACTORS)
        cases.append({"_law": law, "_num": num, "_knowledge": know, "_albedo": albedo,
                      "_logger": logger})
    # the long cases fly the star tracker: with the MEKF, POINTING waits for the filter's
    # convergence, which needs the Sun (measured: 71 s in sunlight, about 1,000 s from an
    # eclipse), so 300 s does not always reach it
    adcs = [k for k in range(n) if cases[k]["_law"] == "adcs" and cases[k]["_knowledge"] == "tracker"]
    long_idx = set(rng.sample(adcs, min(n_long, len(adcs))))
    kinds = [k for k in valid_fault_kinds() if k not in fault_exclude] if faults else []
    rng.shuffle(kinds)
    short = [k for k in range(n) if k not in long_idx]
    rng.shuffle(short)
    fault_of = {k: kind for k, kind in zip(short, kinds)}
    for k in short[len(kinds):]:
        if faults and rng.random() < 0.5:
            fault_of[k] = rng.choice([x for x in valid_fault_kinds() if x not in fault_exclude])
    for k, c in enumerate(cases):
        alt_km, inc, ecc = orbits[k]
        long_case = k in long_idx
        dur = long_s if long_case else round(rng.uniform(*short_s), 1)
        q = _unit(rng, 4)
        w = math.radians(rng.uniform(0.0, LONG_RATE_DEG_S if long_case else max_rate_deg_s))
        wd = _unit(rng, 3)
        c.update({
            "inertia_p_kgm2": " ".join(f"{x:.6g}" for x in inertia(rng)),
            "orbit_a_m": f"{R_E + alt_km * 1e3:.1f}",
            "orbit_e": f"{ecc:.5f}",
            "orbit_i_deg": f"{inc:.4f}",
            "orbit_raan_deg": f"{rng.uniform(0.0, 360.0):.4f}",
            "orbit_argp_deg": f"{rng.uniform(0.0, 360.0):.4f}",
            "orbit_nu_deg": f"{rng.uniform(0.0, 360.0):.4f}",
            "att_q_po": " ".join(f"{x:.9f}" for x in q),
            "att_w_po_p_rad_s": " ".join(f"{w * x:.9f}" for x in wd),
            "epoch_utc": f"{rng.randint(2025, 2029)}-{rng.randint(1, 12):02d}-"
                         f"{rng.randint(1, 28):02d}T{rng.randint(0, 23):02d}:"
                         f"{rng.randint(0, 59):02d}:00Z",
            "seed": str(rng.randrange(2 ** 31)),
            "_duration_s": dur,
            "_long": long_case,
            "_faults": [_fault(rng, fault_of[k], dur, periodic, free)] if k in fault_of else [],
        })
    return cases


def law_name(c) -> str:
    """The --law of adcs-sil and hil/session for a case."""
    return c["_law"] + ("-float" if c["_num"] == "float" else "")


def alt_km(c) -> float:
    return (float(c["orbit_a_m"]) - R_E) / 1e3


def coverage(cases, *, laws=LAWS, nums=NUMS, n_long=3, long_s=300.0, faults=True,
             factors=FACTORS) -> list:
    """What the batch misses of the space it must cover (empty: covered)."""
    miss = []
    key = {"law": "_law", "num": "_num", "knowledge": "_knowledge", "albedo": "_albedo",
           "logger": "_logger"}
    cells = {tuple(c[key[f]] for f in factors) for c in cases}
    for cell in _cells(laws, nums, factors):
        if cell not in cells:
            miss.append(f"cell {'/'.join(map(str, cell))}")
    if faults:
        seen = {f.split("@")[0].split(":")[0] for c in cases for f in c["_faults"]}
        miss += [f"fault kind {k}" for k in valid_fault_kinds() if k not in seen]
    for name, vals, (lo, hi) in (("altitude", [alt_km(c) for c in cases], ALT_KM),
                                 ("inclination", [float(c["orbit_i_deg"]) for c in cases],
                                  INC_DEG),
                                 ("eccentricity", [float(c["orbit_e"]) for c in cases], ECC)):
        for q in range(4):
            a, b = lo + (hi - lo) * q / 4, lo + (hi - lo) * (q + 1) / 4
            if not any(a <= v <= b for v in vals):
                miss.append(f"{name} in [{a:g}, {b:g}]")
    for c in cases:
        e, a = float(c["orbit_e"]), float(c["orbit_a_m"])
        if a * (1.0 - e) < R_E + PERIGEE_MIN_M:
            miss.append(f"perigee below 250 km: {c['orbit_a_m']} {c['orbit_e']}")
        inn = [float(x) for x in c["inertia_p_kgm2"].split()]
        if not inn[1] >= inn[0] >= inn[2]:
            miss.append(f"inertia out of the flight software's domain: {c['inertia_p_kgm2']}")
    longs = [c for c in cases if c["_long"] and c["_law"] == "adcs" and c["_duration_s"] >= long_s]
    if "adcs" in laws and len(longs) < n_long:
        miss.append(f"{n_long} ADCS cases of >= {long_s:g} s (drawn {len(longs)})")
    return miss


def describe(n, c) -> str:
    """One line of a case, for the test's output."""
    w = math.degrees(math.sqrt(sum(float(x) ** 2 for x in c["att_w_po_p_rad_s"].split())))
    return (f"case {n:3d}: {law_name(c):10s} {c['_knowledge']:7s} "
            f"albedo {'on ' if c['_albedo'] else 'off'} {c['_logger']:7s} "
            f"{c['_duration_s']:5.1f} s{' long' if c['_long'] else '     '} "
            f"alt {alt_km(c):6.1f} km i {float(c['orbit_i_deg']):6.2f} e {float(c['orbit_e']):.4f} "
            f"I {c['inertia_p_kgm2']:26s} w {w:5.2f} deg/s {c['epoch_utc']} seed {c['seed']:>10s} "
            f"faults {' '.join(c['_faults']) or '-'}")


def cell_table(cases) -> str:
    """Cases per law x number system x knowledge x albedo x logger cell, and per fault kind."""
    lines = ["cell (law num knowledge albedo logger): cases"]
    for cell in CELLS:
        n = sum(1 for c in cases
                if (c["_law"], c["_num"], c["_knowledge"], c["_albedo"], c["_logger"]) == cell)
        if n:
            lines.append(f"  {' '.join(map(str, cell)):36s} {n}")
    kinds = {}
    for c in cases:
        for f in c["_faults"]:
            kinds[f.split("@")[0].split(":")[0]] = kinds.get(f.split("@")[0].split(":")[0], 0) + 1
    lines.append("fault kinds: " + ", ".join(f"{k} {v}" for k, v in sorted(kinds.items())))
    return "\n".join(lines)


def write_scenario(path, keys, template=TEMPLATE):
    with open(template, encoding="utf-8") as f:
        text = scenario_file.replace(f.read(), keys)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def sil_args(c) -> list:
    """adcs-sil's options for a case (the HIL session's are the same keywords)."""
    a = ["--law", law_name(c), "--knowledge", c["_knowledge"]]
    a += ["--css-albedo"] if c["_albedo"] else []
    for f in c["_faults"]:
        a += ["--fault", f]
    return a
