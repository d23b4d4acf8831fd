/*
 * Onboard Sun model (adcs/sun.h), one source for both number systems: the formula on the
 * integer phases of sun.c and the shadow test; the formats and the arithmetic of each system
 * are in the private pair sun_fixed.h / sun_float.h.
 */
#include <stdbool.h>

#include "adcs/sun.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "sun_fixed.h"
#define sun_num_eci sun_fixed_eci /* adcs/sun.h */
#define sun_num_visible sun_fixed_visible
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "sun_float.h"
#define sun_num_eci sun_float_eci
#define sun_num_visible sun_float_visible
#else
#error "sun_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

adcs_status_t sun_num_eci(num_vec3_t *s_i, num_t *dist_au, const sun_params_t *p, uint64_t t_us)
{
    uint32_t l, g;
    if (s_i == 0 || dist_au == 0) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = sun_phases(&l, &g, p, t_us);
    if (st != ADCS_OK) {
        return st;
    }
    num_t sg, cg, s2g, c2g, sl, cl;
    sun_k_sincos_phase(&sg, &cg, g);
    sun_k_double(&s2g, &c2g, sg, cg);
    sun_k_sincos_lambda(&sl, &cl, l, sg, s2g);
    sun_k_equatorial(s_i, sl, cl);
    *dist_au = sun_k_dist(cg, c2g);
    return ADCS_OK;
}

adcs_status_t sun_num_visible(num_t *frac, const sun_pos_t r_i_m[3], const num_vec3_t *s_i)
{
    if (frac == 0 || r_i_m == 0 || s_i == 0) {
        return ADCS_E_NULL;
    }
    if (!sun_k_finite(r_i_m, s_i)) {
        return ADCS_E_NAN;
    }
    const num_vec3_t r = {r_i_m[0], r_i_m[1], r_i_m[2]};
    num_t rn;
    num_vec3_t e;
    if (sun_k_norm(&rn, &r) != ADCS_OK || !sun_k_above_earth(rn) ||
        sun_k_down(&e, &r, rn) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    /* c: the angle between the Sun and the Earth's centre (e) seen from the spacecraft */
    num_vec3_t x;
    num_t d, xn;
    sun_k_cross(&x, &e, s_i);
    sun_k_dot(&d, &e, s_i);
    (void)sun_k_norm(&xn, &x);
    const num_t c = sun_k_atan2(xn, d);
    *frac = sun_k_frac(c, sun_k_earth_angle(rn));
    return ADCS_OK;
}
