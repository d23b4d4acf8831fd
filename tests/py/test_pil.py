"""Processor in the loop (issue 12): the Cortex-M3 flight image under QEMU on the bus through
hil/py/pil.py (slcan on its UART, Linux's slcan driver, can-gw), driven with python-can.

- The reference: tools/pil/pil_replay.c (adcs-pil-replay), the host build of the image's
  application fed the same sequence under the same clock rule. It is checked first against an
  independent truth: an adcs-sil --law bdot run, whose flight frames it must reproduce.
- The image's frames (SYNC, MTQ_CMD, OBC_TLM, heartbeat) must be those of the reference, byte
  for byte and in order, with no frame lost on the way (image, port, driver, gateway counters).
- The fault paths: a HardFault and a dead lock (the watchdog) in the law each give an OBC_EMCY
  frame naming the faulting code, then a reset and the boot-up message again.

One bus for all (hil/uml/vcan-run, User-Mode Linux here): the flight image's QEMU on the host,
its UART and monitor on the guest's serial lines (pil.HostCm3, the fastest way measured, see
hil/README.md); the fault images' QEMU inside the guest (the other way).
"""

import json
import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "hil", "uml"))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import pil  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
HOST_BIN = os.path.join(ROOT, "build", "host", "bin")
CM3_BIN = os.path.join(ROOT, "build", "cm3", "bin")
IMAGE = os.path.join(CM3_BIN, "adcs-fsw-fixed.elf")
FAULT_IMAGES = {k: os.path.join(CM3_BIN, "tests", "pil", f"pil-{k}.elf")
                for k in ("hardfault", "watchdog")}
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
DURATION_S = 10
OBC_KINDS = {0x080: "SYNC", 0x203: "MTQ_CMD", 0x181: "OBC_TLM", 0x701: "heartbeat"}


def need(*paths):
    for p in paths:
        if not os.path.exists(p):
            pytest.fail(f"{p} is not built: run make and make cross")


def frames(lines):
    return [(int(i, 16), d) for i, d in (l.split()[2].split("#") for l in lines if "#" in l)]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """An adcs-sil --law bdot run, its lock-step sequence, and the reference's answer to it."""
    need(os.path.join(HOST_BIN, "adcs-sil"), os.path.join(HOST_BIN, "adcs-pil-replay"))
    d = tmp_path_factory.mktemp("pil")
    subprocess.run([os.path.join(HOST_BIN, "adcs-sil"), SCENARIO, "--law", "bdot",
                    "--duration-s", str(DURATION_S), "--out", str(d / "sil")],
                   check=True, capture_output=True)
    seq = pil.lockstep_sequence(str(d / "sil" / "bus.log"))
    pil.write_candump(str(d / "seq.log"), seq)
    with open(d / "seq.log") as f:
        ref = subprocess.run([os.path.join(HOST_BIN, "adcs-pil-replay")], stdin=f,
                             capture_output=True, text=True, check=True)
    sil_obc = [(i, data.hex().upper()) for _, i, data in pil.read_candump(str(d / "sil" / "bus.log"))
               if i in pil.OBC_IDS]
    return {"dir": d, "seq": seq, "ref": frames(ref.stdout.splitlines()), "sil_obc": sil_obc}


def test_port_clock_against_an_independent_timer():
    """adcs_port_time_us and adcs_port_sleep_until_us of the mcu port (tests/pil/pil_clock.c)
    against CMSDK timer 1 counting the same 25 MHz, across two SysTick wraps."""
    img = os.path.join(CM3_BIN, "tests", "pil", "pil-clock.elf")
    need(img)
    r = subprocess.run(["bash", os.path.join(ROOT, "tools", "cross", "run-cm3.sh"), img,
                        "-icount", "shift=0"], capture_output=True, text=True, timeout=60)
    rows = re.findall(r"sleep (\d+) late_us (-?\d+) drift_us (-?\d+)", r.stdout)
    assert r.returncode == 0 and len(rows) == 6, r.stdout + r.stderr
    assert all(abs(int(d)) <= 2 for _, _, d in rows)


