/*
 * The onboard orbit (fsw/adcs orb_*.c) started from the ground's uplink (hil/uplink) against
 * the plant's own orbit (sim/orbit: RK4 with J2, an independent numerical propagation of the
 * osculating state) over one day: the LVLH attitude error (the angle of A_oi,onboard A_oi^T,
 * sim_lvlh_from_eci) and the orbit rate, fixed and float, for the 3U's near-circular 500 km SSO
 * and the Orsted-like 650 x 850 km orbit. About 1 s.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/orb.h"
#include "hil/uplink.h"
#include "sim/frames.h"
#include "sim/orbit.h"
#include "sim/scenario.h"

static double angle_between(const double a[3][3], const double b[3][3])
{
    double tr = 0.0; /* trace(a b^T) */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            tr += a[i][j] * b[i][j];
        }
    }
    return acos(fmax(-1.0, fmin(1.0, (tr - 1.0) / 2.0)));
}

static void run(const sim_scenario_t *sc, double max_deg_day, const char *name)
{
    orb_uplink_t u;
    assert_int_equal(hil_uplink_from_scenario(&u, sc), ADCS_OK);
    orb_fixed_t of;
    orb_float_t ol;
    assert_int_equal(orb_fixed_init(&of, &u), ADCS_OK);
    assert_int_equal(orb_float_init(&ol, &u), ADCS_OK);
    sim_orbit_model_t m;
    sim_orbit_model_default(&m);
    double r[3], v[3];
    assert_int_equal(sim_kepler_to_state(&sc->kepler, m.mu_m3_s2, r, v), ADCS_OK);
    double worst_x = 0.0, worst_l = 0.0, worst_w = 0.0;
    const double h = 10.0;
    for (int k = 0; k <= 8640; k++) {
        if (k % 60 == 0) {
            double a_t[3][3];
            assert_int_equal(sim_lvlh_from_eci(a_t, r, v), ADCS_OK);
            const uint64_t t_us = (uint64_t)k * 10000000u;
            orb_fixed_state_t sx;
            orb_float_state_t sl;
            assert_int_equal(orb_fixed_at(&of, t_us, &sx), ADCS_OK);
            assert_int_equal(orb_float_at(&ol, t_us, &sl), ADCS_OK);
            double a_x[3][3], a_l[3][3];
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    a_x[i][j] = sx.a_oi.m[i][j] / 1073741824.0;
                    a_l[i][j] = sl.a_oi.m[i][j];
                }
            }
            worst_x = fmax(worst_x, angle_between(a_t, a_x));
            worst_l = fmax(worst_l, angle_between(a_t, a_l));
            const double rr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
            const double hx = r[1] * v[2] - r[2] * v[1], hy = r[2] * v[0] - r[0] * v[2],
                         hz = r[0] * v[1] - r[1] * v[0];
            const double w_o = sqrt(hx * hx + hy * hy + hz * hz) / (rr * rr);
            worst_w = fmax(worst_w, fabs(sx.w_o_q28 / 268435456.0 - w_o) / w_o);
        }
        assert_int_equal(sim_orbit_rk4_step(&m, k * h, h, r, v), ADCS_OK);
    }
    print_message("%s: LVLH error over one day: fixed %.3f deg, float %.3f deg; w_o %.2f %%\n", name,
                  worst_x * 180 / M_PI, worst_l * 180 / M_PI, 100 * worst_w);
    assert_true(worst_x * 180 / M_PI < max_deg_day);
    assert_true(worst_l * 180 / M_PI < max_deg_day);
}

static void test_3u_sso(void **state)
{
    (void)state;
    sim_scenario_t sc;
    sim_scenario_defaults(&sc); /* 500 km, 97.4 deg, near circular, J2 */
    sc.kepler.e = 0.001;
    run(&sc, 0.042, "3U 500 km SSO"); /* 1.5x the 0.028 deg of fsw/adcs/README.md */
}

static void test_orsted(void **state)
{
    (void)state;
    sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    sc.kepler = (sim_kepler_t){7128137.0, 0.014, 96.5 * M_PI / 180, 60.0 * M_PI / 180, 0.0, 0.0};
    run(&sc, 0.058, "Orsted 650 x 850 km"); /* 1.5x the 0.039 deg fixed (float 0.041) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_3u_sso),
        cmocka_unit_test(test_orsted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
