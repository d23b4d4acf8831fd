"""Monte Carlo campaigns (tools/campaign): the campaign format, the draws, the truth a run gets,
the task's verdicts, the runner on Dask, and the README's campaign figures.

- campaign files: every kind of bad file is refused with its key named (and the CLI exits 2);
- draws, for any valid parameters (hypothesis): inside their bounds, the same for the same run
  id whatever else the campaign holds; against independent truth: the rotation angle of the
  uniform_so3 attitude follows the Haar measure's CDF (theta - sin theta) / pi, rate directions
  are isotropic, the truncated normal has its closed-form mean;
- the truth a run gets: A(q) of Wisniewski eq. (3.32) and its inverse; the principal axes of the
  dispersed inertia tensor rebuild the tensor; every drawn run's scenario is accepted by
  adcs-sil's own parser, with the drawn values in it;
- verdicts (run_one, no Dask, and a stand-in adcs-sil for signals and exit codes): ok, failed,
  invalid (with the scenario parser's key), crash (signal, odd exit status), timeout;
- on a LocalCluster: a campaign whose dispersion drives some runs out of the IGRF's years goes
  on, records them "invalid" naming epoch_utc, and one run rerun alone reproduces its row,
  plant.csv and bus.log bit for bit;
- the README's figures: the smoke campaign (32 runs, `make campaign`) run whole, every outcome
  held at its committed value exactly (the runs reproduce bit for bit); the first 8 runs of the
  full 3U mission campaign (`make campaign CAMPAIGN=tools/campaign/campaigns/mission-3u.toml`)
  for one orbit, held at their committed values exactly; each with negative controls;
- on an existing cluster (`dask scheduler` and two `dask worker` processes of this environment,
  started apart in another directory, loopback only): runs 0-3 of the smoke campaign through
  cli.py run --scheduler equal the LocalCluster's rows bit for bit; not-ok runs make cli.py exit
  1 with how many and why (--allow-failures SHARE); a worker that imports another copy of the
  package, or cannot import it, is named before anything runs (exit 2);
- mode = "hil" equals SIL bit for bit (needs a vcan bus; ADCS_ALLOW_NO_VCAN=1 skips it, saying why).
The package under test is the environment's adcs_campaign, which must be this checkout's
(pip install -e . --no-deps; tools/setup.sh). 376-580 s measured on 2 cores at a load average
of 16-23; the smoke campaign's 32 runs are the largest part.
"""
import copy
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

try:
    import adcs_campaign
except ImportError as e:
    raise ImportError(f"{e}: the project's package is not installed in this environment ({sys.prefix}): "
                      "make setup (tools/setup.sh), or pip install -e . --no-deps in the checkout") from None

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
# The package the environment imports (and every worker with it) must be this checkout's, or
# these tests would test another checkout's code.
if os.path.dirname(os.path.abspath(adcs_campaign.__file__)) != os.path.join(ROOT, "tools", "campaign"):
    raise RuntimeError(f"this environment ({sys.prefix}) imports adcs_campaign from "
                       f"{os.path.dirname(adcs_campaign.__file__)}, not from this checkout ({ROOT}): "
                       "pip install -e . --no-deps here (tools/setup.sh does it for the checkout's .venv)")
sys.path.insert(0, os.path.dirname(__file__))
import figs  # noqa: E402
from adcs_campaign import cli, report, runner, scenario, spec, task  # noqa: E402

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
CAMPAIGNS = os.path.join(ROOT, "tools", "campaign", "campaigns")
MC1U = os.path.join(ROOT, "sim", "scenarios", "mc-1u.scn")


def base_doc():
    return {"campaign": {"name": "t", "scenario": "sim/scenarios/mc-1u.scn", "runs": 4, "seed": 1,
                         "duration_s": 60.0},
            "dispersions": {"kp": {"dist": "uniform", "low": 0.0, "high": 6.0}}}


def bad(path, value):
    """base_doc with the key at path (a tuple) set to value (None: removed)."""
    d = base_doc()
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is None:
        node.pop(path[-1])
    else:
        node[path[-1]] = value
    return d


