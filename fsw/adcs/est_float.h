/*
 * Attitude estimation in the application, the single-precision side of est_num.c (private;
 * its twin is est_fixed.h): the same names over the float units of fsw/est and
 * fsw/ephem, values in the units of their names (rad/s, nT, A m^2).
 */
#ifndef ADCS_EST_FLOAT_H
#define ADCS_EST_FLOAT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_est.h"
#include "adcs/num.h"
#include "adcs/triad.h"

typedef mekf_float_t est_mekf_t;
typedef rdip_float_t est_rdip_t;
typedef rdip_float_out_t est_rdip_out_t;
typedef css_sun_float_t est_css_t;

#define est_k_mekf_init mekf_float_init
#define est_k_mekf_init_attitude mekf_float_init_attitude
#define est_k_mekf_prop mekf_float_propagate
#define est_k_mekf_update mekf_float_update
#define est_k_triad fl_triad
#define est_k_css css_float_sun
#define est_k_sun_eci sun_float_eci
#define est_k_sun_visible sun_float_visible
#define est_k_rdip_init rdip_float_init
#define est_k_rdip_solve rdip_float_estimate

/* The sunlit threshold of the visible fraction of the disc [Q1.30] as a fraction. */
static inline num_t est_k_lit_min(int32_t lit_min_q30)
{
    return (float)lit_min_q30 / (float)FX_ONE(FX_UNIT_FRAC);
}

static inline adcs_status_t est_k_mag_unit(num_vec3_t *u, const int32_t b_nT[3])
{
    const vec3_fl_t b = {(float)b_nT[0], (float)b_nT[1], (float)b_nT[2]};
    return fl_vec3_normalize(u, &b);
}

/* b_i = R3(theta)^T b_e, unit (adcs/orb.h). */
static inline adcs_status_t est_k_field_eci(num_vec3_t *u, const num_vec3_t *b_e,
                                            const num_orb_state_t *os)
{
    const float c = os->cos_era, s = os->sin_era;
    const vec3_fl_t b_i = {c * b_e->x - s * b_e->y, s * b_e->x + c * b_e->y, b_e->z};
    return fl_vec3_normalize(u, &b_i);
}

/* m [uA m^2] x 1e-6 x pulse / cycle [A m^2]. */
static inline num_vec3_t est_k_dipole_mean(const int32_t m_uAm2[3], uint32_t pulse_us,
                                           uint32_t cycle_us)
{
    const float g = 1e-6f * (float)pulse_us / (float)cycle_us;
    return (num_vec3_t){(float)m_uAm2[0] * g, (float)m_uAm2[1] * g, (float)m_uAm2[2] * g};
}

static inline adcs_status_t est_k_rdip_step(est_rdip_t *e, const rdip_params_t *p,
                                            const num_vec3_t *w_b, const int32_t b_nT[3],
                                            const num_vec3_t *m_Am2, const num_vec3_t *nadir_b,
                                            num_t w_o, uint32_t dt_us, bool valid)
{
    const vec3_fl_t b = {(float)b_nT[0], (float)b_nT[1], (float)b_nT[2]};
    return rdip_float_step(e, p, w_b, &b, m_Am2, nadir_b, w_o, dt_us, valid);
}

/* cos(asin(R_E / r) - margin) at the onboard radius. */
static inline num_t est_k_cos_earth(const num_orb_state_t *os)
{
    const float m = (float)EST_SUN_EARTH_MARGIN_DEG * 0.017453293f;
    if (!(os->r_m > (float)SUN_R_EARTH_M)) {
        return 1.0f;
    }
    const float sa = (float)SUN_R_EARTH_M / os->r_m;
    const float ca = sqrtf(1.0f - sa * sa);
    return ca * cosf(m) + sa * sinf(m);
}

/* A unit quantity (|v| <= 1) as Q1.30 for the albedo prediction's integer arithmetic. */
static inline int32_t est_k_q30(num_t v) { return (int32_t)(v * 1073741824.0f); }

/* The sine of the Earth's angular radius, R / r [Q1.30] (1 at or below the surface). */
static inline int32_t est_k_sin_earth_q30(const num_orb_state_t *os)
{
    return os->r_m > (float)SUN_R_EARTH_M ? est_k_q30((float)SUN_R_EARTH_M / os->r_m) : (1 << 30);
}

static inline num_t est_k_dot(const num_vec3_t *a, const num_vec3_t *b)
{
    return a->x * b->x + a->y * b->y + a->z * b->z;
}

static inline bool est_k_dot_close(num_t a, num_t b)
{
    return fabsf(a - b) <= (float)EST_TRIAD_DOT_TOL_Q30 / (float)FX_ONE(FX_UNIT_FRAC);
}

#endif /* ADCS_EST_FLOAT_H */
