/*
 * Magnetorquer board driver: encodes MTQ_CMD (0x203), decodes MTQ_TLM (0x183) and the common
 * board frames. Integer-only.
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/counter.h"
#include "adcs/drv.h"

void drv_mtq_init(drv_mtq_t *d)
{
    memset(d, 0, sizeof(*d));
    drv_board_init(&d->board, DRV_NODE_MTQ);
}

void drv_mtq_new_cycle(drv_mtq_t *d)
{
    d->fresh = false;
}

static bool tlm_in_range(const struct adcs_icd_mtq_tlm_t *s)
{
    return adcs_icd_mtq_tlm_mtq_tlm_i_x_is_in_range(s->mtq_tlm_i_x) &&
           adcs_icd_mtq_tlm_mtq_tlm_i_y_is_in_range(s->mtq_tlm_i_y) &&
           adcs_icd_mtq_tlm_mtq_tlm_i_z_is_in_range(s->mtq_tlm_i_z) &&
           adcs_icd_mtq_tlm_mtq_tlm_sync_counter_is_in_range(s->mtq_tlm_sync_counter);
}

adcs_status_t drv_mtq_rx(drv_mtq_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_counters_t *c = &d->board.cnt;
    struct adcs_icd_mtq_tlm_t s;
    uint8_t again[8];

    drv_count_received(c);
    if (f->id != ADCS_ICD_MTQ_TLM_FRAME_ID) {
        return drv_board_rx(&d->board, f);
    }
    if (f->dlc != ADCS_ICD_MTQ_TLM_LENGTH) {
        return drv_reject(c, DRV_REJ_DLC);
    }
    (void)adcs_icd_mtq_tlm_unpack(&s, f->data, f->dlc);
    (void)adcs_icd_mtq_tlm_pack(again, &s, sizeof(again));
    /* The telemetry has no VALID flag. */
    const drv_meas_t m = {tlm_in_range(&s) && memcmp(again, f->data, sizeof(again)) == 0,
                          s.mtq_tlm_sync_counter, s.mtq_tlm_counter, true};
    const adcs_status_t st = drv_meas_admit(c, &d->tlm_seq, m, sync_counter, d->fresh);
    if (st != ADCS_OK) {
        return st;
    }
    d->tlm.i_uA[0] = (int32_t)s.mtq_tlm_i_x * DRV_MTQ_UA_PER_LSB;
    d->tlm.i_uA[1] = (int32_t)s.mtq_tlm_i_y * DRV_MTQ_UA_PER_LSB;
    d->tlm.i_uA[2] = (int32_t)s.mtq_tlm_i_z * DRV_MTQ_UA_PER_LSB;
    d->tlm.sync_counter = s.mtq_tlm_sync_counter;
    d->tlm.on = s.mtq_tlm_on != 0u;
    d->tlm.limited = s.mtq_tlm_limited != 0u;
    d->tlm.timeout = s.mtq_tlm_timeout != 0u;
    d->tlm.t_us = f->t_us;
    d->fresh = true;
    if (d->tlm.limited || d->tlm.timeout) {
        drv_count_flagged(c);
    }
    drv_count_accept(c);
    return ADCS_OK;
}

/* m [uA m^2] -> raw (0.5 mA m^2 = 500 uA m^2 per LSB), rounded half away from zero and clipped
 * to the DBC range. */
static int16_t dipole_raw(int32_t m_uAm2, bool *clipped)
{
    const int64_t half = DRV_MTQ_UAM2_PER_LSB / 2;
    const int64_t m = m_uAm2;
    /* C division truncates toward zero, so adding +-half first rounds half away from zero. */
    int64_t raw = (m >= 0 ? m + half : m - half) / DRV_MTQ_UAM2_PER_LSB;
    if (raw > DRV_MTQ_CMD_RAW_MAX) {
        raw = DRV_MTQ_CMD_RAW_MAX;
        *clipped = true;
    } else if (raw < -DRV_MTQ_CMD_RAW_MAX) {
        raw = -DRV_MTQ_CMD_RAW_MAX;
        *clipped = true;
    }
    return (int16_t)raw;
}

adcs_status_t drv_mtq_cmd_encode(drv_mtq_t *d, adcs_can_frame_t *f, const int32_t m_uAm2[3],
                                 uint32_t duration_ms, bool enable)
{
    if (d == 0 || f == 0 || m_uAm2 == 0) {
        return ADCS_E_NULL;
    }
    if (duration_ms > DRV_MTQ_DURATION_MAX_MS) {
        return ADCS_E_RANGE;
    }
    bool clipped = false;
    struct adcs_icd_mtq_cmd_t s = {
        .mtq_cmd_x = dipole_raw(m_uAm2[0], &clipped),
        .mtq_cmd_y = dipole_raw(m_uAm2[1], &clipped),
        .mtq_cmd_z = dipole_raw(m_uAm2[2], &clipped),
        .mtq_cmd_duration = (uint8_t)duration_ms,
        .mtq_cmd_counter = (uint8_t)(d->cmd_counter & 0x0Fu),
        .mtq_cmd_enable = enable ? 1u : 0u,
    };
    memset(f, 0, sizeof(*f));
    f->id = ADCS_ICD_MTQ_CMD_FRAME_ID;
    f->dlc = ADCS_ICD_MTQ_CMD_LENGTH;
    if (adcs_icd_mtq_cmd_pack(f->data, &s, sizeof(f->data)) != (int)ADCS_ICD_MTQ_CMD_LENGTH) {
        f->dlc = 0u; /* cannot happen (8 bytes into 8); a frame the board rejects */
        return ADCS_E_DLC;
    }
    d->cmd_counter = (uint8_t)((d->cmd_counter + 1u) & 0x0Fu);
    adcs_count(&d->cmd_sent);
    if (clipped) {
        adcs_count(&d->cmd_saturated);
        return ADCS_E_SATURATED;
    }
    return ADCS_OK;
}
