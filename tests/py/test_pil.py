"""Processor in the loop: the Cortex-M3 flight image under QEMU as the flight node of
a HIL session (hil/session --flight-node cm3: its UART through hil/py/pil.py, Linux's slcan
driver and can-gw onto the session's vcan0).

- A short session of the main scenario, released slowly enough that the ADCS application goes
  SAFE -> DETUMBLE -> POINTING within it: the parameters uploaded over SDO and committed, a
  verdict of ok, and the bus log equal byte for byte to adcs-sil's, whose flight node is the
  host build of the same fixed-point node (adcs-sil = a host HIL session is held by
  test_hil_equals_sil.py); nothing lost on the way (image, port, driver); the target's own
  figures (instructions per control cycle, stack high-water mark, flash and RAM against the
  budget, the watchdog never fired) in the session's report.
- The burst link (ADCS_PIL_LINK=burst, adcs-pil-bridge): the same session byte for byte, nothing
  lost, and the bursts in the image's and the bridge's accounts.
- The fault paths: a HardFault and a dead lock (the watchdog) in the node each give an
  OBC_EMCY frame naming the faulting code, then a reset and the boot-up message again.
- Drawn sessions (tests/py/drawn.py, the seed printed and recorded; ADCS_DRAW_SEED reproduces):
  B-dot and the ADCS application across knowledge, logger, albedo, orbits and faults, each
  equal byte for byte to adcs-sil's.
- The port's clock and QEMU's watchdog model, probed by their own images.
- Without a bus the module is an error, unless ADCS_ALLOW_NO_VCAN=1 (its bus tests then skip).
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
import icd  # noqa: E402  (the ICD: hil/py/icd.py)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drawn  # noqa: E402  (the drawn scenarios, as test_hil_equals_sil.py draws them)
import hil_session  # noqa: E402
import pil  # noqa: E402
import stats_file  # noqa: E402
import telemetry  # noqa: E402
import vcanrun  # noqa: E402

CHOICE = vcanrun.probe()
pytestmark = pytest.mark.serial  # wall-paced QEMU sessions and fault timing (conftest.py)
if CHOICE.mode is None and os.environ.get("ADCS_ALLOW_NO_VCAN") != "1":
    raise RuntimeError(f"no vcan bus can be brought up here ({CHOICE.reason}); the PIL tests "
                       "need one (set ADCS_ALLOW_NO_VCAN=1 to skip them knowingly)")
HOST_BIN = os.path.join(ROOT, "build", "host", "bin")
# Every test of the image runs on each board of the mcu port (fsw/port/mcu/board/; make cross
# builds both); ADCS_PIL_BOARDS=a,b narrows them
BOARDS = [b for b in os.environ.get("ADCS_PIL_BOARDS", ",".join(pil.BOARDS)).split(",") if b]


def image(board):
    return os.path.join(pil.cm3_bin(board), "adcs-fsw-fixed.elf")


def fault_images(board):
    return {k: os.path.join(pil.cm3_bin(board), "tests", "pil", f"pil-{k}.elf")
            for k in ("hardfault", "watchdog")}


@pytest.fixture(scope="module", params=BOARDS)
def board(request):
    return request.param
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "ctrl-detumble-3u.scn")
# The main job's scenario and seed (hil/hil.mk), released at 0.5 deg/s: POINTING at 62 s
OPTS = {"law": "adcs", "seed": 1, "tumble": 0.5}
DURATION_S = 70
# what the onboard computer sends (the DBC's OBC frames: SYNC, EMCY, OBC_TLM, OBC_ATT, OBC_EST,
# MTQ_CMD, SDO replies, the boards' configuration requests, heartbeat)
OBC_IDS = icd.ids_from("OBC")
# Instructions per control cycle of the ADCS application, fixed point, on the image (both
# ticks of the cycle, the node included) in this module's session (70 s, seed 1, 0.5 deg/s):
# QEMU counts instructions (-icount shift=5: SysTick's 40 ns tick is 1.25 instructions), so the
# figure is the image's, not the host's. With time grants the node answers a grant and its next
# cycle start in one step, while the slcan line's bytes arrive: the UART receive interrupts
# that land inside a step are counted in it, and which bytes land there depends on when the
# host wrote them.
# Mean: measured (load 0.1-3.1, the images with link-time optimisation and fault management)
# 15,796-15,839 over 9 sessions of both boards, the albedo prediction's 3 among them; held to
# 2 % of 15,810.
# Worst cycle: what the image's account of each cycle showed (a diagnostic build that kept every
# cycle's ticks and the bytes its receive interrupt took inside the steps; 7 sessions, both
# boards, before link-time optimisation) is the application's heaviest cycle, the first of
# POINTING's once-every-3-s cycles (cycle 621 of the session), the same on both boards in every
# session, plus the receive interrupts that landed in it: 0 to 143 bytes of the line, a median
# 40.6 instructions a byte on lm3s6965evb (PL011; at most 50.6) and 35.4 on mps2-an385 (CMSDK;
# at most 43.8); the largest share seen, 4,454 instructions (a clean clone's make test, 23,046
# against that build's 18,592). With link-time optimisation, fault management and the albedo
# prediction the worst cycle came out 18,704 and 21,252 on mps2-an385 and 18,705 and 19,446 on
# lm3s6965evb (load 0.1-0.6; 18,720 before the albedo prediction, in 3 of 3 sessions on
# mps2-an385: the application's cycle alone). So it is held from below at the application's cycle
# (a worst cycle under it: the heaviest cycle lost work, or the account missed it), and from
# above at that plus 6,000 instructions, the interrupt work of some 150 line bytes, about one
# cycle's incoming line (the session's 106,283 bytes over 699 cycles): a step that grows by a
# third fails at any host load. With the image's receive and send bursts (one run, load 20-26,
# mps2-an385): the mean 15,784 on the slcan link and 15,782 on the burst link, the worst 18,802
# and 18,702: on the burst link a grant's bytes are all in before the step, so no interrupt
# lands in it and the worst cycle is the application's alone, 2 instructions under the 18,704
# measured before (SysTick counts 1.25 instructions a tick): the band's floor is 18,702.
# (tools/bench/85-pil.sh's figures are its 300 s session.)
CYCLE_INSTRUCTIONS = 15810
CYCLE_INSTRUCTIONS_TOL = 316
CYCLE_INSTRUCTIONS_APP_MAX = 18702
CYCLE_INSTRUCTIONS_IRQ_SEEN = 4454
CYCLE_INSTRUCTIONS_IRQ_MAX = 6000


def worst_cycle_problem(worst: int):
    """Why a session's worst control cycle (instructions) is outside its band, or None."""
    if worst < CYCLE_INSTRUCTIONS_APP_MAX:
        return (f"worst cycle {worst:,} below the application's heaviest cycle "
                f"{CYCLE_INSTRUCTIONS_APP_MAX:,}")
    if worst > CYCLE_INSTRUCTIONS_APP_MAX + CYCLE_INSTRUCTIONS_IRQ_MAX:
        return (f"worst cycle {worst:,} above {CYCLE_INSTRUCTIONS_APP_MAX:,} + "
                f"{CYCLE_INSTRUCTIONS_IRQ_MAX:,} of receive interrupts")
    return None


