/*
 * The flight core step (adcs/fsw_core.h). Integer-only.
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/counter.h"
#include "adcs/fsw_core.h"
#include "adcs/od_gen.h"

void fsw_core_config_default(fsw_core_config_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    /* the dictionary's schedule (0x2010, 0x1017; adcs_od.toml) */
    cfg->cycle_us = OD_DEF_CYCLE_US;
    cfg->deadline_us = OD_DEF_DEADLINE_US;
    cfg->duration_ms = OD_DEF_DURATION_MS;
    cfg->quiet_us = OD_DEF_QUIET_US;
    cfg->board_timeout_us = OD_DEF_BOARD_TIMEOUT_US;
    cfg->heartbeat_cycles = OD_DEF_HEARTBEAT_MS * 1000u / OD_DEF_CYCLE_US;
    cfg->initial_mode = (uint8_t)FSW_MODE_SAFE;
    cfg->need_gyro = false;
}

adcs_status_t fsw_core_config_check(const fsw_core_config_t *cfg)
{
    if (cfg == 0) {
        return ADCS_E_NULL;
    }
    if (cfg->cycle_us < OD_MIN_CYCLE_US || cfg->cycle_us > OD_MAX_CYCLE_US || cfg->deadline_us == 0u ||
        cfg->deadline_us > cfg->cycle_us / 2u || cfg->duration_ms > DRV_MTQ_DURATION_MAX_MS ||
        cfg->deadline_us + cfg->quiet_us >= cfg->cycle_us ||
        cfg->board_timeout_us < cfg->cycle_us || cfg->heartbeat_cycles == 0u ||
        cfg->heartbeat_cycles > 1000u || cfg->initial_mode > (uint8_t)FSW_MODE_SCRIPTED) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t fsw_core_init(fsw_core_t *c, const fsw_core_config_t *cfg)
{
    if (c == 0 || cfg == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = fsw_core_config_check(cfg);
    if (st != ADCS_OK) {
        return st;
    }
    memset(c, 0, sizeof(*c));
    c->cfg = *cfg;
    drv_mag_init(&c->mag);
    drv_mtq_init(&c->mtq);
    drv_asb_init(&c->asb);
    drv_css_init(&c->css);
    drv_mode_cmd_init(&c->mode_cmd);
    c->mode = cfg->initial_mode;
    c->pending_cmd = FSW_MODE_CMD_NONE;
    return ADCS_OK;
}

uint32_t fsw_core_rejected(const fsw_core_t *c)
{
    uint32_t n = drv_counters_rejected(&c->mag.board.cnt);
    n = adcs_sat_add_u32(n, drv_counters_rejected(&c->mtq.board.cnt));
    n = adcs_sat_add_u32(n, drv_counters_rejected(&c->asb.board.cnt));
    n = adcs_sat_add_u32(n, drv_counters_rejected(&c->css.board.cnt));
    n = adcs_sat_add_u32(n, drv_counters_rejected(&c->mode_cmd.cnt));
    return adcs_sat_add_u32(n, drv_counters_rejected(&c->other));
}

uint32_t fsw_core_missed(const fsw_core_t *c)
{
    const uint32_t n = adcs_sat_add_u32(
        adcs_sat_add_u32(c->mag.board.cnt.missed, c->mtq.board.cnt.missed), c->asb.board.cnt.missed);
    return adcs_sat_add_u32(n, c->css.board.cnt.missed);
}

uint32_t fsw_core_stale(const fsw_core_t *c)
{
    const uint32_t n = adcs_sat_add_u32(adcs_sat_add_u32(c->mag.board.cnt.rejected[DRV_REJ_STALE],
                                                         c->mtq.board.cnt.rejected[DRV_REJ_STALE]),
                                        c->asb.board.cnt.rejected[DRV_REJ_STALE]);
    return adcs_sat_add_u32(n, c->css.board.cnt.rejected[DRV_REJ_STALE]);
}

/* Output queue of one step. */
typedef struct {
    adcs_can_frame_t *out;
    uint32_t cap, n;
    uint64_t t_us;
    bool overflow;
} outq_t;

static adcs_can_frame_t *outq_slot(outq_t *q)
{
    if (q->n >= q->cap) {
        q->overflow = true;
        return 0;
    }
    adcs_can_frame_t *f = &q->out[q->n++];
    return f;
}

static void outq_stamp_last(outq_t *q)
{
    if (q->n > 0u) {
        q->out[q->n - 1u].t_us = q->t_us;
    }
}

static void rx_one(fsw_core_t *c, const adcs_can_frame_t *f)
{
    const uint16_t id = f->id;
    if (id == DRV_ID_HARNESS_TIME) {
        adcs_count(&c->ignored);
        return;
    }
    if (id == ADCS_ICD_OBC_MODE_CMD_FRAME_ID) {
        uint8_t mode;
        if (c->cfg.law_owns_mode) {
            if (drv_mode_cmd_rx(&c->mode_cmd, f, &mode) == ADCS_OK) {
                c->pending_cmd = mode;
            }
        } else if (drv_mode_cmd_rx(&c->mode_cmd, f, &mode) == ADCS_OK && mode != c->mode) {
            c->mode = mode;
            adcs_count(&c->transitions);
        }
        return;
    }
    const uint8_t window_sync = c->window_open ? c->sync_counter : 0u;
    /* A driver counts every frame it refuses by reason (adcs/drv.h): its status says why,
     * and nothing more is to be done with it here. */
    switch (drv_id_node(id)) {
    case DRV_NODE_MAG:
        (void)drv_mag_rx(&c->mag, f, window_sync);
        return;
    case DRV_NODE_MTQ:
        /* Torquer telemetry answers the command, which goes out when the window closes. */
        (void)drv_mtq_rx(&c->mtq, f, c->started ? c->sync_counter : 0u);
        return;
    case DRV_NODE_ASB:
        (void)drv_asb_rx(&c->asb, f, window_sync);
        if (c->asb.quat_fresh && c->asb.quat.t_us == f->t_us) {
            c->quat_t_us = f->t_us;
            c->have_quat = true;
        }
        return;
    case DRV_NODE_CSS:
        (void)drv_css_rx(&c->css, f, window_sync);
        return;
    default:
        /* Our own identifiers from someone else, SYNC included, and every unknown one. */
        drv_count_received(&c->other);
        (void)drv_reject(&c->other, DRV_REJ_ID);
        return;
    }
}

/* [uA m^2] -> OBC_EST's 10 uA m^2, nearest (ties up, as fx_rshift_round), saturating. */
static int16_t est_dipole_raw(int32_t m_uAm2)
{
    const int64_t v = (int64_t)m_uAm2 + 5;
    const int64_t r = v >= 0 ? v / 10 : -((-v + 9) / 10);
    return (int16_t)(r > 32767 ? 32767 : (r < -32767 ? -32767 : r));
}

/* OBC_EST from the law's estimator state; every field clipped into its signal's range. */
static void est_encode(adcs_can_frame_t *f, const fsw_est_tlm_t *e, uint8_t counter)
{
    const uint32_t nis = (e->nis_q16 + 32768u) >> 16;
    const struct adcs_icd_obc_est_t s = {
        .obc_est_mx = est_dipole_raw(e->m_res_uAm2[0]),
        .obc_est_my = est_dipole_raw(e->m_res_uAm2[1]),
        .obc_est_mz = est_dipole_raw(e->m_res_uAm2[2]),
        .obc_est_filter = (uint8_t)(e->filter > 3u ? 0u : e->filter),
        .obc_est_rdip = (uint8_t)(e->rdip > 3u ? 0u : e->rdip),
        .obc_est_counter = (uint8_t)(counter & 0x0Fu),
        .obc_est_src = (uint8_t)(e->src != 0u ? 1u : 0u),
        .obc_est_lit = (uint8_t)(e->lit ? 1u : 0u),
        .obc_est_vec = (uint8_t)(e->vec > 3u ? 0u : e->vec),
        .obc_est_nis = (uint8_t)(nis > 15u || e->nis_q16 > 0xFFFF0000u ? 15u : nis),
    };
    memset(f, 0, sizeof(*f));
    f->id = ADCS_ICD_OBC_EST_FRAME_ID;
    f->dlc = ADCS_ICD_OBC_EST_LENGTH;
    (void)adcs_icd_obc_est_pack(f->data, &s, sizeof(f->data));
}

static uint32_t sat_u(uint32_t v, uint32_t max)
{
    return v > max ? max : v;
}

/* OBC_FDIR from the law's event; the counts saturate at their signals' maxima. */
static void fdir_encode(adcs_can_frame_t *f, const fsw_fdir_tlm_t *e, uint8_t counter)
{
    const struct adcs_icd_obc_fdir_t s = {
        .obc_fdir_event = (uint8_t)sat_u(e->kind, 3u),
        .obc_fdir_unit = (uint8_t)sat_u(e->unit, 7u),
        .obc_fdir_test = (uint8_t)sat_u(e->test, 11u),
        .obc_fdir_axis = (uint8_t)sat_u(e->axis, 3u),
        .obc_fdir_excluded = e->excluded,
        .obc_fdir_counter = (uint8_t)(counter & 0x0Fu),
        .obc_fdir_detections = (uint16_t)sat_u(e->detections, 65535u),
        .obc_fdir_isolations = (uint8_t)sat_u(e->isolations, 255u),
        .obc_fdir_recoveries = (uint8_t)sat_u(e->recoveries, 255u),
    };
    memset(f, 0, sizeof(*f));
    f->id = ADCS_ICD_OBC_FDIR_FRAME_ID;
    f->dlc = ADCS_ICD_OBC_FDIR_LENGTH;
    (void)adcs_icd_obc_fdir_pack(f->data, &s, sizeof(f->data));
}

static void close_window(fsw_core_t *c, outq_t *q)
{
    fsw_law_out_t lo;
    memset(&lo, 0, sizeof(lo));
    lo.duration_ms = c->cfg.duration_ms;
    c->window_open = false;
    if (!c->mag.fresh) {
        drv_count_missed(&c->mag.board.cnt, 1u);
    }
    if (c->cfg.need_gyro && !c->asb.gyro_fresh) {
        drv_count_missed(&c->asb.board.cnt, 1u);
    }
    if (!c->css.fresh && drv_board_alive(&c->css.board, q->t_us, c->cfg.board_timeout_us)) {
        drv_count_missed(&c->css.board.cnt, 1u);
    }
    if ((c->mode != (uint8_t)FSW_MODE_SAFE || c->cfg.law_owns_mode) && c->cfg.law != 0) {
        const fsw_law_in_t li = {
            .t_us = c->sync_t_us,
            .cycle = c->cycles - 1u,
            .mode = c->mode,
            .mag = (c->mag.fresh) ? &c->mag.sample : 0,
            .gyro = c->asb.gyro_fresh ? &c->asb.gyro : 0,
            .quat = c->asb.quat_fresh ? &c->asb.quat : 0,
            .css = c->css.fresh ? &c->css.sample : 0,
            .mtq = c->mtq.tlm_seq.have ? &c->mtq.tlm : 0,
            .mode_cmd = c->cfg.law_owns_mode ? c->pending_cmd : FSW_MODE_CMD_NONE,
        };
        c->pending_cmd = FSW_MODE_CMD_NONE;
        if (c->cfg.law(c->cfg.law_ctx, &li, &lo) != ADCS_OK) {
            adcs_count(&c->law_errors);
            lo = (fsw_law_out_t){{0, 0, 0}, c->cfg.duration_ms, false, false, 0u, lo.est, lo.fdir};
        }
        if (c->cfg.law_owns_mode && lo.set_mode && lo.mode <= (uint8_t)FSW_MODE_POINTING &&
            lo.mode != c->mode) {
            c->mode = lo.mode;
            adcs_count(&c->transitions);
        }
        if (c->mode == (uint8_t)FSW_MODE_SAFE) {
            lo.enable = false;
        }
        if (lo.duration_ms == 0u) {
            lo.duration_ms = c->cfg.duration_ms;
        }
        /* A pulse must end quiet_us before the next SYNC, so that the magnetometer samples
         * with the coils' field decayed (ARCHITECTURE.md "One control cycle", step 2). The
         * window closes at most deadline_us after SYNC, and the check of the configuration
         * keeps deadline + quiet below the cycle. */
        const uint64_t elapsed = q->t_us - c->sync_t_us;
        const uint64_t max_ms = (elapsed + c->cfg.quiet_us >= c->cfg.cycle_us)
                                    ? 0u
                                    : (c->cfg.cycle_us - c->cfg.quiet_us - elapsed) / 1000u;
        if (lo.duration_ms > max_ms) {
            lo.duration_ms = (uint32_t)max_ms;
        }
    }
    adcs_can_frame_t *f = outq_slot(q);
    if (f != 0) {
        adcs_status_t st = drv_mtq_cmd_encode(&c->mtq, f, lo.m_uAm2, lo.duration_ms, lo.enable);
        if (st == ADCS_E_SATURATED) {
            adcs_count(&c->cmd_saturated);
        } else if (st != ADCS_OK) {
            /* duration out of range cannot happen (clipped above): send coils off. */
            const int32_t zero[3] = {0, 0, 0};
            (void)drv_mtq_cmd_encode(&c->mtq, f, zero, 0u, false);
        }
        outq_stamp_last(q);
        c->cmd_sent_last = true;
    }
    /* OBC_EST between the command and OBC_TLM (its identifier loses to both) */
    f = outq_slot(q);
    if (f != 0) {
        est_encode(f, &lo.est, c->est_counter);
        outq_stamp_last(q);
        f->t_us += FSW_CORE_EST_DELAY_US;
        c->est_counter = (uint8_t)((c->est_counter + 1u) & 0x0Fu);
    }
    /* OBC_FDIR only with an event */
    f = lo.fdir.kind != 0u ? outq_slot(q) : 0;
    if (f != 0) {
        fdir_encode(f, &lo.fdir, c->fdir_counter);
        outq_stamp_last(q);
        f->t_us += FSW_CORE_FDIR_DELAY_US;
        c->fdir_counter = (uint8_t)((c->fdir_counter + 1u) & 0x0Fu);
    }
    f = outq_slot(q);
    if (f != 0) {
        const uint64_t now = q->t_us;
        const drv_obc_tlm_t t = {
            .mode = c->mode,
            .counter = c->tlm_counter,
            .sync_counter = c->sync_counter,
            .rejected = fsw_core_rejected(c),
            .missed = fsw_core_missed(c),
            .stale = fsw_core_stale(c),
            .transitions = c->transitions,
            .mag_ok = c->mag.fresh && drv_board_alive(&c->mag.board, now, c->cfg.board_timeout_us),
            .mtq_ok = drv_board_alive(&c->mtq.board, now, c->cfg.board_timeout_us),
            .asb_ok = drv_board_alive(&c->asb.board, now, c->cfg.board_timeout_us),
            .att_valid = c->have_quat && now - c->quat_t_us <= c->cfg.board_timeout_us,
        };
        drv_obc_tlm_encode(f, &t);
        outq_stamp_last(q);
        /* Ready a little after the command, so that it follows the command on the bus
         * although its identifier would win arbitration (ARCHITECTURE.md "One control cycle"). */
        f->t_us += FSW_CORE_TLM_DELAY_US;
        c->tlm_counter = (uint8_t)((c->tlm_counter + 1u) & 0x0Fu);
    }
}

/* What a cycle start sends: a function of the cycle count and the SYNC counter alone, so
 * that fsw_core_start_preview can tell it ahead (no frame a board sends changes it). The
 * heartbeat before SYNC: SYNC is the last frame a cycle's start sends, so that a lock-step
 * harness can take it as the end of the node's answer (SYNC still wins the arbitration on
 * the bus: its identifier is the lower). */
static void start_frames(const fsw_core_t *c, uint8_t sync_counter, outq_t *q)
{
    adcs_can_frame_t *f;
    if (c->cycles % c->cfg.heartbeat_cycles == 0u) {
        f = outq_slot(q);
        if (f != 0) {
            drv_heartbeat_encode(f, DRV_NODE_OBC, 5u);
            outq_stamp_last(q);
        }
    }
    f = outq_slot(q);
    if (f != 0) {
        drv_sync_encode(f, sync_counter);
        outq_stamp_last(q);
    }
}

static void start_cycle(fsw_core_t *c, outq_t *q)
{
    if (c->cmd_sent_last && !c->mtq.fresh) {
        drv_count_missed(&c->mtq.board.cnt, 1u);
    }
    c->cmd_sent_last = false;
    c->sync_counter = drv_sync_counter_next(c->sync_counter);
    c->sync_t_us = q->t_us;
    drv_mag_new_cycle(&c->mag);
    drv_mtq_new_cycle(&c->mtq);
    drv_asb_new_cycle(&c->asb);
    drv_css_new_cycle(&c->css);
    c->window_open = true;
    c->started = true;
    start_frames(c, c->sync_counter, q);
    adcs_count(&c->cycles);
}

adcs_status_t fsw_core_step(fsw_core_t *c, uint64_t now_us, const adcs_can_frame_t *in,
                            uint32_t n_in, adcs_can_frame_t *out, uint32_t cap, uint32_t *n_out)
{
    if (c == 0 || out == 0 || n_out == 0 || (in == 0 && n_in > 0u)) {
        return ADCS_E_NULL;
    }
    *n_out = 0u;
    if (c->started && now_us < c->sync_t_us) {
        return ADCS_E_RANGE;
    }
    outq_t q = {out, cap, 0u, now_us, false};

    /* 1. The frames, in order; one received after the command phase finds the window closed
     * (it is stale for this cycle). */
    const uint64_t t_cmd = c->sync_t_us + c->cfg.deadline_us;
    for (uint32_t k = 0u; k < n_in; k++) {
        if (c->window_open && in[k].t_us >= t_cmd) {
            close_window(c, &q);
        }
        rx_one(c, &in[k]);
    }
    /* 2. The command phase: the law runs at SYNC + deadline_us, every cycle. */
    if (c->window_open && now_us >= t_cmd) {
        close_window(c, &q);
    }
    /* 3. A new cycle. */
    if (!c->started || now_us >= c->next_sync_us) {
        const bool first = !c->started;
        if (c->window_open) {
            close_window(c, &q);
        }
        start_cycle(c, &q);
        /* Cycles the caller slept through are skipped, not replayed. */
        if (first) {
            c->next_sync_us = now_us + c->cfg.cycle_us;
        } else {
            const uint64_t late = (now_us - c->next_sync_us) / c->cfg.cycle_us;
            c->next_sync_us += (late + 1u) * c->cfg.cycle_us;
        }
    }
    *n_out = q.n;
    return q.overflow ? ADCS_E_FULL : ADCS_OK;
}

bool fsw_core_start_preview(const fsw_core_t *c, uint64_t t_us, adcs_can_frame_t *out,
                            uint32_t cap, uint32_t *n_out)
{
    *n_out = 0u;
    /* Only a start that the step at t_us would take with nothing else to do: the cycle's
     * command phase is behind it (the window closed), and t_us is that start's time. */
    if (c == 0 || out == 0 || !c->started || c->window_open || t_us != c->next_sync_us ||
        cap < 2u) {
        return false;
    }
    outq_t q = {out, cap, 0u, t_us, false};
    start_frames(c, drv_sync_counter_next(c->sync_counter), &q);
    *n_out = q.n;
    return true;
}

uint64_t fsw_core_next_wake_us(const fsw_core_t *c)
{
    if (!c->started) {
        return 0u;
    }
    if (c->window_open) {
        const uint64_t dl = c->sync_t_us + c->cfg.deadline_us;
        return dl < c->next_sync_us ? dl : c->next_sync_us;
    }
    return c->next_sync_us;
}
