/*
 * The single-precision number system of the one-source units (include adcs/num.h, not this
 * header). Its twin is adcs/num_fixed.h: the same names, argument order and meaning; the
 * values are in the SI-like units of the names (nT, rad/s, A m^2), as floats.
 */
#ifndef ADCS_NUM_FLOAT_H
#define ADCS_NUM_FLOAT_H

#include <math.h>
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

typedef float num_t;                 /* a scalar in the SI unit (or nT) of its quantity */
typedef vec3_fl_t num_vec3_t;        /* a vector of num_t */
typedef quat_fl_t num_quat_t;        /* a unit quaternion, scalar first */
typedef mat3_fl_t num_mat3_t;        /* a rotation matrix */
typedef float num_wide_t;            /* a product or a sum of products: num_t itself here */
typedef igrf_field_float_t num_igrf_field_t; /* the onboard field model's state */

/* ---- conversions from and to what the boards and the core deliver ----------------------- */

/* A field count [nT, integer] -> [nT]; exact for every count a board sends (|b| < 2^24), so
 * *sat is never set. */
static inline num_t num_field_from_nT(int32_t b_nT, bool *sat)
{
    (void)sat;
    return (float)b_nT;
}

/* Every conversion to an integer unit or a Q format rounds to nearest, ties up (toward +inf),
 * as the fixed build's fx_rshift_round does: floor(x + 1/2), exact for |x| < 2^23. */
static inline int32_t num_round_half_up(float x) { return (int32_t)floorf(x + 0.5f); }

/* A field magnitude [nT, >= 0] -> [nT, integer]. */
static inline int32_t num_field_norm_to_nT(num_t n_nT) { return num_round_half_up(n_nT); }

/* A dipole [A m^2] -> [uA m^2]; the coil limits (|m| < 8 A m^2) keep it exact. */
static inline int32_t num_dipole_to_uAm2(num_t m_Am2) { return num_round_half_up(m_Am2 * 1e6f); }

/* A rate [urad/s, integer] -> [rad/s]. */
static inline num_t num_rate_from_urad_s(int32_t w_urad_s) { return (float)w_urad_s * 1e-6f; }

/* A rate [rad/s] -> [rad/s, Q3.28 FX_RATE_FRAC] for telemetry. */
static inline int32_t num_rate_to_q28(num_t w_rad_s)
{
    return num_round_half_up(w_rad_s * (float)FX_ONE(FX_RATE_FRAC));
}

/* A quaternion of the attitude board [Q1.30 FX_QUAT_FRAC, scalar first] -> num_quat_t. */
static inline num_quat_t num_quat_from_q30(const int32_t q[4])
{
    const float s = 1.0f / (float)FX_ONE(FX_QUAT_FRAC);
    return (num_quat_t){(float)q[0] * s, (float)q[1] * s, (float)q[2] * s, (float)q[3] * s};
}

/* One component [1] -> [Q1.30]. */
static inline int32_t num_unit_to_q30(float v)
{
    return num_round_half_up(v * (float)FX_ONE(FX_QUAT_FRAC));
}

/* num_quat_t -> [Q1.30] for telemetry. */
static inline quat_fx_t num_quat_to_q30(const num_quat_t *q)
{
    return (quat_fx_t){num_unit_to_q30(q->q0), num_unit_to_q30(q->q1), num_unit_to_q30(q->q2),
                       num_unit_to_q30(q->q3)};
}

/* ---- the layer's kernels (fsw/num/float) ----------------------------------------------- */

static inline adcs_status_t num_quat_conj(num_quat_t *r, const num_quat_t *q)
{
    return fl_quat_conj(r, q);
}

/* q_si = q_sr q_ri in the sense of eq. (3.33) (adcs/quat.h). */
static inline adcs_status_t num_quat_comp(num_quat_t *q_si, const num_quat_t *q_sr,
                                          const num_quat_t *q_ri)
{
    return fl_quat_comp(q_si, q_sr, q_ri);
}

