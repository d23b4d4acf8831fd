"""Process supervision of a HIL session: starting a node that says "ready", stopping one (SIGTERM,
then SIGKILL after a bound), waiting for a logger to fall quiet, the environment of the
real-time class, and what the host and an interface look like before and after a session.
Nothing here knows what the nodes are (hil/py/hil_session.py does).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import threading
import time


def iface_state(iface: str) -> dict:
    """The interface as `ip -details -statistics -json link` reports it: up, kind, the CAN
    controller's state, bit rate, error counters and restarts where the driver has them, and
    the frames the kernel dropped."""
    r = subprocess.run(["ip", "-details", "-statistics", "-json", "link", "show", "dev", iface],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return {"iface": iface, "error": r.stderr.strip()}
    j = json.loads(r.stdout)[0]
    info = j.get("linkinfo", {})
    data = info.get("info_data", {})
    xstats = info.get("info_xstats", {})
    st = j.get("stats64", {})
    return {"iface": iface, "up": "UP" in j.get("flags", []), "kind": info.get("info_kind"),
            "can_state": data.get("state"), "bitrate": data.get("bittiming", {}).get("bitrate"),
            "berr_tx": data.get("berr_counter", {}).get("tx"),
            "berr_rx": data.get("berr_counter", {}).get("rx"),
            "restarts": xstats.get("restarts"), "bus_off": xstats.get("bus_off"),
            "error_passive": xstats.get("error_passive"),
            "rx_dropped": st.get("rx", {}).get("dropped", 0),
            "rx_errors": st.get("rx", {}).get("errors", 0),
            "tx_dropped": st.get("tx", {}).get("dropped", 0),
            "tx_errors": st.get("tx", {}).get("errors", 0),
            "tx_packets": st.get("tx", {}).get("packets"),
            "rx_packets": st.get("rx", {}).get("packets")}


def terminate(p: subprocess.Popen, timeout: float = 5.0) -> int:
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    return p.returncode


def wait_quiet(path: str, quiet_s: float = 0.3, limit_s: float = 600.0) -> None:
    """Waits until the file at path has not grown for quiet_s (at most limit_s): candump reads
    one frame a system call and lags behind a lock-step plant; stopped at once, it would drop
    what its socket still holds. The limit only bounds a logger that never falls quiet: on a
    loaded host candump wrote 1,400 frames/s behind a plant's 4,000 (a 300 s session, 36,526
    frames), and a 10 s limit cut 20,307 of them."""
    t_end = time.monotonic() + limit_s
    last, since = -1, time.monotonic()
    while time.monotonic() < t_end:
        size = os.path.getsize(path) if os.path.exists(path) else 0
        if size != last:
            last, since = size, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return
        time.sleep(0.05)


def start_node(cmd: list, err_path: str, name: str, procs: list, env=None) -> subprocess.Popen:
    """Starts a node that says "ready" on its first line of stderr; the rest goes to err_path."""
    errf = open(err_path, "w", encoding="utf-8")
    p = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, env=env)
    procs.append(p)
    line = p.stderr.readline()
    errf.write(line)
    errf.flush()
    if "ready" not in line:
        rest = p.stderr.read() if p.poll() is not None else ""
        raise RuntimeError(f"{name} did not start: {line}{rest}".strip())

    def pump():
        shutil.copyfileobj(p.stderr, errf)
        errf.close()
    # joined before the file is read: the node's last line (its counters) comes at its exit
    p.pump = threading.Thread(target=pump, daemon=True)
    p.pump.start()
    return p


def rt_env(cfg: dict) -> dict:
    """The environment of the plant and the logger: the real-time class, locking and CPUs the
    session asks for (hil/include/hil/rtprep.h), inside the bus (in User-Mode Linux the guest's
    own scheduler: the host's class of the UML process is vcanrun's host_rt_prio)."""
    env = dict(os.environ)
    rt = (cfg.get("rt_host") or {}) if cfg.get("real_time") else {}
    for key, name in (("prio", "ADCS_RT_PRIO"), ("mlock", "ADCS_RT_MLOCK"), ("cpus", "ADCS_RT_CPUS")):
        env.pop(name, None)
        if rt.get(key):
            env[name] = "1" if rt[key] is True else str(rt[key])
    return env


def host_check() -> dict:
    """The host before a session (session.json "host_check"): load, CPUs, the CPU frequency
    governors, the kernel's real-time throttling, and the processes already in a real-time
    class (they compete with the session's)."""
    out = {"load_1_5_15": list(os.getloadavg()), "cpus": os.cpu_count()}
    govs = {}
    base = "/sys/devices/system/cpu"
    for name in sorted(os.listdir(base)) if os.path.isdir(base) else []:
        try:
            with open(os.path.join(base, name, "cpufreq", "scaling_governor")) as f:
                govs[name] = f.read().strip()
        except OSError:
            pass
    out["governors"] = govs or "none (no cpufreq: the host or hypervisor sets the frequency)"
    try:
        with open("/proc/sys/kernel/sched_rt_runtime_us") as f:
            rtr = int(f.read())
        with open("/proc/sys/kernel/sched_rt_period_us") as f:
            rtp = int(f.read())
        out["rt_throttle"] = {"runtime_us": rtr, "period_us": rtp,
                              "on": 0 <= rtr < rtp}
    except (OSError, ValueError):
        out["rt_throttle"] = None
    rt = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/stat") as f:
                st = f.read()
        except OSError:
            continue
        comm = st[st.index("(") + 1:st.rindex(")")]
        fields = st[st.rindex(")") + 2:].split()
        prio, policy = int(fields[37]), int(fields[38])  # rt_priority, policy (proc(5))
        if policy in (1, 2):  # SCHED_FIFO, SCHED_RR
            rt.append({"pid": int(pid), "comm": comm, "policy": "fifo" if policy == 1 else "rr",
                       "prio": prio, "kernel": int(fields[1]) == 2 or int(pid) == 2})
    # the kernel's own threads (migration, watchdogd, ...: children of kthreadd) are always there
    out["rt_processes"] = [r for r in rt if not r.pop("kernel")]
    out["rt_kernel_threads"] = len(rt) - len(out["rt_processes"])
    return out