def need(*paths):
    for p in paths:
        if not os.path.exists(p):
            pytest.fail(f"{p} is not built: run make and make cross")


stats = stats_file.values


@pytest.fixture(scope="module")
def sil(tmp_path_factory):
    """adcs-sil with the session's options: the host fixed-point node's bus log."""
    need(os.path.join(HOST_BIN, "adcs-sil"))
    d = tmp_path_factory.mktemp("sil")
    subprocess.run([os.path.join(HOST_BIN, "adcs-sil"), SCENARIO, "--duration-s", str(DURATION_S),
                    "--out", str(d)] + hil_session.plant_args(OPTS), check=True,
                   capture_output=True)
    return d


@pytest.fixture(scope="module")
def session(tmp_path_factory, board):
    if CHOICE.mode is None:
        pytest.skip(f"no vcan bus (ADCS_ALLOW_NO_VCAN=1): {CHOICE.reason}")
    need(image(board), os.path.join(HOST_BIN, "adcs-plant"), pil.RELAY)
    out = str(tmp_path_factory.mktemp(f"cm3-{board}") / "session")
    s = hil_session.run_session(SCENARIO, out, DURATION_S, flight_node="cm3", report=True,
                                progress_s=0, board=board, **OPTS)
    assert stats(os.path.join(out, "fsw-stats.txt"))["cm3_board"] == board
    return out, s, stats(os.path.join(out, "fsw-stats.txt"))


