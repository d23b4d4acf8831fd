"""The Cortex-M3 budgets of the flight routines (tools/bench/budgets.txt, asserted by
make target-test through tools/bench/routines.py --check): the committed budgets hold, a budget
below its figure fails and is named, a budget naming no figure fails. One measurement run.

Needs the Cortex-M3 bench and flash-probe images (make target-test or make bench builds them)."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "bench", "routines.py")
BUDGETS = os.path.join(ROOT, "tools", "bench", "budgets.txt")
IMAGES = [os.path.join(ROOT, "build", "cm3", "bin", "bench", s + ".elf")
          for s in ("igrf_fixed", "igrf_float", "prop_fixed", "prop_float", "adcs_fixed",
                    "adcs_float")]

pytestmark = pytest.mark.skipif(not all(os.path.exists(i) for i in IMAGES),
                                reason="Cortex-M3 bench images not built (make target-test)")


def test_budgets_hold_and_a_tight_one_fails(tmp_path):
    lines = open(BUDGETS, encoding="ascii").read()
    extra = tmp_path / "budgets.txt"
    # the committed budgets, one impossible budget, and one naming nothing
    extra.write_text(lines + "prop_fixed fx_att_prop_exp instructions 10\n"
                     "prop_fixed no_such_case instructions 10\n", encoding="ascii")
    p = subprocess.run([sys.executable, TOOL, "--check", str(extra)], capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 1, p.stdout + p.stderr
    over = [l for l in p.stdout.splitlines() if "OVER BUDGET" in l]
    assert over == ["budget prop_fixed fx_att_prop_exp instructions: "
                    + over[0].split(": ", 1)[1].split(" <=")[0] + " <= 10: OVER BUDGET"]
    assert "no figure prop_fixed no_such_case instructions" in p.stderr
    committed = [l for l in p.stdout.splitlines() if l.startswith("budget ")][:-1]
    n = sum(1 for l in lines.splitlines() if l.split("#")[0].strip())
    assert len(committed) == n and all(l.endswith(": ok") for l in committed), p.stdout
