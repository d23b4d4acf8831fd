"""The campaign runner: one Dask task per run (tools/campaign/task.py run_one) on a Dask
distributed cluster, a LocalCluster on this machine by default (one single-threaded worker
process per core) or an existing cluster by its scheduler address. Results in Parquet, one
row per run.

The task goes to the cluster by name (adcs_campaign.task.run_one): the scheduler and every
worker import it from the project's environment, where tools/setup.sh installed this package,
and the workers need the repository built at the path the client has (the task runs
build/host/bin/adcs-sil). check_workers() says, before anything runs, which worker does not.
"""
import json
import os
import subprocess
import sys
import time

import numpy as np

from adcs_campaign import scenario as scn_mod
from adcs_campaign import spec as spec_mod
from adcs_campaign import task

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from adcs_consts import MU_EARTH_M3_S2 as MU_EARTH, orbit_period_s as _period  # noqa: E402


def orbit_period_s(nominal_text):
    d = scn_mod.values(scn_mod.parse(nominal_text))
    if d.get("orbit") == "state":
        r = np.array(scn_mod.nums(d["orbit_r_i_m"]))
        v = np.array(scn_mod.nums(d["orbit_v_i_m_s"]))
        a = 1.0 / (2.0 / np.linalg.norm(r) - v @ v / MU_EARTH)
    else:
        a = float(d["orbit_a_m"])
    return _period(a)


def sil_path():
    return os.path.join(spec_mod.ROOT, "build", "host", "bin", "adcs-sil")


class Plan:
    """What every run of a campaign shares, computed once on the client."""

    def __init__(self, spec):
        self.spec = spec
        c = spec["campaign"]
        with open(c["scenario"], encoding="utf-8") as f:
            self.nominal_text = f.read()
        scn_mod.needs(spec, self.nominal_text)
        self.orbit_s = orbit_period_s(self.nominal_text)
        dur = c["duration_s"] if "duration_s" in c else c["orbits"] * self.orbit_s
        self.duration_s = round(dur, 6)
        self.law_args = ["--law", c["law"]] + (["--ideal-boards"] if c["ideal_boards"] else [])
        self.args = self.law_args + ["--duration-s", f"{self.duration_s:.6f}"]
        for k, v in c["sets"].items():
            self.args += ["--set", f"{k}={v!r}"]
        for f in c["faults"]:
            self.args += ["--fault", f]
        self.nominal_params = None
        if not os.path.exists(sil_path()):
            raise SystemExit(f"{sil_path()}: build first (make)")
        r = subprocess.run([sil_path(), c["scenario"], "--print-params"] + self.law_args,
                           capture_output=True, text=True, check=False)
        if r.returncode != 0:
            raise spec_mod.SpecError("campaign.scenario", r.stderr.strip())
        if c["flight"] == "nominal":
            self.nominal_params = {p[0]: p[1] for p in (ln.split() for ln in r.stdout.splitlines())
                                   if len(p) >= 2}

    def principal_axes_deg(self, text):
        """The angle between the run's principal axes and the nominal ones (q_bp against the
        nominal q_bp): the products of inertia turn them."""
        q0 = scn_mod.nums(scn_mod.values(scn_mod.parse(self.nominal_text))["q_bp"])
        q1 = scn_mod.nums(scn_mod.values(scn_mod.parse(text))["q_bp"])
        c = (np.trace(scn_mod.dcm(q0).T @ scn_mod.dcm(q1)) - 1.0) / 2.0
        return float(np.degrees(np.arccos(min(1.0, max(-1.0, c)))))

    def job(self, run_id, keep=None):
        """The task of run run_id (keys with "_" stay on the client: the row's inputs)."""
        inputs = spec_mod.draw(self.spec, run_id)
        seed = spec_mod.sim_seed(self.spec, run_id)
        c = self.spec["campaign"]
        text = scn_mod.truth(self.nominal_text, inputs, seed)
        return {"run_id": run_id, "root": spec_mod.ROOT, "mode": c["mode"], "law": c["law"],
                "scenario_text": text, "args": self.args, "law_args": self.law_args,
                "timeout_s": c["timeout_s"], "orbit_s": self.orbit_s, "duration_s": self.duration_s,
                "nominal_params": self.nominal_params, "timeseries": c["timeseries"], "keep": keep,
                "_inputs": inputs, "_sim_seed": seed,
                "_principal_axes_deg": self.principal_axes_deg(text)}


class ClusterError(Exception):
    """The cluster cannot run the campaign (said before anything runs)."""


