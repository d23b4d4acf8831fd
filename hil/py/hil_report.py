"""The report of a HIL session folder (hil/py/hil_session.py): PNG plots and summary.md.

    python hil/py/hil_report.py SESSION_DIR

Plots (report/*.png): body rates (truth), flight mode timeline (OBC_TLM), dipole commands
(MTQ_CMD from the bus and the torquer's mean dipole from the plant), measured vs true field
(MAG_MEAS vs the plant's field at the sensor), energy H = kinetic + gravity-gradient +
gyroscopic terms of Wisniewski's eqs. (6.1), (6.2), (6.4) in the orbit frame, pointing
error (the angle of q_po, principal axes against LVLH), bus load per frame ID (bus.log).
Runs on the host side of the bus (matplotlib and numpy may use AVX there, hil/README.md).
"""

from __future__ import annotations

import json
import os
import sys


ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
import icd  # noqa: E402
import stats_file  # noqa: E402
from verdict import read_rt_records  # noqa: E402
sys.path.append(os.path.join(ROOT, "tools"))
from adcs_consts import R_EARTH_M, orbit_period_s as kepler_period_s  # noqa: E402  (fsw/od/adcs_od.toml)
MODES = {0: "SAFE", 1: "DETUMBLE", 2: "POINTING", 3: "SCRIPTED"}


read_stats = stats_file.numbers  # the nodes' "name value" files


def bus_load_by_id(log_path: str):
    """{id: (frames, bits)} and the time span [s] of a candump -L log; frame bits 47 + 8 DLC
    as the bus model counts them (stuff bits not modelled)."""
    by_id = {}
    t_first = t_last = None
    with open(log_path, encoding="ascii") as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or "#" not in parts[2]:
                continue
            t = float(parts[0].strip("()"))
            t_first = t if t_first is None else t_first
            t_last = t
            ident, data = parts[2].split("#", 1)
            n, bits = by_id.get(int(ident, 16), (0, 0))
            by_id[int(ident, 16)] = (n + 1, bits + 47 + 4 * len(data))
    return by_id, (t_last - t_first) if t_first is not None else 0.0