REJECTS = [
    (bad(("campaign", "runs"), None), "campaign.runs"),
    (bad(("campaign", "runs"), 0), "campaign.runs"),
    (bad(("campaign", "runs"), True), "campaign.runs"),
    (bad(("campaign", "colour"), "blue"), "campaign.colour"),
    (bad(("campaign", "scenario"), "sim/scenarios/none.scn"), "campaign.scenario"),
    (bad(("campaign", "orbits"), 1.0), "campaign.duration_s"),
    (bad(("campaign", "duration_s"), -5.0), "campaign.duration_s"),
    (bad(("campaign", "law"), "pid"), "campaign.law"),
    (bad(("campaign", "mode"), "pil"), "campaign.mode"),
    (bad(("campaign", "name"), "../x"), "campaign.name"),
    (bad(("campaign", "seed"), -1), "campaign.seed"),
    (bad(("campaign", "sets"), {"bdot.k_Nms": "big"}), "campaign.sets.bdot.k_Nms"),
    (bad(("extra",), {}), "extra"),
    (bad(("dispersions", "colour"), {"dist": "uniform", "low": 0, "high": 1}), "dispersions.colour"),
    (bad(("dispersions", "kp"), {"dist": "gamma", "low": 0, "high": 1}), "dispersions.kp.dist"),
    (bad(("dispersions", "kp"), {"dist": "normal", "mean": 3}), "dispersions.kp.sigma"),
    (bad(("dispersions", "kp"), {"dist": "normal", "mean": 3, "sigma": 0}), "dispersions.kp.sigma"),
    (bad(("dispersions", "kp"), {"dist": "uniform", "low": 2, "high": 1}), "dispersions.kp.low"),
    (bad(("dispersions", "kp"), {"dist": "uniform", "low": 0, "high": 1, "mode": 2}), "dispersions.kp.mode"),
    (bad(("dispersions", "kp"), {"dist": "uniform", "low": 0, "high": float("nan")}), "dispersions.kp.high"),
    (bad(("dispersions", "kp"), {"dist": "truncated", "mean": 0, "sigma": 1, "low": 50, "high": 51}),
     "dispersions.kp.low"),
    (bad(("dispersions", "kp"), "uniform"), "dispersions.kp"),
    (bad(("dispersions", "attitude"), {"dist": "normal", "mean": 0, "sigma": 1}), "dispersions.attitude.dist"),
    (bad(("dispersions", "kp"), {"dist": "uniform_so3"}), "dispersions.kp.dist"),
    (bad(("dispersions", "mag_bias_nT"), {"dist": "normal", "mean": 0, "sigma": [1, 2]}),
     "dispersions.mag_bias_nT.sigma"),
    (bad(("dispersions", "rate_deg_s"), {"dist": "normal", "mean": 5, "sigma": 1}), "dispersions.rate_deg_s.dist"),
    (bad(("dispersions", "mtq_misalign_deg"), {"dist": "uniform", "low": -1, "high": 1}),
     "dispersions.mtq_misalign_deg.low"),
]


@pytest.mark.parametrize("doc,key", REJECTS, ids=[k for _, k in REJECTS])
def test_rejects_with_key(doc, key):
    with pytest.raises(spec.SpecError) as e:
        spec.check(doc)
    assert str(e.value).startswith(key + ":"), str(e.value)


def test_rejects_what_the_scenario_cannot_take(tmp_path):
    d = base_doc()
    d["campaign"]["scenario"] = "sim/scenarios/ctrl-detumble-1u.scn"  # no environment block
    for name, key in (("kp", "dispersions.kp"), ("com_offset_m", "dispersions.com_offset_m"),
                      ("residual_dipole_Am2", "dispersions.residual_dipole_Am2")):
        d["dispersions"] = {name: {"dist": "uniform", "low": 0.0, "high": 1.0}}
        with pytest.raises(spec.SpecError) as e:
            runner.Plan(spec.check(d))
        assert str(e.value).startswith(key + ":"), str(e.value)
    # the CLI: status 2, the key named; a file that is not TOML names its line
    f = tmp_path / "c.toml"
    f.write_text('[campaign]\nname = "t"\nscenario = "sim/scenarios/mc-1u.scn"\nruns = 2\nseed = 1\n'
                 'duration_s = 10\n[dispersions]\nkp = { dist = "normal", mean = 1 }\n')
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "campaign", "cli.py"), "check", str(f)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "dispersions.kp.sigma" in p.stderr, p.stderr
    f.write_text("[campaign\n")
    with pytest.raises(spec.SpecError) as e:
        spec.load(str(f))
    assert "line 1" in str(e.value)


finite = st.floats(-1e3, 1e3, allow_nan=False)


@st.composite
def dists(draw):
    kind = draw(st.sampled_from(["uniform", "normal", "truncated"]))
    a = draw(finite)
    w = draw(st.floats(1e-3, 1e3))
    if kind == "uniform":
        return {"dist": kind, "low": a, "high": a + w}
    s = draw(st.floats(1e-3, 1e3))
    if kind == "normal":
        return {"dist": kind, "mean": a, "sigma": s}
    lo = a + draw(st.floats(-3, 2)) * s
    return {"dist": kind, "mean": a, "sigma": s, "low": lo, "high": lo + draw(st.floats(0.5, 4)) * s}


@settings(max_examples=60, deadline=None)
@given(d=dists(), other=dists(), run_id=st.integers(0, 10 ** 6), seed=st.integers(0, 2 ** 63 - 1))
def test_draws_bounded_and_reproducible(d, other, run_id, seed):
    doc = base_doc()
    doc["campaign"]["seed"] = seed
    doc["dispersions"] = {"mag_bias_nT": d, "kp": d}
    sp = spec.check(doc)
    x = spec.draw(sp, run_id)
    for v in x["mag_bias_nT"] + [x["kp"]]:
        assert math.isfinite(v)
        if "low" in d:
            assert d["low"] <= v <= d["high"]
    # the same run id gives the same draws whatever else the campaign holds
    doc2 = copy.deepcopy(doc)
    doc2["campaign"]["runs"] = 999
    doc2["dispersions"]["f107_sfu"] = other
    x2 = spec.draw(spec.check(doc2), run_id)
    assert x2["mag_bias_nT"] == x["mag_bias_nT"] and x2["kp"] == x["kp"]
    assert spec.sim_seed(sp, run_id) == spec.sim_seed(spec.check(doc2), run_id)
    assert spec.draw(sp, run_id + 1)["kp"] != x["kp"] or d["dist"] == "uniform" and d["high"] - d["low"] < 1e-300


