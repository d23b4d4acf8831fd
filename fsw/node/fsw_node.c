/*
 * The flight node (adcs/fsw_node.h). Integer only: the number system lives in the binding.
 */
#include <string.h>

#include "adcs/counter.h"
#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"
#include "adcs/qformat.h"

/* the calibration matrix and the torquer scales [Q2.29]: their objects' format (adcs_od.toml) */
#define MAGCAL_FRAC OD_FRAC_MAGCAL_C11
_Static_assert(OD_FRAC_MAGCAL_C33 == MAGCAL_FRAC && OD_FRAC_MTQCAL_X == MAGCAL_FRAC &&
                   OD_FRAC_MTQCAL_Y == MAGCAL_FRAC && OD_FRAC_MTQCAL_Z == MAGCAL_FRAC,
               "the calibrations share one Q format");

/* ---- parameters ------------------------------------------------------------------------- */

void fsw_node_core_config(const fsw_params_t *p, fsw_core_config_t *cc)
{
    fsw_core_config_default(cc);
    cc->cycle_us = p->cycle_us;
    cc->deadline_us = p->deadline_us;
    cc->duration_ms = p->duration_ms;
    cc->quiet_us = p->quiet_us;
    cc->board_timeout_us = p->board_timeout_us;
    const uint64_t hb_us = (uint64_t)p->heartbeat_ms * 1000u;
    cc->heartbeat_cycles = p->cycle_us > 0u ? (uint32_t)(hb_us / p->cycle_us) : 0u;
    cc->initial_mode = p->initial_mode;
    cc->need_gyro = p->need_gyro != 0u;
}

