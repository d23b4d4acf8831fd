/*
 * B-dot detumbling (adcs/bdot.h), one source for both number systems (adcs/num.h): the
 * parameter check, init, reset, the control flow of a step (derivative bookkeeping, gaps and
 * restarts, the weak-field check, the law switch, saturation and its count), |dB/dt| and the
 * Avanzini-Giulietti gain. What each system computes (the derivative filter, |B|^2, the gain
 * factor and its Q shifts) is ctrl_fixed.h / ctrl_float.h.
 */
#include "adcs/bdot.h"

#include <stddef.h>

#include "adcs/counter.h"
#include "adcs/num.h"
#include "adcs/od_gen.h"

#ifdef ADCS_NUM_FIXED
#include "ctrl_fixed.h"
#define bdot_num_params_validate bdot_fixed_params_validate /* adcs/bdot.h */
#define bdot_num_init bdot_fixed_init
#define bdot_num_reset bdot_fixed_reset
#define bdot_num_step bdot_fixed_step
#define bdot_num_dbdt_norm_nT_s bdot_fixed_dbdt_norm_nT_s
#define bdot_num_gain_ag bdot_fixed_gain_ag
#define ctrl_num_sat ctrl_sat_fixed /* adcs/ctrl.h */
typedef bdot_fixed_params_t bdot_num_params_t;
typedef bdot_fixed_state_t bdot_num_state_t;
#else
#include "ctrl_float.h"
#define bdot_num_params_validate bdot_float_params_validate
#define bdot_num_init bdot_float_init
#define bdot_num_reset bdot_float_reset
#define bdot_num_step bdot_float_step
#define bdot_num_dbdt_norm_nT_s bdot_float_dbdt_norm_nT_s
#define bdot_num_gain_ag bdot_float_gain_ag
#define ctrl_num_sat ctrl_sat_float
typedef bdot_float_params_t bdot_num_params_t;
typedef bdot_float_state_t bdot_num_state_t;
#endif

/* Every range check is written as !(in range), so that a float NaN fails it. */
adcs_status_t bdot_num_params_validate(const bdot_num_params_t *p)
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
    if (!bdot_gain_ok(p) || !bdot_tau_ok(p)) {
        return ADCS_E_PARAM;
    }
    const num_t lim[3] = {p->m_max_Am2.x, p->m_max_Am2.y, p->m_max_Am2.z};
    for (int i = 0; i < 3; i++) {
        if (!(lim[i] > 0 && lim[i] <= CTRL_DIPOLE_MAX)) {
            return ADCS_E_PARAM;
        }
    }
    if (!(p->b_min_nT >= OD_MIN_BDOT_B_MIN_NT && p->b_min_nT <= OD_MAX_BDOT_B_MIN_NT)) {
        return ADCS_E_PARAM;
    }
    if (!(p->deadband_nT_s >= BDOT_DEADBAND_MIN && p->deadband_nT_s <= BDOT_DEADBAND_MAX)) {
        return ADCS_E_PARAM;
    }
    if (p->dt_max_us < OD_MIN_BDOT_DT_MAX_US || p->dt_max_us > OD_MAX_BDOT_DT_MAX_US) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void bdot_num_init(bdot_num_state_t *s)
{
    if (s == NULL) {
        return;
    }
    *s = (bdot_num_state_t){0};
}

void bdot_num_reset(bdot_num_state_t *s)
{
    if (s == NULL) {
        return;
    }
    s->n_samples = 0u;
    adcs_count(&s->resets);
}

