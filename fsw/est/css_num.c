/*
 * Sun vector from the coarse sun sensors (adcs/drv_css.h), one source for both number systems:
 * least squares over the lit photodiodes, solved through the adjugate of the 3x3 normal matrix.
 * The formats and the arithmetic of each system are in the private pair css_fixed.h /
 * css_float.h.
 */
#include <stdbool.h>

#include "adcs/drv_css.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "css_fixed.h"
#define css_num_sun css_fixed_sun /* adcs/drv_css.h */
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "css_float.h"
#define css_num_sun css_float_sun
#else
#error "css_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

#define FULL_UA (DRV_CSS_RAW_FULL * DRV_CSS_UA_PER_LSB)

adcs_status_t css_num_sun(css_out_t *out, const drv_css_sample_t *s, const css_params_t *p)
{
    if (out == 0 || s == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (css_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    /* M = sum n n^T, b = sum n y over the lit photodiodes */
    num_wide_t m_acc[3][3] = {{0}}, b_acc[3] = {0};
    num_t nbuf[DRV_CSS_MAX][3], y[DRV_CSS_MAX];
    const num_t *n[DRV_CSS_MAX];
    bool use[DRV_CSS_MAX] = {false};
    uint32_t lit = 0u;
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        const int32_t net = s->i_uA[k] - p->dark_uA;
        if (net < p->lit_min_uA || s->i_uA[k] >= FULL_UA) {
            continue;
        }
        use[k] = true;
        lit++;
        y[k] = css_k_y(net, p->gain_uA[k]);
        n[k] = css_k_normal(nbuf[k], p->normal_b_q30[k]);
        for (uint32_t i = 0u; i < 3u; i++) {
            b_acc[i] = num_mac(b_acc[i], n[k][i], y[k]);
            for (uint32_t j = 0u; j < 3u; j++) {
                m_acc[i][j] = num_mac(m_acc[i][j], n[k][i], n[k][j]);
            }
        }
    }
    out->n_lit = lit;
    out->dark = lit == 0u;
    out->valid = false;
    if (lit < 3u) {
        return ADCS_OK;
    }
    num_t m[3][3], b[3];
    for (uint32_t i = 0u; i < 3u; i++) {
        b[i] = css_k_narrow(b_acc[i]);
        for (uint32_t j = 0u; j < 3u; j++) {
            m[i][j] = css_k_narrow(m_acc[i][j]);
        }
    }
    /* adj(M) (M symmetric): cofactors */
    const num_wide_t a00 = css_k_cof(m[1][1], m[2][2], m[1][2], m[2][1]);
    const num_wide_t a01 = css_k_cof(m[0][2], m[2][1], m[0][1], m[2][2]);
    const num_wide_t a02 = css_k_cof(m[0][1], m[1][2], m[0][2], m[1][1]);
    const num_wide_t a11 = css_k_cof(m[0][0], m[2][2], m[0][2], m[2][0]);
    const num_wide_t a12 = css_k_cof(m[0][2], m[1][0], m[0][0], m[1][2]);
    const num_wide_t a22 = css_k_cof(m[0][0], m[1][1], m[0][1], m[1][0]);
    const num_wide_t det = m[0][0] * a00 + m[0][1] * a01 + m[0][2] * a02;
    if (css_k_det_small(det, p->det_min_q30)) {
        return ADCS_OK;
    }
    /* s = adj(M) b / |adj(M) b| */
    const num_wide_t v[3] = {a00 * b[0] + a01 * b[1] + a02 * b[2], a01 * b[0] + a11 * b[1] + a12 * b[2],
                             a02 * b[0] + a12 * b[1] + a22 * b[2]};
    num_vec3_t u;
    if (css_k_unit(&u, v) != ADCS_OK) {
        return ADCS_OK;
    }
    /* F = sum y c / sum c c, c = n . s */
    num_wide_t num = 0, den = 0;
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        if (use[k]) {
            const num_t c = css_k_cos(n[k], &u);
            num += css_k_prod40(y[k], c);
            den += css_k_prod40(c, c);
        }
    }
    css_k_flux(out, num, den);
    out->s_b = u;
    out->valid = true;
    return ADCS_OK;
}
