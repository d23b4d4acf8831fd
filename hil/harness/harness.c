/*
 * The lock-step harness (hil/harness.h).
 */
#include <inttypes.h>
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_core.h"
#include "adcs/fsw_node.h"
#include "adcs/sdo.h"
#include "harness_internal.h"
#include "hil/harness.h"
#include "sim/quat.h"
#include "sim/run.h"

#define NODE_MAG 2u
#define NODE_MTQ 3u
#define NODE_ASB 4u
#define NODE_CSS 5u
/* Identifiers a ground tool may send while a session runs (NMT, mode command, SDO request),
 * and the logger's start-up marker. Anything else from outside the model is unexpected. */
#define ID_LOGGER_MARK 0x7FFu

bool hil_is_flight_id(uint16_t id)
{
    /* What the onboard computer (node 1) sends: SYNC, its emergency, telemetry, attitude, the
     * torquer command, SDO replies, configuration requests to the boards, its heartbeat. */
    return id == ADCS_ICD_SYNC_FRAME_ID || id == ADCS_ICD_OBC_EMCY_FRAME_ID ||
           id == ADCS_ICD_OBC_TLM_FRAME_ID || id == ADCS_ICD_OBC_ATT_FRAME_ID ||
           id == ADCS_ICD_OBC_EST_FRAME_ID ||
           id == ADCS_ICD_MTQ_CMD_FRAME_ID || id == ADCS_ICD_OBC_SDO_TX_FRAME_ID ||
           (id >= ADCS_ICD_MAG_CFG_REQ_FRAME_ID && id <= ADCS_ICD_CSS_CFG_REQ_FRAME_ID) ||
           id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID;
}

static bool ground_id(uint16_t id);

/* A frame of a board that is real hardware here (not emulated): expected from the bus. */
static bool real_board_id(const hil_harness_t *h, uint16_t id)
{
    const uint16_t node = (uint16_t)(id & 0x7Fu), fc = (uint16_t)(id & 0x780u);
    if (fc == 0u || id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
        return false;
    }
    return (node == 2u && !(h->cfg.boards & HIL_BOARD_MAG)) ||
           (node == 3u && !(h->cfg.boards & HIL_BOARD_MTQ)) ||
           (node == 4u && !(h->cfg.boards & HIL_BOARD_ASB)) ||
           (node == 5u && !(h->cfg.boards & HIL_BOARD_CSS));
}

void hil_h_other_frame(hil_harness_t *h, const adcs_can_frame_t *f)
{
    h->cnt.other_frames++;
    h->other_k = h->k + 1u;
    if (real_board_id(h, f->id)) {
        struct adcs_icd_mtq_tlm_t t;
        if (f->id == ADCS_ICD_MTQ_TLM_FRAME_ID && adcs_icd_mtq_tlm_unpack(&t, f->data, f->dlc) == 0) {
            h->ext_coil_A[0] = (double)t.mtq_tlm_i_x * 50e-6; /* 0.05 mA per LSB (the DBC) */
            h->ext_coil_A[1] = (double)t.mtq_tlm_i_y * 50e-6;
            h->ext_coil_A[2] = (double)t.mtq_tlm_i_z * 50e-6;
        }
        /* the flight node's view of the real board goes into the model, for its log and the
         * other boards' arbitration */
        return;
    }
    if (!ground_id(f->id)) {
        h->cnt.unexpected++;
    }
    if (f->id == ADCS_ICD_OBC_SDO_RX_FRAME_ID) {
        h->foreign_sdo++;
    }
}

static bool ground_id(uint16_t id)
{
    return id == ADCS_ICD_NMT_FRAME_ID || id == ADCS_ICD_OBC_MODE_CMD_FRAME_ID ||
           id == ADCS_ICD_OBC_SDO_RX_FRAME_ID || id == ID_LOGGER_MARK;
}

/* ---- truth for the boards ------------------------------------------------------------------ */

static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    hil_harness_t *h = ctx;
    /* The field at t_k carried to the sample instant by the body rotation (first order): an
     * inertially fixed field seen from the body turns as db_b/dt = -w_bi_b x b_b. */
    const double dt = ((double)t_us - (double)h->t_k_us) * 1e-6;
    const double *w = h->w_bi_b, *b = h->truth.b_b_T;
    const double wxb[3] = {w[1] * b[2] - w[2] * b[1], w[2] * b[0] - w[0] * b[2],
                           w[0] * b[1] - w[1] * b[0]};
    for (int i = 0; i < 3; i++) {
        out->b_b_T[i] = b[i] - dt * wxb[i];
    }
    sim_mtq_current_A(&h->mtq, t_us, out->i_coil_A);
}

/* The sun sensor board's truth: the Sun and the nadir in the body frame at t_k, carried to
 * the sample instant by the body rotation as the magnetometer's field is; the shadow of the
 * scenario's model (conical when the scenario has no environment section). */
static void css_truth(void *ctx, uint64_t t_us, sim_css_truth_t *out)
{
    hil_harness_t *h = ctx;
    const double *r = h->truth.r_i_m;
    double s_i[3] = {h->sun_i_m[0] - r[0], h->sun_i_m[1] - r[1], h->sun_i_m[2] - r[2]};
    const double d = sqrt(s_i[0] * s_i[0] + s_i[1] * s_i[1] + s_i[2] * s_i[2]);
    const double rn = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double n_i[3] = {-r[0] / rn, -r[1] / rn, -r[2] / rn};
    for (int i = 0; i < 3; i++) {
        s_i[i] /= d;
    }
    double s_b[3], n_b[3];
    sim_quat_rotate(s_b, h->truth.q_bi, s_i); /* v_b = A(q_bi) v_i (eq. 3.32) */
    sim_quat_rotate(n_b, h->truth.q_bi, n_i);
    const double dt = ((double)t_us - (double)h->t_k_us) * 1e-6;
    const double *w = h->w_bi_b;
    for (int i = 0; i < 3; i++) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        out->s_b[i] = s_b[i] - dt * (w[j] * s_b[k] - w[k] * s_b[j]);
        out->nadir_b[i] = n_b[i] - dt * (w[j] * n_b[k] - w[k] * n_b[j]);
    }
    out->flux_au2 = (ENV_AU_M / d) * (ENV_AU_M / d);
    out->nu = h->fig.sun_frac;
    out->r_m = rn;
}

static void asb_truth(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    hil_harness_t *h = ctx;
    (void)t_us;
    memcpy(out->q_bi, h->truth.q_bi, sizeof(out->q_bi));
    memcpy(out->w_bi_b, h->w_bi_b, sizeof(out->w_bi_b));
}

/* ---- into the model ------------------------------------------------------------------------ */

void hil_h_model_send(hil_harness_t *h, int node, const adcs_can_frame_t *f)
{
    if (hil_bus_send(&h->bus, (uint32_t)node, f) != ADCS_OK) {
        h->cnt.model_full++;
    }
}

