"""One run of a campaign, as a Dask task: the worker side. Standard library only. The scheduler
and the workers import it from the installed package (adcs_campaign.task, pyproject.toml), so
a worker needs the project's environment and the repository's build at the path the client has.

run_one(job) runs adcs-sil (or a lock-step HIL session, job["mode"] == "hil") on the job's
scenario text in a private folder and returns one results row: status and reason, exit code,
wall time, every "name value" of the run's summary (hil_harness_print and the flight node's
counters) as out_<name>, the pointing and knowledge statistics per orbit from plant.csv, and
the SHA-256 of plant.csv and bus.log (what "reproduces bit for bit" is checked on). It never
raises for a run that went wrong: a run that fails validation, crashes, exits non-zero or
times out comes back with its status and reason, and the campaign goes on.

Status: ok | failed (ran, exit status 1: lock-step misses or a step error) | invalid (refused
before anything was written: the reason is adcs-sil's message naming the key) | crash (killed
by a signal, or an exit status other than 0, 1, 2) | timeout | error (the task itself).
"""
import csv
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def _sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for b in iter(lambda: f.read(1 << 20), b""):
            h.update(b)
    return h.hexdigest()


def parse_summary(text):
    """{name: int | float | str} of "name value" lines."""
    out = {}
    for line in text.splitlines():
        k, sep, v = line.strip().partition(" ")
        if not sep or not k:
            continue
        v = v.strip()
        try:
            out[k] = int(v)
        except ValueError:
            try:
                out[k] = float(v)
            except ValueError:
                out[k] = v
    return out


def _pct(xs, p):
    """Percentile p (0..100) of sorted xs, linear between order statistics (numpy's default)."""
    if not xs:
        return float("nan")
    h = (len(xs) - 1) * p / 100.0
    lo = math.floor(h)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (h - lo) * (xs[hi] - xs[lo])


def orbit_stats(csv_path, orbit_s):
    """Per orbit k = 1, 2, ...: the tilt of the minimum axis from the LVLH vertical (plant.csv
    tilt_deg: the pointing error) p50 / p95 / max, and the knowledge error (know_err_deg where
    knowledge is valid) p95 and max; from the second orbit on, the knowledge error's RMS in
    sunlight (sun_frac 1) and in eclipse (sun_frac 0) and the share of rows with valid knowledge
    (know_lit_rms_deg, know_ecl_rms_deg, know_valid_share: the knowledge goal's figures).
    Returns (row, n_orbits)."""
    buckets = {}
    lit, ecl, n2, v2 = [], [], 0, 0
    with open(csv_path, newline="", encoding="ascii") as f:
        for r in csv.DictReader(f):
            t = float(r["t_s"])
            k = int(t // orbit_s) + 1
            b = buckets.setdefault(k, ([], []))
            b[0].append(float(r["tilt_deg"]))
            ke = float(r["know_err_deg"])
            if ke >= 0.0:
                b[1].append(ke)
            if t >= orbit_s:
                n2 += 1
                sf = float(r["sun_frac"])
                if ke >= 0.0:
                    v2 += 1
                    if sf >= 1.0:
                        lit.append(ke)
                    elif sf <= 0.0:
                        ecl.append(ke)
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")  # noqa: E731
    row = {"know_lit_rms_deg": rms(lit), "know_ecl_rms_deg": rms(ecl),
           "know_valid_share": v2 / n2 if n2 else float("nan")}
    for k, (tilt, know) in sorted(buckets.items()):
        tilt.sort()
        know.sort()
        row[f"tilt_orbit{k}_p50_deg"] = _pct(tilt, 50)
        row[f"tilt_orbit{k}_p95_deg"] = _pct(tilt, 95)
        row[f"tilt_orbit{k}_max_deg"] = tilt[-1] if tilt else float("nan")
        row[f"know_orbit{k}_p95_deg"] = _pct(know, 95)
        row[f"know_orbit{k}_max_deg"] = know[-1] if know else float("nan")
    return row, len(buckets)


def read_timeseries(csv_path):
    """plant.csv as {column: [float]} (mode and know as integers)."""
    cols = {}
    with open(csv_path, newline="", encoding="ascii") as f:
        rd = csv.reader(f)
        head = next(rd)
        for h in head:
            cols[h] = []
        for r in rd:
            for h, v in zip(head, r):
                cols[h].append(float(v))
    return cols


# Flight parameters that describe the run's time, not the satellite: they follow the run's epoch
# as the ground sets them for the day it flies (the uplinked orbit, and the TT of the flight
# clock's zero that the onboard Sun model counts from). Pinned to the nominal epoch's, a run
# with epoch_offset_days d flies an onboard Sun about d degrees away from the Sun.
EPOCH_PARAMS = ("uplink.", "est.tt0_s")


def flight_sets(sil, scn, law_args, nominal, timeout_s):
    """--set NAME=VALUE for every flight parameter of this scenario that differs from the
    nominal set (EPOCH_PARAMS excepted: they follow the run's epoch). Raises RuntimeError with
    adcs-sil's message when the scenario is refused."""
    r = subprocess.run([sil, scn, "--print-params"] + law_args, capture_output=True, text=True,
                       timeout=timeout_s, check=False)
    if r.returncode != 0:
        raise RuntimeError((r.stderr.strip().splitlines() or ["--print-params failed"])[-1])
    sets = []
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and not parts[0].startswith(EPOCH_PARAMS) and parts[0] in nominal \
                and nominal[parts[0]] != parts[1]:
            sets += ["--set", f"{parts[0]}={nominal[parts[0]]}"]
    return sets


def _workdir(mode):
    """A private folder, in memory for SIL; for HIL on the disk, which User-Mode Linux sees
    through hostfs (its /dev/shm is the guest's own)."""
    shm = os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK)
    return tempfile.mkdtemp(prefix="adcs-campaign-", dir="/dev/shm" if shm and mode == "sil" else None)


