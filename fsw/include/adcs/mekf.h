/*
 * Multiplicative extended Kalman filter (MEKF) for attitude and gyro bias, square-root
 * covariance; float (mekf_float_*) and fixed point (mekf_fixed_*) with one API shape.
 *
 * Truth and estimate: v_b = A(q_bi) v_i (eq. 3.32; fsw/README.md conventions). The error is
 * resolved in the body frame, A(q_bi) = A(dq) A(q^_bi), i.e. q_bi = quat_comp(dq, q^_bi)
 * (eq. 3.33), dq = (1, dth/2) to first order, so A(dq) = E + S(dth) = E - [dth x] (S of eq. 4.9).
 * Gyro: w_meas = w_bi_b + b + n_v, b' = n_u (angle random walk sigma_v [rad/sqrt(s)], rate
 * random walk sigma_u [rad/s/sqrt(s)]); w^ = w_meas - b^.
 *
 * State x = (dth [rad], db T_B [rad]) with T_B = MEKF_BIAS_SCALE_S: the bias error is carried
 * times 256 s so that every state's standard deviation lies in [1e-5, 1] and one fixed-point
 * format serves the square root (below). From A = A(dq) A^, A' = S(w) A (eq. 4.17) and
 * A^' = S(w^) A^:
 *     dth' = -[w^ x] dth - db - n_v,     db' = n_u
 * so over a step dt with th = w^ dt:
 *     Phi_11 = E - [th x] + [th x]^2 / 2,   Phi_12 = -(dt / T_B) (E - [th x] / 2),   Phi_22 = E
 * (second order in th; the step's own rotation is the exponential map of fsw/num, eq. 4.27).
 *
 * Covariance P = S S^T is kept as its square root S (6 x 6). The square root halves the word
 * length a covariance needs: S's entries are standard deviations, bounded row by row,
 * |S_ij| <= sqrt(P_ii) (the row norms are the states' standard deviations), and they span
 * 1e-5 .. 1 where the variances span 1e-10 .. 1 (process noise of one 0.1 s step is a variance
 * of 2e-10 rad^2: below one LSB of a Q1.30 variance, 300 LSB as a Q1.30 standard deviation).
 * And P stays symmetric and non-negative by construction whatever the rounding.
 *   time update:   S <- Phi S every propagation (cheap: the bias rows are untouched); every
 *                  q_period_us the accumulated process noise is folded in by triangularising
 *                  [S | sqrt(Q)] with Householder reflections (S <- lower-triangular L with
 *                  L L^T = S S^T + Q). sqrt(Q) per axis is the Cholesky factor of
 *                  [[sv^2 T + su^2 T^3/3, -su^2 T^2/2 T_B], [., su^2 T T_B^2]] over the
 *                  accumulated time T (the attitude block sv^2 E is rotation invariant, so
 *                  folding it late loses nothing but the small cross terms' rotation).
 *   measurement:   Potter's square-root update, one scalar at a time (Potter 1963; Bierman,
 *                  "Factorization Methods for Discrete Sequential Estimation", 1977, ch. V),
 *                  written with bounded normalised quantities (see fsw/est/mekf_fixed.h).
 *
 * Vector measurement (magnetometer, sun sensor): a unit vector m_b in the body frame against
 * its reference r_i in ECI (the caller computes r_i: truncated IGRF at the onboard orbit
 * position, rotated to ECI, normalised; the onboard Sun model). Predicted b^ = A(q^) r_i; with
 * e1, e2 orthonormal and perpendicular to b^ the two scalar measurements are
 *     z_k = e_k . m_b = e_k . (b - b^) = e_k . (b^ x dth) = (e_k x b^) . dth   (+ noise)
 * so h_1 = (-e2, 0), h_2 = (e1, 0): the component along b^ carries no attitude information and
 * is not used. Noise: sigma [rad] per axis (isotropic small-angle direction noise).
 * Innovation gating: the normalised innovations eta_k = nu_k / sqrt(h_k P h_k^T + r) of the two
 * sequential updates sum to the vector's NIS (chi-square, 2 degrees of freedom, for a
 * consistent filter); a vector whose NIS exceeds gate_nis is not applied (the update is
 * computed on a copy and dropped), counted in gated. After each applied vector the error state
 * is moved into the estimate (reset): q^ <- quat_comp(dq(dth), q^), b^ <- b^ + db.
 *
 * Flags for a mode manager (mekf_flag_t): NONE before mekf_*_init_attitude, CONVERGING, then
 * CONVERGED once the largest attitude standard deviation is below conv_sigma_urad after at
 * least conv_updates applied vectors with the NIS watch (an exponential mean of the vector
 * NIS over 2^nis_shift vectors, expected value 2) below nis_max; DIVERGED (until the next
 * initialisation) when the attitude standard deviation exceeds div_sigma_urad, gated_max
 * vectors in a row are gated, or the NIS watch exceeds nis_div. Valid for control: CONVERGED.
 * Eclipse: the caller simply gives no sun vector (the onboard shadow test of adcs/sun.h, or
 * the sensor's own darkness); magnetometer and gyro carry the estimate.
 *
 * Initialisation: mekf_*_init_attitude from a TRIAD (adcs/triad.h) solution when both vectors
 * are available, with the attitude and bias standard deviations of the parameters.
 */
