"""The virtual CAN bus (ARCHITECTURE.md "The CAN bus"): the runner hil/uml/vcan-run, the C Linux port
on a real vcan0, and python-can against it, with candump -L logging and canplayer replay.

On a host whose kernel has CAN the bus is native; otherwise it is inside User-Mode Linux. When
neither is possible the module is an error, unless ADCS_ALLOW_NO_VCAN=1 says to skip it
knowingly (the reason is given, and the run's summary counts it).
"""

import hashlib
import json
import os
import signal
import subprocess
import sys
import threading

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the bus tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
pytestmark = pytest.mark.skipif(CHOICE.mode is None, reason=f"no vcan bus: {CHOICE.reason}")

BIN = os.path.join(ROOT, "build", "host", "bin")
CANPORT = os.path.join(BIN, "adcs-canport")
PORT_TEST = os.path.join(BIN, "tests", "vcan", "test_port_linux")


def need(path):
    if not os.access(path, os.X_OK):
        pytest.fail(f"{path} is not built: run make")


def session_processes(session):
    """Processes still running from one runner session: UML's host processes carry the session
    directory on their command line (init=...), a native command runs under it."""
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    return [line for line in out.splitlines() if session in line]


def test_runner_passes_status_environment_directory_and_interfaces(tmp_path):
    env = dict(os.environ, ADCS_PROBE_VALUE="a b'c")
    res = vcanrun.run(["sh", "-c", 'echo "$ADCS_VCAN_MODE|$ADCS_PROBE_VALUE|$(pwd)";'
                       ' ls /sys/class/net; echo oops >&2; exit 7'],
                      ifaces=2, timeout=30, cwd=str(tmp_path), env=env)
    assert res.mode == CHOICE.mode
    assert res.returncode == 7, res.note + res.stderr
    first, *rest = res.stdout.splitlines()
    assert first == f"{CHOICE.mode}|a b'c|{tmp_path}"
    assert {"vcan0", "vcan1"} <= set(rest)
    assert res.stderr == "oops\n"
    assert not res.timed_out


@pytest.mark.serial  # wall-clock (conftest.py)
def test_runner_timeout_stops_everything(tmp_path):
    res = vcanrun.run(["sh", "-c", "echo started; sleep 60; echo never"], timeout=2,
                      cwd=str(tmp_path))
    assert res.returncode == vcanrun.EXIT_TIMEOUT
    assert res.timed_out
    assert res.stdout == "started\n"
    assert res.wall_s < 20
    assert res.session and not os.path.exists(res.session)
    assert session_processes(res.session) == []


NATIVE_INSIDE = """
set -e
"$PY" hil/uml/vcan-run -m native -n 3 -t 20 -- sh -c 'echo "mode $ADCS_VCAN_MODE $ADCS_VCAN_IFACES"; ls /sys/class/net; exit 5' || echo "rc $?"
echo after; ls /sys/class/net
"""


def test_runner_native_mode(tmp_path):
    # A kernel with CAN is what the native path needs. Where the host has none, the kernel
    # inside User-Mode Linux is one: run the runner there, in native mode. It must use the vcan0
    # it finds, create vcan1 and vcan2, and delete those two again afterwards.
    if CHOICE.mode == "native":
        res = vcanrun.run(["sh", "-c", "ls /sys/class/net"], mode="native", ifaces=2)
        assert res.returncode == 0 and "vcan1" in res.stdout.split()
        return
    res = vcanrun.run(["sh", "-c", NATIVE_INSIDE], timeout=60, cwd=ROOT,
                      env=dict(os.environ, PY=sys.executable))
    assert res.returncode == 0, res.stdout + res.stderr + res.note
    inside, after = res.stdout.split("after\n")
    lines = inside.split()
    assert inside.startswith("mode native vcan0 vcan1 vcan2\n")
    assert {"vcan0", "vcan1", "vcan2"} <= set(lines) and "rc 5" in inside
    assert set(after.split()) == {"lo", "vcan0"}
    assert "mode=native (vcan0 exists on the host)" in res.stderr


