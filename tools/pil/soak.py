"""make pil-soak: the main job's scenario and options (hil/hil.mk: ctrl-detumble-3u, seed 1,
the ADCS application, lock-step) for PIL_SOAK_ORBITS orbits (default 1, rounded up to whole
seconds), once with the host fixed-point node (adcs-fsw) and once with the Cortex-M3 image of
each board in PIL_SOAK_BOARDS (default every board of the port, hil/py/pil.py BOARDS:
hil/session --flight-node cm3 --board B); every verdict must be ok and each image's bus log and
plant trajectory (bus.log, plant.csv) equal the host node's byte for byte. Prints the figures of both runs and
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
import pil  # noqa: E402
import stats_file  # noqa: E402

SCENARIO = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
OPTS = {"law": "adcs", "seed": 1}


def main() -> int:
    orbits = float(os.environ.get("PIL_SOAK_ORBITS", "1"))
    dur = float(math.ceil(hil_session._orbit_duration_s(SCENARIO, orbits)))
    base = os.path.join(ROOT, "build", "hil", "pil-soak")
    boards = [b for b in os.environ.get("PIL_SOAK_BOARDS", ",".join(pil.BOARDS)).split(",") if b]
    runs = {}
    for node in ["host"] + [f"cm3:{b}" for b in boards]:
        kind, _, board = node.partition(":")
        out = os.path.join(base, node.replace(":", "-") if board != pil.DEFAULT_BOARD else kind)
        t0 = time.monotonic()
        s = hil_session.run_session(SCENARIO, out, dur, flight_node=kind, report=kind == "cm3",
                                    progress_s=600, board=board or pil.DEFAULT_BOARD, **OPTS)
        wall = time.monotonic() - t0
        runs[node] = (out, s, wall)
        print(f"pil-soak: {node} node, {dur:.0f} s ({orbits:g} orbit): "
              f"{'ok' if s['ok'] else 'FAILED: ' + '; '.join(s['why_not_ok'])}, {wall:.0f} s "
              f"wall ({dur / wall:.1f} x real time with the boot), session folder {out}",
              flush=True)
    equal = {}
    rec = {"duration_s": dur, "orbits": orbits, "host_wall_s": round(runs["host"][2], 1),
           "load_average": round(os.getloadavg()[0], 1)}
    for board in boards:
        node = f"cm3:{board}"
        k = "" if board == pil.DEFAULT_BOARD else board.replace("-", "_") + "_"
        for name in ("bus.log", "plant.csv"):
            a, b = (open(os.path.join(runs[n][0], name), "rb").read() for n in ("host", node))
            equal[(board, name)] = a == b
            print(f"pil-soak: {name} of the cm3 image on {board} == the host node's: "
                  f"{'yes' if a == b else 'NO'} ({len(a):,} bytes)")
        c = runs[node][1].get("cm3", {})
        print(f"pil-soak: target {board}: {c.get('cm3_instructions_per_cycle')} instructions per "
              f"control cycle (worst {c.get('cm3_instructions_cycle_max')}), stack high-water mark "
              f"{stats_file.values(os.path.join(runs[node][0], 'fsw-stats.txt')).get('cm3_stack_high_water_B')} B, "
              f"starts {c.get('cm3_starts')}, last fault cause {c.get('cm3_last_cause')}")
        rec.update({f"{k}cm3_wall_s": round(runs[node][2], 1),
                    f"{k}cm3_x": round(dur / runs[node][2], 1),
                    f"{k}equal": "yes" if all(v for (b, _), v in equal.items() if b == board)
                    else "no",
                    f"{k}instructions_per_cycle": c.get("cm3_instructions_per_cycle"),
                    f"{k}instructions_cycle_max": c.get("cm3_instructions_cycle_max")})
    ok = all(r[1]["ok"] for r in runs.values()) and all(equal.values())
    rec.update({"ok": "yes" if ok else "no", "boards": ",".join(boards)})
    figures.record("pil-soak", rec)
    print(f"pil-soak: {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
