/*
 * The fixed-point number system of the one-source units (include adcs/num.h, not this header).
 * int32 in the Q format of each quantity (adcs/qformat.h), int64 products; no float.
 * Its twin is adcs/num_float.h: the same names, argument order and meaning.
 */
#ifndef ADCS_NUM_FIXED_H
#define ADCS_NUM_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/att.h"
#include "adcs/igrf.h"
#include "adcs/mat3.h"
#include "adcs/qformat.h"
#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

/* ---- types ------------------------------------------------------------------------------ */

typedef int32_t num_t;               /* a scalar in the Q format of its quantity */
typedef vec3_fx_t num_vec3_t;        /* a vector of num_t, each in its quantity's Q format */
typedef quat_fx_t num_quat_t;        /* [Q1.30 FX_QUAT_FRAC] */
typedef mat3_fx_t num_mat3_t;        /* a rotation [Q1.30 FX_UNIT_FRAC] */
typedef int64_t num_wide_t;          /* a wide intermediate: a product of two num_t or a sum of
                                       them in the product's format (Q2.60 of two Q1.30), a value
                                       before it is narrowed to num_t */
typedef igrf_field_fixed_t num_igrf_field_t; /* the onboard field model's state */

/* ---- conversions from and to what the boards and the core deliver ----------------------- */

/* A field count [nT, integer] -> [nT, Q19.12 FX_FIELD_FRAC]; *sat set if it leaves the format
 * (the magnetometer's +-65 uT are far inside its +-524 uT). */
static inline num_t num_field_from_nT(int32_t b_nT, bool *sat)
{
    return fx_convert(b_nT, 0u, FX_FIELD_FRAC, sat);
}

/* Every conversion to an integer unit or a Q format rounds to nearest, ties up (toward +inf),
 * as fx_rshift_round does; num_float.h rounds the same way. */

/* A field magnitude [nT, Q19.12, >= 0] -> [nT, integer]. */
static inline int32_t num_field_norm_to_nT(num_t n_nT)
{
    return (int32_t)fx_rshift_round(n_nT, FX_FIELD_FRAC);
}

/* A dipole [A m^2, Q7.24 FX_DIPOLE_FRAC] -> [uA m^2], * 1e6 >> 24; |m| < 128 A m^2, so the
 * product stays below 2^51. */
static inline int32_t num_dipole_to_uAm2(num_t m_Am2)
{
    return (int32_t)fx_rshift_round((int64_t)m_Am2 * 1000000, FX_DIPOLE_FRAC);
}

/* A rate [urad/s, integer] -> [rad/s, Q3.28 FX_RATE_FRAC]: x 2^28 / 10^6, rounded (|w| < 2^31
 * urad/s: the product stays below 2^59). No tie can occur (2^28 w = 10^6 (k + 1/2) needs 2^23
 * to divide an odd number), so the rounding of ties, away from zero here, never acts. */
static inline num_t num_rate_from_urad_s(int32_t w_urad_s)
{
    const int64_t p = (int64_t)w_urad_s * ((int64_t)1 << FX_RATE_FRAC);
    return (int32_t)((p + (p >= 0 ? 500000 : -500000)) / 1000000);
}

/* A rate [rad/s] -> [rad/s, Q3.28] for telemetry: the identity here. */
static inline int32_t num_rate_to_q28(num_t w_rad_s) { return w_rad_s; }

/* A quaternion of the attitude board [Q1.30, scalar first] -> num_quat_t: the identity. */
static inline num_quat_t num_quat_from_q30(const int32_t q[4])
{
    return (num_quat_t){q[0], q[1], q[2], q[3]};
}

/* One component [Q1.30] -> [Q1.30]: the identity here. */
static inline int32_t num_unit_to_q30(num_t v) { return v; }

/* num_quat_t -> [Q1.30] for telemetry: the identity here. */
static inline quat_fx_t num_quat_to_q30(const num_quat_t *q) { return *q; }

/* ---- the layer's kernels (fsw/num/fixed) ----------------------------------------------- */

static inline adcs_status_t num_quat_conj(num_quat_t *r, const num_quat_t *q)
{
    return fx_quat_conj(r, q);
}

/* q_si = q_sr q_ri in the sense of eq. (3.33) (adcs/quat.h). */
static inline adcs_status_t num_quat_comp(num_quat_t *q_si, const num_quat_t *q_sr,
                                          const num_quat_t *q_ri)
{
    return fx_quat_comp(q_si, q_sr, q_ri);
}

