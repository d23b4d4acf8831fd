#!/usr/bin/env python3
"""What flies, as digests: the sha256 of bus.log and plant.csv of adcs-sil runs that cover the
flight software (tests/py/flight_digests.json, held by tests/py/test_flight_digests.py).

A restructuring of the flight code that claims to change no bit of what flies runs
`tools/flight_digests.py verify` before and after: the main job, every preset of sim/scenarios in
both number systems and with both knowledge sources, and a drawn batch (tests/py/drawn.py, one
recorded seed: every cell of law x number system x knowledge x albedo x logger, every valid fault
kind, orbits across the altitude, inclination and eccentricity ranges). adcs-sil is the flight
node linked to the plant; the HIL and PIL sessions equal it byte for byte
(tests/py/test_hil_equals_sil.py, tests/py/test_pil.py), so these digests stand for them too.

  tools/flight_digests.py record [--only NAME...]   run every case, write the digests
  tools/flight_digests.py verify [--only NAME...]   run every case, list the ones that differ
  tools/flight_digests.py list                      the cases and their command lines
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "py"))
import drawn  # noqa: E402

SIL = os.path.join(ROOT, "build", "host", "bin", "adcs-sil")
DIGESTS = os.path.join(ROOT, "tests", "py", "flight_digests.json")
DRAW_SEED = 22
DRAW_N = 32
# The ADCS cases of a preset start at 0.3 deg/s, below the mode manager's entry rate (the boom
# CubeSat's reached POINTING at 71 s when this was written): 600 s of them fly the pointing law
# and the chosen knowledge source; the B-dot cases fly the preset's own tumble.

# Presets the flight node refuses as they stand, and why.
REFUSED = {"orsted-boom.scn": "rdip.window_s at its 0.1 s control period"}


def cases():
    """[(name, scenario path or drawn keys, adcs-sil options, number system)]"""
    out = [("main", "sim/scenarios/cubesat-3u-boom.scn",
            ["--orbits", "0.3", "--law", "adcs", "--gain", "5", "--kpoint", "2e-3", "--seed", "1"],
            "fixed")]
    scn_dir = os.path.join(ROOT, "sim", "scenarios")
    for k, scn in enumerate(sorted(f for f in os.listdir(scn_dir) if f.endswith(".scn"))):
        if scn in REFUSED:
            continue
        for num, law in (("fixed", "adcs"), ("float", "adcs-float")):
            for know in ("tracker", "mekf"):
                out.append((f"p-{scn[:-4]}-{num}-{know}", f"sim/scenarios/{scn}",
                            ["--duration-s", "600", "--tumble", "0.3", "--law", law,
                             "--knowledge", know, "--seed", str(100 + k)], num))
        for num, law in (("fixed", "bdot"), ("float", "bdot-float")):
            out.append((f"p-{scn[:-4]}-{num}-bdot", f"sim/scenarios/{scn}",
                        ["--duration-s", "200", "--law", law, "--seed", str(200 + k)], num))
    batch = drawn.draw_batch(DRAW_SEED, DRAW_N, short_s=(60.0, 120.0))
    for n, c in enumerate(batch):
        out.append((f"d{n:02d}-{drawn.law_name(c)}-{c['_knowledge']}", c,
                    ["--duration-s", str(c["_duration_s"])] + drawn.sil_args(c), c["_num"]))
    return out


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run(name, scn, args, tmp, extra=()):
    out = os.path.join(tmp, name)
    if isinstance(scn, dict):
        path = os.path.join(tmp, name + ".scn")
        drawn.write_scenario(path, scn)
        scn = path
    else:
        scn = os.path.join(ROOT, scn)
    p = subprocess.run([SIL, scn, "--out", out, "--quiet"] + args + list(extra), capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{name}: adcs-sil exited {p.returncode}: {p.stderr.strip()}")
    return {"bus_log_sha256": sha(os.path.join(out, "bus.log")),
            "plant_csv_sha256": sha(os.path.join(out, "plant.csv"))}


def commit():
    p = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                       text=True)
    return p.stdout.strip() or "unknown"


def differing(selected, tmp, extra=()):
    """The selected cases whose digests differ from the recorded ones (name, number system)."""
    want = json.load(open(DIGESTS))["cases"]
    bad = []
    for name, scn, args, num in selected:
        got = run(name, scn, args, tmp, extra)
        if any(want.get(name, {}).get(k) != v for k, v in got.items()):
            bad.append((name, num))
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=("record", "verify", "list"))
    ap.add_argument("--only", nargs="*", default=None)
    a = ap.parse_args(argv)
    selected = [c for c in cases() if a.only is None or c[0] in a.only]
    if a.what == "list":
        for name, scn, args, num in selected:
            print(name, num, scn if isinstance(scn, str) else "(drawn)", " ".join(args))
        return 0
    if a.what == "verify":
        with tempfile.TemporaryDirectory() as tmp:
            bad = differing(selected, tmp)
        for name, num in bad:
            print(f"differs: {name} ({num})")
        print(f"{len(selected) - len(bad)} of {len(selected)} cases as recorded")
        return 1 if bad else 0
    got = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, scn, args, num in selected:
            got[name] = dict(run(name, scn, args, tmp), num=num)
    if a.what == "record":
        old = json.load(open(DIGESTS)) if os.path.exists(DIGESTS) and a.only else {"cases": {}}
        old["cases"].update(got)
        old["recorded"] = f"commit {commit()}, draw seed {DRAW_SEED}, {DRAW_N} drawn cases"
        with open(DIGESTS, "w") as f:
            json.dump(old, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"recorded {len(got)} cases in {os.path.relpath(DIGESTS, ROOT)}")
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
