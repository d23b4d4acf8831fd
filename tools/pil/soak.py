"""make pil-soak: the main job's scenario and options (hil/hil.mk: ctrl-detumble-3u, seed 1,
the ADCS application, lock-step) for PIL_SOAK_ORBITS orbits (default 1, rounded up to whole
seconds), once with the host fixed-point node (adcs-fsw) and once with the Cortex-M3 image
(hil/session --flight-node cm3); both verdicts must be ok and the two bus logs and plant
trajectories (bus.log, plant.csv) equal byte for byte. Prints the figures of both runs and
records them in build/results/pil-soak.json; exit status 0 only if all of that holds.
"""

import math
import os
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import figures  # noqa: E402
import hil_session  # noqa: E402

SCENARIO = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
OPTS = {"law": "adcs", "seed": 1}


def main() -> int:
    orbits = float(os.environ.get("PIL_SOAK_ORBITS", "1"))
    dur = float(math.ceil(hil_session._orbit_duration_s(SCENARIO, orbits)))
    base = os.path.join(ROOT, "build", "hil", "pil-soak")
    runs = {}
    for node in ("host", "cm3"):
        out = os.path.join(base, node)
        t0 = time.monotonic()
        s = hil_session.run_session(SCENARIO, out, dur, flight_node=node, report=node == "cm3",
                                    progress_s=600, **OPTS)
        wall = time.monotonic() - t0
        runs[node] = (out, s, wall)
        print(f"pil-soak: {node} node, {dur:.0f} s ({orbits:g} orbit): "
              f"{'ok' if s['ok'] else 'FAILED: ' + '; '.join(s['why_not_ok'])}, {wall:.0f} s "
              f"wall ({dur / wall:.1f} x real time with the boot), session folder {out}",
              flush=True)
    equal = {}
    for name in ("bus.log", "plant.csv"):
        a, b = (open(os.path.join(runs[n][0], name), "rb").read() for n in ("host", "cm3"))
        equal[name] = a == b
        print(f"pil-soak: {name} of the cm3 image == the host node's: "
              f"{'yes' if a == b else 'NO'} ({len(a):,} bytes)")
    c = runs["cm3"][1].get("cm3", {})
    print(f"pil-soak: target: {c.get('cm3_instructions_per_cycle')} instructions per control "
          f"cycle (worst {c.get('cm3_instructions_cycle_max')}), stack high-water mark "
          f"{hil_session._stats(os.path.join(runs['cm3'][0], 'fsw-stats.txt')).get('cm3_stack_high_water_B')} B, "
          f"starts {c.get('cm3_starts')}, last fault cause {c.get('cm3_last_cause')}")
    ok = all(r[1]["ok"] for r in runs.values()) and all(equal.values())
    figures.record("pil-soak", {"duration_s": dur, "orbits": orbits, "ok": "yes" if ok else "no",
                                "equal": "yes" if all(equal.values()) else "no",
                                "host_wall_s": round(runs["host"][2], 1),
                                "cm3_wall_s": round(runs["cm3"][2], 1),
                                "cm3_x": round(dur / runs["cm3"][2], 1),
                                "instructions_per_cycle": c.get("cm3_instructions_per_cycle"),
                                "instructions_cycle_max": c.get("cm3_instructions_cycle_max"),
                                "load_average": round(os.getloadavg()[0], 1)})
    print(f"pil-soak: {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
