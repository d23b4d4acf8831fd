/*
 * Reaction wheel time responses against their closed forms: viscous spin-up
 * w = (tau/c)(1 - exp(-c t / J)), Coulomb spin-down w0 - tau_c t / J with stiction at rest, the
 * speed limit, the torque limit, and a reversal through zero with both frictions (piecewise
 * exponential). Every response is run with small steps and with one or few large steps: the
 * closed-form stepping must not depend on the step.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sim/env_wheel.h"

static env_wheel_param_t base(void)
{
    env_wheel_param_t p = {
        .axis_b = {0.0, 0.0, 1.0},
        .j_kg_m2 = 1e-4,
        .torque_max_Nm = 2e-3,
        .speed_max_rad_s = 1e4,
        .visc_Nms = 0.0,
        .coulomb_Nm = 0.0,
    };
    return p;
}

static void near_rel(double got, double want, double rel, const char *what, double t)
{
    if (fabs(got - want) > rel * fmax(fabs(want), 1.0)) {
        fail_msg("%s at t=%.3f: got %.12e want %.12e", what, t, got, want);
    }
}

static void test_viscous_spin_up(void **state)
{
    (void)state;
    env_wheel_param_t p = base();
    p.visc_Nms = 1e-6; /* time constant J/c = 100 s */
    assert_int_equal(env_wheel_validate(&p), ADCS_OK);
    const double tau = 1e-3;
    env_wheel_t w;
    env_wheel_init(&w, &p, 0.0);
    double h_sum = 0.0;
    for (int k = 1; k <= 2000; k++) {
        assert_int_equal(env_wheel_step(&w, &p, tau, 0.1), ADCS_OK);
        h_sum += w.hdot_Nm * 0.1;
        const double t = 0.1 * k;
        near_rel(w.w_rad_s, (tau / 1e-6) * (1.0 - exp(-t / 100.0)), 1e-11, "w", t);
    }
    /* the body's torque integrates to the wheel's momentum: exact exchange */
    near_rel(h_sum, p.j_kg_m2 * w.w_rad_s, 1e-12, "h", 200.0);
    /* one 200 s step lands on the same speed */
    env_wheel_t w1;
    env_wheel_init(&w1, &p, 0.0);
    assert_int_equal(env_wheel_step(&w1, &p, tau, 200.0), ADCS_OK);
    near_rel(w1.w_rad_s, w.w_rad_s, 1e-12, "one step", 200.0);
    double h[3], n[3];
    env_wheel_h_b(h, &w1, &p);
    env_wheel_torque_b(n, &w1, &p);
    assert_true(h[0] == 0.0 && h[1] == 0.0 && fabs(h[2] - 1e-4 * w1.w_rad_s) < 1e-15);
    assert_true(fabs(n[2] + 1e-4 * w1.w_rad_s / 200.0) < 1e-15);
}

static void test_coulomb_spin_down_and_stiction(void **state)
{
    (void)state;
    env_wheel_param_t p = base();
    p.coulomb_Nm = 1e-4; /* decelerates 1 rad/s^2 */
    env_wheel_t w;
    env_wheel_init(&w, &p, 100.0);
    for (int k = 1; k <= 200; k++) {
        assert_int_equal(env_wheel_step(&w, &p, 0.0, 0.7), ADCS_OK);
        const double t = 0.7 * k;
        near_rel(w.w_rad_s, t < 100.0 ? 100.0 - t : 0.0, 1e-11, "w", t);
    }
    assert_true(w.w_rad_s == 0.0);
    /* a command below the Coulomb torque does not break it loose */
    assert_int_equal(env_wheel_step(&w, &p, 0.9e-4, 10.0), ADCS_OK);
    assert_true(w.w_rad_s == 0.0);
    /* above it, it accelerates at (tau - tau_c)/J */
    assert_int_equal(env_wheel_step(&w, &p, 3e-4, 2.0), ADCS_OK);
    near_rel(w.w_rad_s, 2.0 * 2.0, 1e-12, "breakaway", 2.0);
}

