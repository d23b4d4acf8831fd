/*
 * Bench set: one full control step, fixed-point build (adcs_step.inc).
 */
#include "adcs/adcs_app.h"
#include "adcs/qformat.h"

#define APP_T adcs_app_fixed_t
#define APP_PARAMS_T adcs_app_fixed_params_t
#define APP_INIT adcs_app_fixed_init
#define APP_FN adcs_app_fixed
/* 3U: B-dot at the A-G gain, pointing k = 5e-5 A m^2/(rad/s nT), 0.2 A m^2 */
#define APP_LAW_PARAMS(p)                                                                       \
    do {                                                                                        \
        const int32_t lim = FX_CONST(0.2, FX_DIPOLE_FRAC);                                      \
        (p).bdot = (bdot_fixed_params_t){.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE,          \
                                         .k_nNms = 9631u, .m_max_Am2 = {lim, lim, lim},         \
                                         .b_min_nT = 1000, .dt_max_us = 300000u};               \
        (p).point = (pointing_fixed_params_t){                                                  \
            .inertia_kgm2 = {FX_CONST(0.0415, FX_INERTIA_FRAC), FX_CONST(0.0425, FX_INERTIA_FRAC), \
                             FX_CONST(0.0068, FX_INERTIA_FRAC)},                                \
            .k_Am2_per_radsnT = FX_CONST(5e-5, FX_PGAIN_FRAC), .sat = CTRL_SAT_SCALE,          \
            .m_max_Am2 = {lim, lim, lim}};                                                      \
    } while (0)

#include "adcs_step.inc"
