/* B-dot detumbling, single precision. Laws and status: adcs/bdot.h. */
#include "adcs/bdot.h"

#include <math.h>
#include <stddef.h>

#include "ctrl_sat_float.h"

static bool finite3(const vec3_fl_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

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

void bdot_float_init(bdot_float_state_t *s)
{
    if (s == NULL) {
        return;
    }
    *s = (bdot_float_state_t){0};
}

void bdot_float_reset(bdot_float_state_t *s)
{
    if (s == NULL) {
        return;
    }
    s->n_samples = 0u;
    s->resets++;
}

static adcs_status_t step(bdot_float_state_t *s, const bdot_float_params_t *p,
                          const float b_nT[3], int64_t t_us, const float w_rad_s[3],
                          float m_Am2[3]);

adcs_status_t bdot_float_step(bdot_float_state_t *s, const bdot_float_params_t *p,
                              const vec3_fl_t *b_nT, int64_t t_us, const vec3_fl_t *w_rad_s,
                              vec3_fl_t *m_Am2)
{
    if (s == NULL || p == NULL || b_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (vec3_fl_t){0.0f, 0.0f, 0.0f};
    if (p->law == BDOT_LAW_BCROSS && w_rad_s == NULL) {
        return ADCS_E_NULL;
    }
    if (!finite3(b_nT) || (p->law == BDOT_LAW_BCROSS && !finite3(w_rad_s))) {
        bdot_float_reset(s);
        return ADCS_E_NAN;
    }
    float b[3], w[3] = {0.0f, 0.0f, 0.0f}, m[3] = {0.0f, 0.0f, 0.0f};
    ctrl_fl_get(b, b_nT);
    if (w_rad_s != NULL) {
        ctrl_fl_get(w, w_rad_s);
    }
    adcs_status_t st = step(s, p, b, t_us, w, m);
    ctrl_fl_put(m_Am2, m);
    return st;
}

/* The law on arrays; the state's vectors are loaded and stored around it. */
static adcs_status_t step(bdot_float_state_t *s, const bdot_float_params_t *p,
                          const float b_nT[3], int64_t t_us, const float w_rad_s[3],
                          float m_Am2[3])
{
    float b_prev[3], y[3], lim[3];
    ctrl_fl_get(b_prev, &s->b_prev_nT);
    ctrl_fl_get(y, &s->dbdt_nT_s);
    ctrl_fl_get(lim, &p->m_max_Am2);

    /* Derivative: backward difference over the actual sample interval, then the low-pass
     * y += a (d - y), a = dt / (tau + dt) (backward-Euler discretisation of tau y' = d - y). */
    bool have_rate = false;
    int64_t dt_us = t_us - s->t_prev_us;
    if (s->n_samples > 0u && dt_us > 0 && dt_us <= (int64_t)p->dt_max_us) {
        float dt_s = (float)dt_us * 1e-6f;
        float a = dt_s / (p->tau_s + dt_s);
        for (int i = 0; i < 3; i++) {
            float d = (b_nT[i] - b_prev[i]) / dt_s;
            y[i] = (s->n_samples < 2u) ? d : y[i] + a * (d - y[i]);
        }
        ctrl_fl_put(&s->dbdt_nT_s, y);
        s->n_samples = 2u;
        have_rate = true;
    } else {
        if (s->n_samples > 0u) {
            s->resets++;
        }
        s->n_samples = 1u;
    }
    ctrl_fl_put(&s->b_prev_nT, b_nT);
    s->t_prev_us = t_us;

    float b2 = b_nT[0] * b_nT[0] + b_nT[1] * b_nT[1] + b_nT[2] * b_nT[2];
    if (p->law != BDOT_LAW_BANG && b2 < p->b_min_nT * p->b_min_nT) {
        return ADCS_E_RANGE;
    }

    switch (p->law) {
    case BDOT_LAW_BCROSS: {
        /* m = (k/|B|^2)(W x B): with B in nT, k in N m s and W in rad/s the units give
         * 1e-9 * 1e18 / 1e9 = 1, so m is in A m^2. */
        float f = p->k_Nms * 1e9f / b2;
        m_Am2[0] = f * (w_rad_s[1] * b_nT[2] - w_rad_s[2] * b_nT[1]);
        m_Am2[1] = f * (w_rad_s[2] * b_nT[0] - w_rad_s[0] * b_nT[2]);
        m_Am2[2] = f * (w_rad_s[0] * b_nT[1] - w_rad_s[1] * b_nT[0]);
        break;
    }
    case BDOT_LAW_BANG:
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        for (int i = 0; i < 3; i++) {
            float d = y[i];
            m_Am2[i] = (d > p->deadband_nT_s) ? -lim[i] : (d < -p->deadband_nT_s) ? lim[i] : 0.0f;
        }
        return ADCS_OK;
    case BDOT_LAW_DERIV:
    default: {
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        /* m = -(k/|B|^2) dB/dt: k [N m s] * (nT/s) / nT^2 -> 1e-9 * 1e-9 / 1e-18 = 1. */
        float f = -p->k_Nms * 1e9f / b2;
        for (int i = 0; i < 3; i++) {
            m_Am2[i] = f * y[i];
        }
        break;
    }
    }
    if (ctrl_sat_float(m_Am2, lim, p->sat)) {
        s->saturations++;
        return ADCS_E_SATURATED;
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
