/*
 * Attitude estimation in the application: the tables and the integer bookkeeping both builds
 * share (adcs/adcs_est.h); the cycle itself is est_num.c. Integer only.
 */
#include "adcs/adcs_est.h"
#include "adcs/qformat.h"

const adcs_est_params_t adcs_est_params_default = {
    .src = (uint8_t)ADCS_KNOW_SRC_TRACKER,
    .rdip_on = false,
    .sig_mag_urad = 8700u,      /* 0.5 deg: noise, bias, drift, IGRF truncation */
    .sig_sun_urad = 26000u,     /* 1.5 deg: misalignment 0.5-1 deg, gain errors, quantisation */
    .lit_min_q30 = FX_CONST(0.99, FX_UNIT_FRAC),
    .sun = {.tt_j2000_us_at_t0 = 827236869184000LL}, /* 2026-03-20T00:00:00 UTC in TT */
    .mekf = {
        .arw_nrad_sqrt_s = 43633u,
        .rrw_prad_s_sqrt_s = 632456u,
        .att0_sigma_urad = 174533u,
        .bias0_sigma_nrad_s = 500000u,
        .q_period_us = 1000000u,
        .gate_nis_q16 = 16u * 65536u,
        .nis_shift = 5u,
        .nis_max_q16 = 6u * 65536u,
        .nis_div_q16 = 20u * 65536u,
        .conv_sigma_urad = 26180u,
        .conv_updates = 100u,
        .div_sigma_urad = 523599u,
        .gated_max = 50u,
    },
    .css = {
        .n_sensors = 6u,
        .normal_b_q30 = {{FX_ONE(30), 0, 0}, {-FX_ONE(30), 0, 0}, {0, FX_ONE(30), 0},
                         {0, -FX_ONE(30), 0}, {0, 0, FX_ONE(30)}, {0, 0, -FX_ONE(30)}},
        .gain_uA = {800, 800, 800, 800, 800, 800},
        .dark_uA = 1,
        .lit_min_uA = 40,
        .det_min_q30 = FX_ONE(30) / 4,
    },
    .rdip = {
        .j_b_q20 = {{43516, 0, 0}, {0, 44564, 0}, {0, 0, 7130}}, /* 0.0415 0.0425 0.0068 */
        .window_steps = 100u,
        .min_intervals = 100u,
        .sigma_y_fnms = 840000000u,
        .sigma_valid_uAm2 = 200u,
        .w_max_urad_s = 50000u,
    },
    .cycle_us = 100000u,
    .pulse_us = 65000u,
};

adcs_status_t adcs_est_params_validate(const adcs_est_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->src > (uint8_t)ADCS_KNOW_SRC_MEKF || p->sig_mag_urad < 10u || p->sig_mag_urad > 1000000u ||
        p->sig_sun_urad < 10u || p->sig_sun_urad > 1000000u || p->lit_min_q30 < (1 << 20) ||
        p->lit_min_q30 > FX_ONE(FX_UNIT_FRAC) || p->cycle_us < 10000u || p->cycle_us > 10000000u ||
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