def test_draw_statistics():
    """Against closed forms: Haar measure on SO(3), isotropic directions, truncated normal."""
    doc = base_doc()
    doc["dispersions"] = {"attitude": {"dist": "uniform_so3"},
                          "rate_deg_s": {"dist": "uniform", "low": 1.0, "high": 2.0},
                          "kp": {"dist": "truncated", "mean": 2.0, "sigma": 1.5, "low": 1.0, "high": 6.0}}
    sp = spec.check(doc)
    n = 4000
    xs = [spec.draw(sp, i) for i in range(n)]
    # rotation angle theta = 2 acos |q0|: CDF (theta - sin theta) / pi (Haar measure)
    th = np.sort([2 * math.acos(min(1.0, abs(x["attitude"][0]))) for x in xs])
    cdf = (th - np.sin(th)) / math.pi
    ks = np.max(np.abs(cdf - np.arange(1, n + 1) / n))
    assert ks < 1.63 / math.sqrt(n), ks      # Kolmogorov-Smirnov at 1 %
    ax = np.array([x["rate_deg_s"]["axis"] for x in xs])
    assert np.allclose(np.linalg.norm(ax, axis=1), 1.0, atol=1e-12)
    assert np.all(np.abs(ax.mean(axis=0)) < 4 / math.sqrt(3 * n))
    assert np.all(np.abs((ax ** 2).mean(axis=0) - 1 / 3) < 0.03)
    kp = np.array([x["kp"] for x in xs])
    phi = lambda z: math.exp(-z * z / 2) / math.sqrt(2 * math.pi)  # noqa: E731
    Phi = lambda z: 0.5 * (1 + math.erf(z / math.sqrt(2)))  # noqa: E731
    a, b = (1.0 - 2.0) / 1.5, (6.0 - 2.0) / 1.5
    mean = 2.0 + 1.5 * (phi(a) - phi(b)) / (Phi(b) - Phi(a))
    assert abs(kp.mean() - mean) < 4 * kp.std() / math.sqrt(n) and kp.min() >= 1.0 and kp.max() <= 6.0


unit_q = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda v: sum(x * x for x in v) > 1e-3).map(lambda v: list(np.array(v) / np.linalg.norm(v)))


@settings(max_examples=200, deadline=None)
@given(q=unit_q)
def test_dcm_and_back(q):
    a = scenario.dcm(q)
    assert np.allclose(a @ a.T, np.eye(3), atol=1e-12) and abs(np.linalg.det(a) - 1) < 1e-12
    q2 = scenario.quat_from_dcm(a)
    assert min(np.linalg.norm(q2 - q), np.linalg.norm(q2 + q)) < 1e-9


def test_dcm_is_eq_3_32():
    """A(q) of a rotation by t about z is the frame transformation: A x = (cos t, -sin t, 0)."""
    t = 0.3
    a = scenario.dcm([math.cos(t / 2), 0, 0, math.sin(t / 2)])
    assert np.allclose(a @ [1, 0, 0], [math.cos(t), -math.sin(t), 0], atol=1e-15)


@settings(max_examples=100, deadline=None)
@example(rel=[0.046875, -0.03125, 0.0], prod=[0.0, 0.0, 0.0], q=[0.0, 0.0, 0.0, 1.0])
@given(rel=st.lists(st.floats(-0.06, 0.06), min_size=3, max_size=3),
       prod=st.lists(st.floats(-3e-4, 3e-4), min_size=3, max_size=3), q=unit_q)
def test_inertia_truth_rebuilds_the_tensor(rel, prod, q):
    """The run's principal moments I' and q_bp' give back the dispersed tensor in the body
    frame: with v_b = A(q_bp) v_p, J_b = A J_p A^T, so A(q_bp') diag(I') A(q_bp')^T must equal
    A(q_bp) (diag(I (1 + d)) + P) A(q_bp)^T, P the drawn products in the nominal frame."""
    nominal = open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")).read()
    nominal = "\n".join(f"q_bp = {scenario.fmt(q)}" if ln.startswith("q_bp") else ln
                        for ln in nominal.splitlines())
    text = scenario.truth(nominal, {"inertia_rel": rel, "inertia_products_kgm2": prod}, 5)
    v = scenario.values(scenario.parse(text))
    mom, qbp = scenario.nums(v["inertia_p_kgm2"]), scenario.nums(v["q_bp"])
    jp = np.diag(np.array([0.0415, 0.0425, 0.0068]) * (1 + np.array(rel)))
    jp[0, 1] = jp[1, 0] = prod[0]
    jp[0, 2] = jp[2, 0] = prod[1]
    jp[1, 2] = jp[2, 1] = prod[2]
    a0, a1 = scenario.dcm(q), scenario.dcm(qbp)
    assert np.allclose(a1 @ np.diag(mom) @ a1.T, a0 @ jp @ a0.T, rtol=0, atol=1e-14)
    assert abs(np.linalg.norm(qbp) - 1) < 1e-12
    if prod == [0.0, 0.0, 0.0]:
        # no products: each moment scaled on its own axis, the axes where they were
        assert np.allclose(mom, np.array([0.0415, 0.0425, 0.0068]) * (1 + np.array(rel)), rtol=1e-14, atol=0)
        assert np.allclose(a1, a0, atol=1e-12)


