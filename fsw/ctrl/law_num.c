/*
 * B-dot as the flight core's law hook (adcs/ctrl_law.h), one source for both number systems
 * (adcs/num.h): ctrl_law_fixed_init / ctrl_law_fixed and ctrl_law_float_init / ctrl_law_float.
 */
#include "adcs/ctrl_law.h"

#include <stddef.h>

#include "adcs/counter.h"
#include "adcs/num.h"

#ifdef ADCS_NUM_FIXED
#define ctrl_law_num_init ctrl_law_fixed_init /* adcs/ctrl_law.h */
#define ctrl_law_num ctrl_law_fixed
#define bdot_num_params_validate bdot_fixed_params_validate /* adcs/bdot.h */
#define bdot_num_init bdot_fixed_init
#define bdot_num_reset bdot_fixed_reset
#define bdot_num_step bdot_fixed_step
typedef ctrl_law_fixed_t law_t;
typedef bdot_fixed_params_t law_params_t;
#else
#define ctrl_law_num_init ctrl_law_float_init
#define ctrl_law_num ctrl_law_float
#define bdot_num_params_validate bdot_float_params_validate
#define bdot_num_init bdot_float_init
#define bdot_num_reset bdot_float_reset
#define bdot_num_step bdot_float_step
typedef ctrl_law_float_t law_t;
typedef bdot_float_params_t law_params_t;
#endif

adcs_status_t ctrl_law_num_init(law_t *l, const law_params_t *p)
{
    if (l == NULL || p == NULL) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = bdot_num_params_validate(p);
    if (st != ADCS_OK) {
        return st;
    }
    l->p = *p;
    bdot_num_init(&l->s);
    l->stuck = (ctrl_law_stuck_t){{0, 0, 0}, 0u, false};
    l->cnt = (ctrl_law_counters_t){0};
    return ADCS_OK;
}

adcs_status_t ctrl_law_num(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    law_t *l = ctx;
    if (l == NULL || in == NULL || out == NULL) {
        return ADCS_E_NULL;
    }
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u; /* the core's configured pulse */
    out->enable = false;
    if (in->mode != (uint8_t)FSW_MODE_DETUMBLE) {
        adcs_count(&l->cnt.other_mode);
        return ADCS_OK;
    }
    if (in->mag == NULL || in->mag->coils_active) {
        adcs_count(&l->cnt.no_sample);
        if (in->mag != NULL) {
            adcs_count(&l->cnt.flagged);
        }
        return ADCS_OK;
    }
    if (ctrl_law_stuck_update(&l->stuck, in->mag->b_s_nT)) {
        if (l->stuck.repeats + 1u == CTRL_LAW_STUCK_CYCLES) {
            /* the derivative restarts when the sample moves again */
            bdot_num_reset(&l->s);
        }
        adcs_count(&l->cnt.stuck);
        return ADCS_OK;
    }
    bool sat = false;
    const num_vec3_t b = {
        num_field_from_nT(in->mag->b_s_nT[0], &sat),
        num_field_from_nT(in->mag->b_s_nT[1], &sat),
        num_field_from_nT(in->mag->b_s_nT[2], &sat),
    };
    if (sat) {
        adcs_count(&l->cnt.field_clipped);
    }
    num_vec3_t m;
    const adcs_status_t st = bdot_num_step(&l->s, &l->p, &b, (int64_t)in->t_us, NULL, &m);
    if (st == ADCS_E_STALE) {
        adcs_count(&l->cnt.no_derivative);
        return ADCS_OK;
    }
    if (st == ADCS_E_RANGE) {
        adcs_count(&l->cnt.weak_field);
        return ADCS_OK;
    }
    if (st != ADCS_OK && st != ADCS_E_SATURATED) {
        adcs_count(&l->cnt.step_errors);
        return st;
    }
    if (st == ADCS_E_SATURATED) {
        adcs_count(&l->cnt.saturated);
    }
    out->m_uAm2[0] = num_dipole_to_uAm2(m.x);
    out->m_uAm2[1] = num_dipole_to_uAm2(m.y);
    out->m_uAm2[2] = num_dipole_to_uAm2(m.z);
    out->enable = true;
    adcs_count(&l->cnt.commanded);
    return ADCS_OK;
}
