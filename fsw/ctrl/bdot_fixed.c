/*
 * B-dot detumbling, fixed point (no float, no libm): what is about formats, i.e. the parameter
 * check, |dB/dt| and the Avanzini-Giulietti gain. The step is one source for both builds
 * (bdot_num.c, arithmetic in bdot_kernel_fixed.h). Laws and status: adcs/bdot.h.
 *
 * Formats: field Q19.12 nT, dB/dt Q19.12 nT/s, rate Q3.28 rad/s, dipole Q7.24 A m^2.
 */
#include "adcs/bdot.h"

#include <stddef.h>

#include "adcs/fxmath.h"
#include "adcs/qformat.h"
#include "ctrl_sat_fixed.h"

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
    if (p->k_nNms > BDOT_K_MAX_NNMS) {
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
    return (uint32_t)fx_rshift_round(r_q6, 6u);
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
    if (sat || k > (int64_t)BDOT_K_MAX_NNMS) {
        *k_nNms = BDOT_K_MAX_NNMS;
        return ADCS_E_SATURATED;
    }
    *k_nNms = (uint32_t)k;
    return ADCS_OK;
}
