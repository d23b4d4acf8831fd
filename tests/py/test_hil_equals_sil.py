"""HIL equals SIL on any valid scenario (drawn, not picked): for each drawn case, the lock-step
HIL session's bus.log and plant.csv equal adcs-sil's byte for byte, the bus logger saw every
frame of each node, message by message in the order that node sent it (hil_session.log_check),
the verdict is ok, a drawn fault acted (it touched frames), and the long ADCS cases reached
POINTING in the flight's own telemetry.

The cases come from tests/py/drawn.py: one seed draws the batch, printed with every case (one
line each) and the cell table, recorded in build/drawn/, and named in every failure message;
ADCS_DRAW_SEED=N draws the same batch again, otherwise each run draws a fresh seed. The batch
covers law x number system x knowledge x albedo x logger, every fault kind that leaves a session
valid, the orbit ranges and the long POINTING cases, and the test asserts that it did.

Out of the flight software's domain (principal moments not ordered I_y >= I_x >= I_z) is a
property of its own: adcs-sil and the HIL session both refuse, naming the object, and nothing
flies (no plant.csv, no MTQ_CMD on the bus).

The drawn cases run as one batch on one bus (one User-Mode Linux boot: hil_session.run_sessions).
`make test` runs ADCS_HIL_EXAMPLES (default 32: each cell once) cases; `make hil-soak` runs hundreds.
"""