def probe(root):
    """What a worker is (runner.check_workers asks each before a campaign on an existing
    cluster): where it imports this package from, and whether it has the build the task runs."""
    sil = os.path.join(root, "build", "host", "bin", "adcs-sil")
    return {"package": os.path.dirname(os.path.abspath(__file__)), "sil": sil,
            "has_sil": os.access(sil, os.X_OK), "python": sys.executable, "cwd": os.getcwd()}


def run_one(job):
    """job: run_id, root, scenario_text, args (adcs-sil options but --out), mode, timeout_s,
    orbit_s, nominal_params ({name: text} or None), timeseries (bool), keep (a folder to
    copy the run into, or None). Returns the results row (and "_timeseries" on request)."""
    t_task = time.monotonic()
    row = {"run_id": job["run_id"], "status": "error", "reason": "", "exit_code": None,
           "wall_s": float("nan"), "host": os.uname().nodename, "worker_pid": os.getpid(),
           "t_start_unix": time.time()}
    sil = os.path.join(job["root"], "build", "host", "bin", "adcs-sil")
    work = _workdir(job["mode"])
    try:
        scn = os.path.join(work, "run.scn")
        with open(scn, "w", encoding="ascii") as f:
            f.write(job["scenario_text"])
        out = os.path.join(work, "out")
        args = list(job["args"])
        try:
            if job.get("nominal_params"):
                args = flight_sets(sil, scn, job["law_args"], job["nominal_params"],
                                   job["timeout_s"]) + args
        except RuntimeError as e:
            row.update(status="invalid", reason=str(e), exit_code=1)
            return row
        t0 = time.monotonic()
        if job["mode"] == "hil":
            _run_hil(job, scn, out, args, row)
        else:
            _run_sil(sil, scn, out, args, job["timeout_s"], row)
        row["wall_s"] = time.monotonic() - t0
        csv_path = os.path.join(out, "plant.csv")
        if row["status"] in ("ok", "failed") and os.path.exists(csv_path):
            st, n = orbit_stats(csv_path, job["orbit_s"])
            row.update(st)
            row["orbits_seen"] = n
            row["plant_sha256"] = _sha(csv_path)
            if os.path.exists(os.path.join(out, "bus.log")):
                row["bus_sha256"] = _sha(os.path.join(out, "bus.log"))
            if job.get("timeseries"):
                row["_timeseries"] = read_timeseries(csv_path)
        if job.get("keep"):
            dst = os.path.join(job["keep"], f"run-{job['run_id']:06d}")
            shutil.rmtree(dst, ignore_errors=True)
            shutil.copytree(work, dst)
    except Exception as e:  # the row says what went wrong; the campaign goes on
        row.update(status="error", reason=f"{type(e).__name__}: {e}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
        row["task_s"] = time.monotonic() - t_task
        # the reason names files by their place in the run's folder, not by the private folder's
        # random name: a rerun gives the same reason, and equal reasons group in the verdict
        row["reason"] = row["reason"].replace(work + os.sep, "")
    return row


def _classify(rc, stderr, out_dir, row):
    last = (stderr.strip().splitlines() or [""])[-1]
    row["exit_code"] = rc
    if rc == 0:
        row["status"] = "ok"
    elif rc < 0:
        row.update(status="crash", reason=f"killed by signal {signal.Signals(-rc).name}: {last}".rstrip(": "))
    elif rc in (1, 2) and not os.path.exists(os.path.join(out_dir, "plant.csv")):
        row.update(status="invalid", reason=last)
    elif rc == 1:
        row.update(status="failed", reason=last or "exit status 1 (lock-step misses or a step error)")
    else:
        row.update(status="crash", reason=f"exit status {rc}: {last}")


def _run_sil(sil, scn, out, args, timeout_s, row):
    cmd = [sil, scn, "--quiet", "--out", out] + args
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        so, se = p.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        row.update(status="timeout", reason=f"still running after {timeout_s:g} s", exit_code=None)
        return
    _classify(p.returncode, se, out, row)
    for k, v in parse_summary(so).items():
        row[f"out_{k}"] = v


def _run_hil(job, scn, out, args, row):
    """A lock-step HIL session (hil/py/hil_session.py: adcs-plant and the flight node on a
    virtual CAN bus, inside User-Mode Linux where the kernel has no CAN) in its own process (the
    session runner takes signals, which only a main thread may); its verdict is session.json's,
    its summary plant-stats.txt."""
    cmd = [sys.executable, os.path.join(job["root"], "hil", "py", "hil_session.py"), scn,
           "--duration-s", f"{job['duration_s']:.6f}", "--out", out, "--no-report", "--progress-s", "1e6"]
    it = iter(args)
    for a in it:
        if a in ("--set", "--fault", "--law"):
            cmd += [a, next(it)]
        elif a == "--ideal-boards":
            cmd.append(a)
        elif a == "--duration-s":
            next(it)
        else:
            raise ValueError(f"a HIL session does not take {a}")
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True, cwd=job["root"])
    try:
        _, se = p.communicate(timeout=job["timeout_s"])
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGTERM)  # the session runner stops the bus and its nodes
        try:
            p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
        row.update(status="timeout", reason=f"still running after {job['timeout_s']:g} s", exit_code=None)
        return
    row["exit_code"] = p.returncode
    try:
        with open(os.path.join(out, "session.json"), encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = None
    last = (se.strip().splitlines() or [""])[-1]
    if s is None:
        row.update(status="invalid" if p.returncode in (1, 2) else "crash", reason=last)
    elif s.get("ok"):
        row["status"] = "ok"
    elif not os.path.exists(os.path.join(out, "plant.csv")):
        row.update(status="invalid", reason="; ".join(s.get("why_not_ok", [])) or last)
    else:
        row.update(status="failed", reason="; ".join(s.get("why_not_ok", [])) or last)
    try:
        with open(os.path.join(out, "plant-stats.txt"), encoding="utf-8") as f:
            for k, v in parse_summary(f.read()).items():
                row[f"out_{k}"] = v
    except OSError:
        pass