@pytest.fixture(scope="module")
def burst_session(tmp_path_factory, board):
    """The module's session on the burst link (pil.LINKS): adcs-pil-bridge and the image's
    bursts."""
    if CHOICE.mode is None:
        pytest.skip(f"no vcan bus (ADCS_ALLOW_NO_VCAN=1): {CHOICE.reason}")
    need(image(board), os.path.join(HOST_BIN, "adcs-plant"), pil.RELAY, pil.BRIDGE)
    out = str(tmp_path_factory.mktemp(f"cm3-burst-{board}") / "session")
    old = os.environ.get("ADCS_PIL_LINK")
    os.environ["ADCS_PIL_LINK"] = "burst"
    try:
        s = hil_session.run_session(SCENARIO, out, DURATION_S, flight_node="cm3", report=False,
                                    progress_s=0, board=board, **OPTS)
    finally:
        if old is None:
            del os.environ["ADCS_PIL_LINK"]
        else:
            os.environ["ADCS_PIL_LINK"] = old
    return out, s, stats(os.path.join(out, "fsw-stats.txt"))


def test_session_ok_with_the_parameters_over_sdo(session):
    out, s, fs = session
    assert s["ok"], s["why_not_ok"]
    assert s["flight_node"] == "cm3" and fs["num"] == "fixed"
    # the ground node's upload: every object written, committed once, no abort, started
    assert fs["sdo_downloads"] > 50 and fs["sdo_aborts_sent"] == 0
    assert fs["node_commits"] == 1 and fs["node_commits_refused"] == 0
    assert fs["nmt_state"] == 5 and fs["node_start_refused"] == 0
    ps = stats(os.path.join(out, "plant-stats.txt"))
    assert ps["lockstep_misses"] == 0 and ps["link_timeouts"] == 0


def test_bus_log_equals_the_host_fixed_point_node(session, sil):
    out, _, fs = session
    with open(os.path.join(out, "bus.log"), "rb") as f:
        cm3 = f.read()
    with open(sil / "bus.log", "rb") as f:
        host = f.read()
    assert cm3 == host
    # the whole application ran: SAFE, DETUMBLE, then POINTING (OBC_TLM's mode) -- both,
    # since the logs are equal
    modes = telemetry.modes(os.path.join(out, "bus.log"))
    assert modes[0] == 0 and 1 in modes and modes[-1] == 2
    assert fs["fsw_mode_end"] == 2


def test_no_frame_lost_on_the_way(session):
    nothing_lost(*session)


def nothing_lost(out, s, fs):
    for k in ("tx_failed", "node_errors", "port_rx_drops", "port_tx_drops", "port_rx_errors",
              "port_tx_errors", "cm3_link_rx_ring_full", "cm3_link_uart_rx_overruns",
              "cm3_link_lines_malformed", "cm3_link_frames_filtered", "node_out_overflows",
              "node_pending_overflows", "fsw_rejected"):
        assert fs[k] == 0, k
    if "slcan_bridge_image_frames" not in fs:
        for k in ("slcan_rx_dropped", "slcan_tx_dropped", "slcan_rx_errors"):
            assert fs[k] == 0, k
    # what the other nodes sent on the bus (the logger's bus-wall.log) is what the image took,
    # and what the image sent is what the bus carried of the onboard computer; the slcan
    # driver's packet counters are no frame count (its tx_packets came out one above both in
    # some runs where the log and the image agreed), so they bound the image's own frames
    # only, besides its boot-up messages of the start
    own = others = 0
    for line in open(os.path.join(out, "bus-wall.log"), encoding="ascii"):
        ident = int(line.split()[2].split("#")[0], 16)
        if ident == 0x7FF:  # the logger's own start marker
            continue
        if ident in OBC_IDS:
            own += 1
        else:
            others += 1
    assert (fs["frames_in"], fs["frames_out"]) == (others, own)
    if "slcan_bridge_image_frames" in fs:
        # the burst link (adcs-pil-bridge): every frame of the bus written to the line and
        # answered "z", every frame of the image on the bus, the two start-up boot-up
        # messages held back, nothing malformed, dropped or refused
        assert fs["slcan_bridge_bus_frames"] == fs["slcan_bridge_acks"] == fs["frames_in"]
        assert fs["slcan_bridge_image_frames"] == fs["frames_out"]
        assert fs["slcan_bridge_bootups_held"] == 2 == fs["cm3_bootups"]
        for k in ("malformed", "refusals", "dropped_to_line", "send_errors"):
            assert fs[f"slcan_bridge_{k}"] == 0, k
    else:
        assert fs["frames_out"] <= fs["slcan_rx_packets"] <= fs["frames_out"] + fs["cm3_bootups"]
    # Linux's driver (or the bridge) opened the channel with "C", "S8", "O": all three accepted
    assert (fs["cm3_link_commands"], fs["cm3_link_commands_refused"]) == (3, 0)
    assert s["logs"]["missing_from_bus"] == s["logs"]["extra_on_bus"] == 0


