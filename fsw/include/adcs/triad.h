/*
 * TRIAD attitude from two vector observations (Black 1964; Shuster & Oh, "Three-axis attitude
 * determination from vector observations", J. Guidance Control 4(1), 1981), float and fixed
 * point with one API shape: the initialiser of the MEKF (adcs/mekf.h).
 *
 * Body observations b1, b2 of the reference directions r1, r2 (ECI). The triads
 *   t1 = b1, t2 = (b1 x b2) / |b1 x b2|, t3 = t1 x t2   and   s1 = r1, s2, s3 alike
 * give A(q_bi) = sum_k t_k s_k^T (so that A s_k = t_k: v_b = A v_i, eq. 3.32), then q_bi by
 * Shepperd's method (fl_quat_from_mat, q0 >= 0). The first vector is honoured exactly, the
 * second only in the plane it spans with the first: give the more accurate one first.
 * The inputs need not be unit (normalised here). Vectors closer than TRIAD_MIN_SIN (sine of
 * their angle, in either pair) give ADCS_E_SINGULAR and nothing is written.
 */
#ifndef ADCS_TRIAD_H
#define ADCS_TRIAD_H

#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

/* sin 5.7 deg */
#define TRIAD_MIN_SIN 0.1f
#define TRIAD_MIN_SIN_Q30 107374182

/* ADCS_OK, ADCS_E_NULL, ADCS_E_NAN, ADCS_E_ZERO_NORM, ADCS_E_SINGULAR. */
adcs_status_t fl_triad(quat_fl_t *q_bi, const vec3_fl_t *b1, const vec3_fl_t *b2,
                       const vec3_fl_t *r1, const vec3_fl_t *r2);
/* Vectors in any common format per pair; q_bi [Q1.30]. */
adcs_status_t fx_triad(quat_fx_t *q_bi, const vec3_fx_t *b1, const vec3_fx_t *b2,
                       const vec3_fx_t *r1, const vec3_fx_t *r2);

#endif /* ADCS_TRIAD_H */
