/*
 * The harness engine (hil/harness.h): identifier routing, the emulated boards' adapters and
 * their faults, the ground node on the bus model, start-up and the two halves of a cycle. Its
 * clock (lock-step or real time) is called through h->clock only.
 */
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/adcs_icd_scale.h"
#include "engine.h"
#include "hil/harness.h"
#include "hil/plant_log.h"
#include "hil/score.h"
#include "hil/sdo_client.h"
#include "sim/frames.h"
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
    /* What the onboard computer (node 1) sends: SYNC, its emergency, telemetry, attitude, its
     * fault-management events, the torquer command, SDO replies, configuration requests to the
     * boards, its heartbeat. */
    return id == ADCS_ICD_SYNC_FRAME_ID || id == ADCS_ICD_OBC_EMCY_FRAME_ID ||
           id == ADCS_ICD_OBC_TLM_FRAME_ID || id == ADCS_ICD_OBC_ATT_FRAME_ID ||
           id == ADCS_ICD_OBC_EST_FRAME_ID || id == ADCS_ICD_OBC_FDIR_FRAME_ID ||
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
            /* the DBC's mA per LSB, in A */
            h->ext_coil_A[0] = (double)t.mtq_tlm_i_x * (ADCS_ICD_MTQ_TLM_MTQ_TLM_I_X_SCALE * 1e-3);
            h->ext_coil_A[1] = (double)t.mtq_tlm_i_y * (ADCS_ICD_MTQ_TLM_MTQ_TLM_I_Y_SCALE * 1e-3);
            h->ext_coil_A[2] = (double)t.mtq_tlm_i_z * (ADCS_ICD_MTQ_TLM_MTQ_TLM_I_Z_SCALE * 1e-3);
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
    double s_b[3], n_b[3], a_ei[3][3], e_b[3][3];
    sim_quat_rotate(s_b, h->truth.q_bi, s_i); /* v_b = A(q_bi) v_i (eq. 3.32) */
    sim_quat_rotate(n_b, h->truth.q_bi, n_i);
    /* the ECEF axes (rows of A_ei: each axis in ECI) in the body frame, for the albedo map */
    sim_frames_ecef_from_eci(&h->plant.frames, (int64_t)h->t_k_us, a_ei);
    for (int a = 0; a < 3; a++) {
        sim_quat_rotate(e_b[a], h->truth.q_bi, a_ei[a]);
    }
    const double dt = ((double)t_us - (double)h->t_k_us) * 1e-6;
    const double *w = h->w_bi_b;
    for (int i = 0; i < 3; i++) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        out->s_b[i] = s_b[i] - dt * (w[j] * s_b[k] - w[k] * s_b[j]);
        out->nadir_b[i] = n_b[i] - dt * (w[j] * n_b[k] - w[k] * n_b[j]);
        for (int a = 0; a < 3; a++) {
            out->ecef_b[a][i] = e_b[a][i] - dt * (w[j] * e_b[a][k] - w[k] * e_b[a][j]);
        }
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

/* The model delivers a frame to the flight node: its clock takes it there. */
static void rx_obc(void *ctx, const adcs_can_frame_t *f)
{
    hil_harness_t *h = ctx;
    h->clock.to_node(h->clock.ctx, h, f);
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
    hil_score_telemetry(h, f);
    if (f->id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID && f->dlc == 1u) {
        h->booted = h->booted || f->data[0] == 0u;
        h->node_seen = true;
    } else if (f->id == ADCS_ICD_OBC_SDO_TX_FRAME_ID) {
        h->sdo_reply = *f;
        h->sdo_reply_have = true;
    }
}

/* ---- set-up -------------------------------------------------------------------------------- */

static bool ground_xfer(void *ctx, const adcs_can_frame_t *req, adcs_can_frame_t *reply);

