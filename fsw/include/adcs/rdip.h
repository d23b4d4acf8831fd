/*
 * Residual dipole estimator: batch least squares on Euler's equation, float (rdip_float_*) and
 * fixed point (rdip_fixed_*) with one API shape.
 *
 * Euler's equation (Wisniewski eq. 5.4 with the magnetic torque of eq. 5.6 and the gravity gradient
 * of eq. 5.12), body frame, inertia J (structure body; J = A_bp diag(I) A_bp^T):
 *     J w' = -w x J w + 3 w_o^2 (k x J k) + (m_cmd + m_res) x B + n_other
 * with k the nadir (LVLH z axis) in the body frame and m_res the unknown constant residual
 * dipole. Integrated from t_a to t_b, with m x B = -B x m = -[B x] m:
 *     y = J (w(t_b) - w(t_a)) + int (w x J w - n_gg - m_cmd x B) dt = -[h x] m_res,
 *     h = int B dt
 * so each interval gives three linear equations in m_res; the normal equations
 * L = sum G^T G, g = sum G^T y (G = -[h x]) are accumulated and solved for m_res = L^-1 g,
 * with covariance sigma_y^2 L^-1 (sigma_y the noise of y per interval).
 *
 * The gyro's white noise would swamp a rate difference over one control cycle (the torque of a
 * 1e-3 A m^2 residual in 3e-5 T changes the 3U's rate by 7.5e-8 rad/s per second; one gyro
 * sample is noisy to 1.4e-4 rad/s), so the rates at the interval ends are window means: the
 * run is cut into windows of window_steps steps, w(t) is the mean of a window's gyro rates,
 * and the interval runs from the centre of one window to the centre of the next (the
 * integrals over the last half of the one and the first half of the other). A constant gyro
 * bias cancels in the difference. The intervals' errors are correlated (each window mean
 * appears in two), which leaves the estimate unbiased and makes sigma_y^2 L^-1 approximate.
 * A constant gyro bias cancels in J dw but not in the gyroscopic term: (w + b) x J (w + b)
 * carries w x J b + b x J w (2e-4 rad/s of bias at 0.007 rad/s is a torque of 6e-8 N m, twice a
 * 1e-3 A m^2 residual's), so the rate given must be the gyro's less the MEKF's bias.
 *
 * Per control cycle (rdip_*_step): the body rate less the MEKF's bias, the magnetometer's
 * field (body frame, sampled with the coils off), the mean applied dipole over the cycle (the
 * command times its duty, as the torquer realises it), the nadir in the body frame (MEKF
 * attitude and onboard orbit) and the orbit rate, and the step. A cycle with a missing input
 * is passed with valid false: the current window is dropped. Steps with |w| above
 * w_max_rad_s are not used (the estimator is for pointing and slow rates; a tumble's w x J w
 * would dominate the budget).
 *
 * Output (rdip_*_estimate): m_res [A m^2], its standard deviations, and valid once at least
 * min_intervals intervals are in and every standard deviation is below sigma_valid_uAm2; the
 * controller subtracts m_res from its command (m_cmd = m_law - m_res) when valid.
 */
#ifndef ADCS_RDIP_H
#define ADCS_RDIP_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/status.h"
#include "adcs/vec3.h"

/* Parameters (integer, one table for both builds). */
typedef struct {
    int32_t j_b_q20[3][3];          /* inertia, body frame [kg m^2, Q11.20], symmetric,
                                       0 < J_ii <= 4 */
    uint32_t window_steps;          /* steps per window, even, 20 .. 10000 */
    uint32_t min_intervals;         /* valid after at least this many, >= 3 */
    uint32_t sigma_y_fnms;          /* noise of y per interval [1e-15 N m s], 1 .. 2e9 */
    uint32_t sigma_valid_uAm2;      /* valid when every sigma is below [uA m^2] */
    uint32_t w_max_urad_s;          /* steps faster than this are not used [urad/s] */
} rdip_params_t;

