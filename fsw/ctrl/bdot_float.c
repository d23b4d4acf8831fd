/* B-dot detumbling, single precision: the parameter check, |dB/dt| and the Avanzini-Giulietti
 * gain. The step is one source for both builds (bdot_num.c, arithmetic in bdot_kernel_float.h).
 * Laws and status: adcs/bdot.h. */
#include "adcs/bdot.h"

#include <math.h>
#include <stddef.h>

#include "ctrl_sat_float.h"

adcs_status_t bdot_float_params_validate(const bdot_float_params_t *p)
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
    /* Written as !(in range) so that NaN fails every check. */
    if (!(p->k_Nms >= 0.0f && p->k_Nms <= 1.0f)) {
        return ADCS_E_PARAM;
    }
    if (!(p->tau_s >= 0.0f && p->tau_s <= 100.0f)) {
        return ADCS_E_PARAM;
    }
    float lim[3];
    ctrl_fl_get(lim, &p->m_max_Am2);
    for (int i = 0; i < 3; i++) {
        if (!(lim[i] > 0.0f && lim[i] <= 100.0f)) {
            return ADCS_E_PARAM;
        }
    }
    if (!(p->b_min_nT >= 100.0f && p->b_min_nT <= 20000.0f)) {
        return ADCS_E_PARAM;
    }
    if (!(p->deadband_nT_s >= 0.0f && p->deadband_nT_s <= 10000.0f)) {
        return ADCS_E_PARAM;
    }
    if (p->dt_max_us < 1000u || p->dt_max_us > 60000000u) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

uint32_t bdot_float_dbdt_norm_nT_s(const bdot_float_state_t *s)
{
    if (s == NULL || s->n_samples < 2u) {
        return 0u;
    }
    const vec3_fl_t *d = &s->dbdt_nT_s;
    float n = sqrtf(d->x * d->x + d->y * d->y + d->z * d->z);
    if (!(n < 4.0e9f)) {
        return UINT32_MAX;
    }
    return (uint32_t)(n + 0.5f);
}

adcs_status_t bdot_float_gain_ag(float n_rad_s, float xi_m_rad, float j_min_kgm2, float *k_Nms)
{
    if (k_Nms == NULL) {
        return ADCS_E_NULL;
    }
    if (!(n_rad_s > 0.0f && n_rad_s <= 0.01f) || !(xi_m_rad >= 0.0f && xi_m_rad <= 3.1415927f) ||
        !(j_min_kgm2 > 0.0f && j_min_kgm2 <= 2048.0f)) {
        return ADCS_E_RANGE;
    }
    /* Avanzini & Giulietti 2012: k = 2 n (1 + sin xi_m) J_min. */
    *k_Nms = 2.0f * n_rad_s * (1.0f + sinf(xi_m_rad)) * j_min_kgm2;
    return ADCS_OK;
}