/* A board's frame through the fault injector. */
static void board_send(hil_harness_t *h, int node, uint8_t board, const adcs_can_frame_t *f0)
{
    adcs_can_frame_t f = *f0;
    int copies = 1;
    for (int i = 0; i < h->cfg.n_faults; i++) {
        hil_fault_t *x = &h->cfg.faults[i];
        if (!hil_fault_active(x, f.t_us)) {
            continue;
        }
        if (x->kind == HIL_FAULT_BUSOFF && x->arg == board) {
            x->frames++;
            return;
        }
        if (x->id != f.id) {
            continue;
        }
        switch (x->kind) {
        case HIL_FAULT_DROP:
            x->frames++;
            return;
        case HIL_FAULT_DELAY:
            f.t_us += x->arg;
            x->frames++;
            break;
        case HIL_FAULT_DUP:
            copies = 2;
            x->frames++;
            break;
        case HIL_FAULT_CORRUPT:
            if (f.dlc > 0u) {
                f.data[f.dlc - 1u] = 0u;
                f.dlc--;
                x->frames++;
            }
            break;
        default:
            break;
        }
    }
    if (board == NODE_MAG && f.id == ADCS_ICD_MAG_MEAS_FRAME_ID) {
        h->last_mag = f;
    }
    for (int c = 0; c < copies; c++) {
        hil_h_model_send(h, node, &f);
    }
}

static adcs_status_t tx_mag(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    board_send(h, h->node_mag, NODE_MAG, f);
    return ADCS_OK;
}

static adcs_status_t tx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    board_send(h, h->node_mtq, NODE_MTQ, f);
    return ADCS_OK;
}

static adcs_status_t tx_asb(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    board_send(h, h->node_asb, NODE_ASB, f);
    return ADCS_OK;
}

static adcs_status_t tx_css(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    board_send(h, h->node_css, NODE_CSS, f);
    return ADCS_OK;
}

/* A tick for the flight node's clock: HARNESS_TIME (k, t, grant), closing its answer with
 * `closing` (a granted tick: the cycle start's SYNC, after the command phase's OBC_ATT). */
static void send_tick(hil_harness_t *h, uint64_t t_us, uint16_t closing, bool grant)
{
    for (int i = 0; i < h->cfg.n_faults; i++) {
        hil_fault_t *x = &h->cfg.faults[i];
        if (x->kind == HIL_FAULT_TIME_DROP && hil_fault_active(x, t_us) && h->started) {
            x->frames++;
            return;
        }
    }
    const struct adcs_icd_harness_time_t ht = {.harness_time_tick = h->k & 0x7FFFFFu,
                                               .harness_time_grant = grant ? 1u : 0u,
                                               .harness_time_t = t_us};
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    f.t_us = t_us;
    (void)adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data));
    h->closing = closing;
    h->answer_t_us = t_us;
    h->tick_pending = true;
    h->tick_grant = grant;
    hil_h_model_send(h, h->node_harness, &f);
}

/* ---- the link ------------------------------------------------------------------------------ */

/* Where a flight frame answering at t goes in the model (the delays the node stamps with). */
static uint64_t flight_stamp(uint16_t id, uint64_t t_us)
{
    if (id == ADCS_ICD_OBC_TLM_FRAME_ID) {
        return t_us + FSW_CORE_TLM_DELAY_US;
    }
    if (id == ADCS_ICD_OBC_EST_FRAME_ID) {
        return t_us + FSW_CORE_EST_DELAY_US;
    }
    if (id == ADCS_ICD_OBC_ATT_FRAME_ID) {
        return t_us + FSW_NODE_ATT_DELAY_US;
    }
    return t_us;
}

/* The burst goes to the flight node; its answer comes back into the model at answer_t_us.
 * Returns the link's status. */
/* What the node may send in answer to a burst closed by `closing`: each listed identifier at
 * most its count. Anything else of the node's identifiers is unexpected, but for its
 * emergencies, its configuration requests to the boards, and SDO replies to requests another
 * node made (a ground tool). */
static bool expected(hil_harness_t *h, uint16_t closing, uint16_t id, uint32_t seen[4])
{
    static const uint16_t start[] = {ADCS_ICD_OBC_HEARTBEAT_FRAME_ID, ADCS_ICD_SYNC_FRAME_ID};
    static const uint16_t cmd[] = {ADCS_ICD_MTQ_CMD_FRAME_ID, ADCS_ICD_OBC_TLM_FRAME_ID,
                                   ADCS_ICD_OBC_ATT_FRAME_ID, ADCS_ICD_OBC_EST_FRAME_ID};
    const uint16_t *ids = 0;
    uint32_t n = 0u;
    if (closing == ADCS_ICD_SYNC_FRAME_ID) {
        ids = start;
        n = 2u;
    } else if (closing == ADCS_ICD_OBC_ATT_FRAME_ID) {
        ids = cmd;
        n = 4u;
    } else if (closing == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID || closing == ADCS_ICD_OBC_SDO_TX_FRAME_ID) {
        ids = &closing;
        n = 1u;
    }
    for (uint32_t k = 0u; k < n; k++) {
        if (ids[k] == id && seen[k] == 0u) {
            seen[k] = 1u;
            return true;
        }
    }
    if (id == ADCS_ICD_OBC_EMCY_FRAME_ID ||
        (id >= ADCS_ICD_MAG_CFG_REQ_FRAME_ID && id <= ADCS_ICD_CSS_CFG_REQ_FRAME_ID)) {
        return true;
    }
    if (id == ADCS_ICD_OBC_SDO_TX_FRAME_ID && h->foreign_sdo > 0u) {
        h->foreign_sdo--;
        return true;
    }
    return false;
}

/* The burst goes to the flight node; its answer comes back into the model at answer_t_us.
 * Returns the link's status. */
static adcs_status_t exchange(hil_harness_t *h, uint16_t closing, uint64_t answer_t_us)
{
    /* A granted tick: the answer is the command phase's, closed by OBC_ATT, then the next
     * cycle start's, closed by SYNC, which the model takes when it reaches that tick. */
    const bool granted = h->granting;
    h->granting = false;
    uint32_t n_rx = 0u;
    adcs_status_t st = h->link.exchange(h->link.ctx, h->burst, h->n_burst, closing, h->rx,
                                        HIL_BUS_QUEUE, &n_rx);
    h->cnt.exchanges++;
    h->n_burst = 0u;
    if (st == ADCS_E_TIMEOUT) {
        h->cnt.link_timeouts++;
        h->cnt.timeouts_in_row++;
    } else if (st != ADCS_OK) {
        h->cnt.link_errors++;
    } else {
        h->cnt.timeouts_in_row = 0u;
    }
    uint32_t seen[4] = {0u, 0u, 0u, 0u}, seen_ahead[4] = {0u, 0u, 0u, 0u};
    bool after = false; /* past the command phase's OBC_ATT */
    h->n_ahead = 0u;
    h->have_ahead = false;
    for (uint32_t k = 0u; k < n_rx; k++) {
        adcs_can_frame_t f = h->rx[k].f;
        if (h->rx[k].other || !hil_is_flight_id(f.id)) {
            /* another node's frame, already on the real bus: logged at the model's time */
            hil_h_other_frame(h, &f);
            f.t_us = h->bus.free_us;
            if (h->cfg.bus_log != 0) {
                hil_candump_write(h->cfg.bus_log, h->bus.ifname, &f);
            }
            continue;
        }
        if (granted && after && h->n_ahead < 8u &&
            (f.id == ADCS_ICD_SYNC_FRAME_ID || f.id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID)) {
            /* the next cycle start's frames; anything else (an SDO reply to a ground tool, an
             * emergency) goes into the model now, as with two ticks */
            if (!expected(h, ADCS_ICD_SYNC_FRAME_ID, f.id, seen_ahead)) {
                h->cnt.unexpected++;
            }
            h->ahead[h->n_ahead++] = f; /* into the model at the granted tick */
            continue;
        }
        if (!expected(h, granted ? ADCS_ICD_OBC_ATT_FRAME_ID : closing, f.id, seen)) {
            h->cnt.unexpected++;
        }
        f.t_us = flight_stamp(f.id, answer_t_us);
        if (f.id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
            h->cmd_seen = true;
        }
        h->cnt.flight_frames++;
        hil_h_model_send(h, h->node_obc, &f);
        after = after || (granted && f.id == ADCS_ICD_OBC_ATT_FRAME_ID);
    }
    if (granted) {
        if (seen_ahead[1] != 0u) {
            h->have_ahead = true;
            h->ahead_t_us = h->t_k_us + h->cycle_us;
            h->cnt.grants++;
        } else {
            if (st == ADCS_E_TIMEOUT && after && h->cnt.grants == 0u) {
                /* the command phase complete, no cycle start after it: this node does not
                 * take grants; not a lost answer, and the two ticks from now on */
                h->cnt.link_timeouts--;
                h->cnt.timeouts_in_row--;
                h->cnt.grants_refused = 1u;
                h->grants_off = true;
                st = ADCS_OK;
            }
            for (uint32_t k = 0u; k < h->n_ahead; k++) {
                /* a cycle start without its SYNC: into the model now, as any answer */
                adcs_can_frame_t f = h->ahead[k];
                f.t_us = flight_stamp(f.id, answer_t_us);
                h->cnt.flight_frames++;
                hil_h_model_send(h, h->node_obc, &f);
            }
            h->n_ahead = 0u;
        }
    }
    return st;
}