@pytest.mark.parametrize("name", ["smoke", "mission-3u", "knowledge-albedo-3u"])
def test_every_drawn_run_is_a_scenario(name, tmp_path):
    """adcs-sil's own parser takes the truth of the first runs (--print-params validates the
    whole file and the flight parameters), and the drawn values are in it."""
    sp = spec.load(os.path.join(CAMPAIGNS, f"{name}.toml"))
    plan = runner.Plan(sp)
    for i in range(12):
        j = plan.job(i)
        f = tmp_path / f"r{i}.scn"
        f.write_text(j["scenario_text"])
        sets = task.flight_sets(SIL, str(f), plan.law_args, plan.nominal_params, 30)
        p = subprocess.run([SIL, str(f), "--print-params"] + plan.law_args + sets, capture_output=True,
                           text=True, timeout=30)
        assert p.returncode == 0, p.stderr
        v = scenario.values(scenario.parse(j["scenario_text"]))
        w = np.array(scenario.nums(v["att_w_po_p_rad_s"]))
        assert abs(np.degrees(np.linalg.norm(w)) - j["_inputs"]["rate_deg_s"]["magnitude"]) < 1e-9
        assert int(v["seed"]) == j["_sim_seed"]
        assert scenario.nums(v["mag_bias_nT"]) == j["_inputs"]["mag_bias_nT"]
        if "mtq_misalign_deg" in j["_inputs"]:
            rv = np.array(scenario.nums(v["mtq_misalign_deg"]))
            assert abs(np.linalg.norm(rv) - j["_inputs"]["mtq_misalign_deg"]["angle"]) < 1e-9
        if "css_misalign_deg" in j["_inputs"]:
            # six rotation vectors (to 1e-9 deg per component) and six gains, per photodiode
            rv = np.array(scenario.nums(v["css_misalign_deg"])).reshape(6, 3)
            want = j["_inputs"]["css_misalign_deg"]
            assert all(abs(np.linalg.norm(rv[d]) - want[d]["angle"]) < 1e-8 for d in range(6))
            assert scenario.nums(v["css_scale"]) == j["_inputs"]["css_scale"]
        # the flight keeps the nominal inertia: the pinned parameters say so
        params = dict(ln.split()[:2] for ln in p.stdout.splitlines() if len(ln.split()) >= 2)
        for k in ("point.inertia_x_kgm2", "point.inertia_y_kgm2", "bdot.k_Nms", "point.k"):
            assert params[k] == plan.nominal_params[k]


def test_the_run_epoch_reaches_the_onboard_sun_model(tmp_path, monkeypatch):
    """flight = "nominal" pins the satellite's parameters but not the run's time: a run drawn
    with an epoch offset of d days flies est.tt0_s (the onboard Sun model's time origin) d days
    after the nominal one, as the ground sets it. Negative control: the rule that kept only
    uplink.* out (est.tt0_s pinned to the nominal epoch, whose onboard Sun was d degrees off
    and diverged the MEKF of fsw/ctrl/README.md's dispersed campaign) fails the check."""
    sp = spec.load(os.path.join(CAMPAIGNS, "tilt-3u-tilt.toml"))
    plan = runner.Plan(sp)

    def tt0(rule):
        monkeypatch.setattr(task, "EPOCH_PARAMS", rule)
        out = {}
        for i in range(3):
            j = plan.job(i)
            f = tmp_path / f"r{i}.scn"
            f.write_text(j["scenario_text"])
            sets = task.flight_sets(SIL, str(f), plan.law_args, plan.nominal_params, 30)
            p = subprocess.run([SIL, str(f), "--print-params"] + plan.law_args + sets,
                               capture_output=True, text=True, timeout=30)
            assert p.returncode == 0, p.stderr
            params = dict(ln.split()[:2] for ln in p.stdout.splitlines() if len(ln.split()) >= 2)
            d = j["_inputs"]["epoch_offset_days"]
            out[i] = (float(params["est.tt0_s"]) - float(plan.nominal_params["est.tt0_s"])) / 86400.0, d
            print(i, "epoch offset", d, "days; est.tt0_s after the nominal", out[i][0], "days")
        return out

    for i, (got, d) in tt0(("uplink.", "est.tt0_s")).items():
        # the scenario carries the epoch to the second
        assert d > 1.0 and got == pytest.approx(d, abs=1.0 / 86400.0), (i, got, d)
    for i, (got, d) in tt0(("uplink.",)).items():
        assert got == 0.0 and d > 1.0, (i, got, d)


def _job(text, **kw):
    j = {"run_id": 0, "root": ROOT, "mode": "sil", "law": "adcs", "scenario_text": text,
         "args": ["--law", "adcs", "--duration-s", "20"], "law_args": ["--law", "adcs"], "timeout_s": 60.0,
         "orbit_s": 5677.0, "duration_s": 20.0, "nominal_params": None, "timeseries": False, "keep": None}
    j.update(kw)
    return j