def test_runner_stops_everything_on_sigterm(tmp_path):
    # The command line runner, stopped from outside while its command runs: it must stop the
    # bus (UML and all) and leave no session directory behind. TMPDIR puts its session under
    # tmp_path, so its processes can be told from any other run's.
    env = dict(os.environ, TMPDIR=str(tmp_path))
    p = subprocess.Popen([sys.executable, os.path.join(ROOT, "hil", "uml", "vcan-run"), "-t", "60",
                          "--", "sh", "-c", "echo started; sleep 100"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    watchdog = threading.Timer(30, p.kill)
    watchdog.start()
    try:
        assert p.stdout.readline() == "started\n"
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=20)
    finally:
        watchdog.cancel()
    assert p.returncode == 130, err
    assert "interrupted" in err
    assert session_processes(str(tmp_path)) == []
    assert not [n for n in os.listdir(tmp_path) if n.startswith("adcs-vcan.")]


def test_runner_files_written_inside_arrive_whole(tmp_path):
    # 4 MiB written by the command just before it exits must be on the host, complete.
    target = tmp_path / "blob.bin"
    res = vcanrun.run([sys.executable, "-c",
                       "import sys; open(sys.argv[1], 'wb').write(bytes(range(256)) * 16384)",
                       str(target)], timeout=30)
    assert res.returncode == 0, res.note + res.stderr
    data = target.read_bytes()
    assert hashlib.sha256(data).hexdigest() == hashlib.sha256(bytes(range(256)) * 16384).hexdigest()


FLOAT_PROBE = """
import math, numpy as np
rng = np.random.default_rng(1)
a = rng.standard_normal((200, 200))
b = a @ a.T
print(repr(float(np.trace(b))), repr(float(np.linalg.det(b[:4, :4]))),
      repr(np.sort(a.ravel())[:3].tolist()), repr(float(np.sum(np.sin(a)))),
      repr(sum(math.exp(math.sin(k * 0.37)) for k in range(10000))))
"""


def test_runner_guest_float_math_matches_host():
    # Vector-register state is at risk inside User-Mode Linux (see vcanrun.py): numpy, OpenBLAS
    # and libm results inside must equal the host's exactly, the host running the same code
    # (the environment that keeps them to SSE inside).
    env = vcanrun.guest_environment(os.environ) if CHOICE.mode == "uml" else dict(os.environ)
    host = subprocess.run([sys.executable, "-c", FLOAT_PROBE], capture_output=True, text=True,
                          check=True, env=env).stdout
    plain = subprocess.run([sys.executable, "-c", FLOAT_PROBE], capture_output=True, text=True,
                           check=True).stdout
    # The SSE code paths agree with the host's default (AVX) ones to rounding.
    for x, y in zip(host.replace("[", " ").replace("]", " ").replace(",", " ").split(),
                    plain.replace("[", " ").replace("]", " ").replace(",", " ").split()):
        assert float(x) == pytest.approx(float(y), rel=1e-12)
    res = vcanrun.run([sys.executable, "-c", FLOAT_PROBE], timeout=60)
    assert res.returncode == 0, res.stderr + res.note
    assert res.stdout == host
    assert res.stderr == ""


def test_linux_port_on_the_bus():
    need(PORT_TEST)
    res = vcanrun.run([PORT_TEST], timeout=60, modules=["sch_plug"], cwd=ROOT)
    assert res.returncode == 0, res.stdout + res.stderr + res.note
    assert "[  PASSED  ] 10 test(s)." in res.stdout + res.stderr
    if res.mode == "uml":  # root inside: the back-pressure case must run, not skip
        assert "SKIPPED" not in res.stdout + res.stderr


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    need(CANPORT)
    d = tmp_path_factory.mktemp("vcan")
    out, log = d / "result.json", d / "bus.log"
    res = vcanrun.run([sys.executable, os.path.join(ROOT, "tests", "py", "vcan_scenario.py"),
                       CANPORT, str(out), str(log)], timeout=90, cwd=ROOT)
    assert res.returncode == 0, res.stdout + res.stderr + res.note
    return json.loads(out.read_text())


def test_c_port_to_python_can(scenario):
    r = scenario["c_to_py"]
    assert r["rc"] == 0, r["summary"]
    assert len(r["sent"]) == 200
    assert r["got"] == r["sent"]  # ids, dlc and data exact, in order


def test_python_can_to_c_port(scenario):
    r = scenario["py_to_c"]
    assert r["rc"] == 0, r["summary"]
    assert r["got"] == r["sent"]
    assert {f[1] for f in r["sent"]} == set(range(9))
    assert r["sent"][0][0] == 0x000 and r["sent"][1][0] == 0x7FF


def counters(summary):
    """adcs-canport's summary line '...; tx 300 rx 300 tx_retries 0 ...' -> {name: value}."""
    words = summary.rsplit("; ", 1)[-1].split()
    return {k: int(v) for k, v in zip(words[0::2], words[1::2])}


def test_round_trips(scenario):
    r = scenario["round_trips"]
    assert r["rc"] == 0, r["summary"]
    assert r["bad"] == 0, r["summary"]
    # The echo node took exactly the requests (its kernel filter keeps all else out), lost
    # none and answered each once.
    c = counters(r["summary"])
    assert (c["rx"], c["tx"]) == (r["n"], r["n"]), r["summary"]
    assert c["rx_drops"] == 0 and c["tx_drops"] == 0 and c["rx_errors"] == 0, r["summary"]


def test_candump_log_holds_all_traffic(scenario):
    r = scenario["log"]
    assert r["lead_markers"] >= 1 and r["tail_markers"] >= 1
    assert r["traffic"] == r["expected"]
    # python-can's reader of the candump format agrees with our own parse, line for line.
    assert r["pycan_reader"] == scenario["canplayer"]["logged"]


def test_canplayer_replay(scenario):
    r = scenario["canplayer"]
    assert r["rc"] == 0, r["stderr"]
    assert r["rc_recv"] == 0, r["summary"]
    assert r["got"] == r["logged"]
    # canplayer keeps the recorded timing, and the port's kernel timestamps see it: the replay
    # never runs ahead of the recording (it may fall behind on a loaded machine).
    assert r["span_s"] >= 0.95 * r["log_span_s"] - 0.005
    assert r["span_s"] <= r["log_span_s"] + 5.0


def test_python_can_player_replay(scenario):
    r = scenario["pycan_player"]
    assert r["rc"] == 0, r["summary"]
    assert r["got"] == scenario["canplayer"]["logged"]
