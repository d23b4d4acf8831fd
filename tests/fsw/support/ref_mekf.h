/*
 * Double-precision reference for the MEKF tests (fsw/est, adcs/mekf.h), written independently
 * of the flight filter in the textbook covariance form: Markley & Crassidis, "Fundamentals of
 * Spacecraft Attitude Determination and Control" (2014), sec. 6.2.4 (multiplicative EKF):
 *   - full covariance P (6 x 6), closed-form state transition (their eq. 6.83 ff.):
 *       Phi_11 = E - [w x] sin(w dt)/w + [w x]^2 (1 - cos(w dt))/w^2
 *       Phi_12 = [w x] (1 - cos(w dt))/w^2 - E dt - [w x]^2 (w dt - sin(w dt))/w^3
 *     and the discrete process noise of the gyro model added every step;
 *   - a three-axis vector measurement, H = ([b^ x], 0), R = sigma^2 E, updated at once with
 *     the Joseph form P = (E - K H) P (E - K H)^T + K R K^T (the flight filter uses two scalar
 *     Potter updates of a square root in the plane perpendicular to b^: the same information);
 *   - the same reset, the same scaled bias state (x T_B), the same NIS gate.
 * And a synthetic truth for those tests: an attitude propagated exactly (a constant rate over
 * each step, composed with the exact exponential of eq. 4.27), a gyro with angle and rate random
 * walk, a dipole-like magnetic reference turning twice per orbit, a fixed Sun with an eclipse,
 * unit-vector measurements with isotropic Gaussian noise.
 */
#ifndef TESTS_REF_MEKF_H
#define TESTS_REF_MEKF_H

#include <stdbool.h>
#include <stdint.h>

#define REF_MEKF_TB 256.0

typedef struct {
    double q[4];        /* q_bi, scalar first */
    double b[3];        /* bias [rad/s] */
    double p[6][6];     /* covariance of (dth, db T_B) */
    double sv, su;      /* gyro angle / rate random walk */
    double gate;        /* NIS gate */
    double last_nis;
    long applied, gated;
} ref_mekf_t;

void ref_mekf_init(ref_mekf_t *f, const double q[4], const double b[3], double att0, double bias0,
                   double sv, double su, double gate);
void ref_mekf_propagate(ref_mekf_t *f, const double w_meas[3], double dt);
/* Returns true if applied (NIS within the gate). */
bool ref_mekf_update(ref_mekf_t *f, const double m_b[3], const double r_i[3], double sigma);

/* v_b = A(q) v_i (eq. 3.32) */
void ref_rotate(double out[3], const double q[4], const double v[3]);
/* Attitude error of the estimate qe against the truth qt, body frame: A(qt) = A(dq) A(qe),
 * dth = 2 vec(dq) with dq0 >= 0 [rad]. */
void ref_att_error(double dth[3], const double qt[4], const double qe[4]);
/* x^T P^-1 x for a 6 x 6 symmetric positive definite P (Cholesky). */
double ref_nees6(const double p[6][6], const double x[6]);
double ref_gauss(uint64_t *state);

/* Synthetic truth. */
typedef struct {
    uint64_t rng;
    double t;
    double q[4];            /* true q_bi */
    double w[3];            /* true rate over the coming step */
    double b[3];            /* true bias */
    double w0[3], w1[3];    /* w(t) = w0 + w1 sin(2 pi t / period) */
    double period_s;
    double orbit_s;         /* the magnetic reference turns twice, the eclipse comes once */
    double sv, su;
    double sun_i[3];
} ref_truth_t;

void ref_truth_init(ref_truth_t *s, uint64_t seed, double sv, double su, double bias0_sigma,
                    double rate_rad_s);
/* The gyro sample of the coming step (mean rate over it + bias + noise), then the step. */
void ref_truth_step(ref_truth_t *s, double dt, double gyro[3]);
/* References at the current time: the magnetic direction (ECI) and whether the Sun is seen. */
void ref_truth_mag_ref(const ref_truth_t *s, double r_i[3]);
bool ref_truth_sunlit(const ref_truth_t *s);
/* A measurement of reference r_i: normalise(A(q) r_i + sigma n), n ~ N(0, E). */
void ref_truth_measure(ref_truth_t *s, double m_b[3], const double r_i[3], double sigma);

#endif /* TESTS_REF_MEKF_H */