# The bursts (link "burst"): the accounts of the image (its loop's receive and send bursts,
# its port's) and of adcs-pil-bridge. Measured in 30 s sessions of the main job with time
# grants (load average 31-37, 2,214 frames in, 1,640 out): the image 429-531 receive bursts
# (4.2-5.2 frames each), the bridge 442-640 writes of the bus's frames (3.5-5.0 frames each)
# and 440-473 reads of the image's (3.5-3.7 frames each), against one frame a write on the slcan
# link (Linux's driver) by construction. Held: at least 2 frames a burst each way on average,
# a grant's burst (the boards' frames and the HARNESS_TIME that grants: 5 frames or more)
# taken in one wake-up at least once, no more send bursts than receive bursts.
BURST_FRAMES_MIN = 2.0
BURST_IN_MAX_MIN = 5


def burst_problem(fs: dict):
    """Why a burst-link session's accounts do not show the bursts, or None."""
    if fs["cm3_bursts_in"] != fs["cm3_link_rx_bursts"]:
        return f"loop {fs['cm3_bursts_in']} receive bursts, port {fs['cm3_link_rx_bursts']}"
    for what, frames, bursts in (
            ("a receive burst of the image", fs["frames_in"], fs["cm3_bursts_in"]),
            ("a write of the bridge", fs["slcan_bridge_bus_frames"], fs["slcan_bridge_bus_wakes"]),
            ("a read of the bridge", fs["slcan_bridge_image_frames"],
             fs["slcan_bridge_line_reads"])):
        if frames < BURST_FRAMES_MIN * bursts:
            return f"{frames / max(1, bursts):.2f} frames {what}, below {BURST_FRAMES_MIN}"
    if fs["cm3_burst_in_max"] < BURST_IN_MAX_MIN:
        return f"at most {fs['cm3_burst_in_max']} frames in one wake-up"
    if fs["cm3_bursts_out"] > fs["cm3_bursts_in"]:
        return f"{fs['cm3_bursts_out']} send bursts for {fs['cm3_bursts_in']} receive bursts"
    return None


def test_burst_link_equals_the_host_fixed_point_node(burst_session, sil):
    out, s, fs = burst_session
    assert s["ok"], s["why_not_ok"]
    with open(os.path.join(out, "bus.log"), "rb") as f, open(sil / "bus.log", "rb") as g:
        assert f.read() == g.read()
    with open(os.path.join(out, "plant.csv"), "rb") as f, open(sil / "plant.csv", "rb") as g:
        assert f.read() == g.read()
    nothing_lost(out, s, fs)


def test_burst_link_takes_bursts(burst_session):
    _, _, fs = burst_session
    print(f"{fs['frames_in']:,} frames in, {fs['cm3_bursts_in']:,} receive bursts "
          f"({fs['cm3_link_rx_sleeps']:,} wake-ups, the largest {fs['cm3_burst_in_max']} "
          f"frames), {fs['frames_out']:,} out in {fs['cm3_bursts_out']:,} send bursts, "
          f"{fs['cm3_cycles']:,} cycles; the bridge: {fs['slcan_bridge_bus_wakes']:,} writes, "
          f"{fs['slcan_bridge_line_reads']:,} reads, {fs['slcan_bridge_rest_waits']:,} waits "
          f"for a burst's rest")
    assert burst_problem(fs) is None, burst_problem(fs)
    # the target's figures hold on this link too
    assert abs(fs["cm3_instructions_per_cycle"] - CYCLE_INSTRUCTIONS) <= CYCLE_INSTRUCTIONS_TOL
    assert worst_cycle_problem(fs["cm3_instructions_cycle_max"]) is None, \
        worst_cycle_problem(fs["cm3_instructions_cycle_max"])