#ifndef ADCS_MEKF_H
#define ADCS_MEKF_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

#define MEKF_N 6
#define MEKF_BIAS_SCALE_S 256
/* Longest propagation step [us]; longer gaps are split (at most MEKF_PROP_MAX_STEPS steps). */
#define MEKF_DT_MAX_US 1000000u
#define MEKF_PROP_MAX_STEPS 10u

typedef enum {
    MEKF_NONE = 0,
    MEKF_CONVERGING = 1,
    MEKF_CONVERGED = 2,
    MEKF_DIVERGED = 3,
} mekf_flag_t;

typedef enum {
    MEKF_MEAS_MAG = 0,
    MEKF_MEAS_SUN = 1,
    MEKF_MEAS_N
} mekf_meas_t;

/* Parameters (integer: one table for both builds, validated before use). */
typedef struct {
    uint32_t arw_nrad_sqrt_s;       /* gyro angle random walk sigma_v [nrad/sqrt(s)], 1..10^6 */
    uint32_t rrw_prad_s_sqrt_s;     /* gyro rate random walk sigma_u [prad/s/sqrt(s)], 1..10^7 */
    uint32_t att0_sigma_urad;       /* initial attitude sigma per axis [urad], 10..10^6 */
    uint32_t bias0_sigma_nrad_s;    /* initial bias sigma per axis [nrad/s], 1..3.9e6 */
    uint32_t q_period_us;           /* process noise folded every [us], 10^4..4 10^6 */
    uint32_t gate_nis_q16;          /* vector NIS gate [Q16], 1..1000 (13.8: chi2(2) 99.9 %) */
    uint32_t nis_shift;             /* NIS watch time constant 2^shift vectors, 1..10 */
    uint32_t nis_max_q16;           /* converged only below [Q16] */
    uint32_t nis_div_q16;           /* diverged above [Q16] */
    uint32_t conv_sigma_urad;       /* converged below [urad] */
    uint32_t conv_updates;          /* ... after at least this many applied vectors */
    uint32_t div_sigma_urad;        /* diverged above [urad], <= 10^6 */
    uint32_t gated_max;             /* diverged after this many gated vectors in a row */
} mekf_params_t;

/* The attitude sensor board's gyro (0.15 deg/sqrt(h), bias instability 1e-5 rad/s over
 * 500 s, i.e. a rate random walk of 1e-5 sqrt(2/500) = 6.3e-7 rad/s/sqrt(s)), an initial
 * attitude of 10 deg and bias of 5e-4 rad/s (one sigma), noise folded every second, gate
 * 16 (chi2(2) 99.97 %), NIS watch over 32 vectors, converged below 1.5 deg after 100 vectors
 * with the NIS watch below 6, diverged above 30 deg, NIS watch above 20 or 50 gated in a row. */
extern const mekf_params_t mekf_params_default;

adcs_status_t mekf_params_validate(const mekf_params_t *p);

typedef struct {
    uint32_t propagations;
    uint32_t prop_errors;       /* steps refused by fsw/num or a bad rate */
    uint32_t q_folds;
    uint32_t applied[MEKF_MEAS_N];
    uint32_t gated[MEKF_MEAS_N];
    uint32_t rejected[MEKF_MEAS_N];     /* bad input (not unit, degenerate geometry) */
    uint32_t saturations;       /* fixed point: a value clipped to its format */
    uint32_t inits;
} mekf_counters_t;

/* Integer part shared by both builds: flags, counters, the NIS watch. */
typedef struct {
    mekf_flag_t flag;
    uint32_t nis_ewma_q16;      /* the NIS watch [Q16] */
    uint32_t last_nis_q16;      /* NIS of the last vector offered [Q16] */
    uint32_t gated_run;         /* gated vectors in a row */
    uint32_t updates;           /* vectors applied since the initialisation */
    uint32_t att_sigma_max_urad;/* largest attitude standard deviation [urad]: at every fold
                                   (the flag's input; the float build also after each vector) */
    uint32_t att_sigma_urad[3]; /* attitude standard deviations (row norms of S) [urad] and */
    uint32_t bias_sigma_nrad_s[3]; /* bias ones [nrad/s]: at the initialisation and by
                                      mekf_*_sigmas (telemetry: six square roots) */
    uint64_t fold_us;           /* time accumulated towards the next process-noise fold */
    mekf_counters_t cnt;
} mekf_common_t;