@pytest.mark.serial  # wall-clock (conftest.py)
def test_verdicts(tmp_path):
    nominal = open(MC1U).read()
    r = task.run_one(_job(nominal, timeseries=True))
    assert r["status"] == "ok" and r["exit_code"] == 0 and r["out_cycles"] == 199, r
    assert len(r["plant_sha256"]) == 64 and r["_timeseries"]["t_s"][-1] == 15.0  # output every 5 s
    assert 0 <= r["tilt_orbit1_p50_deg"] <= r["tilt_orbit1_p95_deg"] <= r["tilt_orbit1_max_deg"] <= 90
    # refused before anything ran: the parser's message names the key
    r = task.run_one(_job(nominal.replace("inertia_p_kgm2   = 0.00222 0.00225 0.00218",
                                          "inertia_p_kgm2 = 0.001 0.00225 0.00618")))
    assert r["status"] == "invalid" and "inertia_p_kgm2" in r["reason"], r
    r = task.run_one(_job(nominal + "mtq_scale = 0.7 0 0\n"))
    assert r["status"] == "invalid" and "mtq_scale" in r["reason"], r
    r = task.run_one(_job(nominal, args=["--law", "adcs", "--duration-s", "100000"], timeout_s=0.5))
    assert r["status"] == "timeout" and r["wall_s"] < 10, r
    # a stand-in adcs-sil for what the real one should never do
    for body, status, why in (("kill -SEGV $$", "crash", "SIGSEGV"), ("exit 7", "crash", "exit status 7"),
                              ('mkdir -p "$4"; : > "$4/plant.csv"; echo "cycles 3"; exit 1', "failed", "")):
        root = tmp_path / status / why.replace(" ", "_")
        (root / "build" / "host" / "bin").mkdir(parents=True)
        exe = root / "build" / "host" / "bin" / "adcs-sil"
        exe.write_text(f"#!/bin/sh\n{body}\n")
        exe.chmod(0o755)
        r = task.run_one(_job(nominal, root=str(root)))
        assert r["status"] == status and why in r["reason"], r
        if status == "failed":
            assert r["out_cycles"] == 3


def test_campaign_goes_on_and_reruns_bit_for_bit(tmp_path):
    doc = base_doc()
    doc["campaign"].update(name="goes-on", runs=6, duration_s=300.0, seed=11)
    # after 2030.0 the IGRF has no coefficients: those runs are refused, naming epoch_utc
    doc["dispersions"] = {"epoch_offset_days": {"dist": "uniform", "low": 0.0, "high": 3000.0},
                          "rate_deg_s": {"dist": "uniform", "low": 1.0, "high": 8.0},
                          "attitude": {"dist": "uniform_so3"},
                          "mtq_misalign_deg": {"dist": "uniform", "low": 0.0, "high": 3.0}}
    f = tmp_path / "goes-on.toml"
    import json
    lines = ["[campaign]"] + [f"{k} = {json.dumps(v)}" for k, v in doc["campaign"].items()]
    lines += ["[dispersions]"] + [f"{k} = {{ " + ", ".join(f"{a} = {json.dumps(b)}" for a, b in v.items()) + " }"
                                  for k, v in doc["dispersions"].items()]
    f.write_text("\n".join(lines) + "\n")
    sp = spec.load(str(f))
    out = tmp_path / "out"
    df, meta, plan = cli.run_campaign(sp, str(out), workers=2, progress=False)
    assert list(df["run_id"]) == list(range(6))
    inv = df[df["status"] == "invalid"]
    ok = df[df["status"] == "ok"]
    assert len(inv) >= 1 and len(ok) >= 1, df[["run_id", "status", "in_epoch_offset_days"]]
    assert all("epoch_utc" in r for r in inv["reason"])
    # the split follows the draws: after 2030.0 refused, before it run
    years = 2026.214 + df["in_epoch_offset_days"] / 365.25
    assert set(inv["run_id"]) == set(df[years + 300 / 3.156e7 > 2030.0]["run_id"])
    assert (ok["out_lockstep_misses"] == 0).all() and (ok["out_cycles"] == 2999).all()
    import pyarrow.parquet as pq
    t = pq.read_table(out / "results.parquet")
    assert t.num_rows == 6 and b"adcs_campaign" in t.schema.metadata
    i = int(ok["run_id"].iloc[0])
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "campaign", "cli.py"), "rerun", str(out),
                        str(i)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "reproduces bit for bit" in p.stdout, p.stdout + p.stderr
    # a negative control: a changed row is seen
    row = ok.iloc[0].to_dict()
    assert cli.compare(dict(row, out_tilt_end_deg=row["out_tilt_end_deg"] + 1e-9), row)


def _figures(name):
    return figs.figures.load()["figures"][name]["values"]


# Figures of a campaign that are not outcomes of its runs (the machine's speed, how it was run):
# every other figure of the smoke campaign follows from runs that reproduce bit for bit.
NOT_OUTCOMES = ("wall_s", "wall_per_run_s", "workers")


def _differences(fig, committed):
    """The smoke campaign's outcomes that differ from the committed figures (key: got vs
    committed), every committed value but NOT_OUTCOMES, compared exactly."""
    return [f"{k}: {fig.get(k)!r} != {v!r}" for k, v in sorted(committed.items())
            if k not in NOT_OUTCOMES and fig.get(k) != v]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """The smoke campaign whole on a LocalCluster of two workers: (df, meta, plan, out dir)."""
    out = tmp_path_factory.mktemp("smoke") / "smoke"
    sp = spec.load(os.path.join(CAMPAIGNS, "smoke.toml"))
    df, meta, plan = cli.run_campaign(sp, str(out), workers=2, progress=False)
    return df, meta, plan, out


