/*
 * 3-vectors in two number systems with one API shape (CONTRIBUTING.md point 4): float functions
 * fl_vec3_*, fixed-point functions fx_vec3_*, output argument first, adcs_status_t returned.
 * Outputs may alias inputs.
 *
 * Float: every input is checked; NaN or infinity gives ADCS_E_NAN, a NULL pointer ADCS_E_NULL,
 * and on error nothing is written.
 * Fixed: int32 components in a Q format the caller states (the functions that change format take
 * the shift); products widen to 64 bits; a result outside int32 is saturated, written, and
 * reported as ADCS_E_SATURATED.
 *
 * Shape: the twins take the same arguments in the same order, except that fx_vec3_dot,
 * fx_vec3_cross and fx_vec3_scale (and fx_mat3_add_scaled, mat3.h) take the shift of their format
 * change, which a float, carrying its own exponent, does not have; a float version taking an
 * argument it cannot use would read as if it mattered. One-source code calls num_vec3_dot,
 * num_vec3_cross and num_vec3_scale (adcs/num.h), which have the fixed shape in both builds.
 */
#ifndef ADCS_VEC3_H
#define ADCS_VEC3_H

#include <stdint.h>

#include "adcs/qformat.h"
#include "adcs/status.h"

typedef struct {
    float x, y, z;
} vec3_fl_t;

/* Components in one Q format, stated by whoever holds the vector (e.g. FX_UNIT_FRAC for unit
 * vectors, FX_RATE_FRAC for rates, FX_FIELD_FRAC for the field). */
typedef struct {
    int32_t x, y, z;
} vec3_fx_t;

adcs_status_t fl_vec3_set(vec3_fl_t *r, float x, float y, float z);
adcs_status_t fl_vec3_add(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b);
adcs_status_t fl_vec3_sub(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b);
/* r = s v */
adcs_status_t fl_vec3_scale(vec3_fl_t *r, const vec3_fl_t *v, float s);
/* *r = <a, b> */
adcs_status_t fl_vec3_dot(float *r, const vec3_fl_t *a, const vec3_fl_t *b);
/* r = a x b (right-handed). Note S(b) a = a x b with S of eq. (4.9), see mat3.h. */
adcs_status_t fl_vec3_cross(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b);
/* *r = |v| */
adcs_status_t fl_vec3_norm(float *r, const vec3_fl_t *v);
/* r = v / |v|; ADCS_E_ZERO_NORM if |v| < FL_ZERO_NORM. */
adcs_status_t fl_vec3_normalize(vec3_fl_t *r, const vec3_fl_t *v);

/* Norm below which a float vector or quaternion counts as zero (ADCS_E_ZERO_NORM). */
#define FL_ZERO_NORM 1e-12f

adcs_status_t fx_vec3_set(vec3_fx_t *r, int32_t x, int32_t y, int32_t z);
/* r = a + b, r = a - b: all in one format. */
adcs_status_t fx_vec3_add(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b);
adcs_status_t fx_vec3_sub(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b);
/* r = v * s >> s_frac, rounded: v [Qf], s [Q s_frac] -> r [Qf]. */
adcs_status_t fx_vec3_scale(vec3_fx_t *r, const vec3_fx_t *v, int32_t s, unsigned s_frac);
/* *r = <a, b> >> shift: a [Qa], b [Qb] -> [Q(fa + fb - shift)]; the products are summed in
 * 64 bits with saturation (a sum of three 2^62 products can exceed int64). */
adcs_status_t fx_vec3_dot(int32_t *r, const vec3_fx_t *a, const vec3_fx_t *b, unsigned shift);
/* r = (a x b) >> shift: a [Qa], b [Qb] -> [Q(fa + fb - shift)]. */
adcs_status_t fx_vec3_cross(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b, unsigned shift);
/* *r = |v| in the format of v (64-bit sum of squares, fx_isqrt64, rounded to nearest). */
adcs_status_t fx_vec3_norm(int32_t *r, const vec3_fx_t *v);
/* r [Q1.30, FX_UNIT_FRAC] = v / |v| for v in any format; ADCS_E_ZERO_NORM if v = 0. */
adcs_status_t fx_vec3_normalize(vec3_fx_t *r, const vec3_fx_t *v);

#endif /* ADCS_VEC3_H */
