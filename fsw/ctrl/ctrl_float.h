/*
 * The single-precision arithmetic of the control laws (private to fsw/ctrl; its twin is
 * ctrl_fixed.h): the saturation's scale factor (ctrl_num.c) and what B-dot (bdot_num.c) and
 * the pointing law (pointing_num.c) compute in floats: field in nT, dB/dt in nT/s, rate in
 * rad/s, dipole in A m^2, inertia in kg m^2, energy in J. Nothing here sets *sat: a float
 * result leaves no format (only the coil limits clip it).
 */
#ifndef ADCS_CTRL_FLOAT_H
#define ADCS_CTRL_FLOAT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/ctrl.h"
#include "adcs/num.h"
#include "adcs/pointing.h"

/* ---- saturation ------------------------------------------------------------------------ */

/* The largest per-axis dipole limit a table may hold [A m^2]. */
#define CTRL_DIPOLE_MAX 100.0f

typedef float ctrl_scale_t;

/* SCALE: the factor f in (0, 1] that brings every axis inside its limit; returns whether any
 * axis was beyond it. */
static inline bool ctrl_scale_factor(ctrl_scale_t *f, const num_t m[3], const num_t m_max[3])
{
    bool sat = false;
    float g = 1.0f;
    for (int i = 0; i < 3; i++) {
        float a = (m[i] < 0.0f) ? -m[i] : m[i];
        if (a * g > m_max[i]) {
            g = m_max[i] / a;
            sat = true;
        }
    }
    *f = g;
    return sat;
}

/* f m; rounding of the product may leave a hair outside: clamp the last ulp. */
static inline num_t ctrl_scale(num_t m, ctrl_scale_t f, num_t m_max)
{
    const float v = m * f;
    return (v > m_max) ? m_max : (v < -m_max) ? -m_max : v;
}

/* ---- B-dot (bdot_num.c) ----------------------------------------------------------------- */

typedef float bdot_b2_t;   /* |B|^2 [nT^2] */
typedef float bdot_gain_t; /* k [N m s] */

/* The table's fields whose unit or type is the format's, written as !(in range) by the
 * callers' shape so that NaN fails. */
static inline bool bdot_gain_ok(const bdot_float_params_t *p)
{
    return p->k_Nms >= 0.0f && p->k_Nms <= 1.0f;
}

static inline bool bdot_tau_ok(const bdot_float_params_t *p)
{
    return p->tau_s >= 0.0f && p->tau_s <= 100.0f;
}

#define BDOT_DEADBAND_MAX 10000.0f

/* No NaN or infinity in v. */
static inline bool bdot_finite(const num_vec3_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

/* The derivative filter over dt_us (> 0): backward difference over the actual sample interval,
 * then y = d on the first difference, else the low-pass y += a (d - y), a = dt / (tau + dt)
 * (backward-Euler discretisation of tau y' = d - y). */
static inline void bdot_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                              int64_t dt_us, bool first, const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float dt_s = (float)dt_us * 1e-6f;
    const float a = dt_s / (p->tau_s + dt_s);
    for (int i = 0; i < 3; i++) {
        const float d = (b_nT[i] - b_prev[i]) / dt_s;
        y[i] = first ? d : y[i] + a * (d - y[i]);
    }
}

static inline bdot_b2_t bdot_b2(const num_t b_nT[3])
{
    return b_nT[0] * b_nT[0] + b_nT[1] * b_nT[1] + b_nT[2] * b_nT[2];
}

/* |B| below b_min (no command). */
static inline bool bdot_weak(bdot_b2_t b2_nT2, const bdot_float_params_t *p)
{
    return b2_nT2 < p->b_min_nT * p->b_min_nT;
}

/* BCROSS: m = (k/|B|^2)(W x B); with B in nT, k in N m s and W in rad/s the units give
 * 1e-9 * 1e18 / 1e9 = 1, so m is in A m^2. */
static inline void bdot_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                               bdot_b2_t b2_nT2, const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float f = p->k_Nms * 1e9f / b2_nT2;
    m_Am2[0] = f * (w_rad_s[1] * b_nT[2] - w_rad_s[2] * b_nT[1]);
    m_Am2[1] = f * (w_rad_s[2] * b_nT[0] - w_rad_s[0] * b_nT[2]);
    m_Am2[2] = f * (w_rad_s[0] * b_nT[1] - w_rad_s[1] * b_nT[0]);
}

/* DERIV: m = -(k/|B|^2) dB/dt: k [N m s] * (nT/s) / nT^2 -> 1e-9 * 1e-9 / 1e-18 = 1. */
static inline void bdot_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3], bdot_b2_t b2_nT2,
                                     const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float f = -p->k_Nms * 1e9f / b2_nT2;
    for (int i = 0; i < 3; i++) {
        m_Am2[i] = f * dbdt_nT_s[i];
    }
}

/* |dB/dt| [nT/s] rounded, saturated to UINT32_MAX. */
static inline uint32_t bdot_norm_nT_s(const num_vec3_t *d)
{
    float n = sqrtf(d->x * d->x + d->y * d->y + d->z * d->z);
    if (!(n < 4.0e9f)) {
        return UINT32_MAX;
    }
    return (uint32_t)(n + 0.5f);
}

/* The Avanzini-Giulietti gain's arguments: n in (0, 0.01] rad/s, xi_m in [0, pi], J_min in
 * (0, 2048] kg m^2 (false for NaN). */
static inline bool bdot_gain_ag_args_ok(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2)
{
    return (n_rad_s > 0.0f && n_rad_s <= 0.01f) && (xi_m_rad >= 0.0f && xi_m_rad <= 3.1415927f) &&
           (j_min_kgm2 > 0.0f && j_min_kgm2 <= 2048.0f);
}

/* k = 2 n (1 + sin xi_m) J_min. */
static inline adcs_status_t bdot_gain_ag_k(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2,
                                           bdot_gain_t *k_Nms)
{
    *k_Nms = 2.0f * n_rad_s * (1.0f + sinf(xi_m_rad)) * j_min_kgm2;
    return ADCS_OK;
}

#endif /* ADCS_CTRL_FLOAT_H */