adcs_status_t fsw_node_params_check(const fsw_node_binding_t *b, const fsw_params_t *p,
                                    uint32_t *refusal)
{
    uint32_t dummy;
    if (refusal == 0) {
        refusal = &dummy;
    }
    *refusal = 0u;
    if (b == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    *refusal = od_params_check(p);
    if (*refusal != 0u) {
        return ADCS_E_PARAM;
    }
    /* The heartbeat goes out with SYNC: a whole number of cycles. */
    const uint64_t hb_us = (uint64_t)p->heartbeat_ms * 1000u;
    if (hb_us % p->cycle_us != 0u) {
        *refusal = ((uint32_t)OD_IX_HEARTBEAT_MS << 8) | OD_SUB_HEARTBEAT_MS;
        return ADCS_E_PARAM;
    }
    fsw_core_config_t cc;
    fsw_node_core_config(p, &cc);
    if (fsw_core_config_check(&cc) != ADCS_OK) {
        *refusal = (uint32_t)OD_IX_CONTROL_CYCLE << 8;
        return ADCS_E_PARAM;
    }
    return b->check(p, refusal);
}

/* ---- output ------------------------------------------------------------------------------ */

typedef struct {
    adcs_can_frame_t *f;
    uint32_t cap, n;
    bool overflow;
} out_t;

static void push(fsw_node_t *n, out_t *o, const adcs_can_frame_t *f)
{
    if (o->n >= o->cap) {
        o->overflow = true;
        n->cnt.out_overflows = adcs_sat_inc_u32(n->cnt.out_overflows);
        return;
    }
    o->f[o->n++] = *f;
}

static void frame_init(adcs_can_frame_t *f, uint16_t id, uint8_t dlc, uint64_t t_us)
{
    memset(f, 0, sizeof(*f));
    f->id = id;
    f->dlc = dlc;
    f->t_us = t_us;
}

static void heartbeat(fsw_node_t *n, out_t *o, uint8_t state)
{
    adcs_can_frame_t f;
    frame_init(&f, (uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID), 1u, n->now_us);
    f.data[0] = state;
    push(n, o, &f);
}

static void att_frame(fsw_node_t *n, out_t *o, uint64_t t_us)
{
    fsw_node_att_t a = {{FX_ONE(FX_QUAT_FRAC), 0, 0, 0}, (uint8_t)KNOW_NONE, 0u};
    if (n->law.att != 0) {
        n->law.att(n->law.ctx, &a);
    }
    /* Smallest three at 2^-15: the component of largest magnitude is left out and made
     * positive (q and -q are one rotation, eq. 3.32), so that the receiver's
     * sqrt(1 - a^2 - b^2 - c^2) >= 1/2 is well conditioned. */
    const int32_t q[4] = {a.q_po.q0, a.q_po.q1, a.q_po.q2, a.q_po.q3};
    uint8_t big = 0u;
    for (uint8_t i = 1u; i < 4u; i++) {
        const int64_t mi = q[i] < 0 ? -(int64_t)q[i] : q[i];
        const int64_t mb = q[big] < 0 ? -(int64_t)q[big] : q[big];
        big = mi > mb ? i : big;
    }
    const int64_t sign = q[big] < 0 ? -1 : 1;
    int16_t q15[3];
    const int sh = FX_QUAT_FRAC - 15;
    for (uint8_t i = 0u, j = 0u; i < 4u; i++) {
        if (i == big) {
            continue;
        }
        int64_t r = (sign * q[i] + ((int64_t)1 << (sh - 1))) >> sh;
        r = r > 32767 ? 32767 : (r < -32767 ? -32767 : r);
        q15[j++] = (int16_t)r;
    }
    /* 1-sigma [0.1 deg]: urad x 180 / (pi x 1e5), saturating at 25.5 deg */
    const uint64_t unc = ((uint64_t)a.unc_urad * 1800u + 15707963u) / 31415927u;
    struct adcs_icd_obc_att_t s = {
        .obc_att_a = q15[0], .obc_att_b = q15[1], .obc_att_c = q15[2], .obc_att_dropped = big,
        .obc_att_know = (uint8_t)(a.know & 3u), .obc_att_counter = n->att_counter,
        .obc_att_unc = (uint8_t)(unc > 255u ? 255u : unc),
    };
    adcs_can_frame_t f;
    frame_init(&f, ADCS_ICD_OBC_ATT_FRAME_ID, ADCS_ICD_OBC_ATT_LENGTH, t_us);
    (void)adcs_icd_obc_att_pack(f.data, &s, sizeof(f.data));
    n->att_counter = (uint8_t)((n->att_counter + 1u) & 0x0Fu);
    push(n, o, &f);
}

/* ---- the law behind the calibration ------------------------------------------------------ */

static int32_t sat_i32(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : (int32_t)v);
}

static int64_t round_shift(int64_t v, int sh)
{
    return (v + ((int64_t)1 << (sh - 1))) >> sh;
}

static adcs_status_t node_law(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    fsw_node_t *n = ctx;
    const fsw_params_t *p = &n->active;
    fsw_law_in_t li = *in;
    if (in->mag != 0) {
        /* b_b = C (b_s - bias) [nT], C in Q2.29: |C_ij| < 2, |b| < 2^18, so each product is
         * below 2^48 and the sum of three below 2^50 in int64. */
        const int32_t c[3][3] = {{p->magcal_c11, p->magcal_c12, p->magcal_c13},
                                 {p->magcal_c21, p->magcal_c22, p->magcal_c23},
                                 {p->magcal_c31, p->magcal_c32, p->magcal_c33}};
        const int64_t d[3] = {(int64_t)in->mag->b_s_nT[0] - p->magcal_bias_x,
                              (int64_t)in->mag->b_s_nT[1] - p->magcal_bias_y,
                              (int64_t)in->mag->b_s_nT[2] - p->magcal_bias_z};
        n->mag_cal = *in->mag;
        for (int i = 0; i < 3; i++) {
            const int64_t s = (int64_t)c[i][0] * d[0] + (int64_t)c[i][1] * d[1] +
                              (int64_t)c[i][2] * d[2];
            n->mag_cal.b_s_nT[i] = sat_i32(round_shift(s, MAGCAL_FRAC));
        }
        li.mag = &n->mag_cal;
    }
    if (n->law.fn == 0) {
        out->enable = false;
        return ADCS_OK;
    }
    const adcs_status_t st = n->law.fn(n->law.ctx, &li, out);
    const int32_t k[3] = {p->mtqcal_x, p->mtqcal_y, p->mtqcal_z};
    for (int i = 0; i < 3; i++) {
        out->m_uAm2[i] = sat_i32(round_shift((int64_t)k[i] * out->m_uAm2[i], MAGCAL_FRAC));
    }
    return st;
}

