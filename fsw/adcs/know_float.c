/*
 * Attitude knowledge, single precision (adcs/know.h).
 */
#include <math.h>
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
            c->prop_since_fix = true;
        }
    }
    c->t_us = t_us;
    if (gyro != 0) {
        k->gyro_rad_s = (vec3_fl_t){(float)gyro->w_bi_g_urad_s[0] * 1e-6f,
                                    (float)gyro->w_bi_g_urad_s[1] * 1e-6f,
                                    (float)gyro->w_bi_g_urad_s[2] * 1e-6f};
        c->have_w = true;
        c->gyro_t_us = t_us;
    }
    bool take = quat != 0;
    if (quat != 0) {
        const float s = 1.0f / 1073741824.0f; /* Q1.30 */
        const quat_fl_t q_fix = {(float)quat->q_si[0] * s, (float)quat->q_si[1] * s,
                                 (float)quat->q_si[2] * s, (float)quat->q_si[3] * s};
        const uint64_t T = t_us - c->fix_t_us;
        if (c->have_q && c->prop_since_fix && T > 0u && T <= (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US) {
            quat_fl_t q_inv, d;
            (void)fl_quat_conj(&q_inv, &k->q_bi);
            (void)fl_quat_comp(&d, &q_fix, &q_inv);
            if (d.q0 < 0.0f) {
                d = (quat_fl_t){-d.q0, -d.q1, -d.q2, -d.q3};
            }
            const float ax = fabsf(d.q1), ay = fabsf(d.q2), az = fabsf(d.q3);
            const float amax = fmaxf(ax, fmaxf(ay, az));
            const float ang_urad = 2.0f * amax * 1e6f;
            if (ang_urad > (float)p->gate_urad) {
                c->cnt.gated++;
                if (ang_urad > 3.0f * (float)know_common_unc(c, p, t_us)) {
                    c->cnt.rejected_fixes++;
                    take = false;
                }
            } else {
                const float g = 2.0f / ((float)T * 1e-6f) / (float)(1u << p->bias_shift);
                k->bias_rad_s.x -= g * d.q1;
                k->bias_rad_s.y -= g * d.q2;
                k->bias_rad_s.z -= g * d.q3;
                c->cnt.bias_updates++;
            }
        }
        if (take) {
            k->q_bi = q_fix;
            c->have_q = true;
            c->fix_t_us = t_us;
            c->prop_since_fix = false;
        }
    }
    k->w_bi_b_rad_s = (vec3_fl_t){k->gyro_rad_s.x - k->bias_rad_s.x, k->gyro_rad_s.y - k->bias_rad_s.y,
                                  k->gyro_rad_s.z - k->bias_rad_s.z};
    if (gyro != 0) {
        if (!c->have_lp) {
            k->w_lp_rad_s = k->w_bi_b_rad_s;
            c->have_lp = true;
        }
        const float g = 1.0f / (float)(1u << p->rate_shift);
        k->w_lp_rad_s.x += (k->w_bi_b_rad_s.x - k->w_lp_rad_s.x) * g;
        k->w_lp_rad_s.y += (k->w_bi_b_rad_s.y - k->w_lp_rad_s.y) * g;
        k->w_lp_rad_s.z += (k->w_bi_b_rad_s.z - k->w_lp_rad_s.z) * g;
    }
    know_common_flag(c, p, t_us, take);
    return ADCS_OK;
}
