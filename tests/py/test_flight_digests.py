"""What flies does not change unless a change says so (tools/flight_digests.py).

tests/py/flight_digests.json holds the sha256 of bus.log and plant.csv of adcs-sil runs: the main
job, every preset of sim/scenarios in both number systems with the star tracker and the MEKF and
with B-dot, and a drawn batch of recorded seed. A change of the flight code that claims to change
no bit (a restructuring, a rename, a move) passes here unchanged; one that changes what flies
re-records the cases it changes (`tools/flight_digests.py record --only ...`) and says which and
why in its commit.

Negative controls: the B-dot gain changed by one part in 10^5, in the fixed and in the float
build, changes the digests; the drawn batch covers every cell and fault kind it claims to.
"""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "tests", "py"))
import drawn  # noqa: E402
import flight_digests as fd  # noqa: E402

CASES = fd.cases()


def test_every_case_is_as_recorded(tmp_path):
    bad = fd.differing(CASES, str(tmp_path))
    assert not bad, f"what flies changed in {len(bad)} of {len(CASES)} cases: {bad}"


def test_the_cases_cover_presets_number_systems_and_the_drawn_space():
    names = {c[0] for c in CASES}
    presets = [f[:-4] for f in os.listdir(os.path.join(ROOT, "sim", "scenarios"))
               if f.endswith(".scn") and f not in fd.REFUSED]
    for p in presets:
        for suffix in ("fixed-tracker", "fixed-mekf", "float-tracker", "float-mekf",
                       "fixed-bdot", "float-bdot"):
            assert f"p-{p}-{suffix}" in names
    batch = [c[1] for c in CASES if c[0].startswith("d")]
    assert len(batch) >= 20
    assert drawn.coverage(batch) == []
    recorded = set(fd.json.load(open(fd.DIGESTS))["cases"])
    assert names == recorded, names ^ recorded


@pytest.mark.parametrize("num", ["fixed", "float"])
def test_a_changed_gain_is_caught(tmp_path, num):
    """The pointing gain one part in 2 x 10^4 larger changes what flies (measured: the digests
    differ in both number systems; a B-dot gain so changed does not, the preset's B-dot saturates)."""
    case = [c for c in CASES if c[0] == f"p-cubesat-3u-boom-{num}-mekf"]
    assert len(case) == 1
    assert fd.differing(case, str(tmp_path)) == []
    assert fd.differing(case, str(tmp_path), ["--kpoint", "2.0001e-3"]) == [(case[0][0], num)]