/* ---- NMT and the parameter set ---------------------------------------------------------------- */

static void boot(fsw_node_t *n, out_t *o)
{
    adcs_can_frame_t f;
    frame_init(&f, (uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID), 1u, n->now_us);
    f.data[0] = (uint8_t)FSW_NMT_BOOT; /* the CANopen boot-up message */
    push(n, o, &f);
    n->booted = true;
    n->nmt = (uint8_t)FSW_NMT_PREOP;
    n->next_hb_us = n->now_us + (uint64_t)n->active.heartbeat_ms * 1000u;
}

/* Law 3: the ground's manual dipole (0x2020) every cycle, for a torquer check-out. */
static adcs_status_t manual_law(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    const fsw_node_t *n = ctx;
    (void)in;
    const int32_t m[3] = {n->active.manual_m_x, n->active.manual_m_y, n->active.manual_m_z};
    for (int i = 0; i < 3; i++) {
        /* [A m^2, Q7.24] -> [uA m^2]: |m| <= 16 A m^2, so m x 10^6 stays below 2^55 */
        out->m_uAm2[i] = (int32_t)round_shift((int64_t)m[i] * 1000000, FX_DIPOLE_FRAC);
    }
    out->duration_ms = 0u; /* the configured pulse */
    out->enable = true;
    return ADCS_OK;
}

static adcs_status_t start(fsw_node_t *n)
{
    uint32_t refusal = 0u;
    fsw_core_config_t cc;
    fsw_node_core_config(&n->active, &cc);
    memset(&n->law, 0, sizeof(n->law));
    const fsw_node_law_id_t id = (fsw_node_law_id_t)n->active.law;
    if (id == FSW_NODE_LAW_MANUAL) {
        n->law = (fsw_node_law_t){manual_law, n, false, 0, 0, 0, 0};
    } else if (id != FSW_NODE_LAW_NONE &&
               n->cfg.binding->bind(&n->laws, &n->active, &n->law, &refusal) != ADCS_OK) {
        n->refusal = refusal;
        return ADCS_E_PARAM;
    }
    cc.law = node_law;
    cc.law_ctx = n;
    cc.law_owns_mode = n->law.owns_mode;
    if (n->law.owns_mode) {
        cc.initial_mode = (uint8_t)FSW_MODE_SAFE;
    }
    const adcs_status_t st = fsw_core_init(&n->core, &cc);
    if (st == ADCS_OK) {
        n->n_pending = 0u;
    }
    return st;
}

static void set_defaults(fsw_node_t *n)
{
    const fsw_params_t *b = &fsw_params_default;
    uint32_t refusal;
    if (n->cfg.boot != 0 && fsw_node_params_check(n->cfg.binding, n->cfg.boot, &refusal) == ADCS_OK) {
        b = n->cfg.boot;
    } else if (n->cfg.boot != 0) {
        n->error_register |= 0x81u; /* generic + manufacturer: the stored set was refused */
    }
    n->active = *b;
    n->shadow = *b;
    n->active_crc = od_crc32(0u, (const uint8_t *)&n->active, (uint32_t)sizeof(n->active));
}