def make_report(out: str, session: dict | None = None) -> str:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import pandas as pd

    rep = os.path.join(out, "report")
    os.makedirs(rep, exist_ok=True)
    plant = pd.read_csv(os.path.join(out, "plant.csv"))
    tlm = pd.read_csv(os.path.join(out, "flight-tlm.csv"))
    ps = read_stats(os.path.join(out, "plant-stats.txt"))
    fs = read_stats(os.path.join(out, "fsw-stats.txt"))
    db = icd.db()
    t = plant["t_s"].to_numpy()
    tt = tlm["t_s"].to_numpy()
    scale_t, unit_t = (1.0 / 60.0, "min") if t[-1] < 3 * 3600 else (1.0 / 3600.0, "h")
    pngs = []

    def save(fig, name):
        fig.tight_layout()
        p = os.path.join(rep, name)
        fig.savefig(p + ".part.png", dpi=90)
        os.replace(p + ".part.png", p)
        plt.close(fig)
        pngs.append(name)

    # body rates
    w = np.degrees(plant[["w_bi_b_x_rad_s", "w_bi_b_y_rad_s", "w_bi_b_z_rad_s"]].to_numpy())
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, c in enumerate("xyz"):
        ax.plot(t * scale_t, w[:, i], lw=0.7, label=f"w_bi_b {c}")
    ax.plot(t * scale_t, np.linalg.norm(w, axis=1), "k", lw=1.0, label="|w_bi_b|")
    ax.set(xlabel=f"t [{unit_t}]", ylabel="[deg/s]", title="Body rate relative to inertial (truth)")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, "body_rates.png")

    # mode timeline
    fig, ax = plt.subplots(figsize=(9, 2.5))
    ax.step(tt * scale_t, tlm["OBC_TLM_MODE"], where="post")
    ax.set_yticks(list(MODES), [MODES[m] for m in MODES])
    ax.set(xlabel=f"t [{unit_t}]", title="Flight mode (OBC_TLM, decoded from the bus log)")
    ax.grid(alpha=0.3)
    save(fig, "mode_timeline.png")

    # dipole commands
    fig, ax = plt.subplots(figsize=(9, 4))
    sig_unit = db.get_message_by_name("MTQ_CMD").get_signal_by_name("MTQ_CMD_X").unit or ""
    step = max(1, len(tt) // 20000)
    for i, c in enumerate("XYZ"):
        ax.plot(tt[::step] * scale_t, tlm[f"MTQ_CMD_{c}"].to_numpy()[::step] * 1e-3, lw=0.5,
                label=f"MTQ_CMD {c.lower()} (bus)")
    m = plant[["m_mean_x_Am2", "m_mean_y_Am2", "m_mean_z_Am2"]].to_numpy()
    ax.plot(t * scale_t, np.linalg.norm(m, axis=1), "k", lw=0.8, label="|mean dipole| (torquer)")
    ax.set(xlabel=f"t [{unit_t}]", ylabel="[A m^2]",
           title=f"Dipole commands (MTQ_CMD, {sig_unit} / 1000) and the torquer's mean dipole")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, "dipole_commands.png")

    # measured vs true field
    fig, axs = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for i, c in enumerate("xyz"):
        axs[0].plot(tt[::step] * scale_t, tlm[f"MAG_MEAS_{c.upper()}"].to_numpy()[::step] / 1000,
                    lw=0.6, label=f"MAG_MEAS {c}")
        axs[0].plot(t * scale_t, plant[f"b_true_s_{c}_nT"] / 1000, "k--", lw=0.5)
    axs[0].set(ylabel="[uT]", title="Measured (bus) vs true (plant, dashed) field, sensor frame")
    axs[0].legend(loc="upper right", fontsize=8)
    # difference at the plant's output instants
    idx = np.searchsorted(tt, t + 0.0111) - 1
    ok = idx >= 0
    diff = np.array([tlm[f"MAG_MEAS_{c.upper()}"].to_numpy()[idx[ok]] -
                     plant[f"b_true_s_{c}_nT"].to_numpy()[ok] for c in "xyz"]).T
    axs[1].plot(t[ok] * scale_t, np.linalg.norm(diff, axis=1), lw=0.5)
    axs[1].set(xlabel=f"t [{unit_t}]", ylabel="[nT]", title="|measured - true|")
    for a in axs:
        a.grid(alpha=0.3)
    save(fig, "field_meas_vs_true.png")

    # energy
    h = (plant["e_kin_J"] + plant["e_gg_J"] + plant["e_gyro_J"]).to_numpy()
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.semilogy(t * scale_t, np.maximum(np.abs(h), 1e-12), lw=0.8)
    ax.set(xlabel=f"t [{unit_t}]", ylabel="|H| [J]",
           title="Energy H = kinetic + gravity gradient + gyroscopic (Wisniewski eqs. 6.1, 6.2, 6.4)")
    ax.grid(alpha=0.3, which="both")
    save(fig, "energy.png")

    # pointing error: the tilt of the minimum axis z_p from the LVLH z axis, either sign
    # (|A(q_po)[2][2]|, eq. 3.32: the energy law's equilibria are z_p = +-k_o, y_p = +-j_o),
    # and the whole rotation angle of q_po
    q = plant[["q_po_0", "q_po_1", "q_po_2", "q_po_3"]].to_numpy()
    a33 = q[:, 0] ** 2 - q[:, 1] ** 2 - q[:, 2] ** 2 + q[:, 3] ** 2
    tilt = np.degrees(np.arccos(np.clip(np.abs(a33), 0.0, 1.0)))
    err = np.degrees(2.0 * np.arccos(np.clip(np.abs(q[:, 0]), 0.0, 1.0)))
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t * scale_t, err, color="0.7", lw=0.5, label="rotation angle of q_po")
    ax.plot(t * scale_t, tilt, lw=0.8, label="tilt of z_p from the LVLH z axis (either sign)")
    ax.set(xlabel=f"t [{unit_t}]", ylabel="[deg]", ylim=(0, 180),
           title="Pointing error (principal axes vs LVLH, truth)")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, "pointing_error.png")

    # bus load
    by_id, span = bus_load_by_id(os.path.join(out, "bus.log"))
    ids = sorted(by_id)
    labels = []
    for i in ids:
        try:
            labels.append(f"{i:03X} {db.get_message_by_frame_id(i).name}")
        except KeyError:
            labels.append(f"{i:03X} (unknown)")
    load = [100.0 * by_id[i][1] / 1e6 / span if span > 0 else 0.0 for i in ids]
    fig, ax = plt.subplots(figsize=(9, 0.3 * len(ids) + 1.5))
    ax.barh(range(len(ids)), load)
    ax.set_yticks(range(len(ids)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set(xlabel="bus load at 1 Mbit/s [%]", title=f"Bus load per frame ID (total {sum(load):.2f} %)")
    ax.grid(alpha=0.3, axis="x")
    save(fig, "bus_load.png")

    # the mission's figures: mode changes, settle time, tilt over the last orbit
    modes = tlm["OBC_TLM_MODE"].to_numpy()
    changes = [(float(tt[0]), int(modes[0]))] + [(float(tt[i]), int(modes[i]))
                                                 for i in range(1, len(modes)) if modes[i] != modes[i - 1]]
    wn = np.linalg.norm(w, axis=1)
    orbit_s = orbit_period_s(plant)
    last = t >= t[-1] - orbit_s
    above = np.nonzero(tilt >= 10.0)[0]
    settle = float(t[above[-1] + 1]) if len(above) and above[-1] + 1 < len(t) else (
        float(t[0]) if not len(above) else None)
    figs = {"w_start_deg_s": float(wn[0]), "w_end_deg_s": float(wn[-1]),
            "pointing_err_end_deg": float(err[-1]), "tilt_end_deg": float(tilt[-1]),
            "orbit_s": orbit_s, "tilt_last_orbit_median_deg": float(np.median(tilt[last])),
            "tilt_last_orbit_p95_deg": float(np.percentile(tilt[last], 95)),
            "tilt_last_orbit_max_deg": float(tilt[last].max()),
            "settle_10deg_s": settle, "h_start_J": float(abs(h[0])), "h_end_J": float(abs(h[-1])),
            "mode_changes": changes, "bus_load_pct": sum(load)}
    return write_summary(out, session, pngs, figs)


def orbit_period_s(plant) -> float:
    """The orbit's period from the plant's altitude record: the mean radius, Kepler's third law."""
    import numpy as np
    return kepler_period_s(R_EARTH_M + float(np.mean(plant["alt_m"])))


def cm3_lines(fs: dict, ps: dict) -> list:
    """The section of a session whose flight node was the Cortex-M3 image (hil/py/pil.py
    session_stats): what the target measured of itself."""
    def n(k):
        v = fs.get(k)
        return f"{v:,}" if isinstance(v, int) else "?"

    def pct(k):
        v = fs.get(k)
        return f"{v / 1e4:.3f} %" if isinstance(v, int) else "?"
    shift = fs.get("cm3_icount_shift")
    per_tick = 40 / 2 ** shift if isinstance(shift, int) else None
    lost = sum(fs.get(k, 0) or 0 for k in ("tx_failed", "port_rx_drops", "port_tx_drops",
                                             "cm3_link_lines_malformed", "slcan_rx_dropped",
                                             "slcan_tx_dropped"))
    fired = fs.get("cm3_resets") != 0 or fs.get("cm3_last_cause") != 0
    speed = (ps.get("sim_s", 0) / ps["wall_s"]) if ps.get("wall_s") else 0.0
    return ["", "## Processor in the loop", "",
            f"The flight node was the Cortex-M3 image ({fs.get('num')} point) under "
            f"qemu-system-arm -M {fs.get('cm3_board', 'mps2-an385')} -icount shift={shift} (QEMU {fs.get('cm3_where')} "
            f"of the bus), its CAN link the slcan line on its UART; the figures are the image's "
            f"own account, read from its RAM over QEMU's monitor at the end. Instructions come "
            f"from its SysTick ({per_tick} instructions a tick at this shift) around the node's "
            f"handling of each tick; QEMU counts instructions, not cycles.", "",
            "| figure | value |", "|---|---|",
            f"| instructions per control cycle (both ticks of a cycle), mean / max | "
            f"{n('cm3_instructions_per_cycle')} / {n('cm3_instructions_cycle_max')} over "
            f"{n('cm3_cycles')} cycles |",
            f"| the longest single tick | {n('cm3_instructions_tick_max')} |",
            f"| CPU load at 48 MHz, one instruction a cycle, 10 Hz: mean / worst cycle | "
            f"{pct('cm3_load_48MHz_ppm')} / {pct('cm3_load_max_48MHz_ppm')} |",
            f"| stack high-water mark | {n('cm3_stack_high_water_B')} B of "
            f"{n('cm3_stack_B')} B |",
            f"| flash | {n('cm3_flash_B')} B of 65,536 B |",
            f"| RAM (.data + .bss + stack) | {n('cm3_ram_B')} B of 16,384 B |",
            f"| watchdog | {'FIRED' if fired else 'never fired'}: {n('cm3_resets')} resets during "
            f"the session, last fault cause {fs.get('cm3_last_cause')}, kicked "
            f"{n('cm3_wdog_kicks')} times |",
            f"| link | {n('frames_in')} frames to the image, {n('frames_out')} from it, "
            f"{lost} lost; slcan commands answered {n('cm3_link_commands')} |",
            f"| session speed | {speed:.1f} x real time (lock-step, start-up included) |"]


# The lateness histogram's bins [us]: the last is a whole control cycle or more.
LATE_BINS = (0, 100, 300, 1000, 3000, 10000, 30000, 100000)


def late_histogram(values: list, cycle_us: int) -> list:
    """[(label, count)] of the start lateness over LATE_BINS, the last bin from one cycle."""
    edges = [b for b in LATE_BINS if b < cycle_us] + [cycle_us]
    out = []
    for lo, hi in zip(edges, edges[1:] + [None]):
        n = sum(1 for v in values if v >= lo and (hi is None or v < hi))
        label = (f"{lo / 1000:g}..{hi / 1000:g} ms" if hi is not None
                 else f">= {lo / 1000:g} ms (a whole cycle)")
        out.append((label, n))
    return out


def rt_lines(out: str, s: dict, ps: dict, worst: int = 10) -> list:
    """The real-time section of summary.md: the host's preparation and check, the deadlines
    against their budgets (session.json "deadlines"), the start lateness histogram, and the
    worst cycles and SYNCs with their simulated time."""
    lines = ["", "## Real time", ""]
    hc = s.get("host_check") or {}
    if hc:
        lines.append(f"- host before the session: load {hc.get('load_1_5_15')}, {hc.get('cpus')} "
                     f"CPUs, governors {hc.get('governors')}, RT throttling "
                     f"{hc.get('rt_throttle')}, other real-time processes "
                     f"{[r['comm'] for r in hc.get('rt_processes', [])] or 'none'}")
    lines.append(f"- scheduling: plant {ps.get('rt_sched')} {ps.get('rt_prio')} (asked "
                 f"{ps.get('rt_prio_asked')}), mlock {ps.get('rt_mlock')}, CPUs {ps.get('rt_cpus')}; "
                 f"host class of User-Mode Linux {(s.get('bus') or {}).get('host_rt')}")
    d = s.get("deadlines") or {}
    b = d.get("budgets") or {}
    if b:
        lines += ["", "| deadline | budget | allowed breaks | measured | breaks | worst (simulated time) |",
                  "|---|---|---|---|---|---|"]
        for key, what in (("start_late", "cycle start lateness"),
                          ("reply", "boards' reply to SYNC (latest board)"),
                          ("cmd_late", "torquer command after the command phase")):
            r = d.get(key)
            if r:
                lines.append(f"| {what} | {r['limit_us']} us | {r['allowed']} | {r['n']} | "
                             f"{r['breaks']} | {r['worst_us']} us at t = {r['worst_t_s']:.1f} s |")
        lines.append(f"\nSYNCs short of board replies: {d.get('syncs_short_of_replies')} (usual "
                     f"{d.get('replies_usual')} a SYNC); cycles a whole cycle late: "
                     f"{d.get('whole_cycle_late')}; cycles run at once after the start-up (not "
                     f"paced): {d.get('catchup_cycles')}.")
    rec = read_rt_records(out)
    cyc = rec["cycles"] if isinstance(rec["cycles"], list) else []
    if cyc:
        cycle_us = ps.get("rt_cycle_us") or 100000
        lines += ["", "Cycle start lateness, every cycle:", "", "| lateness | cycles |", "|---|---|"]
        lines += [f"| {lab} | {n} |" for lab, n in late_histogram([c[2] for c in cyc], cycle_us)]
        lines += ["", f"The {worst} latest cycles:", "", "| cycle k | simulated t [s] | start late [us] |",
                  "|---|---|---|"]
        lines += [f"| {k} | {t:.1f} | {v} |" for k, t, v in sorted(cyc, key=lambda c: -c[2])[:worst]]
    syn = rec["syncs"] if isinstance(rec["syncs"], list) else []
    if syn:
        lines += ["", f"The {worst} SYNCs with the latest board reply:", "",
                  "| SYNC | simulated t [s] | replies | latest reply [us] | command [us] |",
                  "|---|---|---|---|---|"]
        lines += [f"| {n} | {t:.1f} | {r} | {m} | {c if c >= 0 else 'none'} |"
                  for n, t, r, m, c in sorted(syn, key=lambda x: -x[3])[:worst]]
    return lines + [""]


def write_summary(out: str, session: dict | None, pngs: list, figs: dict | None = None,
                  error: str | None = None) -> str:
    """report/summary.md: the verdict and why, what ran, the counters, the mission's figures;
    written whatever happened (a session that failed early has fewer lines, never none)."""
    rep = os.path.join(out, "report")
    os.makedirs(rep, exist_ok=True)
    ps = read_stats(os.path.join(out, "plant-stats.txt"))
    fs = read_stats(os.path.join(out, "fsw-stats.txt"))
    s = session or {}
    lines = ["# HIL session report", ""]
    if session is not None:
        why = s.get("why_not_ok", [])
        lines += [f"**Verdict: {'ok' if s.get('ok') else 'FAILED'}**" +
                  ("" if s.get("ok") else ": " + "; ".join(why)), ""]
        lines += [f"- scenario `{s.get('scenario')}`, {s.get('duration_s', 0):.0f} s simulated, "
                  f"clock {s.get('clock')}, flight node {s.get('flight_node')}, "
                  f"options `{' '.join(s.get('plant_args', []))}`",
                  f"- bus: {s.get('bus', {}).get('mode')} ({s.get('bus', {}).get('reason', '')}), "
                  f"boot {s.get('bus', {}).get('boot_s', 0) or 0:.1f} s, session {s.get('wall_s', 0):.1f} s wall",
                  f"- node exits: plant {s.get('inside', {}).get('plant_rc')}, flight "
                  f"{s.get('inside', {}).get('fsw_rc')}, logger {s.get('inside', {}).get('logger_rc')}",
                  f"- bus logs (model vs what the logger saw): {s.get('logs')}"]
    if error:
        lines.append(f"- the report could not be drawn: {error}")
    if ps:
        lines += [f"- plant: {ps.get('cycles')} cycles in {ps.get('wall_s')} s wall "
                  f"({(ps.get('sim_s', 0) / ps['wall_s']) if ps.get('wall_s') else 0:.1f} simulated s "
                  f"per wall s), {ps.get('frames')} frames, bus load {100 * ps.get('bus_load', 0):.2f} %",
                  f"- lock-step misses {ps.get('lockstep_misses')}, link timeouts {ps.get('link_timeouts')}, "
                  f"bus model overflows {ps.get('model_full')}, unexpected frames {ps.get('unexpected_frames')}, "
                  f"parameters written over SDO {ps.get('sdo_writes')}"]
    if fs:
        lines += [f"- flight node ({fs.get('num')}): final mode {MODES.get(fs.get('fsw_mode_end'), fs.get('fsw_mode_end'))}, "
                  f"rejected {fs.get('fsw_rejected')}, missed {fs.get('fsw_missed')}, stale {fs.get('fsw_stale')}, "
                  f"socket drops {fs.get('port_rx_drops')}, commits {fs.get('node_commits')}"]
    if figs:
        settle = figs.get("settle_10deg_s")
        lines += [f"- body rate: {figs['w_start_deg_s']:.2f} deg/s at start, {figs['w_end_deg_s']:.3f} deg/s at the end",
                  f"- pointing: tilt of z_p from the LVLH z axis {figs['tilt_end_deg']:.1f} deg at the end; "
                  f"over the last orbit ({figs['orbit_s']:.0f} s) median {figs['tilt_last_orbit_median_deg']:.1f}, "
                  f"95th percentile {figs['tilt_last_orbit_p95_deg']:.1f}, max {figs['tilt_last_orbit_max_deg']:.1f} deg; "
                  + (f"settled within 10 deg from {settle:.0f} s" if settle is not None else "not settled within 10 deg"),
                  f"- energy |H| {figs['h_start_J']:.3g} J -> {figs['h_end_J']:.3g} J",
                  "- mode timeline: " + ", ".join(f"{MODES.get(m, m)} from {ts:.1f} s"
                                                  for ts, m in figs["mode_changes"][:12])]
    if "cycle_late_n" in ps:
        lines += [f"- real time: cycle start lateness p50 {ps.get('cycle_late_p50_us')} us, p99 "
                  f"{ps.get('cycle_late_p99_us')} us, max {ps.get('cycle_late_max_us')} us; "
                  f"SYNC period deviation p50 {ps.get('sync_period_dev_p50_us')} us, p99 "
                  f"{ps.get('sync_period_dev_p99_us')} us, max {ps.get('sync_period_dev_max_us')} us; "
                  f"deadline misses {ps.get('deadline_misses')} (SYNCs without MTQ_CMD), "
                  f"cycles a whole period late {ps.get('late_cycles')}"]
        lines += rt_lines(out, s, ps)
    if s.get("flight_node") == "cm3" or "cm3_instructions_per_cycle" in fs:
        lines += cm3_lines(fs, ps)
    lines += [""] + [f"![{p}]({p})" for p in pngs] + [""]
    path = os.path.join(rep, "summary.md")
    with open(path + ".part", "w", encoding="utf-8") as f:
        f.write("\n".join(lines))
    os.replace(path + ".part", path)
    if figs:
        with open(os.path.join(rep, "figures.json.part"), "w", encoding="utf-8") as f:
            json.dump(figs, f, indent=1)
        os.replace(os.path.join(rep, "figures.json.part"), os.path.join(rep, "figures.json"))
    return path


if __name__ == "__main__":
    d = sys.argv[1]
    s = None
    if os.path.exists(os.path.join(d, "session.json")):
        with open(os.path.join(d, "session.json"), encoding="utf-8") as f:
            s = json.load(f)
    print(make_report(d, s))
