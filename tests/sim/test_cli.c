/* The strict number parser (sim/cli.h): one test per rule of its grammar; every error names the
 * option and quotes the value, and the output is written only on success. The property test
 * against Python's parsers is tests/py/test_cli.py. */
#include <float.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "sim/cli.h"

static char err[256];

static void expect_msg(const char *want)
{
    if (strstr(err, want) == NULL) {
        fail_msg("message `%s` lacks `%s`", err, want);
    }
}

static void test_u64(void **s)
{
    (void)s;
    uint64_t v = 7u;
    assert_int_equal(sim_cli_u64(&v, "--seed", "0", 0, UINT64_MAX, err, sizeof err), ADCS_OK);
    assert_true(v == 0u);
    assert_int_equal(sim_cli_u64(&v, "--seed", "18446744073709551615", 0, UINT64_MAX, err,
                                 sizeof err), ADCS_OK);
    assert_true(v == UINT64_MAX);
    v = 7u;
    const char *bad[] = {"-1", "abc", "", "+1", " 1", "1 ", "10abc", "0x10", "1e3", "1.0", "1_0"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(sim_cli_u64(&v, "--seed", bad[i], 0, UINT64_MAX, err, sizeof err),
                         ADCS_E_PARAM);
        expect_msg("--seed: `");
        expect_msg("is not a decimal integer");
    }
    assert_true(v == 7u);
    /* no wrap-around at 2^64 */
    assert_int_equal(sim_cli_u64(&v, "--seed", "18446744073709551616", 0, UINT64_MAX, err,
                                 sizeof err), ADCS_E_RANGE);
    expect_msg("`18446744073709551616` is outside [0, 18446744073709551615]");
    assert_int_equal(sim_cli_u64(&v, "--degree", "14", 1, 13, err, sizeof err), ADCS_E_RANGE);
    assert_string_equal(err, "--degree: `14` is outside [1, 13]");
    assert_int_equal(sim_cli_u64(&v, "--degree", "0", 1, 13, err, sizeof err), ADCS_E_RANGE);
    assert_true(v == 7u);
}

static void test_double(void **s)
{
    (void)s;
    double v = 7.0;
    assert_int_equal(sim_cli_double(&v, "--orbits", "2.5", 0.0, 10.0, err, sizeof err), ADCS_OK);
    assert_true(v == 2.5);
    const char *good[] = {"+.5", "-0", "5.", "1e-3", "1E+2", "0.000"};
    const double want[] = {0.5, 0.0, 5.0, 1e-3, 100.0, 0.0};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        assert_int_equal(sim_cli_double(&v, "--x", good[i], -1e3, 1e3, err, sizeof err),
                         ADCS_OK);
        assert_true(v == want[i]);
    }
    v = 7.0;
    const char *bad[] = {"nan", "inf", "-inf", "infinity", "0x10", "0x1p3", "10abc", "", ".",
                         "e5", "1e", "1e+", " 1", "1 ", "1_0", "--1", "1..2", "1e5.5"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(sim_cli_double(&v, "--orbits", bad[i], -1e300, 1e300, err, sizeof err),
                         ADCS_E_PARAM);
        expect_msg("--orbits: `");
    }
    assert_int_equal(sim_cli_double(&v, "--orbits", "1e400", -DBL_MAX, DBL_MAX, err, sizeof err),
                     ADCS_E_PARAM);
    expect_msg("beyond the range of a double");
    assert_int_equal(sim_cli_double(&v, "--orbits", "1e12", 1e-3, 1e3, err, sizeof err),
                     ADCS_E_RANGE);
    assert_string_equal(err, "--orbits: `1e12` is outside [0.001, 1000]");
    assert_int_equal(sim_cli_double(&v, "lon", "1e20", -360.0, 360.0, err, sizeof err),
                     ADCS_E_RANGE);
    /* closed range: both ends accepted */
    assert_int_equal(sim_cli_double(&v, "--x", "-180", -180.0, 180.0, err, sizeof err), ADCS_OK);
    assert_int_equal(sim_cli_double(&v, "--x", "180", -180.0, 180.0, err, sizeof err), ADCS_OK);
    assert_true(v == 180.0);
}

