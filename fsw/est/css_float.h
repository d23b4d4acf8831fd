/*
 * The coarse-sun-sensor least squares, single precision (private to fsw/est/css_num.c; twin:
 * css_fixed.h).
 */
#ifndef ADCS_EST_CSS_FLOAT_H
#define ADCS_EST_CSS_FLOAT_H

#include "adcs/drv_css.h"
#include "adcs/vec3.h"

typedef float css_num_t;
typedef float css_wide_t;
typedef vec3_fl_t css_vec3_t;
typedef css_sun_float_t css_out_t;

static inline css_num_t css_k_y(int32_t net_uA, int32_t gain_uA)
{
    return (float)net_uA / (float)gain_uA;
}

/* Boresight k [Q1.30] as floats, in buf. */
static inline const css_num_t *css_k_normal(css_num_t buf[3], const int32_t n_q30[3])
{
    for (uint32_t i = 0u; i < 3u; i++) {
        buf[i] = (float)n_q30[i] * (1.0f / 1073741824.0f);
    }
    return buf;
}

static inline css_wide_t css_k_mac(css_wide_t acc, css_num_t a, css_num_t b) { return acc + a * b; }

static inline css_num_t css_k_narrow(css_wide_t s) { return s; }

static inline css_wide_t css_k_cof(css_num_t a, css_num_t b, css_num_t c, css_num_t d)
{
    return a * b - c * d;
}

/* det(M) below det_min [Q1.30] (a NaN is). */
static inline bool css_k_det_small(css_wide_t det, int32_t det_min_q30)
{
    return !(det >= (float)det_min_q30 * (1.0f / 1073741824.0f));
}

static inline adcs_status_t css_k_unit(css_vec3_t *u, const css_wide_t v[3])
{
    const vec3_fl_t w = {v[0], v[1], v[2]};
    return fl_vec3_normalize(u, &w);
}

static inline css_num_t css_k_cos(const css_num_t n[3], const css_vec3_t *u)
{
    return n[0] * u->x + n[1] * u->y + n[2] * u->z;
}

static inline css_wide_t css_k_prod40(css_num_t a, css_num_t b) { return a * b; }

static inline void css_k_flux(css_out_t *out, css_wide_t num, css_wide_t den)
{
    out->flux = den > 0.0f ? num / den : 0.0f;
}

#endif /* ADCS_EST_CSS_FLOAT_H */
