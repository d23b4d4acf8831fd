"""Runs build/host/bin/adcs-env (the plant's environment models) on a batch of queries."""
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
ADCS_ENV = ROOT / "build" / "host" / "bin" / "adcs-env"


def query(lines):
    """Sends one query per line, returns the answers as lists of floats (one per query)."""
    assert ADCS_ENV.exists(), f"{ADCS_ENV} missing: run make first"
    res = subprocess.run([str(ADCS_ENV)], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=False, timeout=60)
    out = res.stdout.strip().split("\n")
    assert len(out) == len(lines), res.stdout + res.stderr
    for q, a in zip(lines, out):
        assert not a.startswith("error"), f"{q} -> {a}"
    return [[float(x) for x in a.split()] for a in out]
