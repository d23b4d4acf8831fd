/*
 * 3x3 matrices, float and fixed point, one API shape (see vec3.h for the error rules).
 * m[row][col]. Outputs may alias inputs.
 *
 * Fixed point: rotation matrices (direction cosines) are Q1.30 (FX_UNIT_FRAC). A product of two
 * Q1.30 matrices is Q1.30 (each entry a 64-bit sum of three Q2.60 products, rounded back).
 * fx_mat3_mul_vec keeps the vector's format.
 */
#ifndef ADCS_MAT3_H
#define ADCS_MAT3_H

#include <stdint.h>

#include "adcs/vec3.h"

/* A 3x3 matrix, float. */
typedef struct {
    float m[3][3];              /* m[row][column] */
} mat3_fl_t;

/* Entries Q1.30 (FX_UNIT_FRAC) for rotation matrices; fx_mat3_skew keeps its vector's format. */
typedef struct {
    int32_t m[3][3];            /* m[row][column] */
} mat3_fx_t;

/* r = E (the identity). */
adcs_status_t fl_mat3_identity(mat3_fl_t *r);
/* r = a b */
adcs_status_t fl_mat3_mul(mat3_fl_t *r, const mat3_fl_t *a, const mat3_fl_t *b);
/* r = a^T */
adcs_status_t fl_mat3_transpose(mat3_fl_t *r, const mat3_fl_t *a);
/* r = m v */
adcs_status_t fl_mat3_mul_vec(vec3_fl_t *r, const mat3_fl_t *m, const vec3_fl_t *v);
/* r = m^T v */
adcs_status_t fl_mat3_tmul_vec(vec3_fl_t *r, const mat3_fl_t *m, const vec3_fl_t *v);
/* r = a + s b */
adcs_status_t fl_mat3_add_scaled(mat3_fl_t *r, const mat3_fl_t *a, const mat3_fl_t *b, float s);
/* r = S(v) of eq. (4.9): [0 vz -vy; -vz 0 vx; vy -vx 0]. Mind the sign: S(v) w = w x v, the
 * negative of the usual cross-product matrix (fsw/README.md). */
adcs_status_t fl_mat3_skew(mat3_fl_t *r, const vec3_fl_t *v);
/* *r = det(m) */
adcs_status_t fl_mat3_det(float *r, const mat3_fl_t *m);

adcs_status_t fx_mat3_identity(mat3_fx_t *r);                 /* Q1.30 */
adcs_status_t fx_mat3_mul(mat3_fx_t *r, const mat3_fx_t *a, const mat3_fx_t *b);  /* Q1.30 */
/* r = a^T (any format) */
adcs_status_t fx_mat3_transpose(mat3_fx_t *r, const mat3_fx_t *a);
/* r [Qf] = m [Q1.30] v [Qf] */
adcs_status_t fx_mat3_mul_vec(vec3_fx_t *r, const mat3_fx_t *m, const vec3_fx_t *v);
/* r [Qf] = m^T [Q1.30] v [Qf] */
adcs_status_t fx_mat3_tmul_vec(vec3_fx_t *r, const mat3_fx_t *m, const vec3_fx_t *v);
/* r = a + (s b >> s_frac): a, b, r [Qf], s [Q s_frac]. */
adcs_status_t fx_mat3_add_scaled(mat3_fx_t *r, const mat3_fx_t *a, const mat3_fx_t *b,
                                 int32_t s, unsigned s_frac);
/* r = S(v) of eq. (4.9), entries in the format of v. */
adcs_status_t fx_mat3_skew(mat3_fx_t *r, const vec3_fx_t *v);
/* *r [Q1.30] = det(m [Q1.30]), 64-bit cofactor sums. */
adcs_status_t fx_mat3_det(int32_t *r, const mat3_fx_t *m);

#endif /* ADCS_MAT3_H */