/* v / |v| (a unit vector [Q1.30] in the fixed build). */
static inline adcs_status_t num_vec3_normalize(num_vec3_t *r, const num_vec3_t *v)
{
    return fx_vec3_normalize(r, v);
}

/* r = q / |q| (fx_quat_normalize). */
static inline adcs_status_t num_quat_normalize(num_quat_t *r, const num_quat_t *q)
{
    return fx_quat_normalize(r, q);
}

/* v_s = q_sr v_r q_sr^-1 (adcs/quat.h). */
static inline adcs_status_t num_quat_rotate(num_vec3_t *v_s, const num_quat_t *q_sr,
                                            const num_vec3_t *v_r)
{
    return fx_quat_rotate(v_s, q_sr, v_r);
}

/* The quaternion of a rotation matrix (adcs/quat.h). */
static inline adcs_status_t num_quat_from_mat(num_quat_t *q, const num_mat3_t *m)
{
    return fx_quat_from_mat(q, m);
}

/* |v| in the format of v. */
static inline adcs_status_t num_vec3_norm(num_t *n, const num_vec3_t *v)
{
    return fx_vec3_norm(n, v);
}

/* The twin APIs of adcs/vec3.h differ in shape only where the fixed one changes format
 * (fx_vec3_dot, fx_vec3_cross, fx_vec3_scale take the shift; a float carries its exponent and
 * takes none). Here both builds have the fixed shape, so that one source can call them: shift is
 * the format change fa + fb - fr of the product (s_frac the fraction bits of the factor), which
 * num_float.h accepts and does not need. */

/* *r = <a, b> >> shift. */
static inline adcs_status_t num_vec3_dot(num_t *r, const num_vec3_t *a, const num_vec3_t *b,
                                         unsigned shift)
{
    return fx_vec3_dot(r, a, b, shift);
}

/* r = (a x b) >> shift. */
static inline adcs_status_t num_vec3_cross(num_vec3_t *r, const num_vec3_t *a, const num_vec3_t *b,
                                           unsigned shift)
{
    return fx_vec3_cross(r, a, b, shift);
}

/* r = v s >> s_frac. */
static inline adcs_status_t num_vec3_scale(num_vec3_t *r, const num_vec3_t *v, num_t s,
                                           unsigned s_frac)
{
    return fx_vec3_scale(r, v, s, s_frac);
}

/* Every component a number: always, in integers. */
static inline bool num_vec3_finite(const num_vec3_t *v) { (void)v; return true; }

/* acc + a b, in the product's format. */
static inline num_wide_t num_mac(num_wide_t acc, num_t a, num_t b) { return acc + (int64_t)a * b; }

/* a x b and a . b of two unit vectors [Q1.30], rounded to Q1.30 (no status: a product of unit
 * vectors stays inside the format). */
static inline void num_unit_cross(num_vec3_t *r, const num_vec3_t *a, const num_vec3_t *b)
{
    (void)fx_vec3_cross(r, a, b, FX_UNIT_FRAC);
}

/* a . b of two unit vectors [Q1.30 FX_UNIT_FRAC]. */
static inline num_t num_unit_dot(const num_vec3_t *a, const num_vec3_t *b)
{
    num_t d;
    (void)fx_vec3_dot(&d, a, b, FX_UNIT_FRAC);
    return d;
}

/* Exponential-map propagation of q_sr over dt_us with W_sr [rad/s, Q3.28] (adcs/att.h). */
static inline adcs_status_t num_att_prop_exp(num_quat_t *q_next, const num_quat_t *q_sr,
                                             const num_vec3_t *w_sr_rad_s, uint32_t dt_us)
{
    return fx_att_prop_exp(q_next, q_sr, w_sr_rad_s, dt_us);
}

/* ---- the IGRF field (adcs/igrf.h, fsw/num/fixed/igrf.c) -------------------------------- */

/* Its Earth-fixed components [nT, Q19.12]. */
static inline num_vec3_t num_igrf_ecef(const num_igrf_field_t *b)
{
    return (num_vec3_t){b->e_nT[0], b->e_nT[1], b->e_nT[2]};
}

#endif /* ADCS_NUM_FIXED_H */
