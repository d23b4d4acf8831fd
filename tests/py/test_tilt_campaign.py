"""The tilt hold against the energy law on a reduced 3U campaign (fsw/ctrl/README.md "Tilt hold").

Runs 0 and 6 of tools/campaign/campaigns/tilt-3u-{tilt,energy}.toml (the same draws: the 3U
preset, full environment, MEKF knowledge, the residual dipole subtracted, dispersed inertia,
centre of mass, residual dipole, epoch, solar activity, attitude and tumble; ten orbits; the tilt hold
with the dictionary's gains, tools/ctrl/tilt_gains.py's pole at 6 w_o and its yaw damping
k_dz = k_d I_z / I_h): run 0 (F10.7 109) meets the goal with both laws, run 6 (F10.7 233) with
the tilt hold only (with k_dz = k_d it was 31.1 deg, the yaw damping's horizontal torque: the
README's "The yaw spin's cross-coupling"). A campaign run is deterministic, so the figures of these
runs are the campaign's, held at their recorded size (the tilt of the minimum axis over orbits
6-10, tools/ctrl/tilt_campaign.py):

- the tilt hold's and the energy law's median and 95th percentile per run at their recorded
  values (+- 0.01 deg);
- the MEKF held: no POINTING -> DETUMBLE fallback, no vector gated, one DETUMBLE -> POINTING
  transition at the same time for both laws (the mode manager's transitions unchanged);
- negative control: the energy law on runs 0 and 6 does not meet the tilt hold's median (it sits
  2.5 and 14.7 deg higher: the check can fail, and fails on the law it tells apart).

The figures are NOT the goal (median <= 5 deg, p95 <= 10 deg in 90 % of the runs): neither law
meets it on this campaign (the README says how far). About 4 x 2.5 minutes on two workers (at
load 2; 15 minutes at load 25).
"""
import os
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "ctrl"))
import adcs_campaign  # noqa: E402  (the project's package: missing is an error, never a skip)
from adcs_campaign import cli, spec  # noqa: E402
import tilt_campaign  # noqa: E402

CAMPAIGNS = os.path.join(ROOT, "tools", "campaign", "campaigns")
RUNS = [0, 6]
# cli.py run FILE --only 0-9, orbits 6-10 (fsw/ctrl/README.md "Tilt hold"): median, p95 [deg]
# measured with the Earth's albedo on the sun sensors (the presets' default, the CERES map) and the
# onboard albedo prediction; before them run 0 was 2.171 / 6.388 and 3.952 / 7.537, run 6
# 6.101 / 51.066 and 16.197 / 22.602; with the albedo and k_dz = k_d (the yaw damped as hard as
# the horizontal axes) the tilt hold was 2.198 / 6.607 and 31.082 / 76.718
TILT = {0: (1.390, 3.414), 6: (1.488, 5.017)}
ENERGY = {0: (3.926, 7.521), 6: (16.215, 22.564)}
BETTER = [0, 6]  # the runs where the tilt hold's median beats the energy law's


def _run(tmp_path, law):
    sp = spec.load(os.path.join(CAMPAIGNS, f"tilt-3u-{law}.toml"))
    out = tmp_path / law
    df, _, _ = cli.run_campaign(sp, str(out), workers=2, ids=RUNS, progress=False)
    assert (df["status"] == "ok").all(), df[["run_id", "status", "reason"]]
    assert _knowledge_lost(df) == [], _knowledge_lost(df)
    # negative control: one fallback and one gated vector are each seen
    bad = df.copy()
    bad.loc[bad.index[0], "out_transitions_pointing_detumble"] = 1
    bad.loc[bad.index[-1], "out_est_gated"] = 1
    assert len(_knowledge_lost(bad)) == 2, _knowledge_lost(bad)
    return tilt_campaign.figures(str(out), 5.0)[1], dict(zip(df["run_id"], df["out_t_first_pointing_s"]))


def _knowledge_lost(df):
    """The runs whose knowledge did not hold in POINTING: a POINTING -> DETUMBLE fallback, a
    gated MEKF vector, or other than one DETUMBLE -> POINTING transition."""
    out = []
    for _, r in df.iterrows():
        if r["out_transitions_pointing_detumble"] != 0 or r["out_est_gated"] != 0 or \
                r["out_transitions_detumble_pointing"] != 1:
            out.append((int(r["run_id"]), int(r["out_transitions_pointing_detumble"]),
                        int(r["out_est_gated"]), int(r["out_transitions_detumble_pointing"])))
    return out


@pytest.mark.skipif(os.path.dirname(adcs_campaign.__file__) != os.path.join(ROOT, "tools", "campaign"),
                    reason="the environment's adcs_campaign is another checkout's")
def test_tilt_hold_against_energy_law(tmp_path):
    tilt, t_tilt = _run(tmp_path, "tilt")
    energy, t_energy = _run(tmp_path, "energy")
    assert t_tilt == t_energy, (t_tilt, t_energy)  # the same transition, the same second
    print("\nrun: tilt hold median / p95, energy law median / p95 [deg]")
    for r in RUNS:
        print(r, tilt[r][:2], energy[r][:2])
        assert tilt[r][0] == pytest.approx(TILT[r][0], abs=0.01), (r, tilt[r])
        assert tilt[r][1] == pytest.approx(TILT[r][1], abs=0.01), (r, tilt[r])
        assert energy[r][0] == pytest.approx(ENERGY[r][0], abs=0.01), (r, energy[r])
        assert energy[r][1] == pytest.approx(ENERGY[r][1], abs=0.01), (r, energy[r])
    for r in BETTER:
        # negative control: the energy law misses the tilt hold's median bound on the same run
        assert energy[r][0] > TILT[r][0] + 0.01, (r, energy[r], TILT[r])