static void nmt(fsw_node_t *n, const adcs_can_frame_t *f)
{
    if (f->dlc != 2u) {
        n->cnt.nmt_rejected = adcs_sat_inc_u32(n->cnt.nmt_rejected);
        return;
    }
    if (f->data[1] != 0u && f->data[1] != OD_NODE_ID) {
        return; /* another node's */
    }
    switch (f->data[0]) {
    case FSW_NODE_NMT_START:
        if (n->nmt != (uint8_t)FSW_NMT_OPERATIONAL) {
            if (start(n) == ADCS_OK) {
                n->nmt = (uint8_t)FSW_NMT_OPERATIONAL;
            } else {
                n->cnt.start_refused = adcs_sat_inc_u32(n->cnt.start_refused);
                n->error_register |= 0x01u;
            }
        }
        break;
    case FSW_NODE_NMT_STOP:
        n->nmt = (uint8_t)FSW_NMT_STOPPED;
        break;
    case FSW_NODE_NMT_PREOP:
        n->nmt = (uint8_t)FSW_NMT_PREOP;
        break;
    case FSW_NODE_NMT_RESET:
        set_defaults(n);
        sdo_server_init(&n->sdo);
        n->nmt = (uint8_t)FSW_NMT_BOOT;
        n->booted = false;
        break;
    case FSW_NODE_NMT_RESET_COMM:
        sdo_server_init(&n->sdo);
        n->nmt = (uint8_t)FSW_NMT_BOOT;
        n->booted = false;
        break;
    default:
        n->cnt.nmt_rejected = adcs_sat_inc_u32(n->cnt.nmt_rejected);
        return;
    }
    n->n_pending = 0u;
    n->cnt.nmt_commands = adcs_sat_inc_u32(n->cnt.nmt_commands);
}

static uint32_t commit(fsw_node_t *n)
{
    uint32_t refusal = 0u;
    if (n->nmt == (uint8_t)FSW_NMT_OPERATIONAL) {
        /* a pre-operational-only value written earlier cannot fly now */
        refusal = od_params_diff_preop(&n->shadow, &n->active);
        if (refusal != 0u) {
            n->refusal = refusal;
            n->cnt.commits_refused = adcs_sat_inc_u32(n->cnt.commits_refused);
            return OD_ABORT_STATE;
        }
    }
    if (fsw_node_params_check(n->cfg.binding, &n->shadow, &refusal) != ADCS_OK) {
        n->refusal = refusal;
        n->error_register |= 0x80u;
        n->cnt.commits_refused = adcs_sat_inc_u32(n->cnt.commits_refused);
        return OD_ABORT_STORE;
    }
    const fsw_params_t before = n->active;
    n->active = n->shadow;
    if (n->nmt == (uint8_t)FSW_NMT_OPERATIONAL) {
        /* What may change while operational (OD_WHEN_ANY) takes effect now; the cycle's
         * timing and the law itself were locked by pre-operational-only writes. */
        n->core.cfg.duration_ms = n->active.duration_ms;
        n->core.cfg.board_timeout_us = n->active.board_timeout_us;
        n->core.cfg.need_gyro = n->active.need_gyro != 0u;
        if (memcmp(&before, &n->active, sizeof(before)) != 0 &&
            n->active.law != (uint8_t)FSW_NODE_LAW_NONE &&
            n->active.law != (uint8_t)FSW_NODE_LAW_MANUAL &&
            n->cfg.binding->set_params(&n->laws, &n->active, &n->law, &refusal) != ADCS_OK) {
            /* the running law takes the new set and keeps its state (its mode, knowledge,
             * filter); cannot fail: the set passed the same checks; keep the coils off */
            memset(&n->law, 0, sizeof(n->law));
        }
    }
    n->active_crc = od_crc32(0u, (const uint8_t *)&n->active, (uint32_t)sizeof(n->active));
    n->refusal = 0u;
    n->error_register &= (uint8_t)~0x80u;
    n->cnt.commits = adcs_sat_inc_u32(n->cnt.commits);
    return OD_ABORT_NONE;
}

