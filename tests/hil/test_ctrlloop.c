/*
 * Closed loop: the flight control laws (float and fixed builds) around the plant, through
 * hil/ctrlloop (the magnetometer is a STAND-IN: the plant's truth field in the body frame plus
 * 20 nT white noise, until the SIL runner with the emulated boards exists; the attitude board is
 * the plant's truth). 500 km sun-synchronous orbit (97.4 deg), 0.2 A m^2 per axis, the default
 * 1 s schedule (coils on 50..950 ms).
 *
 *  - Detumble from 10 deg/s about each principal axis: the 1U body below 1 deg/s within half an
 *    orbit, the 3U preset below 0.5 deg/s within 6 orbits (and staying below to the end of the
 *    run; the 3U runs last 3 orbits here); float and fixed detumble times within 5 % of each
 *    other.
 *  - Energy-based pointing, disturbances off, circular two-body orbit: H (plant truth) never
 *    rises from one control step to the next by more than 1e-9 H0 (measured: never, and 1.6e-15 H0
 *    of rounding with the coils off; the bound leaves room for the integrator's
 *    truncation: RK4 at 1 s on motions with periods of ~1000 s); a control run with the coils
 *    held off keeps H within 1e-6 H0 (so the check above can see a rise); H evaluated onboard
 *    agrees with the plant's to 1e-13 J (float) and 5e-12 J (fixed, energy LSB 9e-13 J).
 *  - The same, 3U, 6 orbits: settled within 1 deg of the vertical, float and fixed alike; H
 *    rises by no more than 1e-9 H0 (measured: the float build never; the fixed build by up to
 *    3e-23 J = 1e-16 H0 once H is below 1e-13 J, where W_po is a few LSB of Q3.28).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "hil/ctrlloop.h"

static void detumble_preset(ctrlloop_preset_t preset, double orbits)
{
    for (int axis = 0; axis < 3; axis++) {
        double t[2];
        for (int num = 0; num < 2; num++) {
            ctrlloop_detumble_cfg_t c;
            ctrlloop_detumble_defaults(&c, preset);
            c.axis = axis;
            c.num = (ctrlloop_num_t)num;
            c.duration_s = orbits * 5677.0; /* the orbit period is ~5677 s at 500 km */
            ctrlloop_detumble_result_t r;
            assert_int_equal(ctrlloop_detumble(&c, &r), ADCS_OK);
            assert_int_equal(r.law_errors, 0u);
            /* The run is exactly `orbits` long: below from t_below_s to the end. */
            assert_true(fabs(r.orbit_period_s - 5677.0) < 10.0);
            print_message("%s axis %c %s: below %.1f deg/s from %.0f s (%.3f orbits), end %.3f deg/s, %u saturated of %u\n",
                          preset == CTRLLOOP_1U ? "1U" : "3U", "xyz"[axis], num ? "fixed" : "float",
                          c.thresh_deg_s, r.t_below_s, r.t_below_s / r.orbit_period_s,
                          r.w_end_deg_s, r.saturated_steps, r.steps);
            assert_true(r.t_below_s >= 0.0);
            assert_true(r.w_end_deg_s < c.thresh_deg_s);
            t[num] = r.t_below_s;
        }
        assert_true(fabs(t[1] - t[0]) <= 0.05 * t[0]);
    }
}

static void test_detumble_1u(void **st)
{
    (void)st;
    detumble_preset(CTRLLOOP_1U, 0.5);
}

/* Run for 3 orbits, not 6, to keep the test short: the slowest axis gets below 0.5 deg/s at
 * 1.64 orbits (adcs-ctrl-sweep detumble runs the full 6). */
static void test_detumble_3u(void **st)
{
    (void)st;
    detumble_preset(CTRLLOOP_3U, 3.0);
}

static void test_pointing_energy_never_rises(void **st)
{
    (void)st;
    for (int p = 0; p < 2; p++) {
        for (int num = 0; num < 2; num++) {
            for (int off = 0; off < 2; off++) {
                ctrlloop_pointing_cfg_t c;
                ctrlloop_pointing_defaults(&c, (ctrlloop_preset_t)p);
                c.num = (ctrlloop_num_t)num;
                c.coils_off = off != 0;
                c.duration_s = 5677.0;
                ctrlloop_pointing_result_t r;
                assert_int_equal(ctrlloop_pointing(&c, &r), ADCS_OK);
                print_message("%s %s coils %s: H0 %.3g J, H end %.3g J, %u rises of %u, largest %.2g J (%.2g H0), onboard err %.2g J\n",
                              p ? "3U" : "1U", num ? "fixed" : "float", off ? "off" : "on ",
                              r.h0_J, r.h_end_J, r.rises, r.steps, r.max_rise_J,
                              r.max_rise_J / r.h0_J, r.h_onboard_max_err_J);
                assert_true(r.max_rise_J <= 1e-9 * r.h0_J);
                if (off) {
                    assert_true(fabs(r.h_end_J - r.h0_J) <= 1e-6 * r.h0_J);
                } else {
                    assert_true(r.h_end_J < 0.5 * r.h0_J);
                }
                assert_true(r.h_onboard_max_err_J <= (num ? 5e-12 : 1e-13));
            }
        }
    }
}

/* Disturbances off, 3U, 6 orbits from a random attitude and |W_po| = 3e-3 rad/s: the minimum
 * axis ends within 1 deg of the local vertical (upright or inverted: H does not choose), float
 * and fixed within 0.1 deg of each other for the same seed (measured: 0.001 deg). */
static void test_pointing_settles_3u(void **st)
{
    (void)st;
    int inverted = 0;
    /* Seed 1 settles upright, seed 4 inverted (adcs-ctrl-sweep pointgain has more). */
    static const uint64_t seeds[2] = {1u, 4u};
    for (int si = 0; si < 2; si++) {
        uint64_t seed = seeds[si];
        double tilt[2];
        for (int num = 0; num < 2; num++) {
            ctrlloop_pointing_cfg_t c;
            ctrlloop_pointing_defaults(&c, CTRLLOOP_3U);
            c.num = (ctrlloop_num_t)num;
            c.seed = seed;
            c.duration_s = 6.0 * 5677.0;
            ctrlloop_pointing_result_t r;
            assert_int_equal(ctrlloop_pointing(&c, &r), ADCS_OK);
            tilt[num] = r.tilt_end_deg;
            print_message("3U seed %u %s: tilt %.3f deg after 6 orbits, H %.3g -> %.3g J, %u rises, largest %.2g J\n",
                          (unsigned)seed, num ? "fixed" : "float", r.tilt_end_deg, r.h0_J, r.h_end_J,
                          r.rises, r.max_rise_J);
            assert_true(r.max_rise_J <= 1e-9 * r.h0_J);
        }
        double nearest = tilt[0] < 90.0 ? tilt[0] : 180.0 - tilt[0];
        inverted += tilt[0] > 90.0;
        assert_true(nearest <= 1.0);
        assert_true(fabs(tilt[1] - tilt[0]) <= 0.1);
    }
    assert_int_equal(inverted, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_detumble_1u),
        cmocka_unit_test(test_detumble_3u),
        cmocka_unit_test(test_pointing_energy_never_rises),
        cmocka_unit_test(test_pointing_settles_3u),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
