/* B-dot as the flight core's law hook, single precision. Behaviour: adcs/ctrl_law.h. */
#include "adcs/ctrl_law.h"

#include <math.h>
#include <stddef.h>

adcs_status_t ctrl_law_float_init(ctrl_law_float_t *l, const bdot_float_params_t *p)
{
    if (l == NULL || p == NULL) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = bdot_float_params_validate(p);
    if (st != ADCS_OK) {
        return st;
    }
    l->p = *p;
    bdot_float_init(&l->s);
    l->stuck = (ctrl_law_stuck_t){{0, 0, 0}, 0u, false};
    l->cnt = (ctrl_law_counters_t){0};
    return ADCS_OK;
}

/* A m^2 -> uA m^2, rounded; the coil limits keep it far inside int32. */
static int32_t to_uAm2(float m)
{
    return (int32_t)lrintf(m * 1e6f);
}

adcs_status_t ctrl_law_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    ctrl_law_float_t *l = ctx;
    if (l == NULL || in == NULL || out == NULL) {
        return ADCS_E_NULL;
    }
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u; /* the core's configured pulse */
    out->enable = false;
    if (in->mode != (uint8_t)FSW_MODE_DETUMBLE) {
        l->cnt.other_mode++;
        return ADCS_OK;
    }
    if (in->mag == NULL || in->mag->coils_active) {
        l->cnt.no_sample++;
        if (in->mag != NULL) {
            l->cnt.flagged++;
        }
        return ADCS_OK;
    }
    if (ctrl_law_stuck_update(&l->stuck, in->mag->b_s_nT)) {
        if (l->stuck.repeats + 1u == CTRL_LAW_STUCK_CYCLES) {
            bdot_float_reset(&l->s); /* the derivative restarts when the sample moves again */
        }
        l->cnt.stuck++;
        return ADCS_OK;
    }
    vec3_fl_t b = {(float)in->mag->b_s_nT[0], (float)in->mag->b_s_nT[1], (float)in->mag->b_s_nT[2]};
    vec3_fl_t m;
    adcs_status_t st = bdot_float_step(&l->s, &l->p, &b, (int64_t)in->t_us, NULL, &m);
    if (st == ADCS_E_STALE) {
        l->cnt.no_derivative++;
        return ADCS_OK;
    }
    if (st == ADCS_E_RANGE) {
        l->cnt.weak_field++;
        return ADCS_OK;
    }
    if (st != ADCS_OK && st != ADCS_E_SATURATED) {
        return st;
    }
    out->m_uAm2[0] = to_uAm2(m.x);
    out->m_uAm2[1] = to_uAm2(m.y);
    out->m_uAm2[2] = to_uAm2(m.z);
    out->enable = true;
    l->cnt.commanded++;
    return ADCS_OK;
}