static uint32_t value_read(void *ctx, od_value_t id, uint64_t *v)
{
    const fsw_node_t *n = ctx;
    switch (id) {
    case OD_VAL_DEVICE_TYPE:
        *v = OD_DEVICE_TYPE;
        return 0u;
    case OD_VAL_ERROR_REGISTER:
        *v = n->error_register;
        return 0u;
    case OD_VAL_STORE:
        *v = n->cfg.store != 0 ? 1u : 0u; /* bit 0: saves on command */
        return 0u;
    case OD_VAL_VENDOR_NUMBER:
        *v = OD_VENDOR_NUMBER;
        return 0u;
    case OD_VAL_PRODUCT_NUMBER:
        *v = OD_PRODUCT_NUMBER;
        return 0u;
    case OD_VAL_REVISION_NUMBER:
        *v = OD_REVISION_NUMBER;
        return 0u;
    case OD_VAL_SERIAL_NUMBER:
        *v = n->cfg.serial;
        return 0u;
    case OD_VAL_COMMITS:
        *v = n->cnt.commits;
        return 0u;
    case OD_VAL_REFUSAL:
        *v = n->refusal;
        return 0u;
    case OD_VAL_ACTIVE_CRC:
        *v = n->active_crc;
        return 0u;
    default:
        return OD_ABORT_WRITE_ONLY;
    }
}

static uint32_t value_write(void *ctx, od_value_t id, uint64_t v)
{
    fsw_node_t *n = ctx;
    if (id == OD_VAL_COMMIT) {
        return v == FSW_NODE_COMMIT_KEY ? commit(n) : OD_ABORT_VALUE;
    }
    if (id == OD_VAL_STORE) {
        if (v != FSW_NODE_STORE_KEY) {
            return OD_ABORT_VALUE;
        }
        if (n->cfg.store == 0 || n->cfg.store(n->cfg.store_ctx, &n->active) != ADCS_OK) {
            n->cnt.stores_failed = adcs_sat_inc_u32(n->cnt.stores_failed);
            return OD_ABORT_STORE;
        }
        n->cnt.stores = adcs_sat_inc_u32(n->cnt.stores);
        return 0u;
    }
    return OD_ABORT_READ_ONLY;
}

adcs_status_t fsw_node_init(fsw_node_t *n, const fsw_node_config_t *cfg)
{
    if (n == 0 || cfg == 0 || cfg->binding == 0) {
        return ADCS_E_NULL;
    }
    memset(n, 0, sizeof(*n));
    n->cfg = *cfg;
    set_defaults(n);
    uint32_t refusal;
    if (fsw_node_params_check(cfg->binding, &n->active, &refusal) != ADCS_OK) {
        n->refusal = refusal;
        return ADCS_E_PARAM;
    }
    sdo_server_init(&n->sdo);
    n->od = (od_ctx_t){&n->shadow, true, value_read, value_write, n};
    n->nmt = (uint8_t)FSW_NMT_BOOT;
    return ADCS_OK;
}

/* ---- stepping ------------------------------------------------------------------------------ */

static void core_step(fsw_node_t *n, out_t *o, uint64_t now_us, const adcs_can_frame_t *in,
                      uint32_t n_in)
{
    adcs_can_frame_t buf[2u * FSW_CORE_MIN_OUT];
    uint32_t nb = 0u;
    if (fsw_core_step(&n->core, now_us, in, n_in, buf, 2u * FSW_CORE_MIN_OUT, &nb) != ADCS_OK) {
        n->cnt.step_errors = adcs_sat_inc_u32(n->cnt.step_errors);
    }
    for (uint32_t k = 0u; k < nb; k++) {
        push(n, o, &buf[k]);
        if (buf[k].id == ADCS_ICD_OBC_TLM_FRAME_ID) {
            /* OBC_ATT right after the telemetry it belongs to: stamped a little later */
            att_frame(n, o, buf[k].t_us + (FSW_NODE_ATT_DELAY_US - FSW_CORE_TLM_DELAY_US));
        }
    }
}

static bool operational(const fsw_node_t *n)
{
    return n->nmt == (uint8_t)FSW_NMT_OPERATIONAL;
}

static void preop_heartbeat(fsw_node_t *n, out_t *o)
{
    if (!n->booted || operational(n) || n->now_us < n->next_hb_us) {
        return;
    }
    heartbeat(n, o, n->nmt);
    const uint64_t per = (uint64_t)n->active.heartbeat_ms * 1000u;
    /* Periods slept through are skipped, not replayed. */
    n->next_hb_us += per * ((n->now_us - n->next_hb_us) / per + 1u);
}