def test_burst_check_can_fail():
    """Negative control of burst_problem: a 30 s session's accounts (the figures above) pass;
    frame-by-frame reception (one frame a wake-up, a write or a read) fails at each place, and
    so does each other defect alone."""
    good = {"frames_in": 2214, "frames_out": 1640, "cm3_bursts_in": 531,
            "cm3_link_rx_bursts": 531, "cm3_burst_in_max": 12, "cm3_bursts_out": 415,
            "slcan_bridge_bus_frames": 2214, "slcan_bridge_bus_wakes": 453,
            "slcan_bridge_image_frames": 1640, "slcan_bridge_line_reads": 473}
    assert burst_problem(good) is None
    assert "receive burst" in burst_problem(dict(good, cm3_bursts_in=2214,
                                                 cm3_link_rx_bursts=2214))
    assert "write of the bridge" in burst_problem(dict(good, slcan_bridge_bus_wakes=2214))
    assert "read of the bridge" in burst_problem(dict(good, slcan_bridge_line_reads=1640))
    assert "port" in burst_problem(dict(good, cm3_link_rx_bursts=530))
    assert "one wake-up" in burst_problem(dict(good, cm3_burst_in_max=4))
    assert "send bursts" in burst_problem(dict(good, cm3_bursts_out=532))


# Flash and RAM an image may use on each board [B]: on mps2-an385 (4 MiB of each) the project's
# budget for a small flight computer, 64 KiB / 16 KiB; on lm3s6965evb the board's own memory,
# 256 KiB / 64 KiB (its image is some 300 B larger than mps2-an385's: 48 interrupt vectors and
# the PL011 FIFO driver, fsw/port/mcu/README.md).
MEMORY_B = {"mps2-an385": (65536, 16384), "lm3s6965evb": (262144, 65536)}


