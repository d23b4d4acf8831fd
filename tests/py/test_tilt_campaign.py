"""The tilt hold against the energy law on a reduced 3U campaign (fsw/ctrl/README.md "Tilt hold").

Runs 0 and 6 of tools/campaign/campaigns/tilt-3u-{tilt,energy}.toml (the same draws: the 3U
preset, full environment, MEKF knowledge, the residual dipole subtracted, dispersed inertia,
centre of mass, residual dipole, epoch, solar activity, attitude and tumble; ten orbits; the tilt hold
with the dictionary's gains, tools/ctrl/tilt_gains.py's pole at 6 w_o), two of the first ten
whose MEKF held over orbits 6-10 with that law. A campaign run is deterministic, so the figures of
these runs are the ten-run campaign's, held at their recorded size (the tilt of the minimum axis
over orbits 6-10, tools/ctrl/tilt_campaign.py):

- the tilt hold's median and 95th percentile per run at their recorded values (+- 0.01 deg);
- negative control: the energy law on the same runs does not meet the tilt hold's medians (it
  sits 35-50 deg higher: the check can fail, and fails on the law it tells apart).

The figures are NOT the goal (median <= 5 deg, p95 <= 10 deg in 90 % of the runs): neither law
meets it on this campaign (the README says why). About 4 x 3 minutes on two workers.
"""
import os
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "ctrl"))
adcs_campaign = pytest.importorskip("adcs_campaign")
from adcs_campaign import cli, spec  # noqa: E402
import tilt_campaign  # noqa: E402

CAMPAIGNS = os.path.join(ROOT, "tools", "campaign", "campaigns")
RUNS = [0, 6]
# cli.py run FILE --only 0-9, orbits 6-10 (fsw/ctrl/README.md "Tilt hold"): median, p95 [deg]
TILT = {0: (4.18, 44.18), 6: (15.22, 78.10)}
ENERGY = {0: (53.90, 86.20), 6: (50.81, 85.22)}


def _run(tmp_path, law):
    sp = spec.load(os.path.join(CAMPAIGNS, f"tilt-3u-{law}.toml"))
    out = tmp_path / law
    df, _, _ = cli.run_campaign(sp, str(out), workers=2, ids=RUNS, progress=False)
    assert (df["status"] == "ok").all(), df[["run_id", "status", "reason"]]
    return tilt_campaign.figures(str(out), 5.0)[1]


@pytest.mark.skipif(os.path.dirname(adcs_campaign.__file__) != os.path.join(ROOT, "tools", "campaign"),
                    reason="the environment's adcs_campaign is another checkout's")
def test_tilt_hold_against_energy_law(tmp_path):
    tilt = _run(tmp_path, "tilt")
    energy = _run(tmp_path, "energy")
    print("\nrun: tilt hold median / p95, energy law median / p95 [deg]")
    for r in RUNS:
        print(r, tilt[r][:2], energy[r][:2])
        assert tilt[r][0] == pytest.approx(TILT[r][0], abs=0.01), (r, tilt[r])
        assert tilt[r][1] == pytest.approx(TILT[r][1], abs=0.01), (r, tilt[r])
        assert energy[r][0] == pytest.approx(ENERGY[r][0], abs=0.01), (r, energy[r])
        # negative control: the energy law misses the tilt hold's median bound on the same run
        assert energy[r][0] > TILT[r][0] + 0.01, (r, energy[r], TILT[r])
