"""HIL equals SIL on any valid scenario (drawn, not picked): for each drawn scenario, law and
number system, the lock-step HIL session's bus.log and plant.csv equal adcs-sil's byte for
byte, and the bus logger saw every frame of each node, message by message in the order that
node sent it (hil_session.log_check), with a verdict of ok.

Drawn: principal inertia satisfying the triangle inequality (any order of the axes), orbits of
350-1200 km mean altitude at any inclination with eccentricity up to 0.05 (perigee above
250 km), any node, perigee and true anomaly, an attitude uniform on SO(3), rates up to
15 deg/s in any direction, epochs 2025-2029, seeds, the B-dot law or the ADCS application,
fixed or float point, the knowledge source of the application (star tracker or the MEKF of the
magnetometer, the sun sensor board and the gyro), the sun sensors' albedo, and the logger (the
project's batch logger or can-utils' candump).

The drawn cases run as one batch on one bus (one User-Mode Linux boot: hil_session.run_sessions).
`make test` runs ADCS_HIL_EXAMPLES (default 20) cases; `make hil-soak` runs hundreds.
"""

import math
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import hil_session  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the HIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
TEMPLATE = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
EXAMPLES = int(os.environ.get("ADCS_HIL_EXAMPLES", "20"))
R_E = 6378137.0


@st.composite
def inertia(draw):
    """Principal moments with I_k <= I_j + I_l, 0.002 .. 2 kg m^2, in any order."""
    a = draw(st.floats(0.002, 2.0))
    b = draw(st.floats(0.002, 2.0))
    lo, hi = abs(a - b), a + b
    c = draw(st.floats(max(0.002, lo * 1.0001), hi * 0.9999))
    return draw(st.permutations([a, b, c]))


@st.composite
def scenario(draw):
    alt_km = draw(st.floats(350.0, 1200.0))
    a = R_E + alt_km * 1e3
    e_max = min(0.05, (a - R_E - 250e3) / a)
    q = [draw(st.floats(-1.0, 1.0)) for _ in range(4)]
    nq = math.sqrt(sum(x * x for x in q))
    if nq < 1e-3:
        q, nq = [1.0, 0.0, 0.0, 0.0], 1.0
    w_mag = math.radians(draw(st.floats(0.0, 15.0)))
    w_dir = [draw(st.floats(-1.0, 1.0)) for _ in range(3)]
    nw = math.sqrt(sum(x * x for x in w_dir)) or 1.0
    return {
        "inertia_p_kgm2": " ".join(f"{x:.6g}" for x in draw(inertia())),
        "orbit_a_m": f"{a:.1f}",
        "orbit_e": f"{draw(st.floats(0.0, max(0.0, e_max))):.5f}",
        "orbit_i_deg": f"{draw(st.floats(0.0, 180.0)):.4f}",
        "orbit_raan_deg": f"{draw(st.floats(0.0, 359.99)):.4f}",
        "orbit_argp_deg": f"{draw(st.floats(0.0, 359.99)):.4f}",
        "orbit_nu_deg": f"{draw(st.floats(0.0, 359.99)):.4f}",
        "att_q_po": " ".join(f"{x / nq:.9f}" for x in q),
        "att_w_po_p_rad_s": " ".join(f"{w_mag * x / nw:.9f}" for x in w_dir),
        "epoch_utc": f"{draw(st.integers(2025, 2029))}-{draw(st.integers(1, 12)):02d}-"
                     f"{draw(st.integers(1, 28)):02d}T{draw(st.integers(0, 23)):02d}:"
                     f"{draw(st.integers(0, 59)):02d}:00Z",
        "seed": str(draw(st.integers(0, 2 ** 31))),
        "_law": draw(st.sampled_from(["bdot", "bdot-float", "adcs", "adcs-float"])),
        "_logger": draw(st.sampled_from(["canlog", "candump"])),
        "_knowledge": draw(st.sampled_from(["tracker", "mekf"])),
        "_albedo": draw(st.booleans()),
    }


def write_scenario(path, keys):
    out = []
    with open(TEMPLATE, encoding="utf-8") as f:
        for line in f:
            k = line.split("=", 1)[0].strip()
            out.append(f"{k} = {keys[k]}\n" if k in keys and "=" in line else line)
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(out)


def same(a, b, name):
    with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
        return fa.read() == fb.read()


@settings(max_examples=1, deadline=None, derandomize=False,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(cases=st.lists(scenario(), min_size=EXAMPLES, max_size=EXAMPLES))
def test_hil_equals_sil_on_drawn_scenarios(tmp_path_factory, cases):
    base = tmp_path_factory.mktemp("drawn")
    sessions, sils = [], []
    for n, c in enumerate(cases):
        scn = str(base / f"case{n}.scn")
        write_scenario(scn, c)
        dur = 30.0 if c["_law"].startswith("bdot") else 20.0
        s = str(base / f"sil{n}")
        extra = ["--knowledge", c["_knowledge"]] + (["--css-albedo"] if c["_albedo"] else [])
        r = subprocess.run([SIL, scn, "--law", c["_law"], "--duration-s", str(dur), "--out", s,
                            "--quiet"] + extra, capture_output=True, text=True)
        assert r.returncode == 0, (c, r.stderr)
        sils.append(s)
        sessions.append({"scenario": scn, "out": str(base / f"hil{n}"), "duration_s": dur,
                         "law": c["_law"], "logger": c["_logger"], "progress_s": 0,
                         "knowledge": c["_knowledge"], "css_albedo": c["_albedo"]})
    results = hil_session.run_sessions(sessions)
    for c, sil, kw, res in zip(cases, sils, sessions, results):
        assert res["ok"], (c, res["why_not_ok"])
        assert res["logs"]["missing_from_bus"] == res["logs"]["extra_on_bus"] == 0, (c, res["logs"])
        assert res["logs"]["out_of_order"] == 0, (c, res["logs"])
        assert same(sil, kw["out"], "bus.log"), c
        assert same(sil, kw["out"], "plant.csv"), c