def test_qemu_watchdog_model_as_the_port_assumes():
    """QEMU 7.2's CMSDK watchdog on mps2-an385, probed (tests/pil/pil_wdog_probe.c): reset
    values, the counter running from reset, its NMI every LOAD ticks of 25 MHz (1 ms =
    1,000,000 instructions at -icount shift=0, to one SysTick tick of 40), taken with
    interrupts masked."""
    img = os.path.join(CM3_BIN, "tests", "pil", "pil-wdog-probe.elf")
    need(img)
    r = subprocess.run(["bash", os.path.join(ROOT, "tools", "cross", "run-cm3.sh"), img,
                        "-icount", "shift=0"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    found = dict(re.findall(r"^(\w+) (.*)$", r.stdout, re.M))
    assert found["reset"] == "LOAD 0xffffffff CTRL 0x00000000 LOCK 0x00000000"
    assert found["runs"] == "1"
    assert abs(int(found["nmi_period"]) - 1000000) <= 80
    assert int(found["masked"]) >= 3


def test_image_gain_is_the_scenario_gain():
    """IMAGE_BDOT_K_nNms (fsw/port/mcu/image/image_app.h) is the command's gain."""
    with open(os.path.join(ROOT, "fsw", "port", "mcu", "image", "image_app.h")) as f:
        k_image = int(re.search(r"#define IMAGE_BDOT_K_nNms (\d+)u", f.read()).group(1))
    out = subprocess.run([os.path.join(HOST_BIN, "adcs-plant"), SCENARIO, "--gain", "1",
                          "--print-gain"], capture_output=True, text=True, check=True).stdout
    assert k_image == round(float(out) * 1e9)


def test_reference_reproduces_sil(recorded):
    """The replay under the clock rule gives the flight frames adcs-sil's own flight core sent
    in the session the sequence was recorded from: the reference is right."""
    assert recorded["ref"] == recorded["sil_obc"]
    kinds = {OBC_KINDS.get(i) for i, _ in recorded["ref"]}
    assert {"SYNC", "MTQ_CMD", "OBC_TLM", "heartbeat"} <= kinds
    # B-dot is commanding: coils enabled (bit 60) with non-zero dipoles in most cycles.
    cmds = [d for i, d in recorded["ref"] if i == 0x203]
    on = [d for d in cmds if int(d, 16).to_bytes(8, "big")[7] & 0x10 and d[:12] != "0" * 12]
    assert len(on) > 0.9 * len(cmds)


@pytest.fixture(scope="module")
def bus_run(recorded):
    if CHOICE.mode is None:
        pytest.skip(f"no vcan bus: {CHOICE.reason}")
    need(IMAGE, *FAULT_IMAGES.values())
    d = recorded["dir"]
    py = os.path.join(ROOT, ".venv", "bin", "python")
    inside = os.path.join(ROOT, "tests", "py", "pil_inside.py")
    script = " && ".join([
        f"{py} {inside} replay {IMAGE} {d / 'seq.log'} {d / 'replay.json'}",
        f"{py} {inside} fault {FAULT_IMAGES['hardfault']} hardfault {d / 'hardfault.json'}",
        f"{py} {inside} fault {FAULT_IMAGES['watchdog']} watchdog {d / 'watchdog.json'}",
    ])
    res = pil.run_on_bus(IMAGE, ["sh", "-c", script], icount=0, timeout=240)
    assert res.returncode == 0, res.note + res.stdout + res.stderr
    out = {}
    for k in ("replay", "hardfault", "watchdog"):
        with open(d / f"{k}.json") as f:
            out[k] = json.load(f)
    return out


def test_image_frames_are_the_reference_byte_for_byte(recorded, bus_run):
    r = bus_run["replay"]
    got = [(i, d) for i, d in r["frames"] if not (i == pil.BOOTUP_ID and d == "00")]
    assert r["timeouts"] == 0
    assert len(got) == len(recorded["ref"])
    for k, (a, b) in enumerate(zip(got, recorded["ref"])):
        assert a == b, f"frame {k}: image {a[0]:03X}#{a[1]}, reference {b[0]:03X}#{b[1]}"


def test_no_frame_lost_on_the_way(recorded, bus_run):
    r = bus_run["replay"]
    s = r["stats"]
    n_time = sum(1 for i, _ in recorded["seq"] if i == pil.HARNESS_TIME_ID)
    assert s["steps"] == n_time
    assert s["frames_in"] == len(recorded["seq"]) - n_time
    assert s["frames_out"] == len(recorded["ref"]) + 0  # boot-up messages are not the loop's
    for k in ("step_errors", "tx_failed", "in_dropped", "early", "link_rx_ring_full",
              "link_tx_ring_full", "link_uart_rx_overruns", "link_lines_malformed",
              "port_rx_drops", "port_tx_drops", "port_rx_errors", "port_tx_errors"):
        assert s[k] == 0, k
    link = r["link"]
    assert link["rx_dropped"] == link["tx_dropped"] == link["rx_errors"] == 0
    assert link["tx_packets"] == len(recorded["seq"])
    dropped = [int(x) for x in re.findall(r"(\d+) dropped", r["gw"])]
    assert dropped and not any(dropped), r["gw"]
    assert s["stack_high_water_B"] > 0
    # Linux's driver opened the channel with "C", "S8", "O": all three accepted (CR).
    assert (s["link_commands"], s["link_commands_refused"]) == (3, 0)


def fault_events(res):
    return [(t, i, bytes.fromhex(d)) for t, i, d in res["events"]]


@pytest.mark.parametrize("kind,register,cause", [("hardfault", 0x01, 1), ("watchdog", 0x81, 2)])
def test_fault_sends_emcy_and_resets(bus_run, kind, register, cause):
    res = bus_run[kind]
    ev = fault_events(res)
    emcy = [e for e in ev if e[1] == 0x081]
    assert len(emcy) == 1, ev
    t_emcy, _, data = emcy[0]
    assert int.from_bytes(data[0:2], "little") == 0x6100  # internal software (DBC SOFTWARE)
    assert data[2] == register
    assert data[3] & 0x0F == 1                            # first fault since power-on
    pc = int.from_bytes(data[4:8], "little")
    assert res["fault_here"] is not None and 0 <= pc - (res["fault_here"] & ~1) < 64
    after = [e for e in ev if e[0] > t_emcy]
    assert after and after[-1][1] == pil.BOOTUP_ID and after[-1][2] == b"\x00"
    # The image started again and knows why.
    assert res["stats"]["starts"] == 2
    assert res["stats"]["last_cause"] == cause
    # Not before the cycle that hangs (the watchdog counts QEMU's virtual clock, 32 ns an
    # instruction at -icount shift=5: its 500 ms stage is not wall time).
    assert t_emcy > res["t_hang"]
