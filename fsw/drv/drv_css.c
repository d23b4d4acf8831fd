/*
 * Coarse sun sensor board driver: CSS_MEAS (0x185) plus the common board frames, and the
 * calibration table shared by both sun-vector builds. Integer-only (adcs/drv_css.h).
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv_css.h"
#include "adcs/od_gen.h"
#include "adcs/qformat.h"

/* one gain range for every photodiode (0x2830:20-25) */
_Static_assert(OD_MIN_CSS_GAIN1_UA == OD_MIN_CSS_GAIN0_UA &&
                   OD_MIN_CSS_GAIN2_UA == OD_MIN_CSS_GAIN0_UA && OD_MIN_CSS_GAIN3_UA == OD_MIN_CSS_GAIN0_UA &&
                   OD_MIN_CSS_GAIN4_UA == OD_MIN_CSS_GAIN0_UA && OD_MIN_CSS_GAIN5_UA == OD_MIN_CSS_GAIN0_UA,
               "the photodiodes' gains share one range (min)");
_Static_assert(OD_MAX_CSS_GAIN1_UA == OD_MAX_CSS_GAIN0_UA &&
                   OD_MAX_CSS_GAIN2_UA == OD_MAX_CSS_GAIN0_UA && OD_MAX_CSS_GAIN3_UA == OD_MAX_CSS_GAIN0_UA &&
                   OD_MAX_CSS_GAIN4_UA == OD_MAX_CSS_GAIN0_UA && OD_MAX_CSS_GAIN5_UA == OD_MAX_CSS_GAIN0_UA,
               "the photodiodes' gains share one range (max)");

/* The dictionary's defaults (0x2830, adcs_od.toml): six photodiodes on the body axes. */
const css_params_t css_params_default = {OD_INIT_CSS};


adcs_status_t css_params_validate(const css_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    /* each field in its object's range (0x2830, adcs_od.toml); below, each fitted sensor's
     * boresight a unit vector */
    if (p->n_sensors < OD_MIN_CSS_N || p->n_sensors > DRV_CSS_MAX ||
        p->dark_uA < OD_MIN_CSS_DARK_UA || p->dark_uA > OD_MAX_CSS_DARK_UA ||
        p->lit_min_uA < OD_MIN_CSS_LIT_MIN_UA || p->lit_min_uA > OD_MAX_CSS_LIT_MIN_UA ||
        p->det_min_q30 < OD_MIN_CSS_DET_MIN_Q30 ||
        p->det_min_q30 > OD_MAX_CSS_DET_MIN_Q30) {
        return ADCS_E_PARAM;
    }
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        int64_t n2 = 0;
        for (uint32_t i = 0u; i < 3u; i++) {
            n2 += (int64_t)p->normal_b_q30[k][i] * p->normal_b_q30[k][i];
        }
        /* |n|^2 within 2^-9 of 1 (|n| within about 2^-10) */
        const int64_t one = (int64_t)1 << 60, tol = (int64_t)1 << 51;
        if (n2 < one - tol || n2 > one + tol || p->gain_uA[k] < OD_MIN_CSS_GAIN0_UA ||
            p->gain_uA[k] > OD_MAX_CSS_GAIN0_UA) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

void drv_css_init(drv_css_t *d)
{
    memset(d, 0, sizeof(*d));
    drv_board_init(&d->board, DRV_NODE_CSS);
}

void drv_css_new_cycle(drv_css_t *d)
{
    d->fresh = false;
}

adcs_status_t drv_css_rx(drv_css_t *d, const adcs_can_frame_t *f, uint8_t sync_counter)
{
    drv_counters_t *c = &d->board.cnt;
    struct adcs_icd_css_meas_t s;
    uint8_t again[8];

    drv_count_received(c);
    if (f->id != ADCS_ICD_CSS_MEAS_FRAME_ID) {
        return drv_board_rx(&d->board, f);
    }
    if (f->dlc != ADCS_ICD_CSS_MEAS_LENGTH) {
        return drv_reject(c, DRV_REJ_DLC);
    }
    (void)adcs_icd_css_meas_unpack(&s, f->data, f->dlc);
    (void)adcs_icd_css_meas_pack(again, &s, sizeof(again));
    /* The channels span their whole 8 bits (0 .. 255 is 0 .. 1020 uA): only the SYNC echo has
     * a range to check, and the re-pack catches bits outside every signal. */
    const drv_meas_t m = {
        adcs_icd_css_meas_css_meas_sync_counter_is_in_range(s.css_meas_sync_counter) &&
            memcmp(again, f->data, sizeof(again)) == 0,
        s.css_meas_sync_counter, s.css_meas_counter, s.css_meas_valid != 0u};
    const adcs_status_t st = drv_meas_admit(c, &d->meas_seq, m, sync_counter, d->fresh);
    if (st != ADCS_OK) {
        return st;
    }
    const uint8_t raw[DRV_CSS_MAX] = {s.css_meas_c0, s.css_meas_c1, s.css_meas_c2,
                                      s.css_meas_c3, s.css_meas_c4, s.css_meas_c5};
    for (uint32_t k = 0u; k < DRV_CSS_MAX; k++) {
        d->sample.i_uA[k] = (int32_t)raw[k] * DRV_CSS_UA_PER_LSB;
    }
    d->sample.sync_counter = s.css_meas_sync_counter;
    d->sample.saturated = s.css_meas_saturated != 0u;
    d->sample.t_us = f->t_us;
    d->fresh = true;
    if (d->sample.saturated) {
        drv_count_flagged(c);
    }
    drv_count_accept(c);
    return ADCS_OK;
}
