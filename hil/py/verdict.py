"""The verdict of a HIL session: why it is not ok (an empty list: it is), a pure function of
session.json's content and the session folder's files: the nodes' exit statuses and counters
(every counter it judges must be there and be 0), the interface before and after, the log
check (hil/py/logcheck.py) and, in real time, the deadlines against their budgets
(tests/py/test_verdict.py drives it without a bus).
"""

from __future__ import annotations

import os

import stats_file


# The counters each node writes (hil/app/plant/main.c and hil/harness, fsw/app/fsw/main.c and
# fsw/node/node_report.c, hil/py/pil.py session_stats, hil/app/canlog/main.c) that must be
# there and be 0 in an ok session, with what a nonzero one means. A counter that is missing
# (not written, or renamed) is not ok either: the verdict cannot have read it.
PLANT_ZERO = {
    "interrupted": "the plant was interrupted",
    "start_failed": "the start-up failed",
    "node_lost": "the flight node stopped answering",
    "link_timeouts": "waits for the flight node that expired",
    "link_errors": "errors of the plant's link",
    "link_send_failures": "frames the plant could not send",
    "model_full": "frames the bus model could not queue",
    "unexpected_frames": "unexpected frames on the bus",
    "port_rx_drops": "frames the plant's socket lost",
    "port_tx_drops": "frames the plant's socket could not send",
    "port_tx_errors": "transmit errors of the plant's socket",
    "port_rx_errors": "receive errors of the plant's socket",
    "port_err_frames": "error frames the plant's controller reported",
    "port_bus_off": "bus-off reports to the plant",
}
PLANT_ZERO_LOCKSTEP = {"lockstep_misses": "cycles without a torquer command"}
PLANT_ZERO_RT = {"deadline_misses": "SYNCs whose torquer command never came",
                 "rt_tx_failed": "real-time frames the plant could not send",
                 "rt_records_full": "a session longer than the real-time records hold"}
PLANT_READ = ("mode", "cycles", "frames")
FSW_ZERO = {
    "tx_failed": "frames the flight node could not send",
    "node_errors": "errors of the flight node's loop",
    "port_tx_drops": "frames the flight node's socket could not send",
    "port_rx_drops": "frames the flight node's socket lost",
    "port_tx_errors": "transmit errors of the flight node's socket",
    "port_rx_errors": "receive errors of the flight node's socket",
    "port_err_frames": "error frames the flight node's controller reported",
    "port_bus_off": "bus-off reports to the flight node",
}
# Zero unless the session injected a fault: a babbling node (babble:ID:US) overflows the flight
# node's pending queue by design, as it does in adcs-sil (the same bus log); with a fault the
# count is read and reported (session.json "fault_effects"), not judged.
FSW_ZERO_UNLESS_FAULT = {
    "node_pending_overflows": "frames the flight node's pending queue could not hold",
}
FSW_ZERO_LINUX = {  # adcs-fsw on the host or under qemu-arm (fsw_node_report)
    "node_out_overflows": "frames the flight node's output could not hold",
    "core_errors": "errors of the flight core's step",
}
FSW_ZERO_CM3 = {  # the Cortex-M3 image (hil/py/pil.py session_stats)
    "cm3_resets": "resets of the cm3 image during the session (the watchdog or a fault)",
    "cm3_link_rx_ring_full": "bytes the image's UART receive ring could not hold",
    "cm3_link_tx_ring_full": "bytes the image's UART transmit ring could not hold",
    "cm3_link_uart_rx_overruns": "UART receive overruns of the image",
    "cm3_link_uart_tx_overruns": "UART transmit overruns of the image",
}
# The burst link's bridge between the image's line and the bus (tools/pil/pil_bridge.c), when
# the session ran on it (fsw-stats "cm3_link burst"): a frame it lost is a frame lost.
FSW_ZERO_CM3_BURST = {
    "slcan_bridge_dropped_to_line": "bytes for the image's line the bridge could not hold",
    "slcan_bridge_send_errors": "frames of the image the bridge could not send to the bus",
    "slcan_bridge_malformed": "lines of the image the bridge could not read as frames",
}
FSW_READ = ("num", "frames_in", "frames_out")
LOGGER_ZERO = {"rx_drops": "frames the logger's socket lost",
               "rx_errors": "receive errors of the logger's socket"}


