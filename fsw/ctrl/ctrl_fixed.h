/*
 * The fixed-point arithmetic of the control laws (private to fsw/ctrl; its twin is
 * ctrl_float.h): the saturation's scale factor (ctrl_num.c), int64 helpers, and the Q-format
 * arithmetic of B-dot (bdot_num.c) and of the pointing law (pointing_num.c). Formats
 * (adcs/qformat.h): field Q19.12 nT, dB/dt Q19.12 nT/s, W x B Q19.12 rad/s nT, rate Q3.28 rad/s,
 * q and unit vectors Q1.30, dipole Q7.24 A m^2, inertia Q11.20 kg m^2, energy int64 Q23.40 J,
 * pointing gain Q3.28. Every product that could leave its format sets *sat (the law then
 * reports ADCS_E_SATURATED).
 */
#ifndef ADCS_CTRL_FIXED_H
#define ADCS_CTRL_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/ctrl.h"
#include "adcs/fxmath.h"
#include "adcs/num.h"
#include "adcs/pointing.h"
#include "adcs/qformat.h"

/* ---- saturation and int64 helpers ----------------------------------------------------- */

/* The largest per-axis dipole limit a table may hold: 100 A m^2. */
#define CTRL_DIPOLE_MAX (100 * FX_ONE(FX_DIPOLE_FRAC))

typedef int64_t ctrl_scale_t; /* Q1.30 */

/* SCALE: f = min_i m_max_i / |m_i| over the axes beyond their limit, in Q1.30; returns
 * whether any was. */
static inline bool ctrl_scale_factor(ctrl_scale_t *f, const num_t m[3], const num_t m_max[3])
{
    bool sat = false;
    int64_t f_q30 = (int64_t)1 << FX_UNIT_FRAC;
    for (int i = 0; i < 3; i++) {
        int64_t a = (m[i] < 0) ? -(int64_t)m[i] : (int64_t)m[i];
        if (a > m_max[i]) {
            int64_t fi = ((int64_t)m_max[i] << FX_UNIT_FRAC) / a;
            if (fi < f_q30) {
                f_q30 = fi;
            }
            sat = true;
        }
    }
    *f = f_q30;
    return sat;
}

/* f m, clamped to +-m_max after rounding toward -inf (|f m| <= m_max + 1). */
static inline num_t ctrl_scale(num_t m, ctrl_scale_t f_q30, num_t m_max)
{
    int64_t v = ((int64_t)m * f_q30) >> FX_UNIT_FRAC;
    return (v > m_max) ? m_max : (v < -(int64_t)m_max) ? -m_max : (num_t)v;
}

/* a * b in int64, saturated (never wraps); sets *sat when clipped. */
static inline int64_t ctrl_mul64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_mul_overflow(a, b, &r)) {
        *sat = true;
        return ((a < 0) != (b < 0)) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* a + b in int64, saturated. */
static inline int64_t ctrl_add64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_add_overflow(a, b, &r)) {
        *sat = true;
        return (a < 0) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* Rounding right shift of an int64 that cannot overflow on the rounding add. */
static inline int64_t ctrl_rshift64(int64_t v, unsigned shift)
{
    if (shift == 0u) {
        return v;
    }
    if (v > INT64_MAX - ((int64_t)1 << (shift - 1u))) {
        return v >> shift;
    }
    return (v + ((int64_t)1 << (shift - 1u))) >> shift;
}

/* c = a x b in int64 (Q of a plus Q of b): for a rate |W| < 8 [Q3.28] and a field |B| < 2^19
 * [Q19.12] each product is < 2^61, so the difference fits. */
static inline void ctrl_cross64(int64_t c[3], const num_t a[3], const num_t b[3])
{
    c[0] = (int64_t)a[1] * b[2] - (int64_t)a[2] * b[1];
    c[1] = (int64_t)a[2] * b[0] - (int64_t)a[0] * b[2];
    c[2] = (int64_t)a[0] * b[1] - (int64_t)a[1] * b[0];
}


/* ---- B-dot (bdot_num.c) ----------------------------------------------------------------- */

/* f = k/|B|^2 [A m^2 / (nT/s)] in int64 Q32, clamped to |f| <= 2^31 LSB (0.5): m [Q24] =
 * f [Q32] * dBdt [Q12] >> (32 + 12 - 24). */
#define BDOT_F_FRAC 32

typedef uint64_t bdot_b2_t; /* |B|^2 [nT^2, Q0] */
typedef uint32_t bdot_gain_t; /* k [1e-9 N m s] */

/* The table's fields whose unit or type is the format's. */
static inline bool bdot_gain_ok(const bdot_fixed_params_t *p)
{
    return p->k_nNms <= BDOT_K_MAX_NNMS;
}

static inline bool bdot_tau_ok(const bdot_fixed_params_t *p)
{
    return p->tau_us <= 100000000u;
}

#define BDOT_DEADBAND_MAX (10000 * FX_ONE(FX_FIELD_RATE_FRAC))

/* Every input usable (fixed point has no NaN). */
static inline bool bdot_finite(const num_vec3_t *v)
{
    (void)v;
    return true;
}

/* The derivative filter over dt_us (> 0): d = (b - b_prev) / dt, then y = d on the first
 * difference, else y += a (d - y) with a = dt / (tau + dt) (backward Euler of tau y' = d - y). */
static inline void bdot_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                              int64_t dt_us, bool first, const bdot_fixed_params_t *p, bool *sat)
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
static inline bdot_b2_t bdot_b2(const num_t b_nT[3])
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
static inline bool bdot_weak(bdot_b2_t b2_nT2, const bdot_fixed_params_t *p)
{
    return b2_nT2 < (uint64_t)((int64_t)p->b_min_nT * p->b_min_nT);
}

