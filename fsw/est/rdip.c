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
    /* each field in its object's range (0x2820, adcs_od.toml); the window even */
    if (p->window_steps < OD_MIN_RDIP_WINDOW_STEPS || p->window_steps > OD_MAX_RDIP_WINDOW_STEPS ||
        (p->window_steps & 1u) != 0u || p->min_intervals < OD_MIN_RDIP_MIN_INTERVALS ||
        p->sigma_y_fnms < OD_MIN_RDIP_SIGMA_Y_FNMS || p->sigma_y_fnms > OD_MAX_RDIP_SIGMA_Y_FNMS ||
        p->sigma_valid_uAm2 < OD_MIN_RDIP_SIGMA_VALID_UAM2 ||
        p->w_max_urad_s < OD_MIN_RDIP_W_MAX_URAD_S || p->w_max_urad_s > OD_MAX_RDIP_W_MAX_URAD_S) {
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