def _check_counters(why: list, what: str, stats: dict, zero: dict, read=()) -> None:
    """Appends to why every counter of zero that is missing, not a number or nonzero, and
    every name of read that is missing."""
    vals = stats["values"]
    for line in stats["bad"][:3]:
        why.append(f"{what}: an unreadable line {line!r}")
    for k in stats["dup"][:3]:
        why.append(f"{what}: {k} written twice")
    for k in read:
        if k not in vals:
            why.append(f"{what}: no {k} (the counter is missing or renamed)")
    for k, meaning in zero.items():
        if k not in vals:
            why.append(f"{what}: no {k} (the counter is missing or renamed)")
        elif not isinstance(vals[k], int):
            why.append(f"{what}: {k} {vals[k]!r} is not a count")
        elif vals[k] != 0:
            why.append(f"{vals[k]} {meaning} ({k})")


def parse_logger_line(text: str) -> dict:
    """adcs-canlog's last line, "frames N rx_drops D rx_errors E ctx_voluntary V ...": a dict
    of every "name number" pair of the last line that starts with "frames"."""
    last = None
    for line in text.splitlines():
        if line.startswith("frames "):
            last = line
    if last is None:
        return {}
    words = last.split()
    out = {}
    for k, v in zip(words[::2], words[1::2]):
        try:
            out[k] = int(v)
        except ValueError:
            out[k] = v
    return out


# Real-time budgets (session options; hil/README.md "Real time"): the defaults.
RT_BUDGETS = {
    "rt_start_budget_us": None,   # a cycle starts at most this late; default 10 % of the cycle
    "rt_reply_budget_us": None,   # each board answers SYNC within this; default the command phase
    "rt_cmd_budget_us": 10000,    # the torquer command at most this after the command phase
    "rt_allowed_breaks": 0,       # breaks of each budget the session may have and still be ok
}


def rt_budgets(options: dict, cycle_us: int, cmd_phase_us: int) -> dict:
    """The real-time budgets of a session: its options where set, the defaults otherwise."""
    b = {k: options.get(k) if options.get(k) is not None else v for k, v in RT_BUDGETS.items()}
    if b["rt_start_budget_us"] is None:
        b["rt_start_budget_us"] = cycle_us // 10
    if b["rt_reply_budget_us"] is None:
        b["rt_reply_budget_us"] = cmd_phase_us
    return b


def read_rt_records(out: str) -> dict:
    """rt-cycles.csv (k, t_s, start_late_us) and rt-syncs.csv (n, t_s, replies, reply_max_us,
    cmd_us: -1 when no command came) of a real-time session, as lists of tuples; None for a
    file that is missing."""
    def rows(name, conv):
        try:
            with open(os.path.join(out, name), encoding="ascii") as f:
                head = f.readline()
                return head.strip().split(","), [tuple(c(x) for c, x in zip(conv, ln.split(",")))
                                                 for ln in f if ln.strip()]
        except OSError:
            return None, None
        except ValueError as e:
            return None, e
    ch, cyc = rows("rt-cycles.csv", (int, float, int))
    sh, syn = rows("rt-syncs.csv", (int, float, int, int, int))
    return {"cycles": cyc, "syncs": syn, "cycles_head": ch, "syncs_head": sh}