static void sdo_timeout(fsw_node_t *n, out_t *o)
{
    adcs_can_frame_t r;
    if (sdo_server_poll(&n->sdo, n->now_us, &r)) {
        r.t_us = n->now_us;
        push(n, o, &r);
    }
}

static void tick(fsw_node_t *n, out_t *o, const adcs_can_frame_t *f)
{
    struct adcs_icd_harness_time_t ht;
    if (adcs_icd_harness_time_unpack(&ht, f->data, f->dlc) != 0 ||
        f->dlc != ADCS_ICD_HARNESS_TIME_LENGTH || (n->have_time && ht.harness_time_t < n->now_us)) {
        n->cnt.bad_ticks = adcs_sat_inc_u32(n->cnt.bad_ticks);
        return;
    }
    n->now_us = ht.harness_time_t;
    n->have_time = true;
    n->cnt.ticks = adcs_sat_inc_u32(n->cnt.ticks);
    if (!n->booted) {
        boot(n, o);
    }
    if (operational(n)) {
        const uint32_t before = o->n;
        core_step(n, o, n->now_us, n->pending, n->n_pending);
        n->n_pending = 0u;
        if (n->have_ahead && n->now_us >= n->ahead_t_us) {
            /* the tick a grant reached: what was sent ahead is not sent again */
            const uint32_t m = o->n - before;
            bool same = n->now_us == n->ahead_t_us && m == n->n_ahead;
            for (uint32_t k = 0u; same && k < m; k++) {
                const adcs_can_frame_t *a = &o->f[before + k], *b = &n->ahead[k];
                same = a->id == b->id && a->dlc == b->dlc && a->t_us == b->t_us &&
                       memcmp(a->data, b->data, a->dlc) == 0;
            }
            if (same) {
                o->n = before;
            } else {
                n->cnt.grant_mismatches = adcs_sat_inc_u32(n->cnt.grant_mismatches);
            }
            n->have_ahead = false;
        }
    } else if (n->have_ahead && n->now_us >= n->ahead_t_us) {
        n->cnt.grant_mismatches = adcs_sat_inc_u32(n->cnt.grant_mismatches);
        n->have_ahead = false;
    }
    preop_heartbeat(n, o);
    sdo_timeout(n, o);
    if (ht.harness_time_grant != 0u && operational(n) && !n->have_ahead && n->n_pending == 0u) {
        /* a time grant to the next cycle start: its frames now (adcs/fsw_node.h) */
        const uint64_t t_next = n->core.next_sync_us;
        if (fsw_core_start_preview(&n->core, t_next, n->ahead, 2u, &n->n_ahead)) {
            for (uint32_t k = 0u; k < n->n_ahead; k++) {
                push(n, o, &n->ahead[k]);
            }
            n->ahead_t_us = t_next;
            n->have_ahead = true;
            n->cnt.grants = adcs_sat_inc_u32(n->cnt.grants);
        }
    }
}

/* A frame for the core: buffered until the tick (lock-step), or until the end of the batch
 * (own clock). */
static void hold(fsw_node_t *n, out_t *o, const adcs_can_frame_t *f)
{
    if (!operational(n)) {
        n->cnt.preop_frames = adcs_sat_inc_u32(n->cnt.preop_frames);
        return;
    }
    if (n->n_pending >= FSW_NODE_PENDING_MAX) {
        n->cnt.pending_overflows = adcs_sat_inc_u32(n->cnt.pending_overflows);
        core_step(n, o, n->now_us, n->pending, n->n_pending);
        n->n_pending = 0u;
    }
    n->pending[n->n_pending] = *f;
    if (n->cfg.clock == FSW_NODE_LOCKSTEP) {
        n->pending[n->n_pending].t_us = n->now_us; /* the clock as it reads now */
    }
    n->n_pending++;
}

