/*
 * Driver pieces shared by every board: counters, rolling counters, the common board frames
 * (emergency, status, configuration reply, heartbeat), the onboard computer's own frames.
 * Integer-only. See adcs/drv.h for the validation order.
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/counter.h"
#include "adcs/drv.h"
#include "adcs/isqrt.h"


uint32_t drv_counters_rejected(const drv_counters_t *c)
{
    uint32_t sum = 0u;
    for (uint32_t r = 0u; r < (uint32_t)DRV_REJ_N; r++) {
        sum = adcs_sat_add_u32(sum, c->rejected[r]);
    }
    return sum;
}

static const adcs_status_t reject_status[DRV_REJ_N] = {
    [DRV_REJ_ID] = ADCS_E_ID,           [DRV_REJ_DLC] = ADCS_E_DLC,
    [DRV_REJ_RANGE] = ADCS_E_RANGE,     [DRV_REJ_STALE] = ADCS_E_STALE,
    [DRV_REJ_COUNTER] = ADCS_E_COUNTER, [DRV_REJ_FLAG] = ADCS_E_FLAG,
};

adcs_status_t drv_reject(drv_counters_t *c, drv_reject_t r)
{
    c->rejected[r] = adcs_sat_inc_u32(c->rejected[r]);
    return reject_status[r];
}

void drv_count_accept(drv_counters_t *c)
{
    c->accepted = adcs_sat_inc_u32(c->accepted);
}

void drv_count_missed(drv_counters_t *c, uint32_t n)
{
    c->missed = adcs_sat_add_u32(c->missed, n);
}

adcs_status_t drv_seq_check(const drv_seq_t *seq, uint8_t c, uint32_t *gap)
{
    *gap = 0u;
    if (!seq->have) {
        return ADCS_OK;
    }
    if (c == seq->last) {
        return ADCS_E_COUNTER;
    }
    *gap = (uint32_t)((uint8_t)(c - seq->last - 1u) & 0x0Fu);
    return ADCS_OK;
}

void drv_seq_accept(drv_seq_t *seq, uint8_t c)
{
    seq->last = c;
    seq->have = true;
}

/* A measurement frame is decoded only once its DLC is the ICD's: then neither the generated
 * unpack from f->data nor the pack into 8 bytes can fail (cantools checks the buffer size
 * only), so the drivers ignore their results. */
_Static_assert(ADCS_ICD_MAG_MEAS_LENGTH == 8u && ADCS_ICD_MTQ_TLM_LENGTH == 8u &&
                   ADCS_ICD_ASB_GYRO_LENGTH == 8u && ADCS_ICD_ASB_QUAT_LENGTH == 8u &&
                   ADCS_ICD_CSS_MEAS_LENGTH == 8u,
               "measurement frames are 8 bytes");

adcs_status_t drv_meas_admit(drv_counters_t *c, drv_seq_t *seq, drv_meas_t m,
                             uint8_t sync_counter, bool fresh)
{
    uint32_t gap;
    if (!m.in_range) {
        return drv_reject(c, DRV_REJ_RANGE);
    }
    if (sync_counter == 0u || m.sync_echo != sync_counter) {
        return drv_reject(c, DRV_REJ_STALE);
    }
    if (fresh || drv_seq_check(seq, m.counter, &gap) != ADCS_OK) {
        return drv_reject(c, DRV_REJ_COUNTER);
    }
    drv_seq_accept(seq, m.counter);
    drv_count_missed(c, gap);
    if (!m.valid) {
        return drv_reject(c, DRV_REJ_FLAG);
    }
    return ADCS_OK;
}

uint32_t drv_isqrt64(uint64_t v)
{
    return adcs_isqrt64(v);
}

void drv_board_init(drv_board_t *b, uint8_t node)
{
    memset(b, 0, sizeof(*b));
    b->node = node;
    b->nmt_state = 0xFFu;
}

bool drv_board_alive(const drv_board_t *b, uint64_t now_us, uint64_t timeout_us)
{
    return b->have_heartbeat && b->nmt_state == 5u && now_us >= b->heartbeat_t_us &&
           now_us - b->heartbeat_t_us <= timeout_us;
}

