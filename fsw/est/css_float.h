/*
 * The coarse-sun-sensor least squares, single precision (private to fsw/est/css_num.c; twin:
 * css_fixed.h).
 */
#ifndef ADCS_EST_CSS_FLOAT_H
#define ADCS_EST_CSS_FLOAT_H

#include "adcs/drv_css.h"
#include "adcs/num.h"
#include "adcs/vec3.h"

typedef css_sun_float_t css_out_t;

static inline num_t css_k_y(int32_t net_uA, int32_t gain_uA)
{
    return (float)net_uA / (float)gain_uA;
}

/* Boresight k [Q1.30] as floats, in buf. */
static inline const num_t *css_k_normal(num_t buf[3], const int32_t n_q30[3])
{
    for (uint32_t i = 0u; i < 3u; i++) {
        buf[i] = (float)n_q30[i] * (1.0f / 1073741824.0f);
    }
    return buf;
}

static inline num_t css_k_narrow(num_wide_t s) { return s; }

static inline num_wide_t css_k_cof(num_t a, num_t b, num_t c, num_t d) { return a * b - c * d; }

/* det(M) below det_min [Q1.30] (a NaN is). */
static inline bool css_k_det_small(num_wide_t det, int32_t det_min_q30)
{
    return !(det >= (float)det_min_q30 * (1.0f / 1073741824.0f));
}

static inline adcs_status_t css_k_unit(num_vec3_t *u, const num_wide_t v[3])
{
    const vec3_fl_t w = {v[0], v[1], v[2]};
    return fl_vec3_normalize(u, &w);
}

static inline num_t css_k_cos(const num_t n[3], const num_vec3_t *u)
{
    return n[0] * u->x + n[1] * u->y + n[2] * u->z;
}

static inline num_wide_t css_k_prod40(num_t a, num_t b) { return a * b; }

static inline void css_k_flux(css_out_t *out, num_wide_t num, num_wide_t den)
{
    out->flux = den > 0.0f ? num / den : 0.0f;
}

#endif /* ADCS_EST_CSS_FLOAT_H */