/* What the node sent ahead for the cycle start at answer_t_us goes into the model now, as
 * the answer to that tick would have. */
static void take_ahead(hil_harness_t *h)
{
    for (uint32_t k = 0u; k < h->n_ahead; k++) {
        adcs_can_frame_t f = h->ahead[k];
        f.t_us = flight_stamp(f.id, h->answer_t_us);
        h->cnt.flight_frames++;
        hil_h_model_send(h, h->node_obc, &f);
    }
    h->n_ahead = 0u;
    h->have_ahead = false;
}

/* The model delivers a frame to the flight node: into the burst; a tick or a request ends it. */
static void rx_obc(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (h->rt != 0) {
        hil_rt_send(h, f); /* real time: on the bus when the model delivers it */
        return;
    }
    if (h->n_burst >= HIL_BUS_QUEUE) {
        (void)exchange(h, HIL_NO_CLOSING, h->bus.free_us); /* a flood: no answer is due */
    }
    h->burst[h->n_burst++] = *f;
    if (f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID && h->tick_pending) {
        h->tick_pending = false;
        if (h->have_ahead && h->closing == ADCS_ICD_SYNC_FRAME_ID &&
            h->answer_t_us == h->ahead_t_us) {
            /* granted: the node has answered this tick; the tick goes with the next burst */
            take_ahead(h);
            return;
        }
        h->have_ahead = false;
        h->n_ahead = 0u;
        h->granting = h->tick_grant;
        (void)exchange(h, h->closing, h->answer_t_us);
    } else if (f->id == ADCS_ICD_OBC_SDO_RX_FRAME_ID) {
        (void)exchange(h, ADCS_ICD_OBC_SDO_TX_FRAME_ID, f->t_us);
    }
}

static void rx_mag(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (h->cfg.boards & HIL_BOARD_MAG) {
        sim_mag_rx(&h->mag, f);
    }
}

static void rx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (h->cfg.boards & HIL_BOARD_MTQ) {
        sim_mtq_rx(&h->mtq, f);
    }
}

static void rx_asb(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (h->cfg.boards & HIL_BOARD_ASB) {
        sim_asb_rx(&h->asb, f);
    }
}

static void rx_css(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (h->cfg.boards & HIL_BOARD_CSS) {
        sim_css_rx(&h->css, f);
    }
}

/* The ground node sees what the flight node answers (only during the upload it acts on it). */
static void rx_ground(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    if (f->id == ADCS_ICD_OBC_TLM_FRAME_ID) {
        struct adcs_icd_obc_tlm_t t;
        if (adcs_icd_obc_tlm_unpack(&t, f->data, f->dlc) == 0) {
            if (h->started && t.obc_tlm_mode != h->fig.mode) {
                h->fig.mode_changes++;
            }
            h->fig.mode = t.obc_tlm_mode;
            h->fig.tlm_frames++;
        }
    } else if (f->id == ADCS_ICD_OBC_ATT_FRAME_ID) {
        h->fig.att_frames++;
        struct adcs_icd_obc_att_t a;
        if (adcs_icd_obc_att_unpack(&a, f->data, f->dlc) == 0) {
            h->att_q15[0] = a.obc_att_a;
            h->att_q15[1] = a.obc_att_b;
            h->att_q15[2] = a.obc_att_c;
            h->att_dropped = a.obc_att_dropped;
            h->fig.know = a.obc_att_know;
        }
    } else if (f->id == ADCS_ICD_OBC_EST_FRAME_ID) {
        struct adcs_icd_obc_est_t e;
        if (adcs_icd_obc_est_unpack(&e, f->data, f->dlc) == 0) {
            h->fig.est_frames++;
            h->fig.m_res_est_Am2[0] = e.obc_est_mx * 1e-5;
            h->fig.m_res_est_Am2[1] = e.obc_est_my * 1e-5;
            h->fig.m_res_est_Am2[2] = e.obc_est_mz * 1e-5;
            h->fig.est_filter = e.obc_est_filter;
            h->fig.est_rdip = e.obc_est_rdip;
            h->fig.est_src = e.obc_est_src;
        }
    } else if (f->id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID && f->dlc == 1u) {
        h->booted = h->booted || f->data[0] == 0u;
        h->node_seen = true;
    } else if (f->id == ADCS_ICD_OBC_SDO_TX_FRAME_ID) {
        h->sdo_reply = *f;
        h->sdo_reply_have = true;
    }
}

/* ---- set-up -------------------------------------------------------------------------------- */