def test_worst_cycle_band_can_fail():
    """Negative control of the worst cycle's band: the measured edges pass (the application's
    cycle alone, and it with the largest interrupt share seen), a heaviest cycle one instruction lighter fails,
    and so does the heaviest cycle grown by a third with the interrupts' largest share seen."""
    assert worst_cycle_problem(CYCLE_INSTRUCTIONS_APP_MAX) is None
    assert worst_cycle_problem(CYCLE_INSTRUCTIONS_APP_MAX + CYCLE_INSTRUCTIONS_IRQ_SEEN) is None
    assert "below" in worst_cycle_problem(CYCLE_INSTRUCTIONS_APP_MAX - 1)
    grown = CYCLE_INSTRUCTIONS_APP_MAX * 4 // 3 + CYCLE_INSTRUCTIONS_IRQ_SEEN
    assert "above" in worst_cycle_problem(grown)
    # a third heavier even with no interrupt in it
    assert "above" in worst_cycle_problem(CYCLE_INSTRUCTIONS_APP_MAX * 4 // 3 + 1)


def test_target_figures_in_the_report(session, board):
    out, s, fs = session
    c = s["cm3"]
    flash_max, ram_max = MEMORY_B[board]
    assert c["cm3_flash_B"] <= flash_max and c["cm3_ram_B"] <= ram_max, (board, c)
    assert 0 < fs["cm3_stack_high_water_B"] < c["cm3_stack_B"]
    print(f"{board}: {c['cm3_instructions_per_cycle']} instructions a cycle, worst "
          f"{c['cm3_instructions_cycle_max']}")
    assert abs(c["cm3_instructions_per_cycle"] - CYCLE_INSTRUCTIONS) <= CYCLE_INSTRUCTIONS_TOL, \
        c["cm3_instructions_per_cycle"]
    assert worst_cycle_problem(c["cm3_instructions_cycle_max"]) is None, \
        worst_cycle_problem(c["cm3_instructions_cycle_max"])
    # the image counted every control cycle the node ran: 69.9 s of 10 Hz cycles after the
    # start-up cycle
    assert c["cm3_cycles"] == fs["fsw_cycles"] == DURATION_S * 10 - 1
    # the watchdog never fired: one start, no reset, no fault recorded, and it was kicked
    assert c["cm3_starts"] == 1 and c["cm3_resets"] == 0 and c["cm3_last_cause"] == 0
    assert c["cm3_wdog_kicks"] > 0
    with open(os.path.join(out, "report", "summary.md")) as f:
        md = f.read()
    assert "## Processor in the loop" in md
    for v in (c["cm3_instructions_per_cycle"], c["cm3_flash_B"], c["cm3_ram_B"],
              fs["cm3_stack_high_water_B"]):
        assert f"{v:,}" in md


# The drawn batch (tests/py/drawn.py), the image's number system (fixed): every law x knowledge
# x logger cell (8), the albedo drawn, a fault of a different kind in each case (of those that
# leave a session valid; test_hil_equals_sil.py covers them all), orbits across the ranges;
# 10-15 s each (the session above holds the run to POINTING). A PIL session costs about ten
# host sessions, so the batch is smaller than the HIL one. ADCS_DRAW_SEED reproduces a batch.
EXAMPLES = int(os.environ.get("ADCS_PIL_EXAMPLES", "8"))
SEED = drawn.seed_from_env()
TAG = f"ADCS_DRAW_SEED={SEED}"
# Not drawn here: a babbling node (babble:ID:US, thousands of frames in a few seconds) is more
# than the image's slcan line carries (one frame in flight, 263 bytes a cycle nominal): its
# UART receive ring overflows (cm3_link_rx_ring_full), which the verdict rightly counts; a CAN
# controller on a real board takes it, the emulated UART cannot. test_hil_equals_sil.py draws it.
DRAW = {"nums": ("fixed",), "n_long": 0, "short_s": (10.0, 15.0),
        "factors": ("law", "knowledge", "logger"), "fault_exclude": ("babble",)}


@pytest.mark.parametrize("board", BOARDS)
def test_cm3_equals_sil_on_drawn_scenarios(tmp_path_factory, board):
    """The image's sessions equal adcs-sil's byte for byte (bus.log, plant.csv) on a drawn batch
    (tests/py/drawn.py: body, orbit, attitude, rate, epoch, seed, law, knowledge, albedo,
    logger, faults; the number system the image's: fixed): one batch on one bus, the image
    reset between the sessions; on each board."""
    if CHOICE.mode is None:
        pytest.skip(f"no vcan bus (ADCS_ALLOW_NO_VCAN=1): {CHOICE.reason}")
    need(image(board), os.path.join(HOST_BIN, "adcs-sil"), pil.RELAY)
    cases = drawn.draw_batch(SEED, EXAMPLES, **DRAW)
    lines = [f"test_pil drawn on {board}: {TAG}"] + [drawn.describe(n, c) for n, c in enumerate(cases)]
    print("\n" + "\n".join(lines + [drawn.cell_table(cases)]), flush=True)
    os.makedirs(os.path.join(ROOT, "build", "drawn"), exist_ok=True)
    with open(os.path.join(ROOT, "build", "drawn", f"pil-{board}-{SEED}.txt"), "w") as f:
        f.write("\n".join(lines + [drawn.cell_table(cases)]) + "\n")
    miss = drawn.coverage(cases, nums=("fixed",), n_long=0, faults=False,
                          factors=DRAW["factors"])
    assert miss == [], (TAG, miss)
    base = tmp_path_factory.mktemp("drawn")
    sessions, sils, runs = [], [], []
    for n, c in enumerate(cases):
        scn = str(base / f"case{n}.scn")
        drawn.write_scenario(scn, c)
        s = str(base / f"sil{n}")
        r = subprocess.run([os.path.join(HOST_BIN, "adcs-sil"), scn, "--duration-s",
                            str(c["_duration_s"]), "--out", s] + drawn.sil_args(c),
                           capture_output=True, text=True)
        assert r.returncode == 0, (TAG, drawn.describe(n, c), r.stderr)
        sils.append(s)
        runs.append(r)
        sessions.append({"scenario": scn, "out": str(base / f"pil{n}"),
                         "duration_s": c["_duration_s"], "law": drawn.law_name(c),
                         "logger": c["_logger"], "progress_s": 0, "flight_node": "cm3",
                         "knowledge": c["_knowledge"], "css_albedo": c["_albedo"],
                         "faults": list(c["_faults"]), "board": board})
    results = hil_session.run_sessions(sessions)
    for n, (c, sil, kw, res, r) in enumerate(zip(cases, sils, sessions, results, runs)):
        what = (TAG, drawn.describe(n, c))
        assert res["ok"], what + (res["why_not_ok"],)
        for name in ("bus.log", "plant.csv"):
            with open(os.path.join(sil, name), "rb") as a, open(os.path.join(kw["out"], name),
                                                                "rb") as b:
                assert a.read() == b.read(), what + (name,)
        print(f"case {n:3d}: {res['cm3']['cm3_instructions_per_cycle']:,} instructions a "
              f"cycle, worst {res['cm3']['cm3_instructions_cycle_max']:,}")
        if c["_faults"]:
            frames = [line.split()[1] for line in r.stdout.splitlines()
                      if line.startswith("fault_0_frames ")]
            assert frames and int(frames[0]) > 0, what + ("the fault touched nothing",)


def run_cm3(board, img):
    return subprocess.run(["bash", os.path.join(ROOT, "tools", "cross", "run-cm3.sh"), img,
                           "-icount", "shift=0"], capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, CM3_BOARD=board))