/* v / |v| (a unit vector [Q1.30] in the fixed build). */
static inline adcs_status_t num_vec3_normalize(num_vec3_t *r, const num_vec3_t *v)
{
    return fl_vec3_normalize(r, v);
}

/* r = q / |q| (fl_quat_normalize). */
static inline adcs_status_t num_quat_normalize(num_quat_t *r, const num_quat_t *q)
{
    return fl_quat_normalize(r, q);
}

/* v_s = q_sr v_r q_sr^-1 (adcs/quat.h). */
static inline adcs_status_t num_quat_rotate(num_vec3_t *v_s, const num_quat_t *q_sr,
                                            const num_vec3_t *v_r)
{
    return fl_quat_rotate(v_s, q_sr, v_r);
}

/* The quaternion of a rotation matrix (adcs/quat.h). */
static inline adcs_status_t num_quat_from_mat(num_quat_t *q, const num_mat3_t *m)
{
    return fl_quat_from_mat(q, m);
}

/* |v| in the format of v. */
static inline adcs_status_t num_vec3_norm(num_t *n, const num_vec3_t *v)
{
    return fl_vec3_norm(n, v);
}

/* The fixed shape of adcs/vec3.h's format-changing operations (num_fixed.h): the shift is the
 * fixed build's format change; a float has no format to change, so it is not used here. */

static inline adcs_status_t num_vec3_dot(num_t *r, const num_vec3_t *a, const num_vec3_t *b,
                                         unsigned shift)
{
    (void)shift;
    return fl_vec3_dot(r, a, b);
}

/* r = a x b; shift is the fixed build's output shift, unused here (same call in both builds). */
static inline adcs_status_t num_vec3_cross(num_vec3_t *r, const num_vec3_t *a, const num_vec3_t *b,
                                           unsigned shift)
{
    (void)shift;
    return fl_vec3_cross(r, a, b);
}

/* r = s v; s_frac is the fixed build's format of s, unused here (same call in both builds). */
static inline adcs_status_t num_vec3_scale(num_vec3_t *r, const num_vec3_t *v, num_t s,
                                           unsigned s_frac)
{
    (void)s_frac;
    return fl_vec3_scale(r, v, s);
}

/* No NaN or infinity in v. */
static inline bool num_vec3_finite(const num_vec3_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

/* acc + a b: one multiply-accumulate step. */
static inline num_wide_t num_mac(num_wide_t acc, num_t a, num_t b) { return acc + a * b; }

/* a x b of two unit vectors: fl_vec3_cross (a non-number leaves r unwritten, as there). */
static inline void num_unit_cross(num_vec3_t *r, const num_vec3_t *a, const num_vec3_t *b)
{
    (void)fl_vec3_cross(r, a, b);
}

/* a . b of two unit vectors, written out (a non-number gives a non-number). */
static inline num_t num_unit_dot(const num_vec3_t *a, const num_vec3_t *b)
{
    return a->x * b->x + a->y * b->y + a->z * b->z;
}

/* Exponential-map propagation of q_sr over dt_us with W_sr [rad/s] (adcs/att.h). */
static inline adcs_status_t num_att_prop_exp(num_quat_t *q_next, const num_quat_t *q_sr,
                                             const num_vec3_t *w_sr_rad_s, uint32_t dt_us)
{
    return fl_att_prop_exp(q_next, q_sr, w_sr_rad_s, dt_us);
}

/* ---- the IGRF field (adcs/igrf.h, fsw/num/float/igrf.c) -------------------------------- */

/* Its Earth-fixed components [nT]. */
static inline num_vec3_t num_igrf_ecef(const num_igrf_field_t *b)
{
    return (num_vec3_t){b->e_nT[0], b->e_nT[1], b->e_nT[2]};
}

#endif /* ADCS_NUM_FLOAT_H */