/* Own clock: the frames held in this batch go through the core now. */
static void flush(fsw_node_t *n, out_t *o)
{
    if (n->cfg.clock == FSW_NODE_OWN_CLOCK && operational(n) && n->n_pending > 0u) {
        core_step(n, o, n->now_us, n->pending, n->n_pending);
        n->n_pending = 0u;
    }
}

static adcs_status_t check_args(const fsw_node_t *n, const adcs_can_frame_t *in, uint32_t n_in,
                                const adcs_can_frame_t *out, uint32_t cap, const uint32_t *n_out)
{
    if (n == 0 || out == 0 || n_out == 0 || (in == 0 && n_in > 0u)) {
        return ADCS_E_NULL;
    }
    return cap < FSW_NODE_MIN_OUT ? ADCS_E_RANGE : ADCS_OK;
}

static void own_clock(fsw_node_t *n, out_t *o, uint64_t now_us)
{
    if (n->cfg.clock != FSW_NODE_OWN_CLOCK) {
        return;
    }
    n->now_us = now_us > n->now_us ? now_us : n->now_us;
    n->have_time = true;
    if (!n->booted) {
        boot(n, o);
    }
}

adcs_status_t fsw_node_rx(fsw_node_t *n, uint64_t now_us, const adcs_can_frame_t *in,
                          uint32_t n_in, adcs_can_frame_t *out, uint32_t cap, uint32_t *n_out)
{
    adcs_status_t st = check_args(n, in, n_in, out, cap, n_out);
    if (st != ADCS_OK) {
        return st;
    }
    out_t o = {out, cap, 0u, false};
    own_clock(n, &o, now_us);
    for (uint32_t k = 0u; k < n_in; k++) {
        const adcs_can_frame_t *f = &in[k];
        if (f->id == SDO_RX_ID || f->id == FSW_NODE_ID_NMT) {
            flush(n, &o);
            if (f->id == FSW_NODE_ID_NMT) {
                nmt(n, f);
            } else if (n->nmt != (uint8_t)FSW_NMT_STOPPED) {
                adcs_can_frame_t r;
                n->od.preop = !operational(n);
                if (sdo_server_rx(&n->sdo, &n->od, f, n->now_us, &r)) {
                    r.t_us = n->now_us;
                    push(n, &o, &r);
                }
            }
        } else if (n->cfg.clock == FSW_NODE_LOCKSTEP) {
            if (f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
                tick(n, &o, f);
            } else if (!n->have_time) {
                n->cnt.early_frames = adcs_sat_inc_u32(n->cnt.early_frames);
            } else {
                hold(n, &o, f);
            }
        } else {
            hold(n, &o, f);
        }
    }
    flush(n, &o);
    *n_out = o.n;
    return o.overflow ? ADCS_E_FULL : ADCS_OK;
}

adcs_status_t fsw_node_poll(fsw_node_t *n, uint64_t now_us, adcs_can_frame_t *out, uint32_t cap,
                            uint32_t *n_out)
{
    adcs_status_t st = check_args(n, 0, 0u, out, cap, n_out);
    if (st != ADCS_OK) {
        return st;
    }
    out_t o = {out, cap, 0u, false};
    if (n->cfg.clock == FSW_NODE_OWN_CLOCK) {
        own_clock(n, &o, now_us);
        if (operational(n)) {
            core_step(n, &o, n->now_us, 0, 0u);
        }
        preop_heartbeat(n, &o);
    }
    sdo_timeout(n, &o);
    *n_out = o.n;
    return o.overflow ? ADCS_E_FULL : ADCS_OK;
}

uint64_t fsw_node_next_wake_us(const fsw_node_t *n)
{
    if (!n->booted) {
        return 0u;
    }
    uint64_t t = operational(n) ? fsw_core_next_wake_us(&n->core) : n->next_hb_us;
    if (n->sdo.state != SDO_IDLE) {
        const uint64_t to = n->sdo.t_last_us + SDO_TIMEOUT_US + 1u;
        t = to < t ? to : t;
    }
    return t;
}
