/*
 * Propagation-accuracy scenarios shared by tests/fsw/test_att.c (which asserts the bounds) and
 * tools/att/propagation-accuracy (which prints the figures of the README): a body propagated
 * with fl_att_prop_* / fx_att_prop_* (or a double-precision copy of the same algorithms) over a
 * span, against the closed-form attitude.
 *
 *   constant rate: q(t) = q(0) exp((0, W t / 2)), the solution of q' = 1/2 q W (eq. 4.27) for a
 *     constant W; W of magnitude rate along a fixed oblique axis.
 *   coning: the classic coning motion, q(t) = (cos a/2, sin a/2 cos Wt, sin a/2 sin Wt, 0) with
 *     cone half-angle a and cone rate W; its body rate, from W = 2 q* q' (eq. 4.27), is
 *     w(t) = W (-sin a sin Wt, sin a cos Wt, -2 sin^2(a/2)). This is the standard benchmark
 *     of strapdown attitude algorithms (Miller, "A new strapdown attitude algorithm", J. Guidance
 *     6(4), 1983; Savage, "Strapdown inertial navigation integration algorithm design part 1:
 *     attitude algorithms", J. Guidance Control Dynamics 21(1), 1998); the form above is
 *     derived here for the conventions of fsw/README.md and checked by the test. Each step gets
 *     the mean rate over the step (what an integrating gyro delivers), so an algorithm that holds
 *     the rate constant drifts about the cone axis by the non-commutativity term
 *     1/2 sin^2(a) (W dt - sin W dt) per step (Bortz's coning term, 1/2 int alpha x w dt).
 */
#ifndef TESTS_REF_PROP_H
#define TESTS_REF_PROP_H

#include <stdint.h>

typedef enum { PROP_CASE_CONSTANT = 0, PROP_CASE_CONING = 1 } prop_case_t;
typedef enum { PROP_FIRST_ORDER = 0, PROP_EXP = 1 } prop_method_t;
typedef enum { PROP_FLOAT = 0, PROP_FIXED = 1, PROP_DOUBLE = 2 } prop_num_t;

typedef struct {
    prop_case_t kind;
    double rate_rad_s; /* constant: |W|; coning: cone rate W */
    double cone_half_angle_rad;
    double span_s;
    uint32_t dt_us;
    uint64_t seed; /* constant rate: 0 the fixed oblique axis and start; else both drawn from it */
} prop_scenario_t;

typedef struct {
    long steps;
    long bad_status;      /* steps whose call did not return ADCS_OK */
    double att_err_rad;   /* rotation angle between propagated and closed-form attitude, end */
    double max_err_rad;   /* the same, largest over the span (sampled every 100 steps) */
    double norm_err;      /* |q| - 1 at the end (signed) */
} prop_result_t;

/* One 95-minute orbit at 10 Hz. */
#define PROP_SPAN_S 5700.0
#define PROP_DT_US 100000u
/* The orbit rate of that orbit [rad/s]: 2 pi / 5700 s. */
#define PROP_ORBIT_RATE (2.0 * 3.14159265358979323846 / PROP_SPAN_S)
#define PROP_10DEG_S (10.0 * 3.14159265358979323846 / 180.0)
#define PROP_CONE_HALF_ANGLE (10.0 * 3.14159265358979323846 / 180.0)

void ref_prop_run(prop_result_t *r, const prop_scenario_t *s, prop_method_t m, prop_num_t n);

/* The end error of one scenario over `trials` constant-rate runs with the axis and the start
 * drawn from the seeds 1..trials (s->seed is ignored): the Q1.30 rounding of q in every step is
 * a random walk, so one run's error is one draw of it. */
typedef struct {
    int trials;
    double mean_rad, rms_rad, max_rad; /* end error */
    long bad_status;
} prop_stats_t;
/* The ensemble size of the README figure and of the test. */
#define PROP_ENSEMBLE_TRIALS 16
void ref_prop_ensemble(prop_stats_t *st, const prop_scenario_t *s, prop_method_t m, prop_num_t n,
                       int trials);

/* Expected total loss of first-order propagation at constant rate: per step the normalised
 * q (1, h) turns by 2 atan|h| instead of 2|h|, h = |W| dt / 2: about (|W| dt)^3 / 12. */
double ref_prop_first_order_loss(double rate_rad_s, double dt_s, long steps);
/* Expected coning drift of a constant-rate step: steps * 1/2 sin^2(a) (W dt - sin W dt). */
double ref_prop_coning_drift(double cone_rate, double half_angle, double dt_s, long steps);

#endif /* TESTS_REF_PROP_H */
