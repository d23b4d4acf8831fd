/*
 * B-dot detumbling, fixed point (no float, no libm). Laws and status: adcs/bdot.h.
 *
 * Formats: field Q19.12 nT, dB/dt Q19.12 nT/s, rate Q3.28 rad/s, dipole Q7.24 A m^2. The gain
 * factor f = k / |B|^2 [A m^2 per nT/s] is formed once per step in Q32 (int64) from k_nNms and
 * |B|^2 in whole nT^2: m [Q24] = f [Q32] * dBdt [Q12] >> (32 + 12 - 24).
 */
#include "adcs/bdot.h"

#include <stddef.h>

#include "adcs/fxmath.h"
#include "adcs/qformat.h"
#include "ctrl_sat_fixed.h"

#define F_FRAC 32 /* f = k/|B|^2 [A m^2 / (nT/s)] in int64, clamped to |f| <= 2^31 LSB (0.5) */

adcs_status_t bdot_fixed_params_validate(const bdot_fixed_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (p->law != BDOT_LAW_DERIV && p->law != BDOT_LAW_BANG && p->law != BDOT_LAW_BCROSS) {
        return ADCS_E_PARAM;
    }
    if (p->sat != CTRL_SAT_PER_AXIS && p->sat != CTRL_SAT_SCALE) {
        return ADCS_E_PARAM;
    }
    if (p->k_nNms > (1u << 30)) {
        return ADCS_E_PARAM;
    }
    if (p->tau_us > 100000000u) {
        return ADCS_E_PARAM;
    }
    int32_t lim[3];
    ctrl_fx_get(lim, &p->m_max_Am2);
    for (int i = 0; i < 3; i++) {
        if (lim[i] <= 0 || lim[i] > 100 * FX_ONE(FX_DIPOLE_FRAC)) {
            return ADCS_E_PARAM;
        }
    }
    if (p->b_min_nT < 100 || p->b_min_nT > 20000) {
        return ADCS_E_PARAM;
    }
    if (p->deadband_nT_s < 0 || p->deadband_nT_s > 10000 * FX_ONE(FX_FIELD_RATE_FRAC)) {
        return ADCS_E_PARAM;
    }
    if (p->dt_max_us < 1000u || p->dt_max_us > 60000000u) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void bdot_fixed_init(bdot_fixed_state_t *s)
{
    if (s == NULL) {
        return;
    }
    *s = (bdot_fixed_state_t){0};
}

void bdot_fixed_reset(bdot_fixed_state_t *s)
{
    if (s == NULL) {
        return;
    }
    s->n_samples = 0u;
    s->resets++;
}

/* f = k_nNms / |B|^2 in Q32; |B|^2 [nT^2, Q0] >= b_min^2 >= 1e4. */
static int64_t gain_factor_q32(uint32_t k_nNms, uint64_t b2_nT2, bool *sat)
{
    int64_t f = (int64_t)(((uint64_t)k_nNms << F_FRAC) / b2_nT2);
    if (f > INT32_MAX) {
        *sat = true;
        f = INT32_MAX;
    }
    return f;
}

static adcs_status_t step(bdot_fixed_state_t *s, const bdot_fixed_params_t *p,
                          const int32_t b_nT[3], int64_t t_us, const int32_t w_rad_s[3],
                          int32_t m_Am2[3]);

adcs_status_t bdot_fixed_step(bdot_fixed_state_t *s, const bdot_fixed_params_t *p,
                              const vec3_fx_t *b_nT, int64_t t_us, const vec3_fx_t *w_rad_s,
                              vec3_fx_t *m_Am2)
{
    if (s == NULL || p == NULL || b_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (vec3_fx_t){0, 0, 0};
    if (p->law == BDOT_LAW_BCROSS && w_rad_s == NULL) {
        return ADCS_E_NULL;
    }
    int32_t b[3], w[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    ctrl_fx_get(b, b_nT);
    if (w_rad_s != NULL) {
        ctrl_fx_get(w, w_rad_s);
    }
    adcs_status_t st = step(s, p, b, t_us, w, m);
    ctrl_fx_put(m_Am2, m);
    return st;
}

/* The law on arrays; the state's vectors are loaded and stored around it. */
static adcs_status_t step(bdot_fixed_state_t *s, const bdot_fixed_params_t *p,
                          const int32_t b_nT[3], int64_t t_us, const int32_t w_rad_s[3],
                          int32_t m_Am2[3])
{
    int32_t b_prev[3], y[3], lim[3];
    ctrl_fx_get(b_prev, &s->b_prev_nT);
    ctrl_fx_get(y, &s->dbdt_nT_s);
    ctrl_fx_get(lim, &p->m_max_Am2);

    bool sat = false;
    bool have_rate = false;
    int64_t dt_us = t_us - s->t_prev_us;
    if (s->n_samples > 0u && dt_us > 0 && dt_us <= (int64_t)p->dt_max_us) {
        /* a = dt / (tau + dt) in Q1.30 (backward Euler of tau y' = d - y). */
        int64_t a_q30 = (dt_us << FX_UNIT_FRAC) / (dt_us + (int64_t)p->tau_us);
        for (int i = 0; i < 3; i++) {
            /* d [Q12 nT/s] = dB [Q12 nT] * 1e6 / dt [us]; |dB| < 2^32, so the product < 2^52. */
            int64_t db = (int64_t)b_nT[i] - (int64_t)b_prev[i];
            int64_t num = db * 1000000;
            int64_t d = (num >= 0) ? (num + dt_us / 2) / dt_us : -((-num + dt_us / 2) / dt_us);
            int32_t d32 = fx_sat32(d, &sat);
            if (s->n_samples < 2u) {
                y[i] = d32;
            } else {
                int64_t e = (int64_t)d32 - (int64_t)y[i];
                y[i] = fx_sat32((int64_t)y[i] + fx_rshift_round(e * a_q30, FX_UNIT_FRAC), &sat);
            }
        }
        ctrl_fx_put(&s->dbdt_nT_s, y);
        s->n_samples = 2u;
        have_rate = true;
    } else {
        if (s->n_samples > 0u) {
            s->resets++;
        }
        s->n_samples = 1u;
    }
    ctrl_fx_put(&s->b_prev_nT, b_nT);
    s->t_prev_us = t_us;

    /* |B|^2 in whole nT^2: components rounded to Q6, squared (Q12, < 2^52), shifted to Q0. */
    uint64_t b2_q12 = 0u;
    for (int i = 0; i < 3; i++) {
        int64_t c = fx_rshift_round(b_nT[i], FX_FIELD_FRAC - 6u);
        b2_q12 += (uint64_t)(c * c);
    }
    uint64_t b2_nT2 = (b2_q12 + (1u << 11)) >> 12;
    uint64_t bmin2 = (uint64_t)((int64_t)p->b_min_nT * p->b_min_nT);
    if (p->law != BDOT_LAW_BANG && b2_nT2 < bmin2) {
        return ADCS_E_RANGE;
    }

    switch (p->law) {
    case BDOT_LAW_BCROSS: {
        int64_t f = gain_factor_q32(p->k_nNms, b2_nT2, &sat);
        /* (W x B): Q28 * Q12 = Q40, difference in int64 (< 2^63 for |W| < 8, |B| < 2^19),
         * to Q12 FX_RATE_FIELD_FRAC by >> 28. */
        int64_t c[3];
        c[0] = (int64_t)w_rad_s[1] * b_nT[2] - (int64_t)w_rad_s[2] * b_nT[1];
        c[1] = (int64_t)w_rad_s[2] * b_nT[0] - (int64_t)w_rad_s[0] * b_nT[2];
        c[2] = (int64_t)w_rad_s[0] * b_nT[1] - (int64_t)w_rad_s[1] * b_nT[0];
        for (int i = 0; i < 3; i++) {
            int32_t c12 = fx_sat32(ctrl_rshift64(c[i], FX_RATE_FRAC), &sat);
            int64_t m = ctrl_rshift64(f * c12, F_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC);
            m_Am2[i] = fx_sat32(m, &sat);
        }
        break;
    }
    case BDOT_LAW_BANG:
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        for (int i = 0; i < 3; i++) {
            int32_t d = y[i];
            m_Am2[i] = (d > p->deadband_nT_s) ? -lim[i] : (d < -p->deadband_nT_s) ? lim[i] : 0;
        }
        return ADCS_OK;
    case BDOT_LAW_DERIV:
    default: {
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        int64_t f = gain_factor_q32(p->k_nNms, b2_nT2, &sat);
        for (int i = 0; i < 3; i++) {
            /* |f| <= 2^31, |dBdt| <= 2^31: the product fits int64. */
            int64_t m = ctrl_rshift64(-f * y[i],
                                      F_FRAC + FX_FIELD_RATE_FRAC - FX_DIPOLE_FRAC);
            m_Am2[i] = fx_sat32(m, &sat);
        }
        break;
    }
    }
    if (ctrl_sat_fixed(m_Am2, lim, p->sat) || sat) {
        s->saturations++;
        return ADCS_E_SATURATED;
    }
    return ADCS_OK;
}

uint32_t bdot_fixed_dbdt_norm_nT_s(const bdot_fixed_state_t *s)
{
    if (s == NULL || s->n_samples < 2u) {
        return 0u;
    }
    int32_t d[3];
    ctrl_fx_get(d, &s->dbdt_nT_s);
    uint64_t n2 = 0u;
    for (int i = 0; i < 3; i++) {
        int64_t c = fx_rshift_round(d[i], FX_FIELD_RATE_FRAC - 6u); /* Q6 */
        n2 += (uint64_t)(c * c);                                   /* Q12 < 2^52 */
    }
    uint32_t r_q6 = fx_isqrt64(n2);
    return (r_q6 + 32u) >> 6;
}

adcs_status_t bdot_fixed_gain_ag(int32_t n_rad_s, int32_t xi_m_rad, int32_t j_min_kgm2,
                                 uint32_t *k_nNms)
{
    if (k_nNms == NULL) {
        return ADCS_E_NULL;
    }
    /* 0.01 rad/s in Q28 = 2684355. */
    if (n_rad_s <= 0 || n_rad_s > 2684355 || xi_m_rad < 0 || xi_m_rad > FX_PI_Q28 ||
        j_min_kgm2 <= 0) {
        return ADCS_E_RANGE;
    }
    /* k = 2 n (1 + sin xi_m) J_min (Avanzini & Giulietti 2012), ordered so that a 1U body's
     * k ~ 4e-6 N m s keeps 7 digits:
     *   a = n (1 + sin xi_m): Q28 * Q30 = Q58, exact (< 2^53);
     *   b = 2e9 a: Q58 -> Q31 (>> 27), * 2e9 (< 2^57), -> Q11 (>> 20): b < 4e7, b [Q11] < 2^47;
     *   k [nN m s] = b J: Q11 * Q20 = Q31 -> Q0; below 2^61 whenever k <= 2^30, so a product
     *   that overflows int64 is one that saturates k anyway. */
    int32_t sin_q30, cos_q30;
    if (fx_sincos(&sin_q30, &cos_q30, xi_m_rad) != ADCS_OK) {
        return ADCS_E_NULL;
    }
    int64_t s1_q30 = ((int64_t)1 << FX_UNIT_FRAC) + sin_q30;
    int64_t a_q58 = (int64_t)n_rad_s * s1_q30;
    int64_t b_q11 = fx_rshift_round(fx_rshift_round(a_q58, 27) * 2000000000, 20);
    bool sat = false;
    int64_t k = ctrl_rshift64(ctrl_mul64_sat(b_q11, j_min_kgm2, &sat), 11u + FX_INERTIA_FRAC);
    if (sat || k > (1 << 30)) {
        *k_nNms = 1u << 30;
        return ADCS_E_SATURATED;
    }
    *k_nNms = (uint32_t)k;
    return ADCS_OK;
}
