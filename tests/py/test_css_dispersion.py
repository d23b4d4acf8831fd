"""The sun sensor board's dispersion keys (css_scale, css_misalign_deg: sim/scenarios/README.md
"Board keys"; drawn per photodiode by tools/campaign) reach the plant's photodiodes and not the
flight's calibration: the flight parameters (the ground's calibration of the board, dictionary
0x2830) are the same with and without the keys, while the bus differs once the spacecraft is
lit. Controls: the parameter comparison does see a calibration change (--css-cal nominal), and
the same scenario twice gives the same bus (the difference is the keys', not the run's)."""

import hashlib
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
KEYS = ("css_scale = 0.05 -0.05 0.05 -0.05 0.05 -0.05\n"
        "css_misalign_deg = 0 0 3  0 0 3  3 0 0  3 0 0  0 3 0  0 3 0\n")
# the 3U preset's first sunlit row is at 1080 s (plant.csv sun_frac)
DURATION_S = "1300"


def scenario(tmp_path, name, extra):
    text = open(os.path.join(ROOT, "sim", "scenarios", "cubesat-3u.scn")).read()
    f = tmp_path / f"{name}.scn"
    f.write_text(text + "\n" + extra)
    return str(f)


def params(scn, *extra):
    r = subprocess.run([SIL, scn, "--print-params", *extra], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return [line for line in r.stdout.splitlines() if line.startswith("css.")]


def bus_sha(scn, out):
    r = subprocess.run([SIL, scn, "--duration-s", DURATION_S, "--out", str(out), "--quiet"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
    return hashlib.sha256(open(os.path.join(out, "bus.log"), "rb").read()).hexdigest()


def test_css_keys_reach_the_plant_not_the_flight(tmp_path):
    plain = scenario(tmp_path, "plain", "")
    keyed = scenario(tmp_path, "keyed", KEYS)
    p0, p1 = params(plain), params(keyed)
    assert len(p0) >= 6 * 4, p0  # six boresights and gains at least
    assert p0 == p1, "the flight's sun sensor calibration moved with the plant's dispersion"
    # control: the comparison sees a calibration that did change
    assert params(plain, "--css-cal", "nominal") != p0
    a = bus_sha(plain, tmp_path / "a")
    a2 = bus_sha(plain, tmp_path / "a2")
    b = bus_sha(keyed, tmp_path / "b")
    assert a == a2, "the run is not deterministic: the comparison below would prove nothing"
    assert a != b, "the css keys did not reach the photodiodes"


def test_css_keys_refused_by_name(tmp_path):
    bad = scenario(tmp_path, "bad", "css_scale = 0 0 0 0 0 0.3\n")
    r = subprocess.run([SIL, bad, "--print-params"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode != 0 and "css_scale" in r.stderr, r.stderr