adcs_status_t hil_harness_init(hil_harness_t *h, const hil_harness_config_t *cfg, hil_link_t link,
                               char *err, size_t cap)
{
    memset(h, 0, sizeof(*h));
    h->cfg = *cfg;
    h->link = link;
    if (h->cfg.boards == 0u) {
        h->cfg.boards = HIL_BOARDS_ALL;
    }
    if (h->cfg.out_every == 0u) {
        h->cfg.out_every = 1u;
    }
    if (sim_plant_init(&h->plant, &h->cfg.sc) != ADCS_OK) {
        snprintf(err, cap, "plant init failed");
        return ADCS_E_PARAM;
    }
    /* The environment models the scenario switches on (sim/run.h); the plant refuses to run a
     * switched-on term with nothing behind it. */
    static env_plant_ctx_t env; /* one harness per process */
    if (sim_scenario_needs_env(&h->cfg.sc) && (sim_run_env_from_scenario(&env, &h->cfg.sc) != ADCS_OK ||
                                               env_plant_install(&h->plant, &env) != ADCS_OK)) {
        snprintf(err, cap, "environment models failed");
        return ADCS_E_PARAM;
    }
    h->cycle_us = h->cfg.flight.cycle_us;
    h->cmd_phase_us = h->cfg.flight.deadline_us;
    if ((uint64_t)h->cfg.sc.control_period_us != h->cycle_us) {
        snprintf(err, cap, "control_period_s must be the flight cycle (%.3f s)", (double)h->cycle_us * 1e-6);
        return ADCS_E_PARAM;
    }
    hil_bus_init(&h->bus, h->cfg.bus_log, h->cfg.ifname != 0 ? h->cfg.ifname : "vcan0");
    /* Attach order fixes arbitration ties between equal identifiers (first sent wins). */
    h->node_harness = hil_bus_attach(&h->bus, 0, 0);
    h->node_obc = hil_bus_attach(&h->bus, rx_obc, h);
    h->node_mag = hil_bus_attach(&h->bus, rx_mag, h);
    h->node_mtq = hil_bus_attach(&h->bus, rx_mtq, h);
    h->node_asb = hil_bus_attach(&h->bus, rx_asb, h);
    h->node_css = hil_bus_attach(&h->bus, rx_css, h);
    h->node_babble = hil_bus_attach(&h->bus, 0, 0);
    h->node_ground = hil_bus_attach(&h->bus, rx_ground, h);
    for (int i = 0; i < h->cfg.n_faults; i++) {
        const hil_fault_t *x = &h->cfg.faults[i];
        if (x->kind == HIL_FAULT_COIL_DEAD && x->t0_us == 0u && x->t1_us == UINT64_MAX) {
            h->cfg.mtq.coil_dead[x->arg] = true;
        }
    }
    if (sim_mag_init(&h->mag, &h->cfg.mag, h->cfg.sc.seed, mag_truth, h, (sim_tx_t){tx_mag, h}) != ADCS_OK ||
        sim_mtq_init(&h->mtq, &h->cfg.mtq, (sim_tx_t){tx_mtq, h}) != ADCS_OK ||
        sim_asb_init(&h->asb, &h->cfg.asb, h->cfg.sc.seed, asb_truth, h, (sim_tx_t){tx_asb, h}) != ADCS_OK ||
        sim_css_init(&h->css, &h->cfg.css, h->cfg.sc.seed, css_truth, h, (sim_tx_t){tx_css, h}) != ADCS_OK) {
        snprintf(err, cap, "board parameters rejected");
        return ADCS_E_PARAM;
    }
    for (int i = 0; i < 3; i++) {
        h->fig.t_mode_first_s[i] = -1.0;
    }
    h->fig.t_below1_s = h->fig.t_below05_s = h->fig.t_settle10_s = -1.0;
    h->fig.know_err_now_deg = -1.0;
    h->fig.mode = 0xFFu;
    for (int i = 0; i < 3; i++) {
        h->fig.m_res_true_Am2[i] = h->cfg.mtq.residual_Am2[i] +
                                   (h->cfg.sc.torque_on[SIM_TQ_RESIDUAL] ? h->cfg.sc.env.m_res_b_Am2[i] : 0.0);
    }
    return ADCS_OK;
}


/* ---- start-up: the upload ------------------------------------------------------------------ */

static void ground_send(hil_harness_t *h, const adcs_can_frame_t *f)
{
    adcs_can_frame_t g = *f;
    g.t_us = h->bus.free_us;
    hil_h_model_send(h, h->node_ground, &g);
}

/* Runs the model until it is idle (every frame delivered; nothing else is scheduled in the
 * start-up cycle). */
void hil_h_drain(hil_harness_t *h)
{
    for (uint32_t guard = 0u; guard < 100000u && hil_bus_deliver_one(&h->bus); guard++) {
    }
}

static uint32_t get_u32(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) | ((uint32_t)b[3] << 24);
}

static void put_le(uint8_t *b, uint64_t v, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
}

/* One SDO request through the model and its reply. Returns 0, the abort code, or 0xFFFFFFFF
 * when no reply came. */
static uint32_t sdo_request(hil_harness_t *h, const uint8_t req[8], adcs_can_frame_t *reply)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_OBC_SDO_RX_FRAME_ID;
    f.dlc = 8u;
    memcpy(f.data, req, 8u);
    h->sdo_reply_have = false;
    ground_send(h, &f);
    hil_h_drain(h);
    if (h->rt != 0) {
        hil_rt_await(h, &h->sdo_reply_have);
    }
    if (!h->sdo_reply_have) {
        return 0xFFFFFFFFu;
    }
    *reply = h->sdo_reply;
    h->cnt.sdo_writes++;
    return reply->data[0] == 0x80u ? get_u32(&reply->data[4]) : 0u;
}

static adcs_status_t sdo_fail(hil_harness_t *h, uint16_t index, uint8_t sub, uint32_t code,
                              char *err, size_t cap)
{
    h->cnt.sdo_aborts++;
    h->cnt.last_abort = code;
    h->cnt.abort_index = index;
    h->cnt.abort_sub = sub;
    if (code == 0xFFFFFFFFu) {
        snprintf(err, cap, "SDO write of 0x%04X:%u: no reply from the flight node", index, sub);
        return ADCS_E_TIMEOUT;
    }
    snprintf(err, cap, "SDO write of 0x%04X:%u aborted: 0x%08X", index, sub, code);
    return ADCS_E_IO;
}

/* Writes n bytes to (index, sub): expedited up to 4 bytes, segmented above (CiA 301). */
static adcs_status_t sdo_download(hil_harness_t *h, uint16_t index, uint8_t sub, const uint8_t *v,
                                  uint32_t n, char *err, size_t cap)
{
    uint8_t req[8] = {0};
    adcs_can_frame_t r;
    req[1] = (uint8_t)(index & 0xFFu);
    req[2] = (uint8_t)(index >> 8);
    req[3] = sub;
    if (n <= 4u) {
        req[0] = (uint8_t)(0x23u | ((4u - n) << 2));
        memcpy(&req[4], v, n);
        const uint32_t ab = sdo_request(h, req, &r);
        return ab == 0u && r.data[0] == 0x60u ? ADCS_OK : sdo_fail(h, index, sub, ab, err, cap);
    }
    req[0] = 0x21u; /* initiate, size indicated */
    put_le(&req[4], n, 4u);
    uint32_t ab = sdo_request(h, req, &r);
    if (ab != 0u || r.data[0] != 0x60u) {
        return sdo_fail(h, index, sub, ab, err, cap);
    }
    uint8_t t = 0u;
    for (uint32_t pos = 0u; pos < n;) {
        const uint32_t m = n - pos < 7u ? n - pos : 7u;
        const bool last = pos + m == n;
        memset(req, 0, sizeof(req));
        req[0] = (uint8_t)((t << 4) | ((7u - m) << 1) | (last ? 1u : 0u));
        memcpy(&req[1], &v[pos], m);
        ab = sdo_request(h, req, &r);
        if (ab != 0u || r.data[0] != (uint8_t)(0x20u | (t << 4))) {
            return sdo_fail(h, index, sub, ab, err, cap);
        }
        pos += m;
        t ^= 1u;
    }
    return ADCS_OK;
}

/* The value of a parameter entry, little-endian, from the set the ground uploads. */
static uint32_t entry_bytes(const hil_harness_t *h, const od_entry_t *e, uint8_t *buf)
{
    const uint8_t *src = (const uint8_t *)&h->cfg.flight + e->ref;
    uint64_t v = 0u;
    memcpy(&v, src, e->size); /* little-endian host (x86-64, ARM) */
    put_le(buf, v, e->size);
    return e->size;
}

