/*
 * TRIAD's single-precision arithmetic (private to fsw/est/triad_num.c; twin: triad_fixed.h).
 */
#ifndef ADCS_EST_TRIAD_FLOAT_H
#define ADCS_EST_TRIAD_FLOAT_H

#include "adcs/mat3.h"
#include "adcs/num.h"
#include "adcs/quat.h"
#include "adcs/vec3.h"


/* Whether |t1 x t2| = n is below TRIAD_MIN_SIN (a NaN is). */
static inline bool triad_k_singular(num_t n) { return !(n >= TRIAD_MIN_SIN); }

/* c / |c|, |c| = n. */
static inline void triad_k_unit(num_vec3_t *u, const num_vec3_t *c, num_t n)
{
    (void)fl_vec3_scale(u, c, 1.0f / n);
}

static inline num_t triad_k_entry(num_wide_t acc) { return acc; }

#endif /* ADCS_EST_TRIAD_FLOAT_H */