def check_workers(client, timeout_s=30.0):
    """Before a campaign on an existing cluster: a worker joins within timeout_s, and every
    worker imports this package from where the client does (the same checkout, whose build the
    task runs) and has that build. Raises ClusterError naming each worker that does not."""
    here = os.path.dirname(os.path.abspath(task.__file__))
    try:
        client.wait_for_workers(1, timeout=timeout_s)
    except TimeoutError:
        raise ClusterError(f"{client.scheduler.address}: no worker joined within {timeout_s:g} s") from None
    seen = client.run(task.probe, spec_mod.ROOT, on_error="return")
    names = {a: w.get("name", a) for a, w in client.scheduler_info(n_workers=-1)["workers"].items()}
    bad = []
    for addr, p in sorted(seen.items()):
        w = f"worker {names.get(addr, addr)} ({addr})"
        if isinstance(p, BaseException):  # a worker without the package cannot load the probe
            bad.append(f"{w} cannot load the campaign's task ({type(p).__name__}: {p}): start it with "
                       "the project's environment, where tools/setup.sh installs the package "
                       "adcs_campaign (pyproject.toml)")
        elif p["package"] != here:
            bad.append(f"{w} imports adcs_campaign from {p['package']}, the client from {here}")
        elif not p["has_sil"]:
            bad.append(f"{w} has no {p['sil']} (build the checkout there: make)")
    if bad:
        raise ClusterError("; ".join(bad))
    return seen


def _client(scheduler, workers):
    import warnings
    from distributed import Client, LocalCluster
    # the scheduler's HTTP server (metrics; the dashboard is off) takes another port when a
    # second cluster holds 8787: nothing to warn about
    warnings.filterwarnings("ignore", message="Port 8787 is already in use")
    if scheduler:
        client = Client(scheduler, timeout="30s")
        try:
            check_workers(client)
        except BaseException:
            client.close()
            raise
        return client, None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, memory_limit=0, silence_logs=40)
    return Client(cluster), cluster


def execute(jobs, scheduler=None, workers=2, progress=True, client=None):
    """Runs the jobs as Dask tasks; returns their rows in run-id order. A task lost with its
    worker comes back as status "error" with the reason."""
    from distributed import as_completed
    own = client is None
    cluster = None
    if own:
        client, cluster = _client(scheduler, workers)
    try:
        send = [{k: v for k, v in j.items() if not k.startswith("_")} for j in jobs]
        futs = client.map(task.run_one, send, key=[f"adcs-run-{j['run_id']}" for j in jobs],
                          pure=False, retries=0)
        by_key = {f.key: j for f, j in zip(futs, jobs)}
        rows = []
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=len(futs), unit="run", file=sys.stderr, dynamic_ncols=True,
                       mininterval=0.5, disable=None)
        bad = 0
        for fut in as_completed(futs):
            j = by_key[fut.key]
            try:
                row = fut.result()
            except Exception as e:  # the worker died under the task, or the task could not run
                row = {"run_id": j["run_id"], "status": "error", "reason": f"{type(e).__name__}: {e}"}
            fut.release()
            row["sim_seed"] = j["_sim_seed"]
            row["truth_principal_axes_deg"] = j["_principal_axes_deg"]
            row.update(spec_mod.flat_inputs(j["_inputs"]))
            rows.append(row)
            bad += row["status"] != "ok"
            if bar is not None:
                bar.set_postfix_str(f"{bad} not ok", refresh=False)
                bar.update(1)
        if bar is not None:
            bar.close()
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    return sorted(rows, key=lambda r: r["run_id"])


def write_results(rows, out_dir, spec, meta):
    """results.parquet (one row per run; time series apart, in timeseries.parquet), and
    campaign.json (the checked campaign, the machine, the wall time)."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq
    os.makedirs(out_dir, exist_ok=True)
    series = []
    for r in rows:
        ts = r.pop("_timeseries", None)
        if ts:
            n = len(next(iter(ts.values())))
            series.append(pd.DataFrame({"run_id": np.full(n, r["run_id"], dtype=np.int64), **ts}))
    df = pd.DataFrame(rows)
    first = [c for c in ("run_id", "status", "reason", "exit_code", "sim_seed", "wall_s", "task_s")
             if c in df.columns]
    df = df[first + sorted(c for c in df.columns if c not in first)]
    table = pa.Table.from_pandas(df, preserve_index=False)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                           b"adcs_campaign": json.dumps(meta, default=str).encode()})
    pq.write_table(table, os.path.join(out_dir, "results.parquet.part"))
    os.replace(os.path.join(out_dir, "results.parquet.part"), os.path.join(out_dir, "results.parquet"))
    if series:
        pq.write_table(pa.Table.from_pandas(pd.concat(series, ignore_index=True), preserve_index=False),
                       os.path.join(out_dir, "timeseries.parquet"))
    with open(os.path.join(out_dir, "campaign.json"), "w", encoding="utf-8") as f:
        json.dump(meta, f, indent=1, default=str)
    return df


def meta_of(spec, plan, wall_s, workers, scheduler):
    try:
        rev = subprocess.run(["git", "-C", spec_mod.ROOT, "rev-parse", "HEAD"], capture_output=True,
                             text=True, check=False).stdout.strip()
    except OSError:
        rev = ""
    with open(spec["file"], encoding="utf-8") as f:
        text = f.read()
    return {"campaign": spec["campaign"], "dispersions": spec["dispersions"], "file": spec["file"],
            "file_text": text, "orbit_s": plan.orbit_s, "duration_s": plan.duration_s,
            "git": rev, "host": os.uname().nodename, "cpus": os.cpu_count(), "wall_s": wall_s,
            "workers": workers, "scheduler": scheduler or "LocalCluster",
            "time_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
