"""The plant (adcs-sim) against Basilisk on one rigid-body + gravity-gradient scenario."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import Basilisk  # noqa: E402,F401  (bsk is pinned in requirements.txt: a missing one fails)
import plant_vs_basilisk as pvb  # noqa: E402


def test_basilisk_agrees_after_one_orbit():
    res = pvb.compare(orbits=1.0, step=0.1)
    print(f"\nplant vs Basilisk after one orbit, h = 0.1 s: attitude "
          f"{res['attitude_diff_rad']:.2e} rad, rate {res['rate_diff_rad_s']:.2e} rad/s, "
          f"position {res['position_diff_m']:.2e} m")
    assert res["libration_angle_end_rad"] > 0.1  # the body really moved
    # README: attitude 1.65e-12 rad; each bound 10x the measured figure
    assert res["attitude_diff_rad"] < 1.7e-11
    assert res["rate_diff_rad_s"] < 1.4e-14
    assert res["position_diff_m"] < 6.2e-5


def test_basilisk_sees_a_wrong_inertia():
    """Negative control: 1 % more Iy on Basilisk's side is plainly visible after one orbit."""
    i = pvb.INERTIA
    res = pvb.compare(orbits=1.0, step=0.1, bsk_inertia=(i[0], 1.01 * i[1], i[2]))
    assert res["attitude_diff_rad"] > 1e-3
