/*
 * MEKF (adcs/mekf.h), one source for both number systems: square-root covariance, Potter's
 * scalar update, Householder triangularisation for the process noise. The formats and the
 * arithmetic of each system (the Potter update, the reflection, the reset among them) are in
 * the private pair mekf_fixed.h / mekf_float.h; the parameters, flags and NIS watch in mekf.c.
 */
#include <stdbool.h>
#include <string.h>

#include "adcs/mekf.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "mekf_fixed.h"
#define mekf_num_init mekf_fixed_init /* adcs/mekf.h */
#define mekf_num_init_attitude mekf_fixed_init_attitude
#define mekf_num_propagate mekf_fixed_propagate
#define mekf_num_update mekf_fixed_update
#define mekf_num_sigmas mekf_fixed_sigmas
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "mekf_float.h"
#define mekf_num_init mekf_float_init
#define mekf_num_init_attitude mekf_float_init_attitude
#define mekf_num_propagate mekf_float_propagate
#define mekf_num_update mekf_float_update
#define mekf_num_sigmas mekf_float_sigmas
#else
#error "mekf_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

#define N MEKF_N

void mekf_num_init(mekf_state_t *k)
{
    memset(k, 0, sizeof(*k));
    k->q_bi.q0 = MEKF_K_ONE;
}

/* Every standard deviation, the row norms of S (six square roots): into the common part. */
static void sigmas(mekf_state_t *k)
{
    k->c.att_sigma_max_urad = 0u;
    for (uint32_t i = 0u; i < N; i++) {
        const num_wide_t sd = mekf_k_sqrt(mekf_k_row2(k->s[i]));
        if (i < 3u) {
            k->c.att_sigma_urad[i] = mekf_k_urad(sd);
            if (k->c.att_sigma_urad[i] > k->c.att_sigma_max_urad) {
                k->c.att_sigma_max_urad = k->c.att_sigma_urad[i];
            }
        } else {
            k->c.bias_sigma_nrad_s[i - 3u] = mekf_k_nrad_s(sd);
        }
    }
}

/* The largest attitude standard deviation only (one square root). */
static void sigma_max(mekf_state_t *k)
{
    num_wide_t big = 0;
    for (uint32_t i = 0u; i < 3u; i++) {
        const num_wide_t s2 = mekf_k_row2(k->s[i]);
        big = s2 > big ? s2 : big;
    }
    k->c.att_sigma_max_urad = mekf_k_urad(mekf_k_sqrt(big));
}

adcs_status_t mekf_num_init_attitude(mekf_state_t *k, const mekf_params_t *p,
                                     const num_quat_t *q_bi, const num_vec3_t *bias_rad_s)
{
    if (k == 0 || p == 0 || q_bi == 0 || bias_rad_s == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (!num_vec3_finite(bias_rad_s)) {
        return ADCS_E_NAN;
    }
    num_quat_t q;
    const adcs_status_t st = num_quat_normalize(&q, q_bi);
    if (st != ADCS_OK) {
        return st;
    }
    k->q_bi = q;
    mekf_k_set_bias(k, bias_rad_s);
    /* S = diag(att0, bias0 T_B) */
    memset(k->s, 0, sizeof(k->s));
    const num_t a0 = mekf_k_att0(p), b0 = mekf_k_bias0(p);
    for (uint32_t i = 0u; i < 3u; i++) {
        k->s[i][i] = a0;
        k->s[i + 3u][i + 3u] = b0;
    }
    mekf_common_reset(&k->c);
    sigmas(k);
    return ADCS_OK;
}

/* S <- lower-triangular L with L L^T = S S^T + Q, Q per axis the Cholesky factor of the 2x2
 * block over t_us (adcs/mekf.h). Householder reflections on the rows of [S | sqrt(Q)]. */
static void fold_q(mekf_state_t *k, const mekf_params_t *p, uint64_t t_us)
{
    num_t a, c, d;
    mekf_k_noise(p, t_us, &a, &c, &d);
    num_t m[N][2 * N];
    for (uint32_t i = 0u; i < N; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            m[i][j] = k->s[i][j];
            m[i][N + j] = 0;
        }
    }
    for (uint32_t i = 0u; i < 3u; i++) {
        m[i][N + i] = a;
        m[i + 3u][N + i] = c;
        m[i + 3u][N + 3u + i] = d;
    }
    for (uint32_t i = 0u; i < N; i++) {
        num_wide_t s2 = 0;
        for (uint32_t j = i; j < 2u * N; j++) {
            s2 = num_mac(s2, m[i][j], m[i][j]);
        }
        mekf_k_row_clip(k, m[i], i, &s2);
        const num_wide_t sig = mekf_k_sqrt(s2);
        if (sig <= 0) {
            continue;
        }
        mekf_k_reflect(k, m, i, sig);
    }
    for (uint32_t i = 0u; i < N; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            k->s[i][j] = j <= i ? m[i][j] : 0;
        }
    }
    k->c.cnt.q_folds++;
    if (MEKF_K_SIGMA_MAX_AT_FOLD) {
        sigma_max(k);
    }
}

/* One step: the attitude by fsw/num with w^ = w_meas - b^, then S <- Phi S with
 * Phi = [Phi_11 Phi_12; 0 E] (the bias rows unchanged), the process noise when due. */