static bool has_packed_view(uint16_t index)
{
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        if (od_entries[k].src == OD_SRC_PACKED && od_entries[k].ref == index) {
            return true;
        }
    }
    return false;
}

/* The tilt hold's object (0x2210) goes up only for a flight that chooses it (0x2210:1), so that
 * a set with the energy law is uploaded frame for frame as before the law existed; the flight
 * keeps its dictionary defaults for it. */
static bool tilt_object_skipped(const hil_harness_t *h, uint16_t index)
{
    return h->cfg.flight.tilt_on == 0u && index == 0x2210u;
}

static adcs_status_t upload(hil_harness_t *h, char *err, size_t cap)
{
    uint8_t buf[OD_DOMAIN_MAX];
    if (h->rt != 0 && h->cfg.sdo_optional) {
        /* does the node answer SDO at all? (read its device type, 0x1000) */
        const uint8_t req[8] = {0x40u, 0x00u, 0x10u, 0x00u, 0u, 0u, 0u, 0u};
        adcs_can_frame_t r;
        if (sdo_request(h, req, &r) == 0xFFFFFFFFu) {
            h->sdo_skipped = true;
            h->cnt.link_timeouts = h->cnt.link_timeouts > 0u ? h->cnt.link_timeouts - 1u : 0u;
            return ADCS_OK;
        }
    }
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        adcs_status_t st = ADCS_OK;
        if (tilt_object_skipped(h, e->index)) {
            continue;
        }
        if (e->src == OD_SRC_PARAM && !has_packed_view(e->index)) {
            const uint32_t n = entry_bytes(h, e, buf);
            st = sdo_download(h, e->index, e->sub, buf, n, err, cap);
        } else if (e->src == OD_SRC_PACKED) {
            /* a whole record in one segmented transfer */
            uint32_t n = 0u;
            for (uint32_t j = 0u; j < OD_N_ENTRIES; j++) {
                if (od_entries[j].index == e->ref && od_entries[j].sub > 0u) {
                    n += entry_bytes(h, &od_entries[j], &buf[n]);
                }
            }
            st = sdo_download(h, e->index, e->sub, buf, n, err, cap);
        }
        if (st != ADCS_OK) {
            return st;
        }
    }
    uint8_t key[4];
    put_le(key, FSW_NODE_COMMIT_KEY, 4u);
    adcs_status_t st = sdo_download(h, 0x2F00u, 1u, key, 4u, err, cap);
    if (st != ADCS_OK) {
        snprintf(err + strlen(err), cap - strlen(err),
                 " (the commit: the flight software refused the set; read 0x2F00:3)");
    }
    return st;
}

adcs_status_t hil_harness_start(hil_harness_t *h, char *err, size_t cap)
{
    if (hil_h_begin_cycle(h, 0u) != ADCS_OK) {
        snprintf(err, cap, "plant truth at t = 0 failed");
        return ADCS_E_RANGE;
    }
    h->sdo_reply_have = false;
    h->booted = false;
    if (h->rt != 0) {
        /* real time: the node runs on its own clock; its boot-up frame or heartbeat says it is
         * there (a bounded wait) */
        hil_rt_await(h, &h->node_seen);
        h->booted = h->node_seen;
    } else {
        send_tick(h, 0u, ADCS_ICD_OBC_HEARTBEAT_FRAME_ID, false);
        hil_h_drain(h);
    }
    if (!h->booted) {
        if (h->rt != 0) {
            snprintf(err, cap, "no heartbeat or boot-up frame (0x701) from the flight node within "
                               "the wait on %s: is the flight computer on this bus, powered, at "
                               "1 Mbit/s, and node 1?", h->bus.ifname);
        } else {
            snprintf(err, cap, "the flight node did not boot (no boot-up frame 0x701 #00 after "
                               "the first time frame)");
        }
        return ADCS_E_TIMEOUT;
    }
    adcs_status_t st = upload(h, err, cap);
    if (st != ADCS_OK) {
        return st;
    }
    if (h->sdo_skipped) {
        /* the node keeps its own parameters and its own NMT state */
        h->started = true;
        hil_rt_started(h);
        return hil_h_end_cycle(h);
    }
    adcs_can_frame_t nmt;
    memset(&nmt, 0, sizeof(nmt));
    nmt.id = ADCS_ICD_NMT_FRAME_ID;
    nmt.dlc = ADCS_ICD_NMT_LENGTH;
    nmt.data[0] = FSW_NODE_NMT_START;
    nmt.data[1] = OD_NODE_ID;
    ground_send(h, &nmt);
    hil_h_drain(h);
    h->started = true;
    if (h->rt != 0) {
        hil_rt_started(h);
    }
    /* cycle 0 ends with the coils off */
    return hil_h_end_cycle(h);
}

/* ---- a cycle --------------------------------------------------------------------------------- */

/* Board failure modes switched by time. */
static void apply_board_faults(hil_harness_t *h, uint64_t t_us)
{
    for (int i = 0; i < h->cfg.n_faults; i++) {
        hil_fault_t *x = &h->cfg.faults[i];
        const bool on = hil_fault_active(x, t_us);
        switch (x->kind) {
        case HIL_FAULT_MAG_STUCK:
            if (h->mag.p.fail_stuck != on) {
                h->mag.have_stuck = false;
            }
            h->mag.p.fail_stuck = on;
            break;
        case HIL_FAULT_MAG_SILENT:
            h->mag.p.fail_silent = on;
            break;
        case HIL_FAULT_MAG_INVALID:
            h->mag.p.fail_invalid = on;
            break;
        case HIL_FAULT_MAG_COILS_ON:
            /* every sample flagged COILS_ACTIVE: the threshold below any current */
            h->mag.p.coil_active_mA = on ? -1.0 : h->cfg.mag.coil_active_mA;
            break;
        case HIL_FAULT_ASB_SILENT:
            h->asb.p.fail_silent = on;
            break;
        case HIL_FAULT_CSS_SILENT:
            h->css.p.fail_silent = on;
            break;
        case HIL_FAULT_COIL_DEAD:
            h->mtq.p.coil_dead[x->arg] = on;
            break;
        default:
            continue;
        }
        if (on) {
            x->frames++; /* cycles with the failure on */
        }
    }
}

/* A babbling node has its next frame queued whenever it is due before t_end (one at a time, so
 * that the model's queue never fills with it). */
