/* The scenario's board keys into the board parameter structs (sim/board_keys.h). */
#include "sim/board_keys.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "board_internal.h"

static void deg_to_rad3(double out[3], const double deg[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = deg[i] * M_PI / 180.0;
    }
}

adcs_status_t sim_scenario_apply_boards(const sim_scenario_t *sc, sim_mag_params_t *mag,
                                        sim_mtq_params_t *mtq, sim_asb_params_t *asb, char *err,
                                        size_t len)
{
    if (sc == NULL || mag == NULL || mtq == NULL || asb == NULL) {
        return ADCS_E_NULL;
    }
    const sim_board_keys_t *b = &sc->boards;
    if (b->have[SIM_BK_MAG_BIAS]) {
        memcpy(mag->bias_nT, b->mag_bias_nT, sizeof mag->bias_nT);
    }
    if (b->have[SIM_BK_MAG_MISALIGN]) {
        double rv[3], a[3][3], c[3][3];
        deg_to_rad3(rv, b->mag_misalign_deg);
        sim_board_misalign_dcm(a, rv);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                c[i][j] = a[i][0] * mag->c_sb[0][j] + a[i][1] * mag->c_sb[1][j] +
                          a[i][2] * mag->c_sb[2][j];
            }
        }
        memcpy(mag->c_sb, c, sizeof c);
    }
    if (b->have[SIM_BK_MAG_NOISE]) {
        /* sigma = density / sqrt(2 T) (sim/boards.h, sim_mag_params_t) */
        mag->noise_density_nT = b->mag_noise_nT * sqrt(2.0 * mag->integration_us * 1e-6);
    }
    if (b->have[SIM_BK_GYRO_BIAS]) {
        memcpy(asb->bias_rad_s, b->gyro_bias_rad_s, sizeof asb->bias_rad_s);
    }
    if (b->have[SIM_BK_GYRO_ARW]) {
        asb->arw_rad_sqrt_s = b->gyro_arw_rad_sqrt_s;
    }
    if (b->have[SIM_BK_GYRO_MISALIGN]) {
        deg_to_rad3(asb->misalign_rad, b->gyro_misalign_deg);
    }
    if (b->have[SIM_BK_MTQ_SCALE]) {
        memcpy(mtq->scale, b->mtq_scale, sizeof mtq->scale);
    }
    if (b->have[SIM_BK_MTQ_MISALIGN]) {
        deg_to_rad3(mtq->misalign_rad, b->mtq_misalign_deg);
    }
    const char *bad = sim_mag_params_check(mag) != ADCS_OK ? "mag_*"
                    : sim_asb_params_check(asb) != ADCS_OK ? "gyro_*"
                    : sim_mtq_params_check(mtq) != ADCS_OK ? "mtq_*"
                                                           : NULL;
    if (bad != NULL) {
        (void)snprintf(err, len, "%s: the board keys make the board's parameters invalid "
                       "(sim/boards.h limits)", bad);
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

_Static_assert(SIM_SCENARIO_CSS_N == SIM_CSS_MAX, "one css_scale / css_misalign_deg entry per photodiode");

adcs_status_t sim_scenario_apply_css(const sim_scenario_t *sc, sim_css_params_t *css, char *err,
                                     size_t len)
{
    if (sc == NULL || css == NULL) {
        return ADCS_E_NULL;
    }
    const sim_board_keys_t *b = &sc->boards;
    for (int k = 0; k < SIM_CSS_MAX; k++) {
        if (b->have[SIM_BK_CSS_SCALE]) {
            css->gain_uA[k] *= 1.0 + b->css_scale[k];
        }
        if (b->have[SIM_BK_CSS_MISALIGN]) {
            double rv[3], a[3][3];
            const double *n = css->normal_b[k];
            deg_to_rad3(rv, b->css_misalign_deg[k]);
            sim_board_misalign_dcm(a, rv);
            /* A^T n, renormalised against rounding */
            double m[3], nm = 0.0;
            for (int i = 0; i < 3; i++) {
                m[i] = a[0][i] * n[0] + a[1][i] * n[1] + a[2][i] * n[2];
                nm += m[i] * m[i];
            }
            for (int i = 0; i < 3; i++) {
                css->normal_b[k][i] = m[i] / sqrt(nm);
            }
        }
    }
    if (sim_css_params_check(css) != ADCS_OK) {
        (void)snprintf(err, len, "css_*: the board keys make the board's parameters invalid "
                       "(sim/boards.h limits)");
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}
