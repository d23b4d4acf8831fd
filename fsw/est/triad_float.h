/*
 * TRIAD's single-precision arithmetic (private to fsw/est/triad_num.c; twin: triad_fixed.h).
 */
#ifndef ADCS_EST_TRIAD_FLOAT_H
#define ADCS_EST_TRIAD_FLOAT_H

#include "adcs/mat3.h"
#include "adcs/quat.h"
#include "adcs/vec3.h"

typedef float triad_num_t;
typedef float triad_acc_t;
typedef vec3_fl_t triad_vec3_t;
typedef quat_fl_t triad_quat_t;
typedef mat3_fl_t triad_mat3_t;

#define triad_k_normalize fl_vec3_normalize
#define triad_k_norm fl_vec3_norm
#define triad_k_quat_from_mat fl_quat_from_mat

static inline void triad_k_cross(triad_vec3_t *c, const triad_vec3_t *a, const triad_vec3_t *b)
{
    (void)fl_vec3_cross(c, a, b);
}

/* Whether |t1 x t2| = n is below TRIAD_MIN_SIN (a NaN is). */
static inline bool triad_k_singular(triad_num_t n) { return !(n >= TRIAD_MIN_SIN); }

/* c / |c|, |c| = n. */
static inline void triad_k_unit(triad_vec3_t *u, const triad_vec3_t *c, triad_num_t n)
{
    (void)fl_vec3_scale(u, c, 1.0f / n);
}

static inline triad_acc_t triad_k_mac(triad_acc_t acc, triad_num_t a, triad_num_t b)
{
    return acc + a * b;
}

static inline triad_num_t triad_k_entry(triad_acc_t acc) { return acc; }

#endif /* ADCS_EST_TRIAD_FLOAT_H */