static void test_speed_and_torque_limits(void **state)
{
    (void)state;
    env_wheel_param_t p = base();
    p.speed_max_rad_s = 500.0;
    env_wheel_t w;
    env_wheel_init(&w, &p, 0.0);
    /* 1e-3 N m / 1e-4 kg m^2 = 10 rad/s^2: the limit at t = 50 s, then held */
    for (int k = 1; k <= 80; k++) {
        assert_int_equal(env_wheel_step(&w, &p, 1e-3, 1.3), ADCS_OK);
        const double t = 1.3 * k;
        near_rel(w.w_rad_s, fmin(10.0 * t, 500.0), 1e-12, "w", t);
    }
    assert_true(w.sat_speed > 0);
    assert_true(w.hdot_Nm == 0.0);
    /* reversing the command leaves the limit at once */
    assert_int_equal(env_wheel_step(&w, &p, -1e-3, 1.0), ADCS_OK);
    near_rel(w.w_rad_s, 490.0, 1e-12, "leave", 1.0);
    /* a command beyond the torque limit is clipped to 2e-3 N m = 20 rad/s^2 */
    env_wheel_init(&w, &p, 0.0);
    assert_int_equal(env_wheel_step(&w, &p, -1.0, 2.0), ADCS_OK);
    near_rel(w.w_rad_s, -40.0, 1e-12, "clip", 2.0);
    assert_int_equal(w.sat_torque, 1);
    /* the initial speed is clipped to the limit */
    env_wheel_init(&w, &p, 1e5);
    assert_true(w.w_rad_s == 500.0);
}

static void test_reversal_through_zero(void **state)
{
    (void)state;
    env_wheel_param_t p = base();
    p.visc_Nms = 2e-6;   /* T = J/c = 50 s */
    p.coulomb_Nm = 2e-4;
    const double tau = -1e-3, w0 = 200.0, tj = 50.0;
    /* moving forward: J w' = tau - tau_c - c w  -> w_ss1 = (tau - tau_c)/c = -600 rad/s;
     * zero at t0 = T ln((w0 - w_ss1)/(0 - w_ss1)) = 50 ln(800/600);
     * then backward: w_ss2 = (tau + tau_c)/c = -400, w = w_ss2 (1 - exp(-(t - t0)/T)). */
    const double ws1 = (tau - p.coulomb_Nm) / p.visc_Nms;
    const double ws2 = (tau + p.coulomb_Nm) / p.visc_Nms;
    const double t0 = tj * log((w0 - ws1) / (0.0 - ws1));
    env_wheel_t w;
    env_wheel_init(&w, &p, w0);
    for (int k = 1; k <= 600; k++) {
        assert_int_equal(env_wheel_step(&w, &p, tau, 0.25), ADCS_OK);
        const double t = 0.25 * k;
        const double want = t < t0 ? ws1 + (w0 - ws1) * exp(-t / tj)
                                   : ws2 * (1.0 - exp(-(t - t0) / tj));
        near_rel(w.w_rad_s, want, 1e-10, "w", t);
    }
    env_wheel_t w1;
    env_wheel_init(&w1, &p, w0);
    assert_int_equal(env_wheel_step(&w1, &p, tau, 150.0), ADCS_OK);
    near_rel(w1.w_rad_s, w.w_rad_s, 1e-10, "one step", 150.0);
}

static void test_wheel_errors(void **state)
{
    (void)state;
    env_wheel_param_t p = base();
    env_wheel_t w;
    env_wheel_init(&w, &p, 1.0);
    assert_int_equal(env_wheel_step(&w, &p, 1e-3, 0.0), ADCS_E_RANGE);
    assert_int_equal(env_wheel_step(&w, &p, NAN, 0.1), ADCS_E_NAN);
    assert_int_equal(env_wheel_step(NULL, &p, 0.0, 0.1), ADCS_E_NULL);
    assert_true(w.w_rad_s == 1.0);
    p.axis_b[2] = 0.5;
    assert_int_equal(env_wheel_validate(&p), ADCS_E_PARAM);
    p = base();
    p.coulomb_Nm = p.torque_max_Nm;
    assert_int_equal(env_wheel_validate(&p), ADCS_E_PARAM);
    p = base();
    p.j_kg_m2 = 0.0;
    assert_int_equal(env_wheel_validate(&p), ADCS_E_PARAM);
    assert_int_equal(env_wheel_validate(NULL), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_viscous_spin_up),
        cmocka_unit_test(test_coulomb_spin_down_and_stiction),
        cmocka_unit_test(test_speed_and_torque_limits),
        cmocka_unit_test(test_reversal_through_zero),
        cmocka_unit_test(test_wheel_errors),
    };
    return cmocka_run_group_tests_name("env_wheel", tests, NULL, NULL);
}