def test_smoke_campaign_claims(smoke):
    """The smoke campaign whole (the README's campaign-smoke figures, `make campaign`): its runs
    reproduce bit for bit, so every outcome is held at its committed value, exactly: the counts
    by status, the misses and errors, how many detumbled and reached POINTING, the median, 90 %
    and last detumble times, the pointing and knowledge errors, the most influential dispersion
    and its correlation. Negative controls: one run 0.05 s later to detumble, one run failed,
    one lock-step miss, one run later to POINTING: each is seen, in the figures it moves."""
    df, meta, plan, out = smoke
    fig, _ = report.make(df, plan.orbit_s, str(out), "smoke", meta)
    figs.figures.record("campaign-smoke", {k: v for k, v in fig.items() if isinstance(v, (int, float, str))})
    c = _figures("campaign-smoke")
    assert fig["ok"] == fig["runs"] == c["runs"] == 32, df[["run_id", "status", "reason"]]
    assert _differences(fig, c) == []
    assert os.path.exists(out / "report" / "cdf_detumble.png")
    assert os.path.exists(out / "report" / "influence.png")

    def moved(change):  # the figures (report.figures: those of report.make but the plots') that move
        d = df.copy()
        change(d)
        f = report.figures(d, plan.orbit_s)
        return {line.split(":")[0] for line in _differences(f, {k: v for k, v in c.items() if k in f})}

    assert moved(lambda d: None) == set()
    t = df["out_t_below_1deg_s"]
    median_run = (t - t.median()).abs().idxmin()
    last_run = t.idxmax()
    assert {"detumble_p50_s"} <= moved(lambda d: d.__setitem__(
        "out_t_below_1deg_s", d["out_t_below_1deg_s"].where(d.index != median_run, t[median_run] + 0.05)))
    assert {"detumble_max_s"} <= moved(lambda d: d.__setitem__(
        "out_t_below_1deg_s", d["out_t_below_1deg_s"].where(d.index != last_run, t[last_run] + 0.05)))
    assert {"ok", "failed"} <= moved(lambda d: d.__setitem__(
        "status", d["status"].where(d.index != 3, "failed")))
    assert {"lockstep_misses"} <= moved(lambda d: d.__setitem__(
        "out_lockstep_misses", d["out_lockstep_misses"].where(d.index != 5, 1)))
    tp = df["out_t_first_pointing_s"]
    first = tp[tp >= 0].idxmin()
    assert {"pointing_within_1_orbits"} <= moved(lambda d: d.__setitem__(
        "out_t_first_pointing_s", d["out_t_first_pointing_s"].where(d.index != first, -1.0)))


def _mission_first_runs(tmp_path, n=8):
    sp = spec.load(os.path.join(CAMPAIGNS, "mission-3u.toml"))
    sp["campaign"].pop("orbits")
    sp["campaign"]["orbits"] = 1.0
    df, meta, plan = cli.run_campaign(sp, str(tmp_path / "m"), workers=2, ids=list(range(n)), progress=False)
    return df, plan


def _first_orbit_figures(df, orbit_s):
    """What the first runs show within their first orbit, held at their value: how many reach
    POINTING and how many are below 1 deg/s, and the sum of their times (to the 0.5 s tick) to each."""
    out = {}
    for col, key in (("out_t_first_pointing_s", "pointing"), ("out_t_below_1deg_s", "detumbled")):
        t = df[col].to_numpy()
        hit = (t >= 0) & (t <= orbit_s)
        out[f"first{len(df)}_{key}_within_1_orbits"] = int(hit.sum())
        out[f"first{len(df)}_{key}_t_sum_s"] = float(t[hit].sum())
    return out


def test_mission_subset_claims(tmp_path):
    """The first 8 runs of the 3U mission campaign, one orbit each: the same draws, and the
    first orbit of the same runs as the full campaign's (a run is deterministic). Every run ok,
    no miss, no core error; how many are in POINTING and below 1 deg/s within that orbit, and
    when, held at the committed values (campaign-mission-3u first8_*), exactly. Negative control:
    a run that reaches neither is seen in both counts."""
    df, plan = _mission_first_runs(tmp_path)
    assert (df["status"] == "ok").all(), df[["run_id", "status", "reason"]]
    assert (df["out_lockstep_misses"] == 0).all() and (df["out_core_errors"] == 0).all()
    got = _first_orbit_figures(df, plan.orbit_s)
    figs.figures.record("campaign-mission-3u", got)
    c = _figures("campaign-mission-3u")
    assert got == {k: c[k] for k in got}, (got, {k: c.get(k) for k in got})
    reached = df.index[(df["out_t_below_1deg_s"] >= 0) & (df["out_t_first_pointing_s"] >= 0)]
    assert len(reached), "no run of the eight detumbled and pointed: the control below needs one"
    d = df.copy()
    d.loc[reached[0], ["out_t_below_1deg_s", "out_t_first_pointing_s"]] = -1.0
    bad = _first_orbit_figures(d, plan.orbit_s)
    assert all(bad[k] != c[k] for k in got), bad


def test_failure_verdict():
    """cli.py run exits 1 when more runs are not ok than --allow-failures allows, and says how many
    and why, grouped by status and reason; at the share itself it still passes."""
    import pandas as pd
    df = pd.DataFrame({"run_id": range(10), "status": ["ok"] * 7 + ["error", "error", "timeout"],
                       "reason": [""] * 7 + ["RuntimeError: lost\nmore", "RuntimeError: lost", "still running after 1 s"]})
    rc, text = cli.verdict(df, 0.0, "x")
    assert rc == 1 and "3 of 10 runs not ok" in text and "NOT allowed" in text, text
    assert "2 error: RuntimeError: lost (runs 7,8)" in text and "1 timeout: still running after 1 s (runs 9)" in text
    assert cli.verdict(df, 0.3)[0] == 0 and cli.verdict(df, 0.29)[0] == 1
    assert cli.verdict(df[df["status"] == "ok"], 0.0) == (0, "")