@pytest.mark.parametrize("board", BOARDS)
def test_port_clock_against_an_independent_timer(board):
    """adcs_port_time_us and adcs_port_sleep_until_us of the mcu port (tests/pil/pil_clock.c)
    against an independent counter of the same 25 MHz (mps2-an385: CMSDK timer 1,
    lm3s6965evb: the watchdog's counter), across two SysTick wraps."""
    img = os.path.join(pil.cm3_bin(board), "tests", "pil", "pil-clock.elf")
    need(img)
    r = run_cm3(board, img)
    rows = re.findall(r"sleep (\d+) late_us (-?\d+) drift_us (-?\d+)", r.stdout)
    assert r.returncode == 0 and len(rows) == 6, r.stdout + r.stderr
    assert all(abs(int(d)) <= 2 for _, _, d in rows)


@pytest.mark.parametrize("board", BOARDS)
def test_qemu_watchdog_model_as_the_port_assumes(board):
    """QEMU 7.2's watchdog of the board, probed (tests/pil/pil_wdog_probe.c): reset values, its
    warning every LOAD ticks of 25 MHz (1 ms = 1,000,000 instructions at -icount shift=0, to one
    SysTick tick of 40). mps2-an385 (CMSDK): the counter runs from reset, the warning is the
    NMI, taken with interrupts masked; lm3s6965evb (Luminary): the counter starts with INTEN,
    the warning is IRQ 18, held by PRIMASK, taken under BASEPRI at the port's priority."""
    img = os.path.join(pil.cm3_bin(board), "tests", "pil", "pil-wdog-probe.elf")
    need(img)
    r = run_cm3(board, img)
    assert r.returncode == 0, r.stdout + r.stderr
    found = dict(re.findall(r"^(\w+) (.*)$", r.stdout, re.M))
    assert found["reset"] == "LOAD 0xffffffff CTRL 0x00000000 LOCK 0x00000000"
    assert abs(int(found["nmi_period"]) - 1000000) <= 80
    if board == "mps2-an385":
        assert found["runs"] == "1"
        assert int(found["masked"]) >= 3
    else:
        assert found["runs"] == "0" and found["masked"] == "0"
        assert int(found["basepri"]) >= 3


@pytest.fixture(scope="module")
def faults(tmp_path_factory, board):
    if CHOICE.mode is None:
        pytest.skip(f"no vcan bus (ADCS_ALLOW_NO_VCAN=1): {CHOICE.reason}")
    FAULT_IMAGES = fault_images(board)
    need(*FAULT_IMAGES.values())
    d = tmp_path_factory.mktemp(f"faults-{board}")
    py = os.path.join(ROOT, ".venv", "bin", "python")
    inside = os.path.join(ROOT, "tests", "py", "pil_inside.py")
    # both images on one bus: each QEMU on the host behind two serial lines of the guest
    kinds = list(FAULT_IMAGES)
    hosts = []
    try:
        for n, k in enumerate(kinds):
            hosts.append(pil.HostCm3(FAULT_IMAGES[k], icount=5, ssl=2 * n))
        argv = [py, inside, "fault"]
        for n, k in enumerate(kinds):
            argv += [FAULT_IMAGES[k], k, str(d / f"{k}.json"), f"/dev/ttyS{2 * n}",
                     f"/dev/ttyS{2 * n + 1}"]
        args = [h.vcan_run_args() for h in hosts]
        res = vcanrun.run(argv, modules=["slcan", "can-gw"], timeout=180,
                          uml_args=[a for x in args for a in x["uml_args"]],
                          pass_fds=[f for x in args for f in x["pass_fds"]])
    finally:
        for h in hosts:
            h.close()
    assert res.returncode == 0, res.note + res.stdout + res.stderr
    out = {}
    for k in kinds:
        with open(d / f"{k}.json") as f:
            out[k] = json.load(f)
    return out


