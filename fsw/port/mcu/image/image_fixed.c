/*
 * Fixed-point flavour of the flight image's application (image_app.h): the flight core with
 * the fixed-point B-dot law, as adcs-fsw --law bdot configures it (fsw/app/fsw/main.c).
 */
#include "adcs/ctrl_law.h"
#include "image_app.h"

const char image_app_law_name[] = "bdot-fixed";

static ctrl_law_fixed_t g_law;

adcs_status_t image_app_init(fsw_core_t *core)
{
    fsw_core_config_t cc;
    fsw_core_config_default(&cc);
    cc.need_gyro = true;
    cc.initial_mode = (uint8_t)FSW_MODE_DETUMBLE;
    const bdot_fixed_params_t p = {
        .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = IMAGE_BDOT_K_nNms, .tau_us = 0u,
        .m_max_Am2 = {IMAGE_M_MAX_Q24, IMAGE_M_MAX_Q24, IMAGE_M_MAX_Q24}, .b_min_nT = 1000,
        .deadband_nT_s = 0, .dt_max_us = 3u * (uint32_t)cc.cycle_us,
    };
    const adcs_status_t st = ctrl_law_fixed_init(&g_law, &p);
    if (st != ADCS_OK) {
        return st;
    }
    cc.law = ctrl_law_fixed;
    cc.law_ctx = &g_law;
    return fsw_core_init(core, &cc);
}
