/*
 * Unit quaternions, scalar first: q = q0 + q1 i + q2 j + q3 k stored {q0, q1, q2, q3}; float and
 * fixed point with one API shape (see vec3.h for the error rules). Conventions: fsw/README.md.
 * Outputs may alias inputs.
 *
 * Fixed point: components Q1.30 (FX_QUAT_FRAC), range [-2, 2): one bit of headroom above a unit
 * quaternion's |q_i| <= 1. Rotation matrices Q1.30, angles Q3.28 (FX_ANGLE_FRAC).
 *
 * Float: a quaternion with |q| < FL_ZERO_NORM gives ADCS_E_ZERO_NORM where a unit quaternion is
 * needed (normalize, inverse, to_mat, rotate, to_axis_angle).
 */
#ifndef ADCS_QUAT_H
#define ADCS_QUAT_H

#include <stdint.h>

#include "adcs/mat3.h"
#include "adcs/vec3.h"

/* A quaternion, float. */
typedef struct {
    float q0, q1, q2, q3;       /* scalar part q0, vector part (q1, q2, q3) */
} quat_fl_t;

/* A quaternion, fixed point: components Q1.30 (FX_QUAT_FRAC). */
typedef struct {
    int32_t q0, q1, q2, q3;     /* scalar part q0, vector part (q1, q2, q3) [Q1.30] */
} quat_fx_t;

/* r = 1 (q0 = 1, vector part 0). */
adcs_status_t fl_quat_identity(quat_fl_t *r);
/* r = a b, the product of eq. (3.12): (a0 b0 - <a,b>, a0 b + b0 a + a x b). */
adcs_status_t fl_quat_mul(quat_fl_t *r, const quat_fl_t *a, const quat_fl_t *b);
/* Composition, eq. (3.27) read through (3.33): q_si = q_sr "then" q_ri such that
 * A(q_si) = A(q_sr) A(q_ri). In the product of (3.12) this is q_si = q_ri q_sr (fsw/README.md);
 * adjacent frame letters cancel. */
adcs_status_t fl_quat_comp(quat_fl_t *q_si, const quat_fl_t *q_sr, const quat_fl_t *q_ri);
/* r = q* of eq. (3.14). */
adcs_status_t fl_quat_conj(quat_fl_t *r, const quat_fl_t *q);
/* *r = |q| */
adcs_status_t fl_quat_norm(float *r, const quat_fl_t *q);
/* r = q / |q| */
adcs_status_t fl_quat_normalize(quat_fl_t *r, const quat_fl_t *q);
/* r = q* / |q|^2, eq. (3.19). */
adcs_status_t fl_quat_inv(quat_fl_t *r, const quat_fl_t *q);
/* r = q with q0 >= 0 (the same attitude, eq. 3.26 remark: q and -q). */
adcs_status_t fl_quat_canonical(quat_fl_t *r, const quat_fl_t *q);
/* m = A(q) of eq. (3.32), columns i_r, j_r, k_r: v_s = A(q_sr) v_r. Computed as
 * ((q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q)) / |q|^2, so a slightly non-unit q still gives an
 * orthonormal matrix to rounding. */
adcs_status_t fl_quat_to_mat(mat3_fl_t *m, const quat_fl_t *q);
/* q (unit, q0 >= 0) with A(q) = m for a rotation matrix m; Shepperd's method: of 4 q0^2 = 1 + tr,
 * 4 qi^2 = 1 + 2 m_ii - tr the largest is taken, the other three from the off-diagonal sums
 * and differences, so no branch divides by less than 1/2 (Shepperd, J. Guidance Control 1(3),
 * 1978). m is not checked for orthonormality: the four 4 q_i^2 sum to 4, so the largest is at
 * least 1 and any finite m gives a unit quaternion (the right one only for a rotation matrix). */
adcs_status_t fl_quat_from_mat(quat_fl_t *q, const mat3_fl_t *m);
/* q of eq. (3.26) for a rotation by angle [rad] about axis (normalised here; ADCS_E_ZERO_NORM
 * if |axis| ~ 0). */
adcs_status_t fl_quat_from_axis_angle(quat_fl_t *q, const vec3_fl_t *axis, float angle_rad);
/* Inverse of (3.26): unit axis and angle in [0, pi] of the representative with q0 >= 0. For
 * the identity (vector part 0) the axis is (1, 0, 0) and the angle 0. */
adcs_status_t fl_quat_to_axis_angle(vec3_fl_t *axis, float *angle_rad, const quat_fl_t *q);
/* v_s = A(q_sr) v_r = q_sr* v_r q_sr (products of 3.12; fsw/README.md), evaluated as
 * (q0^2 - |q|^2) v + 2 <q, v> q + 2 q0 (v x q) for unit q. */
adcs_status_t fl_quat_rotate(vec3_fl_t *v_s, const quat_fl_t *q_sr, const vec3_fl_t *v_r);

/* As fl_quat_identity [Q1.30]. */
adcs_status_t fx_quat_identity(quat_fx_t *r);
/* As fl_quat_mul [Q1.30]; a component that leaves Q1.30 saturates (ADCS_E_SATURATED). */
adcs_status_t fx_quat_mul(quat_fx_t *r, const quat_fx_t *a, const quat_fx_t *b);
/* As fl_quat_comp [Q1.30]: q_si = q_sr "then" q_ri. */
adcs_status_t fx_quat_comp(quat_fx_t *q_si, const quat_fx_t *q_sr, const quat_fx_t *q_ri);
/* As fl_quat_conj [Q1.30]. */
adcs_status_t fx_quat_conj(quat_fx_t *r, const quat_fx_t *q);
/* *r [Q1.30] = |q| */
adcs_status_t fx_quat_norm(int32_t *r, const quat_fx_t *q);
/* r = q / |q| (64-bit sum of squares, fx_isqrt64, one 64-bit division per component, rounded);
 * ADCS_E_ZERO_NORM if q = 0. */
adcs_status_t fx_quat_normalize(quat_fx_t *r, const quat_fx_t *q);
/* r = q* / |q|^2; saturates (ADCS_E_SATURATED) if |q| < ~0.7 makes a component leave Q1.30;
 * ADCS_E_ZERO_NORM if q = 0. */
adcs_status_t fx_quat_inv(quat_fx_t *r, const quat_fx_t *q);
/* As fl_quat_canonical [Q1.30]. */
adcs_status_t fx_quat_canonical(quat_fx_t *r, const quat_fx_t *q);
/* m [Q1.30] = A(q) of eq. (3.32) for a unit q (no division: |q| ~ 1 in fixed point). */
adcs_status_t fx_quat_to_mat(mat3_fx_t *m, const quat_fx_t *q);
/* Shepperd's method as fl_quat_from_mat; m [Q1.30]; 4 q_i^2 sums in 64 bits. */
adcs_status_t fx_quat_from_mat(quat_fx_t *q, const mat3_fx_t *m);
/* axis any format (normalised here), angle [Q3.28 rad]. */
adcs_status_t fx_quat_from_axis_angle(quat_fx_t *q, const vec3_fx_t *axis, int32_t angle_q28);
/* axis [Q1.30], angle [Q3.28 rad] in [0, pi]. */
adcs_status_t fx_quat_to_axis_angle(vec3_fx_t *axis, int32_t *angle_q28, const quat_fx_t *q);
/* v_s [Qf] = A(q_sr) v_r [Qf]. */
adcs_status_t fx_quat_rotate(vec3_fx_t *v_s, const quat_fx_t *q_sr, const vec3_fx_t *v_r);

#endif /* ADCS_QUAT_H */