static adcs_status_t prop_step(mekf_state_t *k, const mekf_params_t *p, const num_vec3_t *w_meas,
                               uint32_t dt_us)
{
    bool sat = false;
    const num_vec3_t w = mekf_k_rate(k, w_meas, &sat);
    num_quat_t q;
    const adcs_status_t st = num_att_prop_exp(&q, &k->q_bi, &w, dt_us);
    if (!mekf_k_usable(st)) {
        k->c.cnt.prop_errors++;
        return st;
    }
    k->q_bi = q;
    k->w_bi_b_rad_s = w;
    num_t f11[3][3], f12[3][3];
    mekf_k_phi(k, &w, dt_us, f11, f12);
    num_t top[3][N];
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            num_wide_t acc = 0;
            for (uint32_t l = 0u; l < 3u; l++) {
                acc = mekf_k_mac2(acc, f11[i][l], k->s[l][j], f12[i][l], k->s[3u + l][j]);
            }
            top[i][j] = mekf_k_narrow(k, acc);
        }
    }
    memcpy(k->s, top, sizeof(top));
    k->c.fold_us += dt_us;
    if (k->c.fold_us >= p->q_period_us) {
        fold_q(k, p, k->c.fold_us);
        k->c.fold_us = 0u;
    }
    k->c.cnt.propagations++;
    if (sat || st == ADCS_E_SATURATED) {
        k->c.cnt.saturations++;
    }
    return ADCS_OK;
}

adcs_status_t mekf_num_propagate(mekf_state_t *k, const mekf_params_t *p,
                                 const num_vec3_t *w_meas_rad_s, uint32_t dt_us)
{
    if (k == 0 || p == 0 || w_meas_rad_s == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (k->c.flag == MEKF_NONE) {
        return ADCS_E_STATE;
    }
    if (!num_vec3_finite(w_meas_rad_s)) {
        k->c.cnt.prop_errors++;
        return ADCS_E_NAN;
    }
    if (dt_us == 0u || dt_us > MEKF_PROP_MAX_STEPS * MEKF_DT_MAX_US) {
        k->c.cnt.prop_errors++;
        return ADCS_E_RANGE;
    }
    uint32_t left = dt_us;
    for (uint32_t n = 0u; n < MEKF_PROP_MAX_STEPS && left > 0u; n++) {
        const uint32_t step = left > MEKF_DT_MAX_US ? MEKF_DT_MAX_US : left;
        const adcs_status_t st = prop_step(k, p, w_meas_rad_s, step);
        if (st != ADCS_OK) {
            return st;
        }
        left -= step;
    }
    if (MEKF_K_SIGMAS_EACH_STEP) {
        sigmas(k);
    }
    mekf_common_flag(&k->c, p);
    return ADCS_OK;
}

adcs_status_t mekf_num_update(mekf_state_t *k, const mekf_params_t *p, mekf_meas_t kind,
                              const num_vec3_t *m_b, const num_vec3_t *r_i, uint32_t sigma_urad)
{
    if (k == 0 || p == 0 || m_b == 0 || r_i == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK || (unsigned)kind >= MEKF_MEAS_N) {
        return ADCS_E_PARAM;
    }
    if (k->c.flag == MEKF_NONE) {
        return ADCS_E_STATE;
    }
    if (sigma_urad < 10u || sigma_urad > 1000000u) {
        k->c.cnt.rejected[kind]++;
        return ADCS_E_RANGE;
    }
    num_vec3_t m, r, b;
    adcs_status_t st = mekf_k_unit(&m, m_b);
    if (st == ADCS_OK) {
        st = mekf_k_unit(&r, r_i);
    }
    if (st == ADCS_OK) {
        st = mekf_k_rotate(&b, &k->q_bi, &r);
    }
    if (!mekf_k_usable(st)) {
        k->c.cnt.rejected[kind]++;
        return st;
    }
    /* e1 = b x a / |b x a| with a the axis least aligned with b, e2 = b x e1 */
    const num_t ax = mekf_k_abs(b.x), ay = mekf_k_abs(b.y), az = mekf_k_abs(b.z);
    num_vec3_t a = {0, 0, 0}, e1, e2;
    if (ax <= ay && ax <= az) {
        a.x = MEKF_K_ONE;
    } else if (ay <= az) {
        a.y = MEKF_K_ONE;
    } else {
        a.z = MEKF_K_ONE;
    }
    num_unit_cross(&e1, &b, &a);
    if (!mekf_k_unit_e1(&e1)) {
        k->c.cnt.rejected[kind]++;
        return ADCS_E_ZERO_NORM;
    }
    num_unit_cross(&e2, &b, &e1);
    /* two scalar measurements z = e . m with h = (u, 0): u1 = -e2, u2 = e1 */
    const num_t z1 = num_unit_dot(&e1, &m), z2 = num_unit_dot(&e2, &m);
    const num_t u1[3] = {-e2.x, -e2.y, -e2.z}, u2[3] = {e1.x, e1.y, e1.z};
    num_wide_t sig, rr;
    mekf_k_meas_noise(sigma_urad, &sig, &rr);
    num_t s[N][N];
    num_wide_t dx[N] = {0};
    memcpy(s, k->s, sizeof(s));
    num_wide_t eta1, eta2;
    (void)mekf_k_potter(s, dx, u1, z1, rr, sig, &eta1);
    (void)mekf_k_potter(s, dx, u2, z2, rr, sig, &eta2);
    const uint32_t nis_q16 = mekf_k_nis_q16(eta1, eta2);
    const bool apply = nis_q16 <= p->gate_nis_q16;
    if (apply) {
        memcpy(k->s, s, sizeof(s));
        mekf_k_reset(k, dx);
        if (MEKF_K_SIGMAS_EACH_STEP) {
            sigmas(k);
        }
    }
    mekf_common_vector(&k->c, p, kind, nis_q16, apply);
    return apply ? ADCS_OK : ADCS_E_FLAG;
}

void mekf_num_sigmas(mekf_state_t *k)
{
    if (k != 0) {
        sigmas(k);
    }
}
