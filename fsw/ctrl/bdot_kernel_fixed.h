/*
 * B-dot, the fixed-point arithmetic of one step of bdot_num.c (private to fsw/ctrl; its twin is
 * bdot_kernel_float.h). Formats: field Q19.12 nT, dB/dt Q19.12 nT/s, rate Q3.28 rad/s, dipole
 * Q7.24 A m^2. The gain factor f = k / |B|^2 [A m^2 per nT/s] is formed once per step in Q32
 * (int64) from k_nNms and |B|^2 in whole nT^2: m [Q24] = f [Q32] * dBdt [Q12] >> (32 + 12 - 24).
 * Every product that could leave its format sets *sat (the step then reports ADCS_E_SATURATED).
 */
#ifndef ADCS_BDOT_KERNEL_FIXED_H
#define ADCS_BDOT_KERNEL_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/num.h"
#include "ctrl_sat_fixed.h"

/* f = k/|B|^2 [A m^2 / (nT/s)] in int64 Q32, clamped to |f| <= 2^31 LSB (0.5). */
#define BDOT_F_FRAC 32

typedef uint64_t bdot_b2_t; /* |B|^2 [nT^2, Q0] */

static inline void bdot_kernel_get(num_t a[3], const num_vec3_t *v)
{
    ctrl_fx_get(a, v);
}

static inline void bdot_kernel_put(num_vec3_t *v, const num_t a[3])
{
    ctrl_fx_put(v, a);
}

/* Every input usable (fixed point has no NaN). */
static inline bool bdot_kernel_finite(const num_vec3_t *v)
{
    (void)v;
    return true;
}

/* The derivative filter over dt_us (> 0): d = (b - b_prev) / dt, then y = d on the first
 * difference, else y += a (d - y) with a = dt / (tau + dt) (backward Euler of tau y' = d - y). */
static inline void bdot_kernel_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                                     int64_t dt_us, bool first, const bdot_fixed_params_t *p,
                                     bool *sat)
{
    /* a in Q1.30 */
    const int64_t a_q30 = (dt_us << FX_UNIT_FRAC) / (dt_us + (int64_t)p->tau_us);
    for (int i = 0; i < 3; i++) {
        /* d [Q12 nT/s] = dB [Q12 nT] * 1e6 / dt [us]; |dB| < 2^32, so the product < 2^52. */
        const int64_t db = (int64_t)b_nT[i] - (int64_t)b_prev[i];
        const int64_t num = db * 1000000;
        const int64_t d = (num >= 0) ? (num + dt_us / 2) / dt_us : -((-num + dt_us / 2) / dt_us);
        const int32_t d32 = fx_sat32(d, sat);
        if (first) {
            y[i] = d32;
        } else {
            const int64_t e = (int64_t)d32 - (int64_t)y[i];
            y[i] = fx_sat32((int64_t)y[i] + fx_rshift_round(e * a_q30, FX_UNIT_FRAC), sat);
        }
    }
}

/* |B|^2 in whole nT^2: components rounded to Q6, squared (Q12, < 2^52), shifted to Q0. */
static inline bdot_b2_t bdot_kernel_b2(const num_t b_nT[3])
{
    const unsigned q6 = 6u;
    uint64_t b2_q12 = 0u;
    for (int i = 0; i < 3; i++) {
        const int64_t c = fx_rshift_round(b_nT[i], FX_FIELD_FRAC - q6);
        b2_q12 += (uint64_t)(c * c);
    }
    return (uint64_t)fx_rshift_round((int64_t)b2_q12, 2u * q6);
}

/* |B| below b_min (no command). */
static inline bool bdot_kernel_weak(bdot_b2_t b2_nT2, const bdot_fixed_params_t *p)
{
    return b2_nT2 < (uint64_t)((int64_t)p->b_min_nT * p->b_min_nT);
}

/* f = k_nNms / |B|^2 in Q32; |B|^2 [nT^2, Q0] >= b_min^2 >= 1e4. */
static inline int64_t bdot_kernel_gain_q32(uint32_t k_nNms, bdot_b2_t b2_nT2, bool *sat)
{
    int64_t f = (int64_t)(((uint64_t)k_nNms << BDOT_F_FRAC) / b2_nT2);
    if (f > INT32_MAX) {
        *sat = true;
        f = INT32_MAX;
    }
    return f;
}

/* BCROSS: m = (k/|B|^2) (W x B). */
static inline void bdot_kernel_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                                      bdot_b2_t b2_nT2, const bdot_fixed_params_t *p, bool *sat)
{
    const int64_t f = bdot_kernel_gain_q32(p->k_nNms, b2_nT2, sat);
    /* (W x B): Q28 * Q12 = Q40, difference in int64 (< 2^63 for |W| < 8, |B| < 2^19), to Q12
     * FX_RATE_FIELD_FRAC by >> 28. */
    int64_t c[3];
    c[0] = (int64_t)w_rad_s[1] * b_nT[2] - (int64_t)w_rad_s[2] * b_nT[1];
    c[1] = (int64_t)w_rad_s[2] * b_nT[0] - (int64_t)w_rad_s[0] * b_nT[2];
    c[2] = (int64_t)w_rad_s[0] * b_nT[1] - (int64_t)w_rad_s[1] * b_nT[0];
    for (int i = 0; i < 3; i++) {
        const int32_t c12 = fx_sat32(ctrl_rshift64(c[i], FX_RATE_FRAC), sat);
        const int64_t m = ctrl_rshift64(f * c12, BDOT_F_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* DERIV: m = -(k/|B|^2) dB/dt. */
static inline void bdot_kernel_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3],
                                            bdot_b2_t b2_nT2, const bdot_fixed_params_t *p,
                                            bool *sat)
{
    const int64_t f = bdot_kernel_gain_q32(p->k_nNms, b2_nT2, sat);
    for (int i = 0; i < 3; i++) {
        /* |f| <= 2^31, |dBdt| <= 2^31: the product fits int64. */
        const int64_t m =
            ctrl_rshift64(-f * dbdt_nT_s[i], BDOT_F_FRAC + FX_FIELD_RATE_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* The coil limits by mode (adcs/ctrl.h); returns whether m was brought inside them. */
static inline bool bdot_kernel_clip(num_t m_Am2[3], const num_t m_max[3], ctrl_sat_t mode)
{
    return ctrl_sat_fixed(m_Am2, m_max, mode);
}

#endif /* ADCS_BDOT_KERNEL_FIXED_H */
