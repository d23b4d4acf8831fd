/*
 * Attitude knowledge, single precision (adcs/know.h).
 */
#include <string.h>

#include "adcs/att.h"
#include "adcs/know.h"

void know_float_init(know_float_t *k)
{
    memset(k, 0, sizeof(*k));
    k->c.flag = KNOW_NONE;
}

adcs_status_t know_float_update(know_float_t *k, const know_params_t *p, uint64_t t_us,
                                const drv_gyro_sample_t *gyro, const drv_quat_sample_t *quat)
{
    if (k == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (know_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    know_common_t *c = &k->c;
    if (c->have_q && c->have_w && t_us > c->t_us) {
        uint64_t left = t_us - c->t_us;
        if (left > (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US) {
            c->have_q = false;
            c->cnt.dropped++;
        } else {
            for (uint32_t n = 0u; n < KNOW_PROP_MAX_STEPS && left > 0u; n++) {
                const uint32_t dt = left > ATT_DT_MAX_US ? ATT_DT_MAX_US : (uint32_t)left;
                quat_fl_t q;
                if (fl_att_prop_exp(&q, &k->q_bi, &k->w_bi_b_rad_s, dt) == ADCS_OK) {
                    k->q_bi = q;
                } else {
                    c->cnt.prop_errors++;
                }
                left -= dt;
            }
        }
    }
    c->t_us = t_us;
    if (gyro != 0) {
        k->w_bi_b_rad_s = (vec3_fl_t){(float)gyro->w_bi_g_urad_s[0] * 1e-6f,
                                      (float)gyro->w_bi_g_urad_s[1] * 1e-6f,
                                      (float)gyro->w_bi_g_urad_s[2] * 1e-6f};
        c->have_w = true;
        c->gyro_t_us = t_us;
    }
    if (quat != 0) {
        const float s = 1.0f / 1073741824.0f; /* Q1.30 */
        k->q_bi = (quat_fl_t){(float)quat->q_si[0] * s, (float)quat->q_si[1] * s,
                              (float)quat->q_si[2] * s, (float)quat->q_si[3] * s};
        c->have_q = true;
        c->fix_t_us = t_us;
    }
    know_common_flag(c, p, t_us, quat != 0);
    return ADCS_OK;
}