/* The common board frames have the same layout for every node; these hold one decoded.
 * drv_board_rx checks their DLC (8) first, so the generated unpack cannot fail. */
_Static_assert(ADCS_ICD_MAG_EMCY_LENGTH == 8u && ADCS_ICD_MTQ_EMCY_LENGTH == 8u &&
                   ADCS_ICD_ASB_EMCY_LENGTH == 8u && ADCS_ICD_CSS_EMCY_LENGTH == 8u &&
                   ADCS_ICD_MAG_STATUS_LENGTH == 8u && ADCS_ICD_MTQ_STATUS_LENGTH == 8u &&
                   ADCS_ICD_ASB_STATUS_LENGTH == 8u && ADCS_ICD_CSS_STATUS_LENGTH == 8u &&
                   ADCS_ICD_MAG_CFG_REP_LENGTH == 8u && ADCS_ICD_MTQ_CFG_REP_LENGTH == 8u &&
                   ADCS_ICD_ASB_CFG_REP_LENGTH == 8u && ADCS_ICD_CSS_CFG_REP_LENGTH == 8u,
               "board frames are 8 bytes");
typedef struct {
    uint16_t code;
    uint8_t reg, counter;
    uint32_t info;
} emcy_t;

typedef struct {
    uint8_t state, counter, errors, rx_rejected;
    int8_t temp;
    uint32_t uptime;
} status_t;

typedef struct {
    uint8_t cmd, subindex;
    uint16_t index;
    int32_t value;
} cfg_t;

/* Unpack and re-pack: ADCS_OK only if every bit outside the signals is zero. */
#define REPACK_CHECK(pack_fn, s, data, len)                                                   \
    do {                                                                                      \
        uint8_t again_[8];                                                                    \
        if (pack_fn(again_, (s), (len)) != (int)(len) || memcmp(again_, (data), (len)) != 0) { \
            return ADCS_E_RANGE;                                                              \
        }                                                                                     \
    } while (0)

static adcs_status_t unpack_emcy(uint8_t node, const uint8_t *d, emcy_t *e)
{
    switch (node) {
    case DRV_NODE_MAG: {
        struct adcs_icd_mag_emcy_t s;
        (void)adcs_icd_mag_emcy_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_mag_emcy_pack, &s, d, 8u);
        *e = (emcy_t){s.mag_emcy_code, s.mag_emcy_register, s.mag_emcy_counter, s.mag_emcy_info};
        return ADCS_OK;
    }
    case DRV_NODE_MTQ: {
        struct adcs_icd_mtq_emcy_t s;
        (void)adcs_icd_mtq_emcy_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_mtq_emcy_pack, &s, d, 8u);
        *e = (emcy_t){s.mtq_emcy_code, s.mtq_emcy_register, s.mtq_emcy_counter, s.mtq_emcy_info};
        return ADCS_OK;
    }
    case DRV_NODE_ASB: {
        struct adcs_icd_asb_emcy_t s;
        (void)adcs_icd_asb_emcy_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_asb_emcy_pack, &s, d, 8u);
        *e = (emcy_t){s.asb_emcy_code, s.asb_emcy_register, s.asb_emcy_counter, s.asb_emcy_info};
        return ADCS_OK;
    }
    case DRV_NODE_CSS: {
        struct adcs_icd_css_emcy_t s;
        (void)adcs_icd_css_emcy_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_css_emcy_pack, &s, d, 8u);
        *e = (emcy_t){s.css_emcy_code, s.css_emcy_register, s.css_emcy_counter, s.css_emcy_info};
        return ADCS_OK;
    }
    default:
        return ADCS_E_ID;
    }
}

