"""The knowledge goal with the Earth's albedo on the sun sensors (tools/campaign/campaigns/
knowledge-albedo-3u.toml; fsw/adcs/README.md "Knowledge under albedo") at a reduced size: the
campaign's first runs, drawn as the full campaign draws them, through the same campaign code
(Dask, Parquet), runs 3-5, judged by tools/mission/estimation.py goal_rows: sunlit RMS <= 2 deg and eclipse
RMS <= 5 deg over the second orbit, valid knowledge. Every one of them meets it with the onboard
albedo prediction; negative control: the same runs with the prediction off (est.alb = 0): two
of the three miss it. About a minute and a half of CPU (six runs of two orbits)."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "mission"))
import estimation  # noqa: E402

CAMPAIGN = os.path.join(ROOT, "tools", "campaign", "campaigns", "knowledge-albedo-3u.toml")
# runs 3-5 of the 50 (the sun sensors' calibration dispersed per photodiode, the knowledge error
# in the body frame, hil/harness/score.c): with the prediction 1.65 / 0.83 / 0.59 deg sunlit
# RMS, 0.62 / 0.61 / 0.48 eclipse; with it off 6.79 / 1.01 / 3.26 sunlit (0.79 / 0.61 / 0.46
# eclipse): two of the three miss the goal (the whole campaign: fsw/adcs/README.md's
# knowledge-albedo figures)
ONLY = "3-5"


def run_campaign(tmp_path, name, extra_sets):
    text = open(CAMPAIGN).read()
    text = text.replace('name = "knowledge-albedo-3u"', f'name = "{name}"')
    text = text.replace('sets = { "est.src" = 1 }', "sets = { " + ", ".join(
        f'"{k}" = {v}' for k, v in [("est.src", 1)] + extra_sets) + " }")
    f = tmp_path / f"{name}.toml"
    f.write_text(text)
    out = tmp_path / name
    r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "campaign", "cli.py"), "run", str(f),
                        "--only", ONLY, "--out", str(out), "--workers", "2", "--no-progress",
                        "--allow-failures", "0"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
    import pyarrow.parquet as pq
    rows = pq.read_table(os.path.join(out, "results.parquet")).to_pylist()
    g = estimation.goal_rows(rows)
    for rid, lit, ecl, val, met in g:
        print(f"{name} run {rid}: sunlit RMS {lit:.3f} deg, eclipse RMS {ecl:.3f} deg, valid {val:.3f}, "
              f"{'met' if met else 'NOT MET'}")
    return g


@pytest.mark.serial
def test_knowledge_goal_with_albedo_and_without_the_prediction(tmp_path):
    on = run_campaign(tmp_path, "alb-on", [])
    assert len(on) == 3 and all(x[4] for x in on), on
    off = run_campaign(tmp_path, "alb-off", [("est.alb", 0)])
    assert len(off) == 3 and sum(1 for x in off if not x[4]) >= 2, off