DASK = os.path.join(os.path.dirname(sys.executable), "dask")


class DaskCluster:
    """A `dask scheduler` and `dask worker` processes of this environment (its bin/dask), each
    its own process started in cwd (not the checkout), on the loopback only, without PYTHONPATH:
    what they import comes from the environment. Every wait is bounded; stop() ends them with
    SIGTERM (SIGKILL after 30 s) and returns their exit statuses."""

    def __init__(self, cwd, env=None):
        self.cwd = cwd
        os.makedirs(cwd, exist_ok=True)
        self.env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        self.env.update(env or {})
        self.procs = []
        sched_file = os.path.join(cwd, "scheduler.json")
        self._start("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--dashboard-address", "127.0.0.1:0", "--scheduler-file", sched_file])
        t0 = time.monotonic()
        while not os.path.exists(sched_file):
            assert self.procs[0].poll() is None, f"dask scheduler exited: {self.log('scheduler')}"
            assert time.monotonic() - t0 < 60, f"no scheduler file after 60 s: {self.log('scheduler')}"
            time.sleep(0.2)
        time.sleep(0.2)  # written in one go, but let it land
        with open(sched_file, encoding="utf-8") as f:
            self.address = json.load(f)["address"]

    def _start(self, name, args, env=None):
        log = open(os.path.join(self.cwd, f"{name}.log"), "w")
        p = subprocess.Popen([DASK] + args, cwd=self.cwd, env=env or self.env, stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True)
        p.name = name
        self.procs.append(p)
        log.close()
        return p

    def worker(self, name, env=None):
        e = dict(self.env, **(env or {}))
        return self._start(name, ["worker", self.address, "--name", name, "--nthreads", "1",
                                  "--host", "127.0.0.1", "--no-dashboard", "--dashboard-address", "127.0.0.1:0",
                                  "--death-timeout", "60"], e)

    def log(self, name):
        with open(os.path.join(self.cwd, f"{name}.log"), encoding="utf-8", errors="replace") as f:
            return f.read()[-3000:]

    def pids(self):
        """Every process of the cluster (the dask commands and what they started)."""
        import psutil
        out = set()
        for p in self.procs:
            try:
                pp = psutil.Process(p.pid)
                out |= {pp.pid} | {c.pid for c in pp.children(recursive=True)}
            except psutil.NoSuchProcess:
                pass
        return out

    def listening(self):
        """The addresses the cluster's processes listen on."""
        import psutil
        out = []
        for pid in self.pids():
            try:
                out += [c.laddr for c in psutil.Process(pid).net_connections("inet")
                        if c.status == psutil.CONN_LISTEN]
            except psutil.NoSuchProcess:
                pass
        return out

    def stop(self, procs=None):
        procs = self.procs[::-1] if procs is None else procs
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        codes = {}
        for p in procs:
            try:
                codes[p.name] = p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                codes[p.name] = f"killed after 30 s: {p.wait()}"
        return codes


def _cli(*args, timeout=300):
    return subprocess.run([sys.executable, os.path.join(ROOT, "tools", "campaign", "cli.py")] + list(args),
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT)


