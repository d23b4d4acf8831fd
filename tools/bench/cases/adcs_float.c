/*
 * Bench set: one full control step, float build (soft-float on the Cortex-M3; adcs_step.inc).
 */
#include "adcs/adcs_app.h"

#define APP_T adcs_app_float_t
#define APP_PARAMS_T adcs_app_float_params_t
#define APP_INIT adcs_app_float_init
#define APP_FN adcs_app_float
#define APP_LAW_PARAMS(p)                                                                       \
    do {                                                                                        \
        const float lim = 0.2f;                                                                 \
        (p).bdot = (bdot_float_params_t){.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE,          \
                                         .k_Nms = 9.631e-6f, .m_max_Am2 = {lim, lim, lim},      \
                                         .b_min_nT = 1000.0f, .dt_max_us = 300000u};            \
        (p).point = (pointing_float_params_t){.inertia_kgm2 = {0.0415f, 0.0425f, 0.0068f},      \
                                              .k_Am2_per_radsnT = 5e-5f, .sat = CTRL_SAT_SCALE, \
                                              .m_max_Am2 = {lim, lim, lim}};                    \
    } while (0)

#include "adcs_step.inc"