static adcs_status_t unpack_status(uint8_t node, const uint8_t *d, status_t *o)
{
    switch (node) {
    case DRV_NODE_MAG: {
        struct adcs_icd_mag_status_t s;
        (void)adcs_icd_mag_status_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_mag_status_pack, &s, d, 8u);
        if (!adcs_icd_mag_status_mag_status_state_is_in_range(s.mag_status_state)) {
            return ADCS_E_RANGE;
        }
        *o = (status_t){s.mag_status_state, s.mag_status_counter, s.mag_status_errors,
                        s.mag_status_rx_rejected, s.mag_status_temp, s.mag_status_uptime};
        return ADCS_OK;
    }
    case DRV_NODE_MTQ: {
        struct adcs_icd_mtq_status_t s;
        (void)adcs_icd_mtq_status_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_mtq_status_pack, &s, d, 8u);
        if (!adcs_icd_mtq_status_mtq_status_state_is_in_range(s.mtq_status_state)) {
            return ADCS_E_RANGE;
        }
        *o = (status_t){s.mtq_status_state, s.mtq_status_counter, s.mtq_status_errors,
                        s.mtq_status_rx_rejected, s.mtq_status_temp, s.mtq_status_uptime};
        return ADCS_OK;
    }
    case DRV_NODE_ASB: {
        struct adcs_icd_asb_status_t s;
        (void)adcs_icd_asb_status_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_asb_status_pack, &s, d, 8u);
        if (!adcs_icd_asb_status_asb_status_state_is_in_range(s.asb_status_state)) {
            return ADCS_E_RANGE;
        }
        *o = (status_t){s.asb_status_state, s.asb_status_counter, s.asb_status_errors,
                        s.asb_status_rx_rejected, s.asb_status_temp, s.asb_status_uptime};
        return ADCS_OK;
    }
    case DRV_NODE_CSS: {
        struct adcs_icd_css_status_t s;
        (void)adcs_icd_css_status_unpack(&s, d, 8u);
        REPACK_CHECK(adcs_icd_css_status_pack, &s, d, 8u);
        if (!adcs_icd_css_status_css_status_state_is_in_range(s.css_status_state)) {
            return ADCS_E_RANGE;
        }
        *o = (status_t){s.css_status_state, s.css_status_counter, s.css_status_errors,
                        s.css_status_rx_rejected, s.css_status_temp, s.css_status_uptime};
        return ADCS_OK;
    }
    default:
        return ADCS_E_ID;
    }
}