void hil_h_babble(hil_harness_t *h, uint64_t t_end_us)
{
    for (int i = 0; i < h->cfg.n_faults; i++) {
        hil_fault_t *x = &h->cfg.faults[i];
        if (x->kind != HIL_FAULT_BABBLE) {
            continue;
        }
        bool queued = false;
        for (uint32_t q = 0u; q < h->bus.n; q++) {
            queued = queued || h->bus.q[q].src == (uint32_t)h->node_babble;
        }
        if (h->next_babble_us < x->t0_us) {
            h->next_babble_us = x->t0_us;
        }
        if (queued || h->next_babble_us >= t_end_us || h->next_babble_us >= x->t1_us) {
            return;
        }
        adcs_can_frame_t f;
        memset(&f, 0, sizeof(f));
        f.id = x->id;
        f.dlc = 8u;
        f.t_us = h->next_babble_us;
        memset(f.data, 0xA5, 8u);
        hil_h_model_send(h, h->node_babble, &f);
        x->frames++;
        h->next_babble_us += x->arg;
        return; /* one babbling node */
    }
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Gyro resolution as a rate vector: one ICD LSB (2e-5 rad/s) on each axis [rad/s]. Near the
 * equilibrium W_po is the small difference W_pi + w_o j_o, of the order of this LSB, so the law
 * computes m = k (W_po x B) from a W_po that is wrong by up to this much. */
#define GYRO_DW_RAD_S (1.7320508 * 2e-5)

/* The figures of cycle k, from the truth at t_k and the telemetry of the cycle. */
static void observe(hil_harness_t *h, const double m_b[3])
{
    hil_figures_t *g = &h->fig;
    const double t = (double)h->t_k_us * 1e-6;
    if (g->mode < 3u && g->t_mode_first_s[g->mode] < 0.0) {
        g->t_mode_first_s[g->mode] = t;
    }
    const double wd = norm3(h->truth.w_pi_p_rad_s) * 180.0 / M_PI;
    g->w_deg_s = wd;
    g->t_below1_s = wd >= 1.0 ? -1.0 : (g->t_below1_s < 0.0 ? t : g->t_below1_s);
    g->t_below05_s = wd >= 0.5 ? -1.0 : (g->t_below05_s < 0.0 ? t : g->t_below05_s);
    /* tilt of the minimum axis z_p from the LVLH z axis: A(q_po)[2][2] (eq. 3.32) */
    const double *q = h->truth.q_po;
    const double c33 = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    g->tilt_deg = acos(fmax(-1.0, fmin(1.0, fabs(c33)))) * 180.0 / M_PI;
    g->t_settle10_s = g->tilt_deg >= 10.0 ? -1.0 : (g->t_settle10_s < 0.0 ? t : g->t_settle10_s);
    g->know_err_now_deg = -1.0;
    if (g->know != (uint8_t)KNOW_NONE) {
        /* q_err = q_true* q_onboard (products of eq. 3.12), the telemetered estimate (smallest
         * three) completed with its left-out component sqrt(1 - a^2 - b^2 - c^2); the angle
         * 2 atan2(|vec|, |scalar|) keeps its resolution near zero */
        double p[4], s3 = 0.0;
        for (int i = 0, j = 0; i < 4; i++) {
            if (i != h->att_dropped) {
                p[i] = h->att_q15[j++] / 32768.0;
                s3 += p[i] * p[i];
            }
        }
        p[h->att_dropped] = sqrt(fmax(0.0, 1.0 - s3));
        double nq = 0.0, np = 0.0;
        for (int i = 0; i < 4; i++) {
            nq += q[i] * q[i];
            np += p[i] * p[i];
        }
        nq = sqrt(nq);
        np = sqrt(np);
        const double a0 = q[0] / nq, a1 = -q[1] / nq, a2 = -q[2] / nq, a3 = -q[3] / nq;
        const double b0 = p[0] / np, b1 = p[1] / np, b2 = p[2] / np, b3 = p[3] / np;
        const double e0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3;
        const double e1 = a0 * b1 + b0 * a1 + a2 * b3 - a3 * b2;
        const double e2 = a0 * b2 + b0 * a2 + a3 * b1 - a1 * b3;
        const double e3 = a0 * b3 + b0 * a3 + a1 * b2 - a2 * b1;
        const double err = 2.0 * atan2(sqrt(e1 * e1 + e2 * e2 + e3 * e3), fabs(e0)) * 180.0 / M_PI;
        /* plant.csv shows every estimate (an uncertain one too); the summary the valid ones */
        g->know_err_now_deg = err;
        if (g->know == (uint8_t)KNOW_FIX || g->know == (uint8_t)KNOW_PROPAGATED) {
            g->know_valid_cycles++;
            g->know_err_end_deg = err;
            g->know_err_max_deg = fmax(g->know_err_max_deg, err);
        }
    }
    /* H = E_kin + E_gg + E_gyro of the truth (seed 6.1, 6.2, 6.4), step to step in POINTING */
    const double hj = h->truth.e_kin_J + h->truth.e_gg_J + h->truth.e_gyro_J;
    const bool pt = g->mode == (uint8_t)FSW_MODE_POINTING;
    if (pt && g->h_prev_pointing) {
        const double rise = hj - g->h_J;
        g->h_steps++;
        g->h_rises += rise > 0.0 ? 1u : 0u;
        g->h_over_tol += rise > g->h_tol_prev_J ? 1u : 0u;
        if (g->h_tol_prev_J > 0.0 && rise / g->h_tol_prev_J > g->h_max_rise_over_tol) {
            g->h_max_rise_over_tol = rise / g->h_tol_prev_J;
        }
        if (rise > g->h_max_rise_J) {
            g->h_max_rise_J = rise;
            g->h_max_rise_rel = g->h_J > 0.0 ? rise / g->h_J : 0.0;
        }
    }
    g->h_J = hj;
    g->h_prev_pointing = pt;
    /* Tolerance of the step [t_k, t_k+1]: dH = integral of W_po . (m x B) dt (adcs/pointing.h);
     * the law makes it <= 0 for the W_po and m it computes, so the true step can rise by at
     * most dt |B| (|m| dW + |W_po| dm): dW the gyro's resolution above, dm the dipole the ICD
     * and the board can realise, sqrt(3) x (half the MTQ_CMD LSB 0.25 mA m^2 + half an 8-bit
     * PWM step of the board's full scale), plus 1e-15 J for the plant's integration. */
    const double dm = 1.7320508 * (0.25e-3 + 0.5 * h->cfg.mtq.m_max_Am2 / 255.0);
    g->h_tol_prev_J = (double)h->cycle_us * 1e-6 * norm3(h->truth.b_p_T) *
                          (norm3(m_b) * GYRO_DW_RAD_S + norm3(h->truth.w_po_p_rad_s) * dm) + 1e-15;
}

static void csv_row(hil_harness_t *h, const double m_b[3])
{
    FILE *o = h->cfg.csv;
    if (o == 0 || h->k % h->cfg.out_every != 0u) {
        return;
    }
    struct adcs_icd_mag_meas_t mm;
    int32_t b_meas[3] = {0, 0, 0};
    if (h->last_mag.dlc == ADCS_ICD_MAG_MEAS_LENGTH &&
        adcs_icd_mag_meas_unpack(&mm, h->last_mag.data, h->last_mag.dlc) == 0) {
        b_meas[0] = 2 * mm.mag_meas_x;
        b_meas[1] = 2 * mm.mag_meas_y;
        b_meas[2] = 2 * mm.mag_meas_z;
    }
    const sim_truth_t *t = &h->truth;
    const hil_figures_t *g = &h->fig;
    fprintf(o, "%.6f,%" PRIu32 ",%.3f,%.3f,%.3f,%" PRId32 ",%" PRId32 ",%" PRId32
               ",%.6e,%.6e,%.6e,%.9e,%.9e,%.9e,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,"
               "%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.1f,%u,%u,%.5f,%.4f,%.5f,%.6e,%.4f,%.5f,%.5f,%.5f,%u,"
               "%u",
            (double)h->t_k_us * 1e-6, h->k, h->mag.last_true_s_nT[0], h->mag.last_true_s_nT[1],
            h->mag.last_true_s_nT[2], b_meas[0], b_meas[1], b_meas[2], m_b[0], m_b[1], m_b[2],
            h->w_bi_b[0], h->w_bi_b[1], h->w_bi_b[2], t->q_bi[0], t->q_bi[1], t->q_bi[2], t->q_bi[3],
            t->q_po[0], t->q_po[1], t->q_po[2], t->q_po[3], t->w_po_p_rad_s[0], t->w_po_p_rad_s[1],
            t->w_po_p_rad_s[2], t->e_kin_J, t->e_gg_J, t->e_gyro_J, t->alt_m, (unsigned)g->mode,
            (unsigned)g->know, g->know_err_now_deg, g->tilt_deg, g->w_deg_s, g->h_J, g->sun_frac,
            g->m_res_est_Am2[0], g->m_res_est_Am2[1], g->m_res_est_Am2[2], (unsigned)g->est_filter,
            (unsigned)g->est_rdip);
    /* the torque of each source in {p} (the truth's: the torque budget of a run) */
    static const int src[5] = {SIM_TQ_GG, SIM_TQ_COIL, SIM_TQ_RESIDUAL, SIM_TQ_AERO, SIM_TQ_SRP};
    for (int k = 0; k < 5; k++) {
        fprintf(o, ",%.3e,%.3e,%.3e", t->n_p_Nm[src[k]][0], t->n_p_Nm[src[k]][1], t->n_p_Nm[src[k]][2]);
    }
    fputc('\n', o);
}

static void csv_header(FILE *o)
{
    fprintf(o, "t_s,k,b_true_s_x_nT,b_true_s_y_nT,b_true_s_z_nT,b_meas_x_nT,b_meas_y_nT,"
               "b_meas_z_nT,m_mean_x_Am2,m_mean_y_Am2,m_mean_z_Am2,w_bi_b_x_rad_s,w_bi_b_y_rad_s,"
               "w_bi_b_z_rad_s,q_bi_0,q_bi_1,q_bi_2,q_bi_3,q_po_0,q_po_1,q_po_2,q_po_3,"
               "w_po_p_x_rad_s,w_po_p_y_rad_s,w_po_p_z_rad_s,e_kin_J,e_gg_J,e_gyro_J,alt_m,mode,"
               "know,know_err_deg,tilt_deg,w_deg_s,h_J,sun_frac,m_res_est_x_Am2,m_res_est_y_Am2,"
               "m_res_est_z_Am2,est_filter,est_rdip");
    static const char *const src[5] = {"gg", "coil", "res", "aero", "srp"};
    for (int k = 0; k < 5; k++) {
        fprintf(o, ",n_%s_p_x_Nm,n_%s_p_y_Nm,n_%s_p_z_Nm", src[k], src[k], src[k]);
    }
    fputc('\n', o);
}

/* Whether the command-phase tick of this cycle may grant the node time to the next cycle
 * start t_k+1 (conservative synchronisation with lookahead, hil/README.md "Time grants"): only
 * if the model will deliver the node nothing before that tick but the boards' frames. Anything
 * else due in [t_cmd, t_k+1] shortens the grant to t_cmd (no grant): a fault's window (the
 * babbling node's frames, a dropped time frame), a frame of the ground node or of a babbling
 * node already queued, a node outside the model heard in this cycle or the last (a ground
 * tool), an SDO request of one not yet answered, a wait that expired. */
static bool grant_ok(hil_harness_t *h, uint64_t t_cmd, uint64_t t_next)
{
    if (h->cfg.no_grants || h->grants_off || h->rt != 0 || !h->started ||
        h->k + 1u >= h->cfg.n_cycles) {
        return false; /* no grants; or no next cycle start in this session */
    }
    bool due = h->foreign_sdo > 0u || h->cnt.timeouts_in_row > 0u ||
               (h->other_k != 0u && h->other_k >= h->k);
    for (int i = 0; i < h->cfg.n_faults && !due; i++) {
        const hil_fault_t *x = &h->cfg.faults[i];
        due = x->t0_us <= t_next && t_cmd < x->t1_us;
    }
    for (uint32_t q = 0u; q < h->bus.n && !due; q++) {
        due = h->bus.q[q].src == (uint32_t)h->node_ground || h->bus.q[q].src == (uint32_t)h->node_babble;
    }
    if (due) {
        h->cnt.grants_shortened++;
    }
    return !due;
}

/* The cycle's events in time order until t_k+1: the command-phase tick goes in when the
 * model reaches t_k + command phase. */
static void run_events(hil_harness_t *h, bool cmd_tick)
{
    const uint64_t t_next = h->t_k_us + h->cycle_us, t_cmd = h->t_k_us + h->cmd_phase_us;
    bool cmd_sent = !cmd_tick;
    for (uint32_t guard = 0u; guard < 200000u; guard++) {
        hil_h_babble(h, t_next);
        uint64_t t_frame = UINT64_MAX;
        const bool have = hil_bus_peek_us(&h->bus, &t_frame);
        const bool due = !cmd_sent && t_cmd < t_next;
        if (have && t_frame < t_next && (!due || t_frame <= t_cmd)) {
            (void)hil_bus_deliver_one(&h->bus);
        } else if (due) {
            cmd_sent = true;
            const bool grant = grant_ok(h, t_cmd, t_next);
            send_tick(h, t_cmd, grant ? ADCS_ICD_SYNC_FRAME_ID : ADCS_ICD_OBC_ATT_FRAME_ID, grant);
        } else {
            break;
        }
    }
}

adcs_status_t hil_h_begin_cycle(hil_harness_t *h, uint32_t k)
{
    h->k = k;
    h->t_k_us = (uint64_t)k * h->cycle_us;
    if (sim_plant_truth(&h->plant, &h->truth) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    for (int i = 0; i < 3; i++) {
        /* w_bi_b = A(q_bp) w_pi_p */
        h->w_bi_b[i] = 0.0;
        for (int j = 0; j < 3; j++) {
            h->w_bi_b[i] += h->plant.a_bp[i][j] * h->truth.w_pi_p_rad_s[j];
        }
    }
    /* the Sun and the shadow at t_k (the sun sensor board's truth, plant.csv's sun_frac) */
    const env_shadow_model_t shadow =
        h->cfg.sc.env.present ? (env_shadow_model_t)h->cfg.sc.env.shadow : ENV_SHADOW_CONICAL;
    if (env_sun_pos_i(h->sun_i_m, env_plant_days_tt(&h->cfg.sc.epoch, (double)h->t_k_us * 1e-6)) !=
            ADCS_OK ||
        env_shadow_fraction(&h->fig.sun_frac, h->truth.r_i_m, h->sun_i_m, shadow) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    h->cmd_seen = false;
    apply_board_faults(h, h->t_k_us);
    if (h->cfg.boards & HIL_BOARD_MAG) {
        sim_mag_tick(&h->mag, h->t_k_us);
    }
    if (h->cfg.boards & HIL_BOARD_MTQ) {
        sim_mtq_tick(&h->mtq, h->t_k_us);
    }
    if (h->cfg.boards & HIL_BOARD_ASB) {
        sim_asb_tick(&h->asb, h->t_k_us);
    }
    if (h->cfg.boards & HIL_BOARD_CSS) {
        sim_css_tick(&h->css, h->t_k_us);
    }
    return ADCS_OK;
}

adcs_status_t hil_h_end_cycle(hil_harness_t *h)
{
    const uint64_t t_next = h->t_k_us + h->cycle_us;
    double m_b[3];
    if (h->cfg.boards & HIL_BOARD_MTQ) {
        sim_mtq_dipole_mean_Am2(&h->mtq, h->t_k_us, t_next, m_b);
    } else {
        /* a real torquer board: its reported currents through the coils' area-turns (the
         * board model's na_m2), held over the cycle */
        for (int i = 0; i < 3; i++) {
            m_b[i] = h->cfg.mtq.na_m2[i] * h->ext_coil_A[i];
        }
    }
    observe(h, m_b);
    csv_row(h, m_b);
    if (h->k > 0u) {
        h->cnt.cycles_run++; /* operational cycles: each one SYNC, one command, one OBC_TLM */
    }
    if (sim_plant_set_coil_dipole(&h->plant, m_b) != ADCS_OK ||
        sim_plant_step_to(&h->plant, (int64_t)t_next) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

adcs_status_t hil_harness_cycle(hil_harness_t *h, uint32_t k)
{
    if (h->rt != 0) {
        return hil_rt_cycle(h, k);
    }
    adcs_status_t st = hil_h_begin_cycle(h, k);
    if (st != ADCS_OK) {
        return st;
    }
    send_tick(h, h->t_k_us, ADCS_ICD_SYNC_FRAME_ID, false);
    run_events(h, true);
    if (!h->cmd_seen) {
        h->cnt.misses++;
    }
    return hil_h_end_cycle(h);
}

void hil_harness_finish(hil_harness_t *h)
{
    /* what is still on the bus model: frames of the last cycle, late ones */
    h->tick_pending = false;
    h->have_ahead = false;
    for (uint32_t guard = 0u; guard < 100000u && hil_bus_deliver_one(&h->bus); guard++) {
    }
    if (h->n_burst > 0u) {
        (void)exchange(h, HIL_NO_CLOSING, h->bus.free_us);
    }
}

void hil_harness_write_header(hil_harness_t *h)
{
    if (h->cfg.csv != 0) {
        csv_header(h->cfg.csv);
    }
}

void hil_harness_print(const hil_harness_t *h, FILE *o)
{
    const hil_harness_counters_t *c = &h->cnt;
    const hil_figures_t *g = &h->fig;
    static const char *const name[4] = {"safe", "detumble", "pointing", "scripted"};
    const uint64_t k = c->cycles_run;
    fprintf(o, "cycles %" PRIu64 "\n", k);
    fprintf(o, "frames %" PRIu64 "\n", h->bus.delivered);
    fprintf(o, "bus_load %.4f\n", k > 0u ? (double)h->bus.busy_us / ((double)k * (double)h->cycle_us) : 0.0);
    if (h->rt == 0) {
        fprintf(o, "lockstep_misses %" PRIu64 "\n", c->misses);
    }
    fprintf(o, "link_timeouts %" PRIu64 "\n", c->link_timeouts);
    fprintf(o, "link_errors %" PRIu64 "\n", c->link_errors);
    fprintf(o, "exchanges %" PRIu64 "\n", c->exchanges);
    if (h->rt == 0) {
        fprintf(o, "grants %" PRIu64 "\n", c->grants);
        fprintf(o, "grants_shortened %" PRIu64 "\n", c->grants_shortened);
        fprintf(o, "grants_refused %" PRIu64 "\n", c->grants_refused);
    }
    fprintf(o, "flight_frames %" PRIu64 "\n", c->flight_frames);
    fprintf(o, "other_frames %" PRIu64 "\n", c->other_frames);
    fprintf(o, "unexpected_frames %" PRIu64 "\n", c->unexpected);
    fprintf(o, "model_full %" PRIu64 "\n", c->model_full + h->bus.dropped);
    fprintf(o, "sdo_writes %" PRIu64 "\n", c->sdo_writes);
    fprintf(o, "sdo_skipped %d\n", h->sdo_skipped ? 1 : 0);
    fprintf(o, "tlm_frames %" PRIu64 "\n", g->tlm_frames);
    fprintf(o, "att_frames %" PRIu64 "\n", g->att_frames);
    fprintf(o, "mtq_commands %" PRIu32 "\n", h->mtq.commands);
    fprintf(o, "est_frames %" PRIu64 "\n", g->est_frames);
    fprintf(o, "board_rejected %" PRIu32 "\n",
            h->mag.base.rx_rejected_total + h->mtq.base.rx_rejected_total +
                h->asb.base.rx_rejected_total + h->css.base.rx_rejected_total);
    fprintf(o, "emergencies %" PRIu32 "\n",
            h->mag.base.emergencies + h->mtq.base.emergencies + h->asb.base.emergencies +
                h->css.base.emergencies);
    fprintf(o, "css_samples %" PRIu32 "\n", h->css.samples);
    fprintf(o, "mode_end %s\n", g->mode < 4u ? name[g->mode] : "none");
    for (int i = 0; i < 3; i++) {
        fprintf(o, "t_first_%s_s %.1f\n", name[i], g->t_mode_first_s[i]);
    }
    fprintf(o, "mode_changes_seen %" PRIu32 "\n", g->mode_changes);
    fprintf(o, "w_end_deg_s %.4f\n", norm3(h->w_bi_b) * 180.0 / M_PI);
    fprintf(o, "t_below_1deg_s %.1f\n", g->t_below1_s);
    fprintf(o, "t_below_0.5deg_s %.1f\n", g->t_below05_s);
    fprintf(o, "tilt_end_deg %.3f\n", g->tilt_deg);
    fprintf(o, "t_settle_10deg_s %.1f\n", g->t_settle10_s);
    fprintf(o, "know_err_max_deg %.4f\n", g->know_err_max_deg);
    fprintf(o, "know_err_end_deg %.4f\n", g->know_err_end_deg);
    fprintf(o, "know_valid_cycles %" PRIu32 "\n", g->know_valid_cycles);
    fprintf(o, "h_pointing_steps %" PRIu32 "\n", g->h_steps);
    fprintf(o, "h_rises %" PRIu32 "\n", g->h_rises);
    fprintf(o, "h_max_rise_J %.3e\n", g->h_max_rise_J);
    fprintf(o, "h_max_rise_rel %.3e\n", g->h_max_rise_rel);
    fprintf(o, "h_over_tol %" PRIu32 "\n", g->h_over_tol);
    fprintf(o, "h_max_rise_over_tol %.3f\n", g->h_max_rise_over_tol);
    fprintf(o, "h_end_J %.6e\n", g->h_J);
    static const char ax[3] = {'x', 'y', 'z'};
    for (int i = 0; i < 3; i++) {
        fprintf(o, "m_res_true_%c_Am2 %.6f\nm_res_est_%c_Am2 %.5f\n", ax[i], g->m_res_true_Am2[i], ax[i],
                g->m_res_est_Am2[i]);
    }
    fprintf(o, "obc_est_src %u\nobc_est_filter_end %u\nobc_est_rdip_end %u\n", (unsigned)g->est_src,
            (unsigned)g->est_filter, (unsigned)g->est_rdip);
    for (int i = 0; i < h->cfg.n_faults; i++) {
        fprintf(o, "fault_%d %s\nfault_%d_frames %" PRIu64 "\n", i, h->cfg.faults[i].spec, i,
                h->cfg.faults[i].frames);
    }
}