def rt_deadlines(out: str, ps: dict, options: dict) -> dict:
    """The real-time deadlines of a session against its budgets: per budget the number of
    breaks, the worst (value and simulated time) and the allowed number; "why": what is not ok."""
    why = []
    cycle_us, cmd_phase_us = ps.get("rt_cycle_us"), ps.get("rt_cmd_phase_us")
    if not isinstance(cycle_us, int) or not isinstance(cmd_phase_us, int):
        return {"why": ["plant statistics: no rt_cycle_us / rt_cmd_phase_us (the real-time "
                        "budgets cannot be set)"]}
    b = rt_budgets(options, cycle_us, cmd_phase_us)
    rec = read_rt_records(out)
    res = {"budgets": b}
    allowed = b["rt_allowed_breaks"]
    if not isinstance(rec["cycles"], list) or not isinstance(rec["syncs"], list):
        return {"budgets": b, "why": ["no real-time records (rt-cycles.csv, rt-syncs.csv) or "
                                      f"an unreadable one ({rec['cycles'] or rec['syncs']})"]}
    catchup = ps.get("rt_catchup_cycles")
    if not isinstance(catchup, int):
        why.append("plant statistics: no rt_catchup_cycles")
    elif len(rec["cycles"]) + catchup != ps.get("cycles"):
        why.append(f"rt-cycles.csv holds {len(rec['cycles'])} paced cycles and {catchup} caught "
                   f"up after the start-up, the plant ran {ps.get('cycles')}")
    res["catchup_cycles"] = catchup

    def budget(name, what, items, limit):
        """items: (t_s, value_us) of every record; a break: value > limit."""
        br = [(t, v) for t, v in items if v > limit]
        worst = max(items, key=lambda x: x[1]) if items else (None, None)
        r = {"n": len(items), "limit_us": limit, "breaks": len(br), "allowed": allowed,
             "worst_us": worst[1], "worst_t_s": worst[0],
             "first_breaks": [{"t_s": t, "us": v} for t, v in br[:5]]}
        res[name] = r
        if len(br) > allowed:
            why.append(f"{len(br)} {what} over the budget of {limit} us ({allowed} allowed): "
                       f"the worst {worst[1]} us at t = {worst[0]:.1f} s simulated, the first at "
                       f"t = {br[0][0]:.1f} s ({br[0][1]} us)")
    budget("start_late", "cycles started late", [(t, v) for _, t, v in rec["cycles"]],
           b["rt_start_budget_us"])
    whole = [(t, v) for _, t, v in rec["cycles"] if v >= cycle_us]
    res["whole_cycle_late"] = len(whole)
    if whole and allowed < len(whole) and not any("cycles started late" in w for w in why):
        why.append(f"{len(whole)} cycles started a whole cycle late")
    syncs = rec["syncs"]
    if syncs:
        # a SYNC that no board answered, or fewer boards than the session's usual: the window
        # was missed; its latency counts as unbounded
        usual = sorted(r[2] for r in syncs)[len(syncs) // 2]
        unanswered = [(r[1], r[2]) for r in syncs if r[2] < usual and r[0] < len(syncs) - 1]
        res["syncs_short_of_replies"] = len(unanswered)
        res["replies_usual"] = usual
        if len(unanswered) > allowed:
            why.append(f"{len(unanswered)} SYNCs with fewer board replies than the usual "
                       f"{usual} ({allowed} allowed): the first at t = {unanswered[0][0]:.1f} s "
                       f"simulated ({unanswered[0][1]} replies)")
        budget("reply", "SYNCs whose boards answered late",
               [(r[1], r[3]) for r in syncs if r[2] > 0], b["rt_reply_budget_us"])
        budget("cmd_late", "torquer commands late",
               [(r[1], r[4] - cmd_phase_us) for r in syncs if r[4] >= 0], b["rt_cmd_budget_us"])
    else:
        why.append("no SYNC in rt-syncs.csv")
    res["why"] = why
    return res


def verdict(session: dict, out: str) -> list:
    """Why the session is not ok (empty: it is). A pure function of session.json's content
    and the session folder's files (tests/py/test_verdict.py drives it without a bus)."""
    why = []
    bus, inside = session.get("bus", {}), session.get("inside", {})
    flight_node = session.get("flight_node", "host")
    real_time = session.get("clock") == "real-time"
    if session.get("interrupted") or inside.get("interrupted"):
        why.append("interrupted")
    if bus.get("returncode") != 0:
        why.append(f"the bus runner exited {bus.get('returncode')}")
    for node in ("plant", "fsw", "logger"):
        if inside.get(f"{node}_rc") != 0:
            why.append(f"{node} exited {inside.get(f'{node}_rc')}")
    if inside.get("error"):
        why.append(inside["error"])
    if "during" in inside:
        d = inside["during"]
        if d.get("error"):
            why.append(f"the mid-session hook failed: {d['error']}")
        elif "value" not in d:
            why.append("the mid-session hook did not finish")
    pst = stats_file.read(os.path.join(out, "plant-stats.txt"))
    if pst["values"] is None:
        why.append("no plant statistics (plant-stats.txt)")
        ps = {}
    else:
        ps = pst["values"]
        zero = dict(PLANT_ZERO, **(PLANT_ZERO_RT if real_time else PLANT_ZERO_LOCKSTEP))
        _check_counters(why, "plant statistics", pst, zero, PLANT_READ)
        want = "real-time" if real_time else "lock-step"
        if "mode" in ps and ps["mode"] != want:
            why.append(f"plant statistics: mode {ps['mode']}, the session ran {want}")
    if flight_node != "external":
        fst = stats_file.read(os.path.join(out, "fsw-stats.txt"))
        if fst["values"] is None:
            why.append("no flight node statistics (fsw-stats.txt)")
        else:
            extra = FSW_ZERO_CM3 if flight_node == "cm3" else FSW_ZERO_LINUX
            faulted = bool((session.get("options") or {}).get("faults"))
            if flight_node != "cm3":
                if faulted:
                    session["fault_effects"] = {k: fst["values"].get(k)
                                                for k in FSW_ZERO_UNLESS_FAULT}
                    read = FSW_READ + tuple(FSW_ZERO_UNLESS_FAULT)
                else:
                    extra, read = dict(extra, **FSW_ZERO_UNLESS_FAULT), FSW_READ
            else:
                read = FSW_READ
                if fst["values"].get("cm3_link") == "burst":
                    extra = dict(extra, **FSW_ZERO_CM3_BURST)
            _check_counters(why, "flight node statistics", fst, dict(FSW_ZERO, **extra), read)
    if session.get("logger", inside.get("logger_kind", "canlog")) == "canlog":
        lg = inside.get("logger")
        if not lg:
            why.append("no logger statistics (its last line in logger.err)")
        else:
            _check_counters(why, "logger statistics", {"values": lg, "bad": [], "dup": []},
                            LOGGER_ZERO, ("frames",))
    before, after = inside.get("iface_before", {}), inside.get("iface_after", {})
    if after.get("error"):
        why.append(f"interface: {after['error']}")
    elif after and not after.get("up"):
        why.append(f"{after.get('iface')} is down")
    for key in ("bus_off", "error_passive", "restarts", "rx_dropped", "rx_errors", "tx_dropped",
                "tx_errors"):
        if (after.get(key) or 0) > (before.get(key) or 0):
            why.append(f"{after.get('iface')}: {key} {before.get(key)} -> {after.get(key)}")
    if after.get("can_state") not in (None, "ERROR-ACTIVE"):
        why.append(f"{after.get('iface')}: controller {after.get('can_state')} at the end")
    logs = session.get("logs")
    if logs:
        for key, what in (("missing_from_bus", "missing from bus"), ("extra_on_bus", "extra on bus"),
                          ("out_of_order", "out of order or different")):
            if logs.get(key, 0) != 0:
                why.append(f"{logs[key]} frames {what} (bus.log vs bus-wall.log)")
        if logs.get("unreadable_lines", 0) != 0:
            why.append(f"{logs['unreadable_lines']} lines of the bus logs are not frames "
                       f"({logs.get('first_unreadable')})")
        # every frame that crossed the interface is in bus-wall.log: the interface's own count
        # (a logger that filtered remote, extended or error frames would fall short of it)
        if isinstance(before.get("tx_packets"), int) and isinstance(after.get("tx_packets"), int) \
                and before.get("kind") == "vcan":
            crossed = after["tx_packets"] - before["tx_packets"]
            if crossed != logs.get("frames_bus"):
                why.append(f"{crossed} frames crossed {after.get('iface')}, bus-wall.log holds "
                           f"{logs.get('frames_bus')}")
        lg = inside.get("logger") or {}
        if isinstance(lg.get("frames"), int) and lg["frames"] != logs.get("frames_bus"):
            why.append(f"the logger wrote {lg['frames']} frames, bus-wall.log holds "
                       f"{logs.get('frames_bus')}")
    else:
        why.append("no bus logs")
    if real_time and ps:
        session["deadlines"] = rt_deadlines(out, ps, session.get("options") or {})
        why += session["deadlines"]["why"]
    return why