static adcs_status_t unpack_cfg_rep(uint8_t node, const uint8_t *d, cfg_t *o)
{
    switch (node) {
    case DRV_NODE_MAG: {
        struct adcs_icd_mag_cfg_rep_t s;
        (void)adcs_icd_mag_cfg_rep_unpack(&s, d, 8u);
        *o = (cfg_t){s.mag_cfg_rep_cmd, s.mag_cfg_rep_subindex, s.mag_cfg_rep_index,
                     s.mag_cfg_rep_value};
        break;
    }
    case DRV_NODE_MTQ: {
        struct adcs_icd_mtq_cfg_rep_t s;
        (void)adcs_icd_mtq_cfg_rep_unpack(&s, d, 8u);
        *o = (cfg_t){s.mtq_cfg_rep_cmd, s.mtq_cfg_rep_subindex, s.mtq_cfg_rep_index,
                     s.mtq_cfg_rep_value};
        break;
    }
    case DRV_NODE_ASB: {
        struct adcs_icd_asb_cfg_rep_t s;
        (void)adcs_icd_asb_cfg_rep_unpack(&s, d, 8u);
        *o = (cfg_t){s.asb_cfg_rep_cmd, s.asb_cfg_rep_subindex, s.asb_cfg_rep_index,
                     s.asb_cfg_rep_value};
        break;
    }
    case DRV_NODE_CSS: {
        struct adcs_icd_css_cfg_rep_t s;
        (void)adcs_icd_css_cfg_rep_unpack(&s, d, 8u);
        *o = (cfg_t){s.css_cfg_rep_cmd, s.css_cfg_rep_subindex, s.css_cfg_rep_index,
                     s.css_cfg_rep_value};
        break;
    }
    default:
        return ADCS_E_ID;
    }
    if (o->cmd != DRV_CFG_READ_REPLY && o->cmd != DRV_CFG_WRITE_ACK && o->cmd != DRV_CFG_ABORT) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

static bool nmt_state_valid(uint8_t s)
{
    return s == 0u || s == 4u || s == 5u || s == 127u;
}

/* The rejection of a board frame whose decode returned st: ADCS_E_ID (the node is no board's)
 * counts as DRV_REJ_ID, anything else (a reserved bit, a value outside its range) DRV_REJ_RANGE. */
static adcs_status_t decode_reject(drv_counters_t *c, adcs_status_t st)
{
    return drv_reject(c, st == ADCS_E_ID ? DRV_REJ_ID : DRV_REJ_RANGE);
}

adcs_status_t drv_board_rx(drv_board_t *b, const adcs_can_frame_t *f)
{
    drv_counters_t *c = &b->cnt;
    if (drv_id_node(f->id) != b->node) {
        return drv_reject(c, DRV_REJ_ID);
    }
    const uint16_t fc = drv_id_function(f->id);
    adcs_status_t st;
    uint32_t gap;
    switch (fc) {
    case DRV_FC_EMCY: {
        emcy_t e;
        if (f->dlc != 8u) {
            return drv_reject(c, DRV_REJ_DLC);
        }
        st = unpack_emcy(b->node, f->data, &e);
        if (st != ADCS_OK) {
            return decode_reject(c, st);
        }
        if (drv_seq_check(&b->emcy_seq, e.counter, &gap) != ADCS_OK) {
            return drv_reject(c, DRV_REJ_COUNTER);
        }
        drv_seq_accept(&b->emcy_seq, e.counter);
        b->emcy_code = e.code;
        b->emcy_info = e.info;
        if (e.code != 0u) {
            c->emergencies = adcs_sat_inc_u32(c->emergencies);
        }
        break;
    }
    case DRV_FC_STATUS: {
        status_t s;
        if (f->dlc != 8u) {
            return drv_reject(c, DRV_REJ_DLC);
        }
        st = unpack_status(b->node, f->data, &s);
        if (st != ADCS_OK) {
            return decode_reject(c, st);
        }
        if (drv_seq_check(&b->status_seq, s.counter, &gap) != ADCS_OK) {
            return drv_reject(c, DRV_REJ_COUNTER);
        }
        drv_seq_accept(&b->status_seq, s.counter);
        b->status_state = s.state;
        b->status_errors = s.errors;
        b->temp_halfdeg = s.temp;
        b->uptime_s = s.uptime;
        break;
    }
    case DRV_FC_CFG_REP: {
        cfg_t r;
        if (f->dlc != 8u) {
            return drv_reject(c, DRV_REJ_DLC);
        }
        st = unpack_cfg_rep(b->node, f->data, &r);
        if (st != ADCS_OK) {
            return decode_reject(c, st);
        }
        b->cfg_cmd = r.cmd;
        b->cfg_index = r.index;
        b->cfg_subindex = r.subindex;
        b->cfg_value = r.value;
        c->cfg_replies = adcs_sat_inc_u32(c->cfg_replies);
        if (r.cmd == DRV_CFG_ABORT) {
            c->cfg_aborts = adcs_sat_inc_u32(c->cfg_aborts);
        }
        break;
    }
    case DRV_FC_HEARTBEAT:
        /* Same layout for every node: one byte, the NMT state (exactly CANopen's). */
        if (f->dlc != 1u) {
            return drv_reject(c, DRV_REJ_DLC);
        }
        if (!nmt_state_valid(f->data[0])) {
            return drv_reject(c, DRV_REJ_RANGE);
        }
        b->nmt_state = f->data[0];
        b->heartbeat_t_us = f->t_us;
        b->have_heartbeat = true;
        c->heartbeats = adcs_sat_inc_u32(c->heartbeats);
        break;
    default:
        return drv_reject(c, DRV_REJ_ID);
    }
    drv_count_accept(c);
    return ADCS_OK;
}

/* ---- Frames of the onboard computer ---- */

static void frame_clear(adcs_can_frame_t *f, uint16_t id, uint8_t dlc)
{
    memset(f, 0, sizeof(*f));
    f->id = id;
    f->dlc = dlc;
}

/* The result n of a generated pack into f->data: it must have written exactly f->dlc bytes
 * (a cantools pack fails only into a buffer shorter than the frame, which the assertions below
 * rule out for every frame the onboard computer sends). A failed pack leaves DLC 0, a frame
 * every receiver rejects, and ADCS_E_DLC. */
_Static_assert(ADCS_ICD_SYNC_LENGTH <= sizeof(((adcs_can_frame_t *)0)->data), "SYNC fits");
_Static_assert(ADCS_ICD_OBC_TLM_LENGTH <= sizeof(((adcs_can_frame_t *)0)->data), "TLM fits");
_Static_assert(ADCS_ICD_OBC_MODE_CMD_LENGTH <= sizeof(((adcs_can_frame_t *)0)->data), "fits");
_Static_assert(ADCS_ICD_MAG_CFG_REQ_LENGTH == 8u && ADCS_ICD_MTQ_CFG_REQ_LENGTH == 8u &&
                   ADCS_ICD_ASB_CFG_REQ_LENGTH == 8u,
               "configuration requests are 8 bytes");
static adcs_status_t frame_packed(adcs_can_frame_t *f, int n)
{
    if (n != (int)f->dlc) {
        f->dlc = 0u;
        return ADCS_E_DLC;
    }
    return ADCS_OK;
}

/* The same for the encoders without a status (SYNC, OBC_TLM): the DLC 0 frame is the report. */
static void frame_packed_or_empty(adcs_can_frame_t *f, int n)
{
    if (n != (int)f->dlc) {
        f->dlc = 0u;
    }
}

void drv_sync_encode(adcs_can_frame_t *f, uint8_t sync_counter)
{
    struct adcs_icd_sync_t s = {.sync_counter = sync_counter};
    frame_clear(f, ADCS_ICD_SYNC_FRAME_ID, ADCS_ICD_SYNC_LENGTH);
    frame_packed_or_empty(f, adcs_icd_sync_pack(f->data, &s, sizeof(f->data)));
}

void drv_heartbeat_encode(adcs_can_frame_t *f, uint8_t node, uint8_t nmt_state)
{
    frame_clear(f, (uint16_t)(DRV_FC_HEARTBEAT + node), 1u);
    f->data[0] = nmt_state;
}

adcs_status_t drv_cfg_req_encode(adcs_can_frame_t *f, uint8_t node, uint8_t cmd, uint16_t index,
                                 uint8_t subindex, int32_t value)
{
    if (f == 0) {
        return ADCS_E_NULL;
    }
    if (cmd != DRV_CFG_READ && cmd != DRV_CFG_WRITE) {
        return ADCS_E_RANGE;
    }
    switch (node) {
    case DRV_NODE_MAG: {
        struct adcs_icd_mag_cfg_req_t s = {cmd, index, subindex, value};
        frame_clear(f, ADCS_ICD_MAG_CFG_REQ_FRAME_ID, 8u);
        return frame_packed(f, adcs_icd_mag_cfg_req_pack(f->data, &s, 8u));
    }
    case DRV_NODE_MTQ: {
        struct adcs_icd_mtq_cfg_req_t s = {cmd, index, subindex, value};
        frame_clear(f, ADCS_ICD_MTQ_CFG_REQ_FRAME_ID, 8u);
        return frame_packed(f, adcs_icd_mtq_cfg_req_pack(f->data, &s, 8u));
    }
    case DRV_NODE_ASB: {
        struct adcs_icd_asb_cfg_req_t s = {cmd, index, subindex, value};
        frame_clear(f, ADCS_ICD_ASB_CFG_REQ_FRAME_ID, 8u);
        return frame_packed(f, adcs_icd_asb_cfg_req_pack(f->data, &s, 8u));
    }
    case DRV_NODE_CSS: {
        struct adcs_icd_css_cfg_req_t s = {cmd, index, subindex, value};
        frame_clear(f, ADCS_ICD_CSS_CFG_REQ_FRAME_ID, 8u);
        (void)adcs_icd_css_cfg_req_pack(f->data, &s, 8u);
        return ADCS_OK;
    }
    default:
        return ADCS_E_RANGE;
    }
}

void drv_mode_cmd_init(drv_mode_cmd_t *d)
{
    memset(d, 0, sizeof(*d));
}

adcs_status_t drv_mode_cmd_rx(drv_mode_cmd_t *d, const adcs_can_frame_t *f, uint8_t *mode)
{
    struct adcs_icd_obc_mode_cmd_t s;
    uint32_t gap;
    d->cnt.received = adcs_sat_inc_u32(d->cnt.received);
    if (f->id != ADCS_ICD_OBC_MODE_CMD_FRAME_ID) {
        return drv_reject(&d->cnt, DRV_REJ_ID);
    }
    if (f->dlc != ADCS_ICD_OBC_MODE_CMD_LENGTH) {
        return drv_reject(&d->cnt, DRV_REJ_DLC);
    }
    if (adcs_icd_obc_mode_cmd_unpack(&s, f->data, f->dlc) != 0) {
        return drv_reject(&d->cnt, DRV_REJ_DLC);
    }
    if (!adcs_icd_obc_mode_cmd_obc_mode_cmd_mode_is_in_range(s.obc_mode_cmd_mode) ||
        !adcs_icd_obc_mode_cmd_obc_mode_cmd_key_is_in_range(s.obc_mode_cmd_key)) {
        return drv_reject(&d->cnt, DRV_REJ_RANGE);
    }
    if (drv_seq_check(&d->seq, s.obc_mode_cmd_counter, &gap) != ADCS_OK) {
        return drv_reject(&d->cnt, DRV_REJ_COUNTER);
    }
    drv_seq_accept(&d->seq, s.obc_mode_cmd_counter);
    drv_count_accept(&d->cnt);
    *mode = s.obc_mode_cmd_mode;
    return ADCS_OK;
}

adcs_status_t drv_mode_cmd_encode(adcs_can_frame_t *f, uint8_t mode, uint8_t counter)
{
    if (f == 0) {
        return ADCS_E_NULL;
    }
    if (mode > 3u) {
        return ADCS_E_RANGE;
    }
    struct adcs_icd_obc_mode_cmd_t s = {mode, (uint8_t)(counter & 0x0Fu), DRV_MODE_CMD_KEY};
    frame_clear(f, ADCS_ICD_OBC_MODE_CMD_FRAME_ID, ADCS_ICD_OBC_MODE_CMD_LENGTH);
    return frame_packed(f, adcs_icd_obc_mode_cmd_pack(f->data, &s, sizeof(f->data)));
}

static uint8_t sat_u8(uint32_t v)
{
    return (uint8_t)(v > 255u ? 255u : v);
}

void drv_obc_tlm_encode(adcs_can_frame_t *f, const drv_obc_tlm_t *t)
{
    struct adcs_icd_obc_tlm_t s = {
        .obc_tlm_mode = (uint8_t)(t->mode & 0x0Fu),
        .obc_tlm_counter = (uint8_t)(t->counter & 0x0Fu),
        .obc_tlm_sync_counter = t->sync_counter,
        .obc_tlm_rejected = (uint16_t)(t->rejected > 65535u ? 65535u : t->rejected),
        .obc_tlm_missed = sat_u8(t->missed),
        .obc_tlm_stale = sat_u8(t->stale),
        .obc_tlm_transitions = sat_u8(t->transitions),
        .obc_tlm_mag_ok = t->mag_ok ? 1u : 0u,
        .obc_tlm_mtq_ok = t->mtq_ok ? 1u : 0u,
        .obc_tlm_asb_ok = t->asb_ok ? 1u : 0u,
        .obc_tlm_att_valid = t->att_valid ? 1u : 0u,
    };
    frame_clear(f, ADCS_ICD_OBC_TLM_FRAME_ID, ADCS_ICD_OBC_TLM_LENGTH);
    frame_packed_or_empty(f, adcs_icd_obc_tlm_pack(f->data, &s, sizeof(f->data)));
}

void drv_count_received(drv_counters_t *c)
{
    c->received = adcs_sat_inc_u32(c->received);
}

void drv_count_flagged(drv_counters_t *c)
{
    c->flagged = adcs_sat_inc_u32(c->flagged);
}
