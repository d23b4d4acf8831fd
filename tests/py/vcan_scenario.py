"""Bus scenario run ON a vcan bus (through hil/uml/vcan-run) by test_vcan.py: python-can
against the C Linux port (adcs-canport), logged by candump -L, replayed by canplayer and by
python-can's player. Writes what it saw as JSON; test_vcan.py judges it.

usage: vcan_scenario.py ADCS_CANPORT OUT_JSON CANDUMP_LOG
"""

import json
import random
import socket
import subprocess
import sys
import time

import can

DEV = "vcan0"
N = 200          # frames each way
M = 300          # request/reply round trips
MARK_ID = 0x7FF  # marker frames that show candump is listening


def frame_tuple(msg):
    return [msg.arbitration_id, msg.dlc, bytes(msg.data).hex().upper()]


def parse_candump(text):
    """candump -L lines '(sec.usec) dev ID#DATA' -> [id, dlc, DATA], independently of
    python-can's reader (which the replay step uses)."""
    out = []
    for line in text.splitlines():
        parts = line.split()
        if len(parts) != 3 or "#" not in parts[2]:
            continue
        ident, data = parts[2].split("#", 1)
        out.append([int(ident, 16), len(data) // 2, data.upper()])
    return out


RCVBUF = 8 << 20  # receive buffers big enough that a node starved of CPU loses nothing


def start(argv):
    """Start an adcs-canport node and wait until it has its socket open."""
    argv = [argv[0], "-r", str(RCVBUF), *argv[1:]]
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    if line.strip() != "ready":
        raise RuntimeError(f"{argv}: {line}{p.stderr.read()}")
    return p


def recv_n(bus, n, timeout=2.0, accept=None):
    got = []
    deadline = time.monotonic() + 10.0
    while len(got) < n and time.monotonic() < deadline:
        m = bus.recv(timeout)
        if m is None:
            break
        if m.is_error_frame or (accept and not accept(m)):
            continue
        got.append(m)
    return got


def wait_in_log(bus, log_path, tag):
    """Send marker frames carrying tag until candump has logged one."""
    for _ in range(100):
        bus.send(can.Message(arbitration_id=MARK_ID, data=bytes([tag]), is_extended_id=False))
        time.sleep(0.02)
        with open(log_path, encoding="ascii") as f:
            if f"{MARK_ID:03X}#{tag:02X}" in f.read():
                return
    raise RuntimeError("candump did not log the marker")


def main():
    canport, out_json, log_path = sys.argv[1:4]
    res = {}
    bus = can.Bus(interface="socketcan", channel=DEV)
    try:  # as for the C nodes; SO_RCVBUFFORCE needs root, else the system's limit applies
        bus.socket.setsockopt(socket.SOL_SOCKET, 33, RCVBUF // 2)  # 33: SO_RCVBUFFORCE
    except OSError:
        bus.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RCVBUF // 2)
    log = open(log_path, "w", encoding="ascii")
    # A big receive buffer (-r, forced as root): candump writing each line through hostfs
    # inside User-Mode Linux falls behind the round-trip bursts and would lose frames.
    dump = subprocess.Popen(["candump", "-L", "-r", str(RCVBUF), DEV], stdout=log)
    try:
        wait_in_log(bus, log_path, 1)

        # C -> python-can.
        p = start([canport, "send", DEV, str(N), "12345", "100"])
        got = recv_n(bus, N)
        out, err = p.communicate(timeout=20)
        res["c_to_py"] = {"sent": parse_candump(out), "got": [frame_tuple(m) for m in got],
                          "rc": p.returncode, "summary": err.strip()}

        # python-can -> C: ids over the whole 11-bit range, every dlc, the extremes included.
        rng = random.Random(7)
        msgs = []
        for k in range(N):
            ident = (0x000, 0x7FF)[k] if k < 2 else rng.randrange(0x800)
            dlc = k % 9
            msgs.append(can.Message(arbitration_id=ident, is_extended_id=False,
                                    data=bytes(rng.randrange(256) for _ in range(dlc))))
        p = start([canport, "recv", DEV, str(N), "3000"])
        for m in msgs:
            bus.send(m, timeout=1.0)
            time.sleep(0.0005)
        out, err = p.communicate(timeout=20)
        res["py_to_c"] = {"sent": [frame_tuple(m) for m in msgs], "got": parse_candump(out),
                          "rc": p.returncode, "summary": err.strip()}

        # Round trips: python-can asks (0x601), the C node answers (0x581) with the same data.
        p = start([canport, "-q", "echo", DEV, str(M), "3000"])
        bad = 0
        trips = []
        t0 = time.perf_counter()
        for k in range(M):
            req = can.Message(arbitration_id=0x601, is_extended_id=False,
                              data=k.to_bytes(4, "little") + bytes([0x40, 0, 0, 0]))
            bus.send(req, timeout=1.0)
            rep = recv_n(bus, 1, 1.0, accept=lambda m: m.arbitration_id == 0x581)
            if not rep or bytes(rep[0].data) != bytes(req.data):
                bad += 1
            else:
                trips.append([frame_tuple(req), frame_tuple(rep[0])])
        dt = time.perf_counter() - t0
        _, err = p.communicate(timeout=20)
        res["round_trips"] = {"n": M, "bad": bad, "seconds": dt, "per_second": M / dt,
                              "rc": p.returncode, "summary": err.strip()}

        wait_in_log(bus, log_path, 2)
    finally:
        dump.terminate()
        dump.wait(timeout=5)
        log.close()

    # What the log must hold, in order: the markers sent until candump listened (the first
    # logged one), both directions, every request and its reply, then the closing markers.
    expected_log = (res["c_to_py"]["sent"] + res["py_to_c"]["sent"]
                    + [f for pair in trips for f in pair])
    with open(log_path, encoding="ascii") as f:
        logged = parse_candump(f.read())
    lead = 0
    while lead < len(logged) and logged[lead][0] == MARK_ID:
        lead += 1
    tail = len(logged)
    while tail > lead and logged[tail - 1][0] == MARK_ID:
        tail -= 1
    res["log"] = {"frames": len(logged), "traffic": logged[lead:tail], "expected": expected_log,
                  "lead_markers": lead, "tail_markers": len(logged) - tail,
                  "pycan_reader": [frame_tuple(m) for m in can.LogReader(log_path)]}

    # Replay 1: canplayer puts the log back on the bus with its recorded timing; the C port
    # receives it (a python-can listener in User-Mode Linux cannot keep up with the recorded
    # round-trip bursts and would lose frames to its socket buffer).
    p = start([canport, "recv", DEV, str(len(logged)), "3000"])
    player = subprocess.run(["canplayer", "-I", log_path], capture_output=True, text=True,
                            timeout=60)
    out, err = p.communicate(timeout=30)
    got = out.splitlines()
    stamps = [float(line.split()[0].strip("()")) for line in got]
    with open(log_path, encoding="ascii") as f:
        log_stamps = [float(line.split()[0].strip("()")) for line in f if line.strip()]
    res["canplayer"] = {"rc": player.returncode, "stderr": player.stderr, "got": parse_candump(out),
                        "logged": logged, "rc_recv": p.returncode, "summary": err.strip(),
                        "span_s": stamps[-1] - stamps[0] if stamps else 0.0,
                        "log_span_s": log_stamps[-1] - log_stamps[0]}

    # Replay 2: python-can's player (LogReader + MessageSync) into the C port.
    p = start([canport, "recv", DEV, str(len(logged)), "3000"])
    player_bus = can.Bus(interface="socketcan", channel=DEV)
    n_sent = 0
    for m in can.MessageSync(can.LogReader(log_path), timestamps=False, gap=0.0005):
        player_bus.send(m, timeout=1.0)
        n_sent += 1
    out, err = p.communicate(timeout=30)
    player_bus.shutdown()
    res["pycan_player"] = {"sent": n_sent, "got": parse_candump(out), "rc": p.returncode,
                           "summary": err.strip()}
    bus.shutdown()

    with open(out_json, "w", encoding="ascii") as f:
        json.dump(res, f)


if __name__ == "__main__":
    main()
