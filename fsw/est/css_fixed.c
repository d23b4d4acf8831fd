/*
 * Sun vector from the coarse sun sensors, fixed point (adcs/drv_css.h), the algorithm of
 * css_float.c. Formats (qformat.h conventions):
 *   boresights n_k, y_k, the result s_b:   Q1.30 (|y| <= 1020/100 would not fit: y is clipped
 *                                          to 1.99, reached only with a gain far below the
 *                                          current, i.e. a wrong calibration)
 *   M = sum n n^T, b = sum n y:            int64 Q2.60 sums (|M_ij| <= 6, |b_i| <= 12), then
 *                                          Q3.28 (|.| < 8 for up to 6 unit boresights)
 *   adj(M):                                Q28 x Q28 products (Q56, |.| <= 2 * 36) >> 36: Q20
 *   det(M) = M_0 . adj_0:                  Q28 x Q20 = Q48 int64, |det| <= 216 * 2^48 < 2^56
 *   v = adj(M) b:                          Q20 x Q28 = Q48 int64 (|v_i| <= 3 * 72 * 12 < 2^12),
 *                                          block-shifted to int32 before fx_vec3_normalize
 *   F:                                     Q1.30 from two Q40 sums (one 64-bit division)
 */
#include "adcs/drv_css.h"
#include "adcs/qformat.h"

#define FULL_UA (DRV_CSS_RAW_FULL * DRV_CSS_UA_PER_LSB)
#define Y_MAX_Q30 ((int32_t)0x7FFFFFFF)

static int64_t cof(int32_t a, int32_t b, int32_t c, int32_t d)
{
    /* (a b - c d) >> 36: Q28 entries -> Q20 */
    return fx_rshift_round((int64_t)a * b - (int64_t)c * d, 36u);
}

adcs_status_t css_fixed_sun(css_sun_fixed_t *out, const drv_css_sample_t *s,
                            const css_params_t *p)
{
    if (out == 0 || s == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (css_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    int64_t m60[3][3] = {{0}}, b60[3] = {0};
    int32_t y[DRV_CSS_MAX] = {0};
    bool use[DRV_CSS_MAX] = {false};
    uint32_t lit = 0u;
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        const int32_t net = s->i_uA[k] - p->dark_uA;
        if (net < p->lit_min_uA || s->i_uA[k] >= FULL_UA) {
            continue;
        }
        use[k] = true;
        lit++;
        /* y = net / G in Q1.30: net < 2^11, so net << 30 < 2^41 */
        const int64_t yq = (((int64_t)net << 30) + p->gain_uA[k] / 2) / p->gain_uA[k];
        y[k] = yq > Y_MAX_Q30 ? Y_MAX_Q30 : (int32_t)yq;
        const int32_t *n = p->normal_b_q30[k];
        for (uint32_t i = 0u; i < 3u; i++) {
            b60[i] += (int64_t)n[i] * y[k];
            for (uint32_t j = 0u; j < 3u; j++) {
                m60[i][j] += (int64_t)n[i] * n[j];
            }
        }
    }
    out->n_lit = lit;
    out->dark = lit == 0u;
    out->valid = false;
    if (lit < 3u) {
        return ADCS_OK;
    }
    int32_t m[3][3], b[3];
    for (uint32_t i = 0u; i < 3u; i++) {
        b[i] = (int32_t)fx_rshift_round(b60[i], 32u);
        for (uint32_t j = 0u; j < 3u; j++) {
            m[i][j] = (int32_t)fx_rshift_round(m60[i][j], 32u);
        }
    }
    const int64_t a00 = cof(m[1][1], m[2][2], m[1][2], m[2][1]);
    const int64_t a01 = cof(m[0][2], m[2][1], m[0][1], m[2][2]);
    const int64_t a02 = cof(m[0][1], m[1][2], m[0][2], m[1][1]);
    const int64_t a11 = cof(m[0][0], m[2][2], m[0][2], m[2][0]);
    const int64_t a12 = cof(m[0][2], m[1][0], m[0][0], m[1][2]);
    const int64_t a22 = cof(m[0][0], m[1][1], m[0][1], m[1][0]);
    const int64_t det48 = m[0][0] * a00 + m[0][1] * a01 + m[0][2] * a02;
    if (det48 < ((int64_t)p->det_min_q30 << 18)) {
        return ADCS_OK;
    }
    int64_t v48[3] = {a00 * b[0] + a01 * b[1] + a02 * b[2], a01 * b[0] + a11 * b[1] + a12 * b[2],
                      a02 * b[0] + a12 * b[1] + a22 * b[2]};
    /* block shift: the largest component below 2^30 (the direction is all that is kept) */
    int64_t big = 0;
    for (uint32_t i = 0u; i < 3u; i++) {
        const int64_t a = v48[i] < 0 ? -v48[i] : v48[i];
        big = a > big ? a : big;
    }
    unsigned sh = 0u;
    while ((big >> sh) >= ((int64_t)1 << 30) && sh < 40u) {
        sh++;
    }
    const vec3_fx_t v = {(int32_t)(v48[0] >> sh), (int32_t)(v48[1] >> sh), (int32_t)(v48[2] >> sh)};
    vec3_fx_t u;
    if (fx_vec3_normalize(&u, &v) != ADCS_OK) {
        return ADCS_OK;
    }
    int64_t num40 = 0, den40 = 0;
    for (uint32_t k = 0u; k < p->n_sensors; k++) {
        if (use[k]) {
            const int32_t *n = p->normal_b_q30[k];
            const int32_t c = (int32_t)fx_rshift_round(
                (int64_t)n[0] * u.x + (int64_t)n[1] * u.y + (int64_t)n[2] * u.z, 30u);
            num40 += fx_rshift_round((int64_t)y[k] * c, 20u);
            den40 += fx_rshift_round((int64_t)c * c, 20u);
        }
    }
    /* F = num / den [Q1.30]: |num40| < 6 * 2 * 2^40 < 2^44, so num40 << 19 < 2^63; den40 >> 11
     * keeps 19 bits or more for a lit photodiode (|n . s| >= 0.05) */
    const int64_t d29 = den40 >> 11;
    const int64_t f = d29 > 0 ? (num40 * ((int64_t)1 << 19)) / d29 : 0;
    out->flux_q30 = fx_sat32(f, 0);
    out->s_b = u;
    out->valid = true;
    return ADCS_OK;
}