/* f = k_nNms / |B|^2 in Q32; |B|^2 [nT^2, Q0] >= b_min^2 >= 1e4. */
static inline int64_t bdot_gain_q32(uint32_t k_nNms, bdot_b2_t b2_nT2, bool *sat)
{
    int64_t f = (int64_t)(((uint64_t)k_nNms << BDOT_F_FRAC) / b2_nT2);
    if (f > INT32_MAX) {
        *sat = true;
        f = INT32_MAX;
    }
    return f;
}

/* BCROSS: m = (k/|B|^2) (W x B). */
static inline void bdot_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                               bdot_b2_t b2_nT2, const bdot_fixed_params_t *p, bool *sat)
{
    const int64_t f = bdot_gain_q32(p->k_nNms, b2_nT2, sat);
    /* (W x B): Q28 * Q12 = Q40, to Q12 FX_RATE_FIELD_FRAC by >> 28. */
    int64_t c[3];
    ctrl_cross64(c, w_rad_s, b_nT);
    for (int i = 0; i < 3; i++) {
        const int32_t c12 = fx_sat32(ctrl_rshift64(c[i], FX_RATE_FRAC), sat);
        const int64_t m = ctrl_rshift64(f * c12, BDOT_F_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* DERIV: m = -(k/|B|^2) dB/dt. */
static inline void bdot_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3], bdot_b2_t b2_nT2,
                                     const bdot_fixed_params_t *p, bool *sat)
{
    const int64_t f = bdot_gain_q32(p->k_nNms, b2_nT2, sat);
    for (int i = 0; i < 3; i++) {
        /* |f| <= 2^31, |dBdt| <= 2^31: the product fits int64. */
        const int64_t m =
            ctrl_rshift64(-f * dbdt_nT_s[i], BDOT_F_FRAC + FX_FIELD_RATE_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* |dB/dt| [nT/s] rounded: components rounded to Q6, squared (Q12 < 2^52), integer root. */
static inline uint32_t bdot_norm_nT_s(const num_vec3_t *v)
{
    const int32_t d[3] = {v->x, v->y, v->z};
    uint64_t n2 = 0u;
    for (int i = 0; i < 3; i++) {
        int64_t c = fx_rshift_round(d[i], FX_FIELD_RATE_FRAC - 6u); /* Q6 */
        n2 += (uint64_t)(c * c);                                   /* Q12 < 2^52 */
    }
    uint32_t r_q6 = fx_isqrt64(n2);
    return (uint32_t)fx_rshift_round(r_q6, 6u);
}

/* The Avanzini-Giulietti gain's arguments: n in (0, 0.01] rad/s (0.01 in Q28 = 2684355), xi_m
 * in [0, pi], J_min > 0 (its Q11.20 format ends at 2048). */
static inline bool bdot_gain_ag_args_ok(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2)
{
    return n_rad_s > 0 && n_rad_s <= 2684355 && xi_m_rad >= 0 && xi_m_rad <= FX_PI_Q28 &&
           j_min_kgm2 > 0;
}

/* k = 2 n (1 + sin xi_m) J_min, ordered so that a 1U body's k ~ 4e-6 N m s keeps 7 digits:
 *   a = n (1 + sin xi_m): Q28 * Q30 = Q58, exact (< 2^53);
 *   b = 2e9 a: Q58 -> Q31 (>> 27), * 2e9 (< 2^57), -> Q11 (>> 20): b < 4e7, b [Q11] < 2^47;
 *   k [nN m s] = b J: Q11 * Q20 = Q31 -> Q0; below 2^61 whenever k <= 2^30, so a product
 *   that overflows int64 is one that saturates k anyway (k_nNms = 2^30, ADCS_E_SATURATED). */
static inline adcs_status_t bdot_gain_ag_k(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2,
                                           bdot_gain_t *k_nNms)
{
    int32_t sin_q30, cos_q30;
    if (fx_sincos(&sin_q30, &cos_q30, xi_m_rad) != ADCS_OK) {
        return ADCS_E_NULL;
    }
    int64_t s1_q30 = ((int64_t)1 << FX_UNIT_FRAC) + sin_q30;
    int64_t a_q58 = (int64_t)n_rad_s * s1_q30;
    int64_t b_q11 = fx_rshift_round(fx_rshift_round(a_q58, 27) * 2000000000, 20);
    bool sat = false;
    int64_t k = ctrl_rshift64(ctrl_mul64_sat(b_q11, j_min_kgm2, &sat), 11u + FX_INERTIA_FRAC);
    if (sat || k > (int64_t)BDOT_K_MAX_NNMS) {
        *k_nNms = BDOT_K_MAX_NNMS;
        return ADCS_E_SATURATED;
    }
    *k_nNms = (uint32_t)k;
    return ADCS_OK;
}

#endif /* ADCS_CTRL_FIXED_H */
