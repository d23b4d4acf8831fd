/* Session epoch and tick conversions against known dates. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "sim/time.h"

static void assert_near(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%.17g != %.17g (tol %g)", a, b, tol);
    }
}

static void test_j2000(void **s)
{
    (void)s;
    sim_epoch_t ep;
    assert_int_equal(sim_epoch_parse(&ep, "2000-01-01T12:00:00"), ADCS_OK);
    double a, b;
    sim_time_jd_utc(&ep, 0, &a, &b);
    assert_near(a + b, 2451545.0, 1e-9);
    assert_near(ep.tai_utc_s, 32.0, 0); /* TAI - UTC in 2000 */
    sim_time_jd_utc(&ep, 3LL * 86400 * SIM_US_PER_S + 43200LL * SIM_US_PER_S, &a, &b);
    assert_near(a + b, 2451548.5, 1e-9);
}

static void test_tt_and_ticks(void **s)
{
    (void)s;
    sim_epoch_t ep;
    assert_int_equal(sim_epoch_parse(&ep, "2026-03-20T12:00:00Z"), ADCS_OK);
    assert_near(ep.tai_utc_s, 37.0, 0); /* leap seconds since 2017-01-01 */
    double u1, u2, t1, t2;
    sim_time_jd_utc(&ep, 1, &u1, &u2);
    sim_time_jd_tt(&ep, 1, &t1, &t2);
    assert_near(((t1 - u1) + (t2 - u2)) * 86400.0, 69.184, 1e-6);
    /* One microsecond is resolved in the two-part date. */
    double a, b;
    sim_time_jd_utc(&ep, 0, &a, &b);
    assert_near(((u1 - a) + (u2 - b)) * 86400.0, 1e-6, 1e-10);
}

static void test_decimal_year(void **s)
{
    (void)s;
    sim_epoch_t ep;
    assert_int_equal(sim_epoch_parse(&ep, "2026-01-01T00:00:00"), ADCS_OK);
    assert_near(sim_time_decimal_year(&ep, 0), 2026.0, 1e-12);
    /* 2 July 2026 12:00 is 182.5 days into a 365-day year. */
    assert_near(sim_time_decimal_year(&ep, (int64_t)(182.5 * 86400.0) * SIM_US_PER_S),
                2026.0 + 182.5 / 365.0, 1e-12);
    assert_int_equal(sim_epoch_parse(&ep, "2024-12-31T00:00:00"), ADCS_OK); /* leap year */
    assert_near(sim_time_decimal_year(&ep, 0), 2024.0 + 365.0 / 366.0, 1e-12);
}

static void test_rejects(void **s)
{
    (void)s;
    sim_epoch_t ep;
    assert_int_equal(sim_epoch_parse(&ep, "2026-13-01T00:00:00"), ADCS_E_RANGE);
    assert_int_equal(sim_epoch_parse(&ep, "2026-02-30T00:00:00"), ADCS_E_RANGE);
    assert_int_equal(sim_epoch_parse(&ep, "2026-01-01 00:00:00"), ADCS_E_RANGE);
    assert_int_equal(sim_epoch_parse(&ep, "2026-01-01T00:00:00+01"), ADCS_E_RANGE);
    assert_int_equal(sim_epoch_parse(&ep, "yesterday"), ADCS_E_RANGE);
    assert_int_equal(sim_epoch_parse(NULL, "2026-01-01T00:00:00"), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_j2000),
        cmocka_unit_test(test_tt_and_ticks),
        cmocka_unit_test(test_decimal_year),
        cmocka_unit_test(test_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