/* The law on arrays; the state's vectors are loaded and stored around it. */
static adcs_status_t step(bdot_num_state_t *s, const bdot_num_params_t *p, const num_t b_nT[3],
                          int64_t t_us, const num_t w_rad_s[3], num_t m_Am2[3])
{
    const num_t b_prev[3] = {s->b_prev_nT.x, s->b_prev_nT.y, s->b_prev_nT.z};
    num_t y[3] = {s->dbdt_nT_s.x, s->dbdt_nT_s.y, s->dbdt_nT_s.z};
    const num_t lim[3] = {p->m_max_Am2.x, p->m_max_Am2.y, p->m_max_Am2.z};

    bool sat = false;
    bool have_rate = false;
    const int64_t dt_us = t_us - s->t_prev_us;
    if (s->n_samples > 0u && dt_us > 0 && dt_us <= (int64_t)p->dt_max_us) {
        bdot_deriv(y, b_nT, b_prev, dt_us, s->n_samples < 2u, p, &sat);
        s->dbdt_nT_s = (num_vec3_t){y[0], y[1], y[2]};
        s->n_samples = 2u;
        have_rate = true;
    } else {
        if (s->n_samples > 0u) {
            adcs_count(&s->resets); /* a gap, or a time that did not advance */
        }
        s->n_samples = 1u;
    }
    s->b_prev_nT = (num_vec3_t){b_nT[0], b_nT[1], b_nT[2]};
    s->t_prev_us = t_us;

    const bdot_b2_t b2 = bdot_b2(b_nT);
    if (p->law != BDOT_LAW_BANG && bdot_weak(b2, p)) {
        return ADCS_E_RANGE;
    }

    switch (p->law) {
    case BDOT_LAW_BCROSS:
        bdot_bcross(m_Am2, w_rad_s, b_nT, b2, p, &sat);
        break;
    case BDOT_LAW_BANG:
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        /* m_i = -m_max_i sign(dB/dt_i) outside the deadband (dB/dt and deadband in one format) */
        for (int i = 0; i < 3; i++) {
            const num_t d = y[i];
            m_Am2[i] = (d > p->deadband_nT_s) ? -lim[i] : (d < -p->deadband_nT_s) ? lim[i] : 0;
        }
        return ADCS_OK;
    case BDOT_LAW_DERIV:
    default:
        if (!have_rate) {
            return ADCS_E_STALE;
        }
        bdot_deriv_dipole(m_Am2, y, b2, p, &sat);
        break;
    }
    if (ctrl_num_sat(m_Am2, lim, p->sat) || sat) {
        adcs_count(&s->saturations);
        return ADCS_E_SATURATED;
    }
    return ADCS_OK;
}

adcs_status_t bdot_num_step(bdot_num_state_t *s, const bdot_num_params_t *p,
                            const num_vec3_t *b_nT, int64_t t_us, const num_vec3_t *w_rad_s,
                            num_vec3_t *m_Am2)
{
    if (s == NULL || p == NULL || b_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (num_vec3_t){0, 0, 0};
    if (p->law == BDOT_LAW_BCROSS && w_rad_s == NULL) {
        return ADCS_E_NULL;
    }
    if (!num_vec3_finite(b_nT) || (p->law == BDOT_LAW_BCROSS && !num_vec3_finite(w_rad_s))) {
        bdot_num_reset(s);
        return ADCS_E_NAN;
    }
    const num_t b[3] = {b_nT->x, b_nT->y, b_nT->z};
    num_t w[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    if (w_rad_s != NULL) {
        w[0] = w_rad_s->x;
        w[1] = w_rad_s->y;
        w[2] = w_rad_s->z;
    }
    const adcs_status_t st = step(s, p, b, t_us, w, m);
    *m_Am2 = (num_vec3_t){m[0], m[1], m[2]};
    return st;
}

uint32_t bdot_num_dbdt_norm_nT_s(const bdot_num_state_t *s)
{
    if (s == NULL || s->n_samples < 2u) {
        return 0u;
    }
    return bdot_norm_nT_s(&s->dbdt_nT_s);
}

adcs_status_t bdot_num_gain_ag(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2, bdot_gain_t *k)
{
    if (k == NULL) {
        return ADCS_E_NULL;
    }
    if (!bdot_gain_ag_args_ok(n_rad_s, xi_m_rad, j_min_kgm2)) {
        return ADCS_E_RANGE;
    }
    return bdot_gain_ag_k(n_rad_s, xi_m_rad, j_min_kgm2, k);
}