void mekf_common_reset(mekf_common_t *c);
/* After a vector was offered: nis [Q16], applied (not gated), then the flag update. */
void mekf_common_vector(mekf_common_t *c, const mekf_params_t *p, mekf_meas_t kind,
                        uint32_t nis_q16, bool applied);
/* The flag from the standard deviations (after any covariance change). */
void mekf_common_flag(mekf_common_t *c, const mekf_params_t *p);
/* Will the next propagation over dt_us fold the process noise (the costly step)? A cycle
 * that folds is the one to leave without a vector update (the recommended schedule). */
static inline bool mekf_fold_due(const mekf_common_t *c, const mekf_params_t *p, uint32_t dt_us)
{
    return c->fold_us + dt_us >= p->q_period_us;
}
static inline bool mekf_valid(mekf_flag_t f)
{
    return f == MEKF_CONVERGED;
}

typedef struct {
    mekf_common_t c;
    quat_fl_t q_bi;
    vec3_fl_t bias_rad_s;
    vec3_fl_t w_bi_b_rad_s;             /* last gyro rate less bias */
    float s[MEKF_N][MEKF_N];            /* P = S S^T; states (dth [rad], db T_B [rad]) */
} mekf_float_t;

typedef struct {
    mekf_common_t c;
    quat_fx_t q_bi;                     /* [Q1.30] */
    vec3_fx_t bias_rad_s;               /* [Q3.28 rad/s] (LSB 3.7e-9 rad/s), bias_q36 rounded */
    int64_t bias_q36[3];                /* the bias [rad/s, Q36]: the filter's corrections are
                                           db T_B [Q28 rad] = db [Q36] and would be lost below
                                           the Q28 LSB */
    vec3_fx_t w_bi_b_rad_s;             /* [Q3.28 rad/s] */
    int32_t s[MEKF_N][MEKF_N];          /* [Q1.30], |S_ij| <= sqrt(P_ii) <= 1 (see fsw/est/mekf_fixed.h) */
} mekf_fixed_t;

/* Before anything: flag NONE. */
void mekf_float_init(mekf_float_t *k);
void mekf_fixed_init(mekf_fixed_t *k);

/* Start (or restart) from an attitude (TRIAD) and a bias; S = diag(att0, bias0 T_B).
 * ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM, ADCS_E_NAN / ADCS_E_ZERO_NORM (bad quaternion). */
adcs_status_t mekf_float_init_attitude(mekf_float_t *k, const mekf_params_t *p,
                                       const quat_fl_t *q_bi, const vec3_fl_t *bias_rad_s);
adcs_status_t mekf_fixed_init_attitude(mekf_fixed_t *k, const mekf_params_t *p,
                                       const quat_fx_t *q_bi, const vec3_fx_t *bias_rad_s);

/* Propagate over dt_us (0 < dt_us <= MEKF_PROP_MAX_STEPS s) with the gyro's measured rate
 * w_meas [rad/s, gyro = body frame; Q3.28 in fixed]. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM,
 * ADCS_E_STATE (not initialised), ADCS_E_RANGE (dt, or a step fsw/num refuses), ADCS_E_NAN. */
adcs_status_t mekf_float_propagate(mekf_float_t *k, const mekf_params_t *p,
                                   const vec3_fl_t *w_meas_rad_s, uint32_t dt_us);
adcs_status_t mekf_fixed_propagate(mekf_fixed_t *k, const mekf_params_t *p,
                                   const vec3_fx_t *w_meas_rad_s, uint32_t dt_us);

/* One vector measurement: m_b measured (unit, body), r_i reference (unit, ECI), sigma_urad its
 * per-axis noise [urad, 10..10^6]. ADCS_OK (applied), ADCS_E_FLAG (gated: not applied),
 * ADCS_E_NULL, ADCS_E_PARAM, ADCS_E_STATE, ADCS_E_ZERO_NORM / ADCS_E_NAN (bad vector),
 * ADCS_E_RANGE (sigma). Unit vectors in Q1.30 in fixed point. */
adcs_status_t mekf_float_update(mekf_float_t *k, const mekf_params_t *p, mekf_meas_t kind,
                                const vec3_fl_t *m_b, const vec3_fl_t *r_i, uint32_t sigma_urad);
adcs_status_t mekf_fixed_update(mekf_fixed_t *k, const mekf_params_t *p, mekf_meas_t kind,
                                const vec3_fx_t *m_b, const vec3_fx_t *r_i, uint32_t sigma_urad);

/* Refresh every standard deviation of the common part (telemetry, e.g. at 1 Hz). */
void mekf_float_sigmas(mekf_float_t *k);
void mekf_fixed_sigmas(mekf_fixed_t *k);

#endif /* ADCS_MEKF_H */
