/* Residual dipole estimator: parameters (adcs/rdip.h). Integer only. */
#include "adcs/rdip.h"
#include "adcs/od_gen.h"

/* The dictionary's defaults (0x2820, adcs_od.toml; the inertia is the pointing law's, 0x2200:
 * 0.0415 0.0425 0.0068 kg m^2, interval noise 8.4e-7 N m s). */
const rdip_params_t rdip_params_default = {
    .j_b_q20 = {{OD_DEF_POINT_INERTIA_X, 0, 0}, {0, OD_DEF_POINT_INERTIA_Y, 0},
                {0, 0, OD_DEF_POINT_INERTIA_Z}},
    OD_INIT_RDIP,
};

adcs_status_t rdip_params_validate(const rdip_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->window_steps < 20u || p->window_steps > 10000u || (p->window_steps & 1u) != 0u ||
        p->min_intervals < 3u || p->sigma_y_fnms < 1u || p->sigma_y_fnms > 2000000000u || p->sigma_valid_uAm2 < 1u ||
        p->w_max_urad_s < 1u || p->w_max_urad_s > 200000u) {
        return ADCS_E_PARAM;
    }
    for (int i = 0; i < 3; i++) {
        if (p->j_b_q20[i][i] <= 0 || p->j_b_q20[i][i] > (4 << 20)) {
            return ADCS_E_PARAM;
        }
        for (int j = 0; j < 3; j++) {
            if (p->j_b_q20[i][j] != p->j_b_q20[j][i] || p->j_b_q20[i][j] > (4 << 20) ||
                p->j_b_q20[i][j] < -(4 << 20)) {
                return ADCS_E_PARAM;
            }
        }
    }
    return ADCS_OK;
}
