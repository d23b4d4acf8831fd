/*
 * Magnetometer board driver: MAG_MEAS (0x182) plus the common board frames.
 * Integer-only: the field comes out in nT exactly (raw * 2 nT).
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"

void drv_mag_init(drv_mag_t *d)
{
    memset(d, 0, sizeof(*d));
    drv_board_init(&d->board, DRV_NODE_MAG);
}

void drv_mag_new_cycle(drv_mag_t *d)
{
    d->fresh = false;
}

static bool meas_in_range(const struct adcs_icd_mag_meas_t *s)
{
    return adcs_icd_mag_meas_mag_meas_x_is_in_range(s->mag_meas_x) &&
           adcs_icd_mag_meas_mag_meas_y_is_in_range(s->mag_meas_y) &&
           adcs_icd_mag_meas_mag_meas_z_is_in_range(s->mag_meas_z) &&
           adcs_icd_mag_meas_mag_meas_sync_counter_is_in_range(s->mag_meas_sync_counter);
}

adcs_status_t drv_mag_rx(drv_mag_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_counters_t *c = &d->board.cnt;
    struct adcs_icd_mag_meas_t s;
    uint8_t again[8];

    drv_count_received(c);
    if (f->id != ADCS_ICD_MAG_MEAS_FRAME_ID) {
        return drv_board_rx(&d->board, f);
    }
    if (f->dlc != ADCS_ICD_MAG_MEAS_LENGTH) {
        return drv_reject(c, DRV_REJ_DLC);
    }
    (void)adcs_icd_mag_meas_unpack(&s, f->data, f->dlc);
    (void)adcs_icd_mag_meas_pack(again, &s, sizeof(again));
    const drv_meas_t m = {meas_in_range(&s) && memcmp(again, f->data, sizeof(again)) == 0,
                          s.mag_meas_sync_counter, s.mag_meas_counter, s.mag_meas_valid != 0u};
    const adcs_status_t st = drv_meas_admit(c, &d->meas_seq, m, sync_counter, d->fresh);
    if (st != ADCS_OK) {
        return st;
    }
    d->sample.b_s_nT[0] = (int32_t)s.mag_meas_x * DRV_MAG_NT_PER_LSB;
    d->sample.b_s_nT[1] = (int32_t)s.mag_meas_y * DRV_MAG_NT_PER_LSB;
    d->sample.b_s_nT[2] = (int32_t)s.mag_meas_z * DRV_MAG_NT_PER_LSB;
    d->sample.sync_counter = s.mag_meas_sync_counter;
    d->sample.coils_active = s.mag_meas_coils_active != 0u;
    d->sample.saturated = s.mag_meas_saturated != 0u;
    d->sample.t_us = f->t_us;
    d->fresh = true;
    if (d->sample.coils_active || d->sample.saturated) {
        drv_count_flagged(c);
    }
    drv_count_accept(c);
    return ADCS_OK;
}
