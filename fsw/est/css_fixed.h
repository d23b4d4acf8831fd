/*
 * The coarse-sun-sensor least squares, fixed point (private to fsw/est/css_num.c; twin:
 * css_float.h). Formats (qformat.h conventions):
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
#ifndef ADCS_EST_CSS_FIXED_H
#define ADCS_EST_CSS_FIXED_H

#include "adcs/drv_css.h"
#include "adcs/num.h"
#include "adcs/qformat.h"
#include "adcs/vec3.h"

/* num_t: n, y [Q1.30]; M, b [Q3.28]. num_wide_t: the Q2.60 sums, adj(M) [Q20], det, v [Q48],
 * F's sums [Q40]. */
typedef css_sun_fixed_t css_out_t;

#define CSS_Y_MAX_Q30 ((int32_t)0x7FFFFFFF)

/* y = net / G [Q1.30]: net < 2^11, so net << 30 < 2^41. */
static inline num_t css_k_y(int32_t net_uA, int32_t gain_uA)
{
    const int64_t yq = (((int64_t)net_uA << 30) + gain_uA / 2) / gain_uA;
    return yq > CSS_Y_MAX_Q30 ? CSS_Y_MAX_Q30 : (int32_t)yq;
}

/* Boresight k [Q1.30] as it is (buf unused). */
static inline const num_t *css_k_normal(num_t buf[3], const int32_t n_q30[3])
{
    (void)buf;
    return n_q30;
}

/* A Q2.60 sum -> Q3.28. */
static inline num_t css_k_narrow(num_wide_t s) { return (int32_t)fx_rshift_round(s, 32u); }

/* a b - c d of Q28 entries -> Q20. */
static inline num_wide_t css_k_cof(num_t a, num_t b, num_t c, num_t d)
{
    return fx_rshift_round((int64_t)a * b - (int64_t)c * d, 36u);
}

/* det(M) [Q48] below det_min [Q1.30]. */
static inline bool css_k_det_small(num_wide_t det, int32_t det_min_q30)
{
    return det < ((int64_t)det_min_q30 << 18);
}

/* v / |v| [Q1.30] from v [Q48]: block shift, the largest component below 2^30 (the
 * direction is all that is kept). */
static inline adcs_status_t css_k_unit(num_vec3_t *u, const num_wide_t v48[3])
{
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
    return fx_vec3_normalize(u, &v);
}

/* n . u [Q1.30]. */
static inline num_t css_k_cos(const num_t n[3], const num_vec3_t *u)
{
    return (int32_t)fx_rshift_round((int64_t)n[0] * u->x + (int64_t)n[1] * u->y + (int64_t)n[2] * u->z,
                                    30u);
}

/* a b [Q40] of two Q1.30 values. */
static inline num_wide_t css_k_prod40(num_t a, num_t b)
{
    return fx_rshift_round((int64_t)a * b, 20u);
}

/* F = num / den [Q1.30]: |num40| < 6 * 2 * 2^40 < 2^44, so num40 << 19 < 2^63; den40 >> 11
 * keeps 19 bits or more for a lit photodiode (|n . s| >= 0.05). */
static inline void css_k_flux(css_out_t *out, num_wide_t num40, num_wide_t den40)
{
    const int64_t d29 = den40 >> 11;
    const int64_t f = d29 > 0 ? (num40 * ((int64_t)1 << 19)) / d29 : 0;
    out->flux_q30 = fx_sat32(f, 0);
}

#endif /* ADCS_EST_CSS_FIXED_H */