static void test_duration(void **s)
{
    (void)s;
    int64_t v = 7;
    const char *good[] = {"20", "20.000001", "20.0000010000", "2e-6", "1.5e3", "+1", "0.5",
                          "000.000001", "1000000e-6", "9223372036854.775807"};
    const int64_t want[] = {20000000, 20000001, 20000001, 2, 1500000000, 1000000, 500000, 1,
                            1000000, INT64_MAX};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        assert_int_equal(sim_cli_duration_us(&v, "--duration-s", good[i], 0, INT64_MAX, err,
                                             sizeof err), ADCS_OK);
        assert_true(v == want[i]);
    }
    v = 7;
    /* not whole microseconds: decided on the digits, not rounded */
    const char *frac[] = {"20.0000005", "1e-7", "0.0000001", "1.0000000000000000000001"};
    for (size_t i = 0; i < sizeof frac / sizeof frac[0]; i++) {
        assert_int_equal(sim_cli_duration_us(&v, "--duration-s", frac[i], 0, INT64_MAX, err,
                                             sizeof err), ADCS_E_PARAM);
        expect_msg("is not a whole number of microseconds");
    }
    assert_int_equal(sim_cli_duration_us(&v, "--duration-s", "-5", 0, INT64_MAX, err, sizeof err),
                     ADCS_E_PARAM);
    assert_string_equal(err, "--duration-s: `-5` is negative (a duration in seconds)");
    const char *bad[] = {"nan", "inf", "", "5s", "0x10", "1e", " 5"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(sim_cli_duration_us(&v, "--duration-s", bad[i], 0, INT64_MAX, err,
                                             sizeof err), ADCS_E_PARAM);
        expect_msg("is not a duration in seconds");
    }
    /* huge values: a range error with the limits in seconds */
    assert_int_equal(sim_cli_duration_us(&v, "duration_s", "9.3e15", 1, 315576000000000LL, err,
                                         sizeof err), ADCS_E_RANGE);
    assert_string_equal(err, "duration_s: `9.3e15` s is outside [0.000001, 315576000] s");
    assert_int_equal(sim_cli_duration_us(&v, "d", "9223372036854.775808", 0, INT64_MAX, err,
                                         sizeof err), ADCS_E_RANGE);
    assert_int_equal(sim_cli_duration_us(&v, "d", "1e99999999999", 0, INT64_MAX, err, sizeof err),
                     ADCS_E_RANGE);
    assert_int_equal(sim_cli_duration_us(&v, "d", "1e-99999999999", 0, INT64_MAX, err, sizeof err),
                     ADCS_E_PARAM);
    assert_int_equal(sim_cli_duration_us(&v, "--duration-s", "0", 1, INT64_MAX, err, sizeof err),
                     ADCS_E_RANGE);
    assert_true(v == 7);
    /* zero with any exponent is zero */
    assert_int_equal(sim_cli_duration_us(&v, "d", "0e-999", 0, 10, err, sizeof err), ADCS_OK);
    assert_true(v == 0);
}

static void test_choice_value_unknown(void **s)
{
    (void)s;
    const char *const impls[] = {"double", "float", "fixed"};
    size_t k = 9;
    assert_int_equal(sim_cli_choice(&k, "--impl", "fixed", impls, 3, err, sizeof err), ADCS_OK);
    assert_int_equal(k, 2);
    assert_int_equal(sim_cli_choice(&k, "--impl", "Fixed", impls, 3, err, sizeof err),
                     ADCS_E_PARAM);
    assert_string_equal(err, "--impl: `Fixed` is not one of double, float, fixed");
    char *argv[] = {"prog", "--seed", "5", "--orbits", NULL};
    int i = 1;
    assert_string_equal(sim_cli_value(4, argv, &i, err, sizeof err), "5");
    assert_int_equal(i, 2);
    i = 3;
    assert_null(sim_cli_value(4, argv, &i, err, sizeof err));
    assert_string_equal(err, "--orbits: missing value");
    assert_int_equal(sim_cli_unknown("--foo", err, sizeof err), ADCS_E_PARAM);
    assert_string_equal(err, "unknown option --foo");
    assert_int_equal(sim_cli_unknown("extra", err, sizeof err), ADCS_E_PARAM);
    assert_string_equal(err, "unexpected argument `extra`");
}

static void test_quote_and_truncation(void **s)
{
    (void)s;
    char q[64];
    assert_string_equal(sim_cli_quote(q, sizeof q, "a\tb\x01"), "a\\x09b\\x01");
    char longv[200];
    memset(longv, '9', sizeof longv - 1);
    longv[sizeof longv - 1] = '\0';
    sim_cli_quote(q, sizeof q, longv);
    assert_int_equal(strlen(q), SIM_CLI_QUOTE_MAX + 3);
    /* a short error buffer is cut, never overrun, and stays terminated */
    char small[8];
    uint64_t v;
    assert_int_equal(sim_cli_u64(&v, "--seed", "-1", 0, 10, small, sizeof small), ADCS_E_PARAM);
    assert_int_equal(strlen(small), 7);
    assert_int_equal(sim_cli_u64(NULL, "--seed", "1", 0, 10, err, sizeof err), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_u64),
        cmocka_unit_test(test_double),
        cmocka_unit_test(test_duration),
        cmocka_unit_test(test_choice_value_unknown),
        cmocka_unit_test(test_quote_and_truncation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
