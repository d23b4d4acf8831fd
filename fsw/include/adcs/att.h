/*
 * Attitude kinematics and propagation, float and fixed point with one API shape (see vec3.h for
 * the error rules). Conventions: fsw/README.md.
 *
 * q_sr: attitude of {s} in {r} (v_s = A(q_sr) v_r); w_sr: rate of {s} relative to {r} resolved
 * in {s}. Kinematics eq. (4.27): q0' = -1/2 <W, q>, q' = 1/2 q0 W - 1/2 W x q, which is
 * q' = 1/2 q (0, W) in the product of (3.12).
 *
 * Propagation over one step of dt_us microseconds (0 < dt_us <= ATT_DT_MAX_US) with the rate held
 * constant; the step's rotation |W| dt must not exceed ATT_STEP_MAX_RAD (ADCS_E_RANGE).
 *   first order: q+ = normalise(q + dt q' ) = normalise(q (1, W dt/2)), eq. (4.26)/(4.27) with
 *                renormalisation; rotation error per step 2(h - atan h), h = |W| dt/2, about
 *                (|W| dt)^3 / 12.
 *   exponential map: q+ = q exp(W dt/2) = q (cos h, sin(h)/h W dt/2), exact for a constant rate
 *                (the solution of q' = 1/2 q W), then renormalised.
 * Both are evaluated as q+ = q + q d with the small quaternion d = exp(W dt/2) - 1 (or (0, W dt/2))
 * so that the rounding of the update is that of the increment, not of the whole quaternion.
 *
 * Fixed point: W [Q3.28 rad/s], q [Q1.30], d is formed in 64 bits with 40 fractional bits
 * (LSB 9.1e-13 rad: a constant-rate systematic error below 1e-12 rad per step; no division:
 * W dt/2 is W times a per-call factor) and carried in a block format Q(40 - s), s chosen per
 * step so that |d_i| <= 2^30 (|d| <= 2^31, so each four-term int64 sum of the product q d
 * stays below |q| |d| < 2^62). sin(h)/h and (1 - cos h)/h^2 are Taylor series in h^2 with as
 * many terms as h^2 needs (two below |h| = 0.011 rad, six for |h| <= 1; truncation below
 * 2^-33) evaluated in Q1.30, so no trigonometric call. The renormalisation is folded into the
 * increment: 1/|q (1 + d)| = (1 + e)^-1/2 ~ 1 - e/2 + 3e^2/8 with e = |q|^2 |1 + d|^2 - 1 from
 * q and d, d' = d (1 - k) - k, and q + q d' is formed in 64 bits and rounded once to Q1.30
 * (|e| < 2^-10 and |W| dt < 1 rad; beyond, fx_quat_normalize): no square root, no division
 * in a normal step.
 */
#ifndef ADCS_ATT_H
#define ADCS_ATT_H

#include <stdint.h>

#include "adcs/mat3.h"
#include "adcs/quat.h"
#include "adcs/vec3.h"

/* Longest propagation step [us] (1 s: keeps W dt in the 64-bit range of the fixed build). */
#define ATT_DT_MAX_US 1000000u
/* Largest rotation of one step [rad]: |W| dt <= 2 rad (|h| <= 1 for the series). */
#define ATT_STEP_MAX_RAD 2.0f

/* qdot = 1/2 q (0, w) of eq. (4.27): qdot [1/s], w [rad/s]. */
adcs_status_t fl_att_quat_deriv(quat_fl_t *qdot, const quat_fl_t *q_sr, const vec3_fl_t *w_sr);
/* adot = S(w) A of eq. (4.17) [1/s] (matrix kinematics, used by the tests). */
adcs_status_t fl_att_mat_deriv(mat3_fl_t *adot, const mat3_fl_t *a_sr, const vec3_fl_t *w_sr);
/* One first-order step (the file's description): q_next = q_sr propagated over dt_us [us] at
 * the constant rate w_sr [rad/s]. ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (dt_us 0 or above
 * ATT_DT_MAX_US, |W| dt above ATT_STEP_MAX_RAD), ADCS_E_NAN, ADCS_E_ZERO_NORM. */
adcs_status_t fl_att_prop_first_order(quat_fl_t *q_next, const quat_fl_t *q_sr,
                                      const vec3_fl_t *w_sr, uint32_t dt_us);
/* One exponential-map step, exact for a constant rate; arguments and status as
 * fl_att_prop_first_order. */
adcs_status_t fl_att_prop_exp(quat_fl_t *q_next, const quat_fl_t *q_sr, const vec3_fl_t *w_sr,
                              uint32_t dt_us);
/* Rate relative to LVLH, eq. (4.28): w_po = w_pi + w_o j_o, with j_o the LVLH y axis resolved
 * in {p}, the second column of A(q_po). w [rad/s], w_o the orbit rate [rad/s]. */
adcs_status_t fl_att_rate_lvlh(vec3_fl_t *w_po, const vec3_fl_t *w_pi, const quat_fl_t *q_po,
                               float w_o_rad_s);

/* qdot [Q1.30 per s] = 1/2 q [Q1.30] (0, w [Q3.28 rad/s]). */
adcs_status_t fx_att_quat_deriv(quat_fx_t *qdot, const quat_fx_t *q_sr, const vec3_fx_t *w_sr);
/* adot [Q1.30 per s] = S(w [Q3.28]) A [Q1.30]; saturates above 2 /s. */
adcs_status_t fx_att_mat_deriv(mat3_fx_t *adot, const mat3_fx_t *a_sr, const vec3_fx_t *w_sr);
/* As fl_att_prop_first_order: q [Q1.30], w_sr [Q3.28 rad/s]; ADCS_E_SATURATED for a clipped
 * component, no ADCS_E_NAN. */
adcs_status_t fx_att_prop_first_order(quat_fx_t *q_next, const quat_fx_t *q_sr,
                                      const vec3_fx_t *w_sr, uint32_t dt_us);
/* As fl_att_prop_exp in fixed point (the file's description, "Fixed point"). */
adcs_status_t fx_att_prop_exp(quat_fx_t *q_next, const quat_fx_t *q_sr, const vec3_fx_t *w_sr,
                              uint32_t dt_us);
/* w [Q3.28 rad/s], q_po [Q1.30], w_o [Q3.28 rad/s]. */
adcs_status_t fx_att_rate_lvlh(vec3_fx_t *w_po, const vec3_fx_t *w_pi, const quat_fx_t *q_po,
                               int32_t w_o_q28);

#endif /* ADCS_ATT_H */
