/*
 * Attitude knowledge (adcs/know.h), one source for both number systems (adcs/num.h): the
 * propagation loop, the fix, the gate and the bookkeeping; the arithmetic of each system is
 * in the private pair know_fixed.h / know_float.h, the integer part both share is know.c.
 */
#include <string.h>

#include "adcs/counter.h"
#include "adcs/know.h"
#include "adcs/num.h"
#ifdef ADCS_NUM_FIXED
#include "know_fixed.h"
typedef know_fixed_t know_num_t;              /* adcs/know.h */
#define know_num_init know_fixed_init
#define know_num_update know_fixed_update
#else
#include "know_float.h"
typedef know_float_t know_num_t;
#define know_num_init know_float_init
#define know_num_update know_float_update
#endif

void know_num_init(know_num_t *k)
{
    memset(k, 0, sizeof(*k));
    k->c.flag = KNOW_NONE;
}

/* 1. Propagates the estimate from its time to t_us with the last rate, in steps of at most
 * ATT_DT_MAX_US; a gap above KNOW_PROP_MAX_STEPS of them drops it. */
static void propagate(know_num_t *k, uint64_t t_us)
{
    know_common_t *c = &k->c;
    if (!(c->have_q && c->have_w && t_us > c->t_us)) {
        return;
    }
    uint64_t left = t_us - c->t_us;
    if (left > (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US) {
        c->have_q = false;
        adcs_count(&c->cnt.dropped);
        return;
    }
    for (uint32_t n = 0u; n < KNOW_PROP_MAX_STEPS && left > 0u; n++) {
        const uint32_t dt = left > ATT_DT_MAX_US ? ATT_DT_MAX_US : (uint32_t)left;
        num_quat_t q;
        if (num_att_prop_exp(&q, &k->q_bi, &k->w_bi_b_rad_s, dt) == ADCS_OK) {
            k->q_bi = q;
        } else {
            adcs_count(&c->cnt.prop_errors);
        }
        left -= dt;
    }
    c->prop_since_fix = true;
}

/* 3. A fix q_fix at t_us after a propagated estimate: its innovation d = q_fix q_est^-1
 * (quat_comp, eq. 3.33) feeds the bias filter below the gate; above the gate and 3 x the
 * uncertainty the fix is rejected. Returns whether the fix is taken. */
static bool innovation(know_num_t *k, const know_params_t *p, uint64_t t_us,
                       const num_quat_t *q_fix, bool use)
{
    know_common_t *c = &k->c;
    const uint64_t T = t_us - c->fix_t_us;
    if (!(c->have_q && c->prop_since_fix && T > 0u &&
          (!use || T <= (uint64_t)KNOW_PROP_MAX_STEPS * ATT_DT_MAX_US))) {
        return use; /* monitored: judged against the propagation however long the bridge */
    }
    num_quat_t q_inv, d;
    adcs_status_t st = num_quat_conj(&q_inv, &k->q_bi);
    if (st == ADCS_OK || st == ADCS_E_SATURATED) {
        const adcs_status_t sc = num_quat_comp(&d, q_fix, &q_inv);
        st = sc != ADCS_OK ? sc : st;
    }
    if (st != ADCS_OK) {
        adcs_count(&c->cnt.math_errors);
        if (st != ADCS_E_SATURATED) {
            return true; /* no innovation: the fix is taken, the bias kept */
        }
    }
    if (d.q0 < 0) {
        d = (num_quat_t){-d.q0, -d.q1, -d.q2, -d.q3};
    }
    const know_urad_t ang_urad = know_k_innov_urad(&d);
    c->innov_urad = know_k_urad_u32(ang_urad);
    adcs_count(&c->innovations);
    if (!use) {
        return false; /* monitored only (fault management excluded the tracker) */
    }
    if (know_k_above(ang_urad, p->gate_urad, 1u)) {
        adcs_count(&c->cnt.gated);
        if (know_k_above(ang_urad, know_common_unc(c, p, t_us), 3u)) {
            adcs_count(&c->cnt.rejected_fixes);
            return false;
        }
        return true;
    }
    know_k_bias_step(&k->bias_rad_s, &d, T, p->bias_shift);
    adcs_count(&c->cnt.bias_updates);
    return true;
}

adcs_status_t know_num_update(know_num_t *k, const know_params_t *p, uint64_t t_us,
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
    propagate(k, t_us);
    c->t_us = t_us;
    /* 2. the rate */
    if (gyro != 0) {
        k->gyro_rad_s = (num_vec3_t){num_rate_from_urad_s(gyro->w_bi_g_urad_s[0]),
                                     num_rate_from_urad_s(gyro->w_bi_g_urad_s[1]),
                                     num_rate_from_urad_s(gyro->w_bi_g_urad_s[2])};
        c->have_w = true;
        c->gyro_t_us = t_us;
    }
    /* 3. the fix, and the bias from its innovation */
    bool take = false;
    if (quat != 0) {
        const num_quat_t q_fix = num_quat_from_q30(quat->q_si);
        take = innovation(k, p, t_us, &q_fix, !c->fix_monitor) && !c->fix_monitor;
        if (take) {
            k->q_bi = q_fix;
            c->have_q = true;
            c->fix_t_us = t_us;
            c->prop_since_fix = false;
        }
    }
    /* the rate used everywhere: gyro less bias, and its low-pass for control */
    k->w_bi_b_rad_s = know_k_sub(&k->gyro_rad_s, &k->bias_rad_s);
    if (gyro != 0) {
        if (!c->have_lp) {
            k->w_lp_rad_s = k->w_bi_b_rad_s;
            c->have_lp = true;
        }
        know_k_lowpass(&k->w_lp_rad_s, &k->w_bi_b_rad_s, p->rate_shift);
    }
    /* 4. uncertainty and flag */
    know_common_flag(c, p, t_us, take);
    return ADCS_OK;
}