import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drawn  # noqa: E402
import hil_session  # noqa: E402
import icd  # noqa: E402
import telemetry  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the HIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
needs_bus = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
EXAMPLES = int(os.environ.get("ADCS_HIL_EXAMPLES", "32"))
# long ADCS cases (300 s, to POINTING): 3 in make test, one in 12 in a soak
N_LONG = int(os.environ.get("ADCS_HIL_LONG", str(max(3, EXAMPLES // 12))))
OUT_OF_DOMAIN = int(os.environ.get("ADCS_HIL_OOD_EXAMPLES", "4"))
SEED = drawn.seed_from_env()
TAG = f"ADCS_DRAW_SEED={SEED}"
REFUSAL = re.compile(r"point\.inertia_[xyz]_kgm2: the flight software refuses the set "
                     r"\(object 0x2200:\d+\)")


def record(name, lines):
    """Prints the drawn cases and keeps them in build/drawn/NAME-SEED.txt."""
    d = os.path.join(ROOT, "build", "drawn")
    os.makedirs(d, exist_ok=True)
    text = "\n".join([f"{name}: {TAG} (rerun with this in the environment)"] + lines) + "\n"
    with open(os.path.join(d, f"{name}-{SEED}.txt"), "w", encoding="utf-8") as f:
        f.write(text)
    print("\n" + text, flush=True)


def same(a, b, name):
    with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
        return fa.read() == fb.read()


def summary(text):
    s = {}
    for line in text.splitlines():
        k, _, v = line.partition(" ")
        s[k] = v
    return s


modes = telemetry.modes  # the flight's mode in each OBC_TLM of a bus log (decoded with the DBC)


def run_sil(scn, c, out):
    return subprocess.run([SIL, scn, "--duration-s", str(c["_duration_s"]), "--out", out]
                          + drawn.sil_args(c), capture_output=True, text=True)


def session_kw(scn, out, c):
    return {"scenario": scn, "out": out, "duration_s": c["_duration_s"],
            "law": drawn.law_name(c), "logger": c["_logger"], "progress_s": 0,
            "knowledge": c["_knowledge"], "css_albedo": c["_albedo"],
            "faults": list(c["_faults"])}


# ---- the draw itself: reproducible, covering, and the coverage check can fail ----

def test_the_draw_is_reproducible_and_covers_the_space():
    a, b = drawn.draw_batch(SEED, EXAMPLES, n_long=N_LONG), drawn.draw_batch(SEED, EXAMPLES, n_long=N_LONG)
    assert a == b, TAG
    assert drawn.draw_batch(SEED + 1, EXAMPLES, n_long=N_LONG) != a
    assert drawn.coverage(a, n_long=N_LONG) == [], (TAG, drawn.coverage(a, n_long=N_LONG))
    # varied, not one case repeated: every case differs from every other in its body, orbit
    # and seed
    for key in ("inertia_p_kgm2", "orbit_a_m", "orbit_i_deg", "att_q_po", "seed"):
        assert len({c[key] for c in a}) == len(a), (key, TAG)


def test_the_coverage_check_catches_what_a_batch_lacks(tmp_path):
    """Negative controls of drawn.coverage: each injected gap is reported."""
    cases = drawn.draw_batch(SEED, EXAMPLES, n_long=N_LONG)
    # a cell removed: its cases moved to another cell
    cell = (cases[0]["_law"], cases[0]["_num"], cases[0]["_knowledge"], cases[0]["_albedo"],
            cases[0]["_logger"])
    other = next(c for c in cases if c["_logger"] != cell[4])
    lost = [dict(c, _logger=other["_logger"]) if
            (c["_law"], c["_num"], c["_knowledge"], c["_albedo"], c["_logger"]) == cell else c
            for c in cases]
    assert any(m.startswith("cell ") for m in drawn.coverage(lost)), TAG
    # a fault kind never drawn
    kind = cases[next(k for k, c in enumerate(cases) if c["_faults"])]["_faults"][0]
    k0 = kind.split("@")[0].split(":")[0]
    nofault = [dict(c, _faults=[f for f in c["_faults"] if not f.startswith(k0)]) for c in cases]
    assert f"fault kind {k0}" in drawn.coverage(nofault), TAG
    # a kind added to the grammar is in the coverage at once (read from the parser's table)
    src = open(os.path.join(ROOT, "hil", "fault", "fault.c"), encoding="utf-8").read()
    fake = tmp_path / "fault.c"
    fake.write_text(src.replace('{"drop", HIL_FAULT_DROP, A_ID},',
                                '{"drop", HIL_FAULT_DROP, A_ID}, {"new-kind", HIL_FAULT_NEW, A_NONE},'))
    assert "new-kind" in drawn.fault_kinds(str(fake))
    # every orbit at one altitude, inclination, eccentricity
    flat = [dict(c, orbit_a_m=cases[0]["orbit_a_m"], orbit_i_deg="97.4", orbit_e="0.00100")
            for c in cases]
    miss = drawn.coverage(flat)
    for name in ("altitude", "inclination", "eccentricity"):
        assert any(m.startswith(name) for m in miss), (name, miss)
    # no long case; an inertia out of the domain; a perigee below 250 km
    assert any("ADCS cases of" in m for m in drawn.coverage([dict(c, _long=False) for c in cases]))
    bad = [dict(cases[0], inertia_p_kgm2="0.05 0.04 0.01")] + cases[1:]
    assert any("domain" in m for m in drawn.coverage(bad))
    low = [dict(cases[0], orbit_a_m=f"{drawn.R_E + 400e3:.1f}", orbit_e="0.04")] + cases[1:]
    assert any("perigee" in m for m in drawn.coverage(low))
    # a batch smaller than the cells cannot cover them
    assert drawn.coverage(drawn.draw_batch(SEED, 16))


# ---- HIL = SIL on the drawn batch ----

@needs_bus
def test_hil_equals_sil_on_drawn_scenarios(tmp_path_factory):
    cases = drawn.draw_batch(SEED, EXAMPLES, n_long=N_LONG)
    record("hil_equals_sil", [drawn.describe(n, c) for n, c in enumerate(cases)]
           + [drawn.cell_table(cases)])
    assert drawn.coverage(cases, n_long=N_LONG) == [], (TAG, drawn.coverage(cases, n_long=N_LONG))
    base = tmp_path_factory.mktemp("drawn")
    scns = [str(base / f"case{n}.scn") for n in range(len(cases))]
    sils = [str(base / f"sil{n}") for n in range(len(cases))]
    for scn, c in zip(scns, cases):
        drawn.write_scenario(scn, c)
    with ThreadPoolExecutor(2) as ex:
        runs = list(ex.map(run_sil, scns, cases, sils))
    for n, (c, r) in enumerate(zip(cases, runs)):
        assert r.returncode == 0, (TAG, drawn.describe(n, c), r.stderr)
    sessions = [session_kw(scn, str(base / f"hil{n}"), c)
                for n, (scn, c) in enumerate(zip(scns, cases))]
    results = hil_session.run_sessions(sessions)
    for n, (c, sil, kw, res, r) in enumerate(zip(cases, sils, sessions, results, runs)):
        what = (TAG, drawn.describe(n, c))
        assert res["ok"], what + (res["why_not_ok"],)
        assert res["logs"]["missing_from_bus"] == res["logs"]["extra_on_bus"] == 0, \
            what + (res["logs"],)
        assert res["logs"]["out_of_order"] == 0, what + (res["logs"],)
        assert same(sil, kw["out"], "bus.log"), what
        assert same(sil, kw["out"], "plant.csv"), what
        s = summary(r.stdout)
        if c["_faults"]:
            assert int(s["fault_0_frames"]) > 0, what + ("the fault touched nothing",)
        if c["_long"]:
            m = modes(os.path.join(kw["out"], "bus.log"))
            assert 2 in m and m[-1] == 2, what + ("no POINTING", sorted(set(m)))
    # the POINTING check can fail: no short ADCS case (at most 20 s, under the mode manager's
    # 60 s dwell) shows POINTING in its telemetry
    short = [kw["out"] for c, kw in zip(cases, sessions) if c["_law"] == "adcs" and not c["_long"]]
    assert short and all(2 not in modes(os.path.join(o, "bus.log")) for o in short), TAG
    # the equality check fails on one differing byte (negative control on this batch's logs)
    for name in ("bus.log", "plant.csv"):
        bad = str(base / f"bad-{name}")
        shutil.copytree(sils[0], bad)
        p = os.path.join(bad, name)
        data = bytearray(open(p, "rb").read())
        data[len(data) // 2] ^= 0x01
        open(p, "wb").write(bytes(data))
        assert same(sessions[0]["out"], sils[0], name) and not same(sessions[0]["out"], bad, name)


# ---- out of the domain: refused, the object named, nothing flown ----

def ood_cases():
    import random
    rng = random.Random(SEED ^ 0x5A5A5A5A)
    cases = drawn.draw_batch(SEED ^ 0x5A5A5A5A, max(OUT_OF_DOMAIN, 4), n_long=0, faults=False)
    for c in cases:
        c["inertia_p_kgm2"] = " ".join(f"{x:.6g}" for x in drawn.inertia_out_of_domain(rng))
        c["_duration_s"] = 10.0
    return cases[:OUT_OF_DOMAIN]


def nothing_flown(out):
    if os.path.exists(os.path.join(out, "plant.csv")):
        with open(os.path.join(out, "plant.csv"), encoding="ascii") as f:
            assert len(f.readlines()) <= 1, "plant.csv has rows"
    for log in ("bus.log", "bus-wall.log"):
        p = os.path.join(out, log)
        if os.path.exists(p):
            with open(p, encoding="ascii") as f:
                assert not any(f" {icd.ID.MTQ_CMD:03X}#" in line for line in f), f"MTQ_CMD in {log}"


def test_out_of_domain_is_refused_by_adcs_sil(tmp_path):
    cases = ood_cases()
    record("out_of_domain_sil", [drawn.describe(n, c) for n, c in enumerate(cases)])
    for n, c in enumerate(cases):
        scn, out = str(tmp_path / f"c{n}.scn"), str(tmp_path / f"sil{n}")
        drawn.write_scenario(scn, c)
        r = run_sil(scn, c, out)
        what = (TAG, drawn.describe(n, c))
        assert r.returncode != 0 and REFUSAL.search(r.stderr), what + (r.stderr,)
        nothing_flown(out)
    # negative control: the same cases with their moments ordered fly
    c = dict(cases[0])
    x = sorted((float(v) for v in c["inertia_p_kgm2"].split()), reverse=True)
    c["inertia_p_kgm2"] = f"{x[1]:.6g} {x[0]:.6g} {x[2]:.6g}"
    scn = str(tmp_path / "ordered.scn")
    drawn.write_scenario(scn, c)
    r = run_sil(scn, c, str(tmp_path / "ordered"))
    assert r.returncode == 0, r.stderr
    with pytest.raises(AssertionError):
        nothing_flown(str(tmp_path / "ordered"))


@needs_bus
def test_out_of_domain_is_refused_by_the_hil_session(tmp_path):
    cases = ood_cases()[:2]
    scns = [str(tmp_path / f"c{n}.scn") for n in range(len(cases))]
    for scn, c in zip(scns, cases):
        drawn.write_scenario(scn, c)
    sessions = [session_kw(scn, str(tmp_path / f"hil{n}"), c)
                for n, (scn, c) in enumerate(zip(scns, cases))]
    results = hil_session.run_sessions(sessions)
    for n, (c, kw, res) in enumerate(zip(cases, sessions, results)):
        what = (TAG, drawn.describe(n, c))
        assert not res["ok"], what
        with open(os.path.join(kw["out"], "plant.err"), encoding="utf-8") as f:
            err = f.read()
        assert REFUSAL.search(err), what + (err,)
        nothing_flown(kw["out"])
