/*
 * Attitude estimation in the application: the tables and the integer bookkeeping both builds
 * share (adcs/adcs_est.h); the cycle itself is est_num.c. Integer only.
 */
#include "adcs/adcs_est.h"
#include "adcs/od_gen.h"
#include "adcs/qformat.h"

/* The dictionary's defaults (adcs_od.toml 0x2800-0x2830, the inertia of 0x2200, the cycle and
 * pulse of 0x2010): sigmas 0.5 deg (magnetometer: noise, bias, drift, IGRF truncation) and
 * 1.5 deg (sun sensors: misalignment, gain errors, quantisation), the Sun model's epoch
 * 2026-03-20T00:00:00 UTC in TT, six photodiodes on the body axes. */
const adcs_est_params_t adcs_est_params_default = {
    OD_INIT_EST,
    .mekf = {OD_INIT_MEKF},
    .css = {OD_INIT_CSS},
    .rdip = {
        .j_b_q20 = {{OD_DEF_POINT_INERTIA_X, 0, 0}, {0, OD_DEF_POINT_INERTIA_Y, 0},
                    {0, 0, OD_DEF_POINT_INERTIA_Z}},
        OD_INIT_RDIP,
    },
    .cycle_us = OD_DEF_CYCLE_US,
    .pulse_us = OD_DEF_DURATION_MS * 1000u,
};

adcs_status_t adcs_est_params_validate(const adcs_est_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->src > (uint8_t)ADCS_KNOW_SRC_MEKF || p->sig_mag_urad < 10u || p->sig_mag_urad > 1000000u ||
        p->sig_sun_urad < 10u || p->sig_sun_urad > 1000000u || p->lit_min_q30 < (1 << 20) ||
        p->lit_min_q30 > FX_ONE(FX_UNIT_FRAC) || p->alb_q30 < 0 || p->alb_q30 > FX_ONE(FX_UNIT_FRAC) ||
        p->alb_gate_q30 < -FX_ONE(FX_UNIT_FRAC) || p->alb_gate_q30 > FX_ONE(FX_UNIT_FRAC) ||
        p->cycle_us < 10000u || p->cycle_us > 10000000u ||
        p->pulse_us > p->cycle_us || sun_params_validate(&p->sun) != ADCS_OK ||
        mekf_params_validate(&p->mekf) != ADCS_OK || css_params_validate(&p->css) != ADCS_OK ||
        rdip_params_validate(&p->rdip) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

know_flag_t adcs_est_know_flag(mekf_flag_t f, uint8_t vec)
{
    switch (f) {
    case MEKF_CONVERGED:
        return vec != (uint8_t)EST_VEC_NONE ? KNOW_FIX : KNOW_PROPAGATED;
    case MEKF_CONVERGING:
    case MEKF_DIVERGED:
        return KNOW_UNCERTAIN;
    default:
        return KNOW_NONE;
    }
}
