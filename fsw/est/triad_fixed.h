/*
 * TRIAD's fixed-point arithmetic (private to fsw/est/triad_num.c; twin: triad_float.h). Unit
 * vectors and the matrix Q1.30; the cross product of two Q1.30 vectors is shifted by 30 (Q1.30,
 * |.| <= 1); an entry of A_rc is the sum of three Q2.60 products >> 30.
 */
#ifndef ADCS_EST_TRIAD_FIXED_H
#define ADCS_EST_TRIAD_FIXED_H

#include "adcs/mat3.h"
#include "adcs/num.h"
#include "adcs/qformat.h"
#include "adcs/quat.h"
#include "adcs/vec3.h"


/* Whether |t1 x t2| = n is below TRIAD_MIN_SIN. */
static inline bool triad_k_singular(num_t n) { return n < TRIAD_MIN_SIN_Q30; }

/* c / |c|, |c| = n: renormalised from c itself (the root keeps 30 significant bits). */
static inline void triad_k_unit(num_vec3_t *u, const num_vec3_t *c, num_t n)
{
    (void)n;
    (void)fx_vec3_normalize(u, c);
}

/* An entry of A [Q1.30] from its Q2.60 sum: rounded, saturated. */
static inline num_t triad_k_entry(num_wide_t acc)
{
    return fx_sat32(fx_rshift_round(acc, FX_UNIT_FRAC), 0);
}

#endif /* ADCS_EST_TRIAD_FIXED_H */
