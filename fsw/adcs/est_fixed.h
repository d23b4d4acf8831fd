/*
 * Attitude estimation in the application, the fixed-point side of est_num.c (private; its twin
 * is est_float.h): the names of the twin units of fsw/est it calls, and the format arithmetic
 * between them and fsw/ephem. Formats (adcs/qformat.h): unit vectors and quaternions
 * Q1.30, rates Q3.28, the field Q19.12 nT, dipoles Q7.24 A m^2.
 */
#ifndef ADCS_EST_FIXED_H
#define ADCS_EST_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_est.h"
#include "adcs/fxmath.h"
#include "adcs/num.h"
#include "adcs/triad.h"

typedef mekf_fixed_t est_mekf_t;
typedef rdip_fixed_t est_rdip_t;
typedef rdip_fixed_out_t est_rdip_out_t;
typedef css_sun_fixed_t est_css_t;

/* The twin units est_num.c calls (adcs/mekf.h, adcs/triad.h, adcs/drv_css.h, adcs/sun.h,
 * adcs/rdip.h, adcs/quat.h). */
#define est_k_mekf_init mekf_fixed_init
#define est_k_mekf_init_attitude mekf_fixed_init_attitude
#define est_k_mekf_prop mekf_fixed_propagate
#define est_k_mekf_update mekf_fixed_update
#define est_k_triad fx_triad
#define est_k_css css_fixed_sun
#define est_k_sun_eci sun_fixed_eci
#define est_k_sun_visible sun_fixed_visible
#define est_k_rdip_init rdip_fixed_init
#define est_k_rdip_solve rdip_fixed_estimate

/* The sunlit threshold of the visible fraction of the disc [Q1.30], as it is. */
static inline num_t est_k_lit_min(int32_t lit_min_q30) { return lit_min_q30; }

/* A field sample [nT, integer] as a unit vector [Q1.30] (|b| < 2^18 nT: any format goes). */
static inline adcs_status_t est_k_mag_unit(num_vec3_t *u, const int32_t b_nT[3])
{
    const vec3_fx_t b = {b_nT[0], b_nT[1], b_nT[2]};
    return fx_vec3_normalize(u, &b);
}

/* The Earth-frame field [nT, Q19.12] in ECI, unit [Q1.30]: b_i = R3(theta)^T b_e, i.e.
 * x_i = c x_e - s y_e, y_i = s x_e + c y_e, z_i = z_e (adcs/orb.h); |b_e| < 2^31 and
 * |c|, |s| <= 2^30, so each product stays below 2^61. */
static inline adcs_status_t est_k_field_eci(num_vec3_t *u, const num_vec3_t *b_e,
                                            const num_orb_state_t *os)
{
    const int64_t c = os->cos_era_q30, s = os->sin_era_q30;
    const vec3_fx_t b_i = {(int32_t)((c * b_e->x - s * b_e->y) >> FX_UNIT_FRAC),
                           (int32_t)((s * b_e->x + c * b_e->y) >> FX_UNIT_FRAC), b_e->z};
    return fx_vec3_normalize(u, &b_i);
}

/* n / d to nearest, ties up (the rounding of fx_rshift_round), d > 0. */
static inline int64_t est_k_div_round(int64_t n, int64_t d)
{
    const int64_t v = n + d / 2;
    return v >= 0 ? v / d : -((-v + d - 1) / d);
}

/* The dipole a command [uA m^2] realises over a cycle [A m^2, Q7.24]: m 2^24 / 10^6 (|m| <
 * 2^31: below 2^55), then times pulse / cycle (a Q7.24 value times pulse_us <= 2^20 stays below
 * 2^51), each rounded. */
static inline num_vec3_t est_k_dipole_mean(const int32_t m_uAm2[3], uint32_t pulse_us,
                                           uint32_t cycle_us)
{
    int32_t r[3];
    for (int i = 0; i < 3; i++) {
        const int64_t q24 = est_k_div_round((int64_t)m_uAm2[i] * FX_ONE64(FX_DIPOLE_FRAC), 1000000);
        r[i] = (int32_t)est_k_div_round(q24 * (int64_t)pulse_us, (int64_t)cycle_us);
    }
    return (num_vec3_t){r[0], r[1], r[2]};
}

/* The field sample goes in as the integer nT it is. */
#define est_k_rdip_step rdip_fixed_step

/* cos(asin(R_E / r) - margin) [Q1.30] at the onboard radius: cos a cos m + sin a sin m with
 * sin a = R_E / r, cos a = sqrt(1 - sin^2 a) (r above the Earth's radius). */
static inline num_t est_k_cos_earth(const num_orb_state_t *os)
{
    /* cos, sin EST_SUN_EARTH_MARGIN_DEG (10 deg) [Q1.30] */
    static const int64_t cm = 1057429273, sm = 186453311;
    if (os->r_m <= SUN_R_EARTH_M) {
        return FX_ONE(FX_UNIT_FRAC);
    }
    const int64_t sa = ((int64_t)SUN_R_EARTH_M << FX_UNIT_FRAC) / os->r_m;
    const int64_t ca = (int64_t)fx_isqrt64((uint64_t)(((int64_t)1 << 60) - sa * sa));
    return (num_t)((ca * cm + sa * sm) >> FX_UNIT_FRAC);
}

/* A unit quantity as Q1.30 (the albedo prediction's integer arithmetic): as it is. */
static inline int32_t est_k_q30(num_t v) { return v; }

/* The sine of the Earth's angular radius, R / r [Q1.30] (1 at or below the surface). */
static inline int32_t est_k_sin_earth_q30(const num_orb_state_t *os)
{
    return os->r_m <= SUN_R_EARTH_M ? FX_ONE(FX_UNIT_FRAC)
                                    : (int32_t)(((int64_t)SUN_R_EARTH_M << FX_UNIT_FRAC) / os->r_m);
}

/* a . b for unit vectors [Q1.30]. */
static inline num_t est_k_dot(const num_vec3_t *a, const num_vec3_t *b)
{
    return (num_t)(((int64_t)a->x * b->x + (int64_t)a->y * b->y + (int64_t)a->z * b->z) >> FX_UNIT_FRAC);
}

/* |a - b| <= the TRIAD tolerance, for two dot products [Q1.30]. */
static inline bool est_k_dot_close(num_t a, num_t b)
{
    const int64_t d = (int64_t)a - b;
    return d <= EST_TRIAD_DOT_TOL_Q30 && d >= -EST_TRIAD_DOT_TOL_Q30;
}

#endif /* ADCS_EST_FIXED_H */