@pytest.mark.parametrize("kind,register,cause", [("hardfault", 0x01, 1), ("watchdog", 0x81, 2)])
def test_fault_sends_emcy_and_resets(faults, kind, register, cause):
    res = faults[kind]
    ev = [(t, i, bytes.fromhex(d)) for t, i, d in res["events"]]
    emcy = [e for e in ev if e[1] == icd.ID.OBC_EMCY]
    assert len(emcy) == 1, ev
    t_emcy, _, data = emcy[0]
    e = icd.decode(icd.ID.OBC_EMCY, data, decode_choices=False)
    assert e["OBC_EMCY_CODE"] == 0x6100  # internal software (DBC SOFTWARE)
    assert e["OBC_EMCY_REGISTER"] == register
    assert e["OBC_EMCY_COUNTER"] == 1    # first fault since power-on
    pc = e["OBC_EMCY_INFO"]
    assert res["fault_here"] is not None and 0 <= pc - (res["fault_here"] & ~1) < 64
    after = [e for e in ev if e[0] > t_emcy]
    assert after and after[-1][1] == pil.BOOTUP_ID and after[-1][2] == b"\x00"
    # The image started again and knows why.
    assert res["stats"]["starts"] == 2
    assert res["stats"]["last_cause"] == cause
    # The EMCY answered the tick that faults (tests/pil/pil_fault.c PIL_FAULT_TICK), not an
    # earlier one: the loop of tests/py/pil_inside.py stops sending time frames at the first
    # EMCY. The hard fault traps in that tick's step, so its EMCY comes inside that tick's
    # 0.3 s; the watchdog's NMI comes 500 ms of QEMU's virtual clock (16 million instructions
    # at -icount shift=5) later, which in wall time may fall after a further tick or two.
    tick = int(re.search(r"#define PIL_FAULT_TICK (\d+)u", open(os.path.join(
        ROOT, "tests", "pil", "pil_fault.c")).read()).group(1))
    if kind == "hardfault":
        assert res["ticks_sent"] == tick, res["ticks_sent"]
    else:
        assert tick <= res["ticks_sent"] <= tick + 3, res["ticks_sent"]
    # the image answered the ticks before the faulting one: its boot-up message at the first
    assert any(e[1] == pil.BOOTUP_ID for e in ev if e[0] < t_emcy), ev


def test_no_bus_is_an_error_unless_allowed(tmp_path):
    """Negative control of the guard of this module and test_hil_equals_sil.py: with no bus
    to be had (no User-Mode Linux kernel where ADCS_UML_BIN points, no native vcan here),
    collecting them is an error; with ADCS_ALLOW_NO_VCAN=1 their bus tests skip, saying so."""
    if vcanrun.probe().mode == "native":
        pytest.skip("a native vcan bus here: ADCS_UML_BIN cannot take it away")
    files = [os.path.join(ROOT, "tests", "py", f) for f in ("test_pil.py", "test_hil_equals_sil.py")]
    env = dict(os.environ, ADCS_UML_BIN=str(tmp_path / "no-linux"))
    env.pop("ADCS_ALLOW_NO_VCAN", None)
    py = os.path.join(ROOT, ".venv", "bin", "python")
    r = subprocess.run([py, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--collect-only"]
                       + files, env=env, capture_output=True, text=True, cwd=str(tmp_path))
    assert r.returncode != 0 and r.stdout.count("RuntimeError: no vcan bus") >= 2, r.stdout
    assert all(f"ERROR collecting tests/py/{os.path.basename(f)}" in r.stdout for f in files), \
        r.stdout
    env["ADCS_ALLOW_NO_VCAN"] = "1"
    r = subprocess.run([py, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs",
                        files[0] + f"::test_cm3_equals_sil_on_drawn_scenarios[{pil.DEFAULT_BOARD}]",
                        files[1] + "::test_out_of_domain_is_refused_by_the_hil_session"],
                       env=env, capture_output=True, text=True, cwd=str(tmp_path))
    assert r.returncode == 0 and "2 skipped" in r.stdout and "no vcan bus" in r.stdout, r.stdout


@pytest.mark.parametrize("board", BOARDS)
def test_each_image_runs_on_its_own_board_only(board):
    """The board of an image is its build's (pil.board_of, what QEMU is started as): each
    board's flight image announces itself on its UART under its own machine, and not under the
    other board's (their UARTs, timers and memory differ), so a session on a board ran there."""
    img = image(board)
    need(img)
    assert pil.board_of(img) == board
    boot = os.path.join(ROOT, "tools", "cross", "boot-flight-cm3.sh")
    assert subprocess.run(["bash", boot, img, board], capture_output=True).returncode == 0
    for other in pil.BOARDS:
        if other != board:
            r = subprocess.run(["bash", boot, img, other], capture_output=True, text=True)
            assert r.returncode == 1, r.stdout + r.stderr
