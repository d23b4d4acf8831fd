/*
 * B-dot detumbling (adcs/bdot.h), one source for both number systems (adcs/num.h): init,
 * reset and the control flow of a step (derivative bookkeeping, gaps and restarts, the weak-field
 * check, the law switch, saturation and its count). The arithmetic of each system is
 * bdot_kernel_fixed.h / bdot_kernel_float.h; validation, the Avanzini-Giulietti gain and
 * |dB/dt| are about formats and stay twins in bdot_fixed.c / bdot_float.c.
 */
#include "adcs/bdot.h"

#include <stddef.h>

#include "adcs/counter.h"
#include "adcs/num.h"
#ifdef ADCS_NUM_FIXED
#include "bdot_kernel_fixed.h"
#else
#include "bdot_kernel_float.h"
#endif

typedef ADCS_NUM_NAME(bdot, _params_t) bdot_num_params_t;
typedef ADCS_NUM_NAME(bdot, _state_t) bdot_num_state_t;

void ADCS_NUM_NAME(bdot, _init)(bdot_num_state_t *s)
{
    if (s == NULL) {
        return;
    }
    *s = (bdot_num_state_t){0};
}

void ADCS_NUM_NAME(bdot, _reset)(bdot_num_state_t *s)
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
    num_t b_prev[3], y[3], lim[3];
    bdot_kernel_get(b_prev, &s->b_prev_nT);
    bdot_kernel_get(y, &s->dbdt_nT_s);
    bdot_kernel_get(lim, &p->m_max_Am2);

    bool sat = false;
    bool have_rate = false;
    const int64_t dt_us = t_us - s->t_prev_us;
    if (s->n_samples > 0u && dt_us > 0 && dt_us <= (int64_t)p->dt_max_us) {
        bdot_kernel_deriv(y, b_nT, b_prev, dt_us, s->n_samples < 2u, p, &sat);
        bdot_kernel_put(&s->dbdt_nT_s, y);
        s->n_samples = 2u;
        have_rate = true;
    } else {
        if (s->n_samples > 0u) {
            adcs_count(&s->resets); /* a gap, or a time that did not advance */
        }
        s->n_samples = 1u;
    }
    bdot_kernel_put(&s->b_prev_nT, b_nT);
    s->t_prev_us = t_us;

    const bdot_b2_t b2 = bdot_kernel_b2(b_nT);
    if (p->law != BDOT_LAW_BANG && bdot_kernel_weak(b2, p)) {
        return ADCS_E_RANGE;
    }

    switch (p->law) {
    case BDOT_LAW_BCROSS:
        bdot_kernel_bcross(m_Am2, w_rad_s, b_nT, b2, p, &sat);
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
        bdot_kernel_deriv_dipole(m_Am2, y, b2, p, &sat);
        break;
    }
    if (bdot_kernel_clip(m_Am2, lim, p->sat) || sat) {
        adcs_count(&s->saturations);
        return ADCS_E_SATURATED;
    }
    return ADCS_OK;
}

adcs_status_t ADCS_NUM_NAME(bdot, _step)(bdot_num_state_t *s, const bdot_num_params_t *p,
                                         const num_vec3_t *b_nT, int64_t t_us,
                                         const num_vec3_t *w_rad_s, num_vec3_t *m_Am2)
{
    if (s == NULL || p == NULL || b_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (num_vec3_t){0, 0, 0};
    if (p->law == BDOT_LAW_BCROSS && w_rad_s == NULL) {
        return ADCS_E_NULL;
    }
    if (!bdot_kernel_finite(b_nT) || (p->law == BDOT_LAW_BCROSS && !bdot_kernel_finite(w_rad_s))) {
        ADCS_NUM_NAME(bdot, _reset)(s);
        return ADCS_E_NAN;
    }
    num_t b[3], w[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    bdot_kernel_get(b, b_nT);
    if (w_rad_s != NULL) {
        bdot_kernel_get(w, w_rad_s);
    }
    const adcs_status_t st = step(s, p, b, t_us, w, m);
    bdot_kernel_put(m_Am2, m);
    return st;
}