@pytest.mark.serial  # wall-clock (conftest.py)
def test_campaign_on_a_dask_cluster(smoke, tmp_path):
    """An existing Dask cluster, started as a team that outgrows one machine would: `dask
    scheduler` and two `dask worker` processes of the project's environment, from another
    working directory, on the loopback. cli.py run --scheduler runs runs 0-3 of the smoke
    campaign on them (their worker processes, not the client's), exit 0, rows equal to the
    LocalCluster's bit for bit (every column but timings and pids). A campaign whose runs are
    all refused exits 1 and says how many and why (0 with --allow-failures 1); a third worker
    that imports another copy of the package, or none, is named before anything runs (exit 2).
    Every process listens on 127.0.0.1 only, and they all exit 0 on SIGTERM."""
    df_local, _, _, out_local = smoke
    cl = DaskCluster(str(tmp_path / "cluster"))
    try:
        for i in range(2):
            cl.worker(f"w{i}")
        from distributed import Client
        with Client(cl.address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=120)
            assert len(client.scheduler_info()["workers"]) == 2
        listen = cl.listening()
        assert listen and all(a.ip == "127.0.0.1" for a in listen), listen

        out = tmp_path / "on-cluster"
        p = _cli("run", os.path.join(CAMPAIGNS, "smoke.toml"), "--scheduler", cl.address, "--only", "0-3",
                 "--out", str(out), "--no-progress", "--no-report")
        assert p.returncode == 0, p.stdout + p.stderr
        import pandas as pd
        remote = pd.read_parquet(out / "results.parquet")
        local = pd.read_parquet(out_local / "results.parquet")
        assert list(remote["run_id"]) == [0, 1, 2, 3] and (remote["status"] == "ok").all()
        assert set(remote["worker_pid"]) <= cl.pids(), "the runs did not run in the cluster's workers"
        for i in range(4):
            r = remote[remote["run_id"] == i].iloc[0].to_dict()
            old = local[local["run_id"] == i].iloc[0].to_dict()
            assert cli.compare(r, old) == [], (i, cli.compare(r, old))
        # the comparison sees one changed character of a hash, and a changed output
        flip = "1" if r["plant_sha256"][-1] != "1" else "2"
        assert cli.compare(dict(r, plant_sha256=r["plant_sha256"][:-1] + flip), r)
        assert cli.compare(dict(r, out_t_below_1deg_s=r["out_t_below_1deg_s"] + 0.5), r)

        # failed runs: the exit status and the reason (every run's epoch past the IGRF's 2030)
        text = open(os.path.join(CAMPAIGNS, "smoke.toml")).read()
        assert 'epoch_offset_days = { dist = "uniform", low = 0.0, high = 365.0 }' in text
        bad = tmp_path / "refused.toml"
        bad.write_text(text.replace('name = "smoke"', 'name = "refused"').replace(
            'epoch_offset_days = { dist = "uniform", low = 0.0, high = 365.0 }',
            'epoch_offset_days = { dist = "uniform", low = 3000.0, high = 3001.0 }'))
        p = _cli("run", str(bad), "--scheduler", cl.address, "--only", "0-1", "--out", str(tmp_path / "r"),
                 "--no-progress", "--no-report")
        assert p.returncode == 1, p.stdout + p.stderr
        assert "2 of 2 runs not ok" in p.stderr and "2 invalid:" in p.stderr and "epoch_utc" in p.stderr, p.stderr
        p = _cli("run", str(bad), "--scheduler", cl.address, "--only", "0-1", "--out", str(tmp_path / "r"),
                 "--no-progress", "--no-report", "--allow-failures", "1")
        assert p.returncode == 0 and "allowed by --allow-failures 1" in p.stderr, p.stdout + p.stderr

        # a worker whose environment imports another copy of the package, then one with none
        for what, pkg, said in (("copy", "copy", "imports adcs_campaign from"), ("none", None, "cannot load")):
            shadow = tmp_path / f"shadow-{what}"
            (shadow / "adcs_campaign").mkdir(parents=True)
            if pkg:
                for f in os.listdir(os.path.join(ROOT, "tools", "campaign")):
                    if f.endswith(".py"):
                        shutil.copy(os.path.join(ROOT, "tools", "campaign", f), shadow / "adcs_campaign" / f)
            else:  # a module of that name, not the package: adcs_campaign.task cannot be imported
                os.rmdir(shadow / "adcs_campaign")
                (shadow / "adcs_campaign.py").write_text('"""not the package"""\n')
            w = cl.worker(f"odd-{what}", env={"PYTHONPATH": str(shadow)})
            with Client(cl.address, timeout="30s") as client:
                client.wait_for_workers(3, timeout=120)
            p = _cli("run", os.path.join(CAMPAIGNS, "smoke.toml"), "--scheduler", cl.address, "--only", "0",
                     "--out", str(tmp_path / f"odd-{what}"), "--no-progress", "--no-report")
            assert p.returncode == 2 and f"worker odd-{what} " in p.stderr and said in p.stderr, p.stderr
            assert "worker w0 " not in p.stderr and "worker w1 " not in p.stderr, p.stderr
            codes = cl.stop([w])
            cl.procs.remove(w)
            assert codes == {f"odd-{what}": 0}, codes
            with Client(cl.address, timeout="30s") as client:
                t0 = time.monotonic()
                while len(client.scheduler_info()["workers"]) != 2:
                    assert time.monotonic() - t0 < 60, "the scheduler still lists the stopped worker"
                    time.sleep(0.2)
    finally:
        codes = cl.stop()
    assert codes == {"w1": 0, "w0": 0, "scheduler": 0}, (codes, cl.log("scheduler"))


def test_hil_session_runs_equal_sil(tmp_path):
    """mode = "hil": the run as a lock-step HIL session (adcs-plant and adcs-fsw on a virtual
    CAN bus, User-Mode Linux here) writes the same plant.csv and bus.log, bit for bit, as the
    same run in SIL: the dispersions, board keys included, reach the HIL plant the same way.
    Without a bus it fails, or, with ADCS_ALLOW_NO_VCAN=1, skips saying why."""
    sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
    import vcanrun
    choice = vcanrun.probe()
    if choice.mode is None:
        if os.environ.get("ADCS_ALLOW_NO_VCAN") == "1":
            pytest.skip(f"no vcan bus: {choice.reason}")
        pytest.fail(f"no vcan bus can be brought up here ({choice.reason}); this test needs one "
                    "(set ADCS_ALLOW_NO_VCAN=1 to skip it knowingly)")
    doc = base_doc()
    doc["campaign"].update(name="hil", runs=1, duration_s=20.0, seed=5, timeout_s=300.0)
    doc["dispersions"] = {"rate_deg_s": {"dist": "uniform", "low": 2.0, "high": 10.0},
                          "mag_bias_nT": {"dist": "normal", "mean": 0.0, "sigma": 200.0},
                          "mtq_misalign_deg": {"dist": "uniform", "low": 1.0, "high": 2.0}}
    rows = {}
    for mode in ("sil", "hil"):
        d = copy.deepcopy(doc)
        d["campaign"]["mode"] = mode
        sp = spec.check(d)
        sp["file"] = os.path.join(CAMPAIGNS, "smoke.toml")  # only for the metadata
        df, _, _ = cli.run_campaign(sp, str(tmp_path / mode), workers=1, progress=False)
        rows[mode] = df.iloc[0]
        assert rows[mode]["status"] == "ok", rows[mode]["reason"]
    assert rows["hil"]["plant_sha256"] == rows["sil"]["plant_sha256"]
    assert rows["hil"]["bus_sha256"] == rows["sil"]["bus_sha256"]
    assert rows["hil"]["out_cycles"] == rows["sil"]["out_cycles"] == 199