/* The 3U preset's inertia (sim/scenarios/cubesat-3u.scn, principal = body), windows of 10 s
 * at 10 Hz, valid after 100 intervals with every sigma below 2e-4 A m^2, steps up to
 * 0.05 rad/s; sigma_y from the gyro: J sqrt(2) 1.4e-4 rad/s / sqrt(100) = 8.4e-7 N m s. */
extern const rdip_params_t rdip_params_default;

adcs_status_t rdip_params_validate(const rdip_params_t *p);

typedef struct {
    uint32_t steps, skipped_fast, dropped_windows, intervals, saturations;
} rdip_counters_t;

typedef struct {
    vec3_fl_t m_res_Am2;
    vec3_fl_t sigma_Am2;
    bool valid;
    uint32_t intervals;
} rdip_float_out_t;

typedef struct {
    vec3_fx_t m_res_Am2;            /* [Q7.24 A m^2, FX_DIPOLE_FRAC] */
    uint32_t sigma_uAm2[3];
    bool valid;
    uint32_t intervals;
} rdip_fixed_out_t;

typedef struct {
    rdip_counters_t cnt;
    uint32_t n;                     /* steps in the current window */
    bool have_prev;                 /* a previous window's mean and second half exist */
    float wsum[3];                  /* sum of rates in the window [rad/s] */
    float wbar_prev[3];
    float t1[3], t2[3];             /* int (w x Jw - n_gg - m x B) dt, first / second half [N m s] */
    float h1[3], h2[3];             /* int B dt, halves [nT s] */
    float t_prev[3], h_prev[3];     /* the previous window's second half */
    float l[3][3], g[3];            /* normal equations: h [nT s], y [1e-9 N m s], so that
                                       y = m x h, L += |h|^2 E - h h^T, g += h x y */
} rdip_float_t;

typedef struct {
    rdip_counters_t cnt;
    uint32_t n;
    bool have_prev;
    int64_t wsum[3];                /* [Q28 rad/s] sums */
    int64_t wbar_prev[3];           /* [Q28] */
    int64_t t1[3], t2[3], t_prev[3];/* [N m s, Q46] */
    int64_t h1[3], h2[3], h_prev[3];/* [nT us] */
    int64_t l[3][3], g[3];          /* as the float build with h [nT s] and y [N m s, Q32],
                                       y = (m x h) 2^32 1e-9 */
} rdip_fixed_t;

void rdip_float_init(rdip_float_t *e);
void rdip_fixed_init(rdip_fixed_t *e);

/* One control cycle: w_b (gyro less bias) [rad/s], b_b [nT], m_cmd_b mean applied dipole
 * [A m^2], nadir_b unit, w_o orbit rate [rad/s], dt_us, valid (every input real). ADCS_OK,
 * ADCS_E_NULL, ADCS_E_PARAM, ADCS_E_RANGE (dt_us 0 or above 1 s). Fixed: w, w_o [Q3.28],
 * b [nT, integer: three of them], m [Q7.24], nadir [Q1.30]. */
adcs_status_t rdip_float_step(rdip_float_t *e, const rdip_params_t *p, const vec3_fl_t *w_b,
                              const vec3_fl_t *b_b_nT, const vec3_fl_t *m_cmd_b,
                              const vec3_fl_t *nadir_b, float w_o_rad_s, uint32_t dt_us,
                              bool valid);
adcs_status_t rdip_fixed_step(rdip_fixed_t *e, const rdip_params_t *p, const vec3_fx_t *w_b,
                              const int32_t *b_b_nT, const vec3_fx_t *m_cmd_b,
                              const vec3_fx_t *nadir_b, int32_t w_o_q28, uint32_t dt_us,
                              bool valid);

/* The current solution (nothing changes). ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM, ADCS_E_STATE
 * (fewer than three intervals, or the normal equations singular: out->valid false). */
adcs_status_t rdip_float_estimate(rdip_float_out_t *out, const rdip_float_t *e,
                                  const rdip_params_t *p);
adcs_status_t rdip_fixed_estimate(rdip_fixed_out_t *out, const rdip_fixed_t *e,
                                  const rdip_params_t *p);

#endif /* ADCS_RDIP_H */
