/*
 * Sun vector from the coarse sun sensors, single precision (adcs/drv_css.h): least squares over
 * the lit photodiodes, solved through the adjugate of the 3x3 normal matrix.
 */
#include "adcs/drv_css.h"

#define FULL_UA (DRV_CSS_RAW_FULL * DRV_CSS_UA_PER_LSB)

adcs_status_t css_float_sun(css_sun_float_t *out, const drv_css_sample_t *s,
                            const css_params_t *p)
{
    if (out == 0 || s == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (css_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    float m[3][3] = {{0}}, b[3] = {0}, n[DRV_CSS_MAX][3], y[DRV_CSS_MAX];
    uint32_t lit = 0u;
    bool use[DRV_CSS_MAX] = {false};
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        const int32_t net = s->i_uA[k] - p->dark_uA;
        if (net < p->lit_min_uA || s->i_uA[k] >= FULL_UA) {
            continue;
        }
        use[k] = true;
        lit++;
        y[k] = (float)net / (float)p->gain_uA[k];
        for (uint32_t i = 0u; i < 3u; i++) {
            n[k][i] = (float)p->normal_b_q30[k][i] * (1.0f / 1073741824.0f);
        }
        for (uint32_t i = 0u; i < 3u; i++) {
            b[i] += n[k][i] * y[k];
            for (uint32_t j = 0u; j < 3u; j++) {
                m[i][j] += n[k][i] * n[k][j];
            }
        }
    }
    out->n_lit = lit;
    out->dark = lit == 0u;
    out->valid = false;
    if (lit < 3u) {
        return ADCS_OK;
    }
    /* adj(M) (M symmetric): cofactors */
    const float a00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    const float a01 = m[0][2] * m[2][1] - m[0][1] * m[2][2];
    const float a02 = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    const float a11 = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    const float a12 = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    const float a22 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const float det = m[0][0] * a00 + m[0][1] * a01 + m[0][2] * a02;
    if (!(det >= (float)p->det_min_q30 * (1.0f / 1073741824.0f))) {
        return ADCS_OK;
    }
    const vec3_fl_t v = {a00 * b[0] + a01 * b[1] + a02 * b[2], a01 * b[0] + a11 * b[1] + a12 * b[2],
                         a02 * b[0] + a12 * b[1] + a22 * b[2]};
    vec3_fl_t u;
    if (fl_vec3_normalize(&u, &v) != ADCS_OK) {
        return ADCS_OK;
    }
    float num = 0.0f, den = 0.0f;
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        if (use[k]) {
            const float c = n[k][0] * u.x + n[k][1] * u.y + n[k][2] * u.z;
            num += y[k] * c;
            den += c * c;
        }
    }
    out->s_b = u;
    out->flux = den > 0.0f ? num / den : 0.0f;
    out->valid = true;
    return ADCS_OK;
}