adcs_status_t hil_harness_init(hil_harness_t *h, const hil_harness_config_t *cfg, hil_clock_t clock,
                               char *err, size_t cap)
{
    memset(h, 0, sizeof(*h));
    h->cfg = *cfg;
    h->clock = clock;
    hil_sdo_client_init(&h->ground, ground_xfer, h);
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
    hil_score_init(h);
    return ADCS_OK;
}

/* ---- start-up: the ground node ------------------------------------------------------------- */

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

/* The ground node's transport (hil/sdo_client.h): the request through the model, its reply as
 * the ground node saw it (rx_ground). */
static bool ground_xfer(void *ctx, const adcs_can_frame_t *req, adcs_can_frame_t *reply)
{
    hil_harness_t *h = ctx;
    h->sdo_reply_have = false;
    ground_send(h, req);
    hil_h_drain(h);
    h->clock.await(h->clock.ctx, h, &h->sdo_reply_have);
    if (!h->sdo_reply_have) {
        return false;
    }
    *reply = h->sdo_reply;
    return true;
}

static adcs_status_t upload(hil_harness_t *h, char *err, size_t cap)
{
    if (h->clock.paced && h->cfg.sdo_optional && !hil_sdo_probe(&h->ground)) {
        /* the node does not answer SDO at all (its device type, 0x1000, unread) */
        h->sdo_skipped = true;
        h->cnt.link_timeouts = h->cnt.link_timeouts > 0u ? h->cnt.link_timeouts - 1u : 0u;
        return ADCS_OK;
    }
    return hil_sdo_upload_params(&h->ground, &h->cfg.flight, err, cap);
}

adcs_status_t hil_harness_start(hil_harness_t *h, char *err, size_t cap)
{
    if (hil_h_begin_cycle(h, 0u) != ADCS_OK) {
        snprintf(err, cap, "plant truth at t = 0 failed");
        return ADCS_E_RANGE;
    }
    h->sdo_reply_have = false;
    h->booted = false;
    h->clock.boot(h->clock.ctx, h);
    if (!h->booted) {
        if (h->clock.paced) {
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
        h->cnt.exchanges_startup = h->cnt.exchanges;
        h->clock.started(h->clock.ctx, h);
        return hil_h_end_cycle(h);
    }
    adcs_can_frame_t nmt;
    hil_nmt_start_frame(&nmt, OD_NODE_ID);
    ground_send(h, &nmt);
    hil_h_drain(h);
    h->started = true;
    h->cnt.exchanges_startup = h->cnt.exchanges;
    h->clock.started(h->clock.ctx, h);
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
        case HIL_FAULT_COIL_STUCK:
            h->mtq.p.coil_stuck[x->arg] = on;
            h->mtq.p.coil_stuck_Am2[x->arg] = on ? x->value : 0.0;
            break;
        case HIL_FAULT_MAG_BIAS:
            h->mag.p.fail_bias_nT[x->arg] = on ? x->value : 0.0;
            break;
        case HIL_FAULT_MAG_SCALE:
            h->mag.p.fail_scale[x->arg] = on ? x->value : 0.0;
            break;
        case HIL_FAULT_MAG_STUCK_AXIS:
            h->mag.p.fail_stuck_axis[x->arg] = on;
            break;
        case HIL_FAULT_GYRO_BIAS:
            h->asb.p.fail_bias_rad_s[x->arg] = on ? x->value : 0.0;
            break;
        case HIL_FAULT_GYRO_STUCK_AXIS:
            h->asb.p.fail_stuck_axis[x->arg] = on;
            break;
        case HIL_FAULT_QUAT_WRONG:
            h->asb.p.fail_quat_rad[x->arg] = on ? x->value : 0.0;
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
    hil_score_cycle(h, m_b);
    hil_plant_log_row(h, m_b);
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
    return h->clock.cycle(h->clock.ctx, h, k);
}

void hil_harness_finish(hil_harness_t *h)
{
    h->clock.finish(h->clock.ctx, h);
}
