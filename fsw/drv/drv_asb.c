/*
 * Attitude sensor board driver: ASB_GYRO (0x184), ASB_QUAT (0x384) and the common board
 * frames. Integer-only: rates in urad/s exactly (raw * 20), the quaternion in Q1.30.
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "adcs/qformat.h"

void drv_asb_init(drv_asb_t *d)
{
    memset(d, 0, sizeof(*d));
    drv_board_init(&d->board, DRV_NODE_ASB);
}

void drv_asb_new_cycle(drv_asb_t *d)
{
    d->gyro_fresh = false;
    d->quat_fresh = false;
}

static adcs_status_t rx_gyro(drv_asb_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_counters_t *c = &d->board.cnt;
    struct adcs_icd_asb_gyro_t s;
    uint8_t again[8];

    if (f->dlc != ADCS_ICD_ASB_GYRO_LENGTH) {
        return drv_reject(c, DRV_REJ_DLC);
    }
    (void)adcs_icd_asb_gyro_unpack(&s, f->data, f->dlc);
    (void)adcs_icd_asb_gyro_pack(again, &s, sizeof(again));
    const bool in_range = adcs_icd_asb_gyro_asb_gyro_x_is_in_range(s.asb_gyro_x) &&
                          adcs_icd_asb_gyro_asb_gyro_y_is_in_range(s.asb_gyro_y) &&
                          adcs_icd_asb_gyro_asb_gyro_z_is_in_range(s.asb_gyro_z) &&
                          adcs_icd_asb_gyro_asb_gyro_sync_counter_is_in_range(s.asb_gyro_sync_counter) &&
                          memcmp(again, f->data, sizeof(again)) == 0;
    const drv_meas_t m = {in_range, s.asb_gyro_sync_counter, s.asb_gyro_counter,
                          s.asb_gyro_valid != 0u};
    const adcs_status_t st = drv_meas_admit(c, &d->gyro_seq, m, sync_counter, d->gyro_fresh);
    if (st != ADCS_OK) {
        return st;
    }
    d->gyro.w_bi_g_urad_s[0] = (int32_t)s.asb_gyro_x * DRV_GYRO_URAD_S_PER_LSB;
    d->gyro.w_bi_g_urad_s[1] = (int32_t)s.asb_gyro_y * DRV_GYRO_URAD_S_PER_LSB;
    d->gyro.w_bi_g_urad_s[2] = (int32_t)s.asb_gyro_z * DRV_GYRO_URAD_S_PER_LSB;
    d->gyro.sync_counter = s.asb_gyro_sync_counter;
    d->gyro.saturated = s.asb_gyro_saturated != 0u;
    d->gyro.t_us = f->t_us;
    d->gyro_fresh = true;
    if (d->gyro.saturated) {
        drv_count_flagged(c);
    }
    drv_count_accept(c);
    return ADCS_OK;
}

static adcs_status_t rx_quat(drv_asb_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_counters_t *c = &d->board.cnt;
    struct adcs_icd_asb_quat_t s;
    uint8_t again[8];

    if (f->dlc != ADCS_ICD_ASB_QUAT_LENGTH) {
        return drv_reject(c, DRV_REJ_DLC);
    }
    (void)adcs_icd_asb_quat_unpack(&s, f->data, f->dlc);
    (void)adcs_icd_asb_quat_pack(again, &s, sizeof(again));
    /* Vector part in Q1.30 (raw is Q0.15). |q|^2 in Q2.60 must not exceed 1: the scalar
     * part sqrt(1 - |q|^2) would be the square root of a negative number (NaN in a floating
     * point decoder). */
    const int32_t v[3] = {(int32_t)s.asb_quat_q1 * (1 << DRV_QUAT_LSB_SHIFT),
                          (int32_t)s.asb_quat_q2 * (1 << DRV_QUAT_LSB_SHIFT),
                          (int32_t)s.asb_quat_q3 * (1 << DRV_QUAT_LSB_SHIFT)};
    const uint64_t one_q60 = (uint64_t)1 << (2 * FX_QUAT_FRAC);
    uint64_t n2 = 0u;
    for (uint32_t k = 0u; k < 3u; k++) {
        n2 += (uint64_t)((int64_t)v[k] * (int64_t)v[k]);
    }
    const bool in_range = adcs_icd_asb_quat_asb_quat_q1_is_in_range(s.asb_quat_q1) &&
                          adcs_icd_asb_quat_asb_quat_q2_is_in_range(s.asb_quat_q2) &&
                          adcs_icd_asb_quat_asb_quat_q3_is_in_range(s.asb_quat_q3) &&
                          adcs_icd_asb_quat_asb_quat_sync_counter_is_in_range(s.asb_quat_sync_counter) &&
                          memcmp(again, f->data, sizeof(again)) == 0 && n2 <= one_q60;
    /* The star tracker sends every few cycles, so a counter gap here is missed frames only
     * in the sense of its own sequence, which is what the counter counts. */
    const drv_meas_t m = {in_range, s.asb_quat_sync_counter, s.asb_quat_counter,
                          s.asb_quat_valid != 0u};
    const adcs_status_t st = drv_meas_admit(c, &d->quat_seq, m, sync_counter, d->quat_fresh);
    if (st != ADCS_OK) {
        return st;
    }
    d->quat.q_si[0] = (int32_t)drv_isqrt64(one_q60 - n2);
    d->quat.q_si[1] = v[0];
    d->quat.q_si[2] = v[1];
    d->quat.q_si[3] = v[2];
    d->quat.sync_counter = s.asb_quat_sync_counter;
    d->quat.t_us = f->t_us;
    d->quat_fresh = true;
    drv_count_accept(c);
    return ADCS_OK;
}

adcs_status_t drv_asb_rx(drv_asb_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_count_received(&d->board.cnt);
    if (f->id == ADCS_ICD_ASB_GYRO_FRAME_ID) {
        return rx_gyro(d, f, sync_counter);
    }
    if (f->id == ADCS_ICD_ASB_QUAT_FRAME_ID) {
        return rx_quat(d, f, sync_counter);
    }
    return drv_board_rx(&d->board, f);
}
