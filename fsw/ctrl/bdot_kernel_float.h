/*
 * B-dot, the single-precision arithmetic of one step of bdot_num.c (private to fsw/ctrl; its
 * twin is bdot_kernel_fixed.h). Field in nT, dB/dt in nT/s, rate in rad/s, dipole in A m^2.
 */
#ifndef ADCS_BDOT_KERNEL_FLOAT_H
#define ADCS_BDOT_KERNEL_FLOAT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/num.h"
#include "ctrl_sat_float.h"

typedef float bdot_b2_t; /* |B|^2 [nT^2] */

static inline void bdot_kernel_get(num_t a[3], const num_vec3_t *v)
{
    ctrl_fl_get(a, v);
}

static inline void bdot_kernel_put(num_vec3_t *v, const num_t a[3])
{
    ctrl_fl_put(v, a);
}

/* No NaN or infinity in v. */
static inline bool bdot_kernel_finite(const num_vec3_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

/* The derivative filter over dt_us (> 0): backward difference over the actual sample interval,
 * then y = d on the first difference, else the low-pass y += a (d - y), a = dt / (tau + dt)
 * (backward-Euler discretisation of tau y' = d - y). *sat is never set. */
static inline void bdot_kernel_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                                     int64_t dt_us, bool first, const bdot_float_params_t *p,
                                     bool *sat)
{
    (void)sat;
    const float dt_s = (float)dt_us * 1e-6f;
    const float a = dt_s / (p->tau_s + dt_s);
    for (int i = 0; i < 3; i++) {
        const float d = (b_nT[i] - b_prev[i]) / dt_s;
        y[i] = first ? d : y[i] + a * (d - y[i]);
    }
}

static inline bdot_b2_t bdot_kernel_b2(const num_t b_nT[3])
{
    return b_nT[0] * b_nT[0] + b_nT[1] * b_nT[1] + b_nT[2] * b_nT[2];
}

/* |B| below b_min (no command). */
static inline bool bdot_kernel_weak(bdot_b2_t b2_nT2, const bdot_float_params_t *p)
{
    return b2_nT2 < p->b_min_nT * p->b_min_nT;
}

/* BCROSS: m = (k/|B|^2)(W x B); with B in nT, k in N m s and W in rad/s the units give
 * 1e-9 * 1e18 / 1e9 = 1, so m is in A m^2. */
static inline void bdot_kernel_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                                      bdot_b2_t b2_nT2, const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float f = p->k_Nms * 1e9f / b2_nT2;
    m_Am2[0] = f * (w_rad_s[1] * b_nT[2] - w_rad_s[2] * b_nT[1]);
    m_Am2[1] = f * (w_rad_s[2] * b_nT[0] - w_rad_s[0] * b_nT[2]);
    m_Am2[2] = f * (w_rad_s[0] * b_nT[1] - w_rad_s[1] * b_nT[0]);
}

/* DERIV: m = -(k/|B|^2) dB/dt: k [N m s] * (nT/s) / nT^2 -> 1e-9 * 1e-9 / 1e-18 = 1. */
static inline void bdot_kernel_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3],
                                            bdot_b2_t b2_nT2, const bdot_float_params_t *p,
                                            bool *sat)
{
    (void)sat;
    const float f = -p->k_Nms * 1e9f / b2_nT2;
    for (int i = 0; i < 3; i++) {
        m_Am2[i] = f * dbdt_nT_s[i];
    }
}

/* The coil limits by mode (adcs/ctrl.h); returns whether m was brought inside them. */
static inline bool bdot_kernel_clip(num_t m_Am2[3], const num_t m_max[3], ctrl_sat_t mode)
{
    return ctrl_sat_float(m_Am2, m_max, mode);
}

#endif /* ADCS_BDOT_KERNEL_FLOAT_H */
