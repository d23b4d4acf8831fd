/*
 * Attitude knowledge, fixed point (adcs/know.h).
 */
#include <string.h>

#include "adcs/att.h"
#include "adcs/know.h"
#include "adcs/qformat.h"

void know_fixed_init(know_fixed_t *k)
{
    memset(k, 0, sizeof(*k));
    k->c.flag = KNOW_NONE;
}

/* [urad/s] -> [rad/s, Q3.28]: x 2^28 / 10^6, rounded (|w| < 2^31 urad/s: product < 2^59). */
static int32_t urad_to_q28(int32_t v)
{
    const int64_t p = (int64_t)v * ((int64_t)1 << FX_RATE_FRAC);
    return (int32_t)((p + (p >= 0 ? 500000 : -500000)) / 1000000);
}

adcs_status_t know_fixed_update(know_fixed_t *k, const know_params_t *p, uint64_t t_us,
                                const drv_gyro_sample_t *gyro, const drv_quat_sample_t *quat)
{
    if (k == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (know_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    know_common_t *c = &k->c;
    /* 1. propagate with the last rate */
    if (c->have_q && c->have_w && t_us > c->t_us) {
        uint64_t left = t_us - c->t_us;
        if (left > (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US) {
            c->have_q = false;
            c->cnt.dropped++;
        } else {
            for (uint32_t n = 0u; n < KNOW_PROP_MAX_STEPS && left > 0u; n++) {
                const uint32_t dt = left > ATT_DT_MAX_US ? ATT_DT_MAX_US : (uint32_t)left;
                quat_fx_t q;
                if (fx_att_prop_exp(&q, &k->q_bi, &k->w_bi_b_rad_s, dt) == ADCS_OK) {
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
    /* 2. the rate */
    if (gyro != 0) {
        k->gyro_rad_s = (vec3_fx_t){urad_to_q28(gyro->w_bi_g_urad_s[0]),
                                    urad_to_q28(gyro->w_bi_g_urad_s[1]),
                                    urad_to_q28(gyro->w_bi_g_urad_s[2])};
        c->have_w = true;
        c->gyro_t_us = t_us;
    }
    /* 3. the fix (Q1.30 already), and the bias from its innovation */
    bool take = quat != 0;
    if (quat != 0) {
        const quat_fx_t q_fix = {quat->q_si[0], quat->q_si[1], quat->q_si[2], quat->q_si[3]};
        const uint64_t T = t_us - c->fix_t_us;
        if (c->have_q && c->prop_since_fix && T > 0u && T <= (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US) {
            quat_fx_t q_inv, d;
            (void)fx_quat_conj(&q_inv, &k->q_bi);
            (void)fx_quat_comp(&d, &q_fix, &q_inv);
            if (d.q0 < 0) {
                d = (quat_fx_t){-d.q0, -d.q1, -d.q2, -d.q3};
            }
            /* |2 vec(d)| [urad] = 2 |d| 1e6 / 2^30 */
            const int64_t ax = d.q1 < 0 ? -(int64_t)d.q1 : d.q1, ay = d.q2 < 0 ? -(int64_t)d.q2 : d.q2,
                          az = d.q3 < 0 ? -(int64_t)d.q3 : d.q3;
            const int64_t amax = ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az);
            const int64_t ang_urad = (2 * amax * 1000000) >> 30;
            if (ang_urad > (int64_t)p->gate_urad) {
                c->cnt.gated++;
                if (ang_urad > 3 * (int64_t)know_common_unc(c, p, t_us)) {
                    c->cnt.rejected_fixes++;
                    take = false;
                }
            } else {
                /* (W - W^) [Q28] = 2 d [Q30] 1e6 / T_us / 4 = d 5e5 / T */
                const int32_t dv[3] = {d.q1, d.q2, d.q3};
                int32_t *b[3] = {&k->bias_rad_s.x, &k->bias_rad_s.y, &k->bias_rad_s.z};
                for (int i = 0; i < 3; i++) {
                    const int64_t e = ((int64_t)dv[i] * 500000) / (int64_t)T;
                    *b[i] -= (int32_t)(e >> p->bias_shift);
                }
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
    k->w_bi_b_rad_s = (vec3_fx_t){k->gyro_rad_s.x - k->bias_rad_s.x, k->gyro_rad_s.y - k->bias_rad_s.y,
                                  k->gyro_rad_s.z - k->bias_rad_s.z};
    if (gyro != 0) {
        if (!c->have_lp) {
            k->w_lp_rad_s = k->w_bi_b_rad_s;
            c->have_lp = true;
        }
        /* arithmetic shift of the difference: |w| < 8 rad/s, no overflow */
        k->w_lp_rad_s.x += (k->w_bi_b_rad_s.x - k->w_lp_rad_s.x) >> p->rate_shift;
        k->w_lp_rad_s.y += (k->w_bi_b_rad_s.y - k->w_lp_rad_s.y) >> p->rate_shift;
        k->w_lp_rad_s.z += (k->w_bi_b_rad_s.z - k->w_lp_rad_s.z) >> p->rate_shift;
    }
    know_common_flag(c, p, t_us, take);
    return ADCS_OK;
}
