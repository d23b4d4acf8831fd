/*
 * Float flavour (software floating point on the Cortex-M3) of the flight image's application
 * (image_app.h): the flight core with the float B-dot law, for the comparison with the fixed
 * one.
 */
#include "adcs/ctrl_law.h"
#include "image_app.h"

const char image_app_law_name[] = "bdot-float";

static ctrl_law_float_t g_law;

adcs_status_t image_app_init(fsw_core_t *core)
{
    fsw_core_config_t cc;
    fsw_core_config_default(&cc);
    cc.need_gyro = true;
    cc.initial_mode = (uint8_t)FSW_MODE_DETUMBLE;
    const float lim = (float)IMAGE_M_MAX_Q24 / 16777216.0f;
    const bdot_float_params_t p = {
        .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)IMAGE_BDOT_K_nNms * 1e-9f,
        .tau_s = 0.0f, .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f,
        .dt_max_us = 3u * (uint32_t)cc.cycle_us,
    };
    const adcs_status_t st = ctrl_law_float_init(&g_law, &p);
    if (st != ADCS_OK) {
        return st;
    }
    cc.law = ctrl_law_float;
    cc.law_ctx = &g_law;
    return fsw_core_init(core, &cc);
}
