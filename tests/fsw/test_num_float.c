/*
 * Unit tests of the float half of the number system of the one-source units (adcs/num.h with
 * ADCS_NUM_FLOAT; its twin is test_num_fixed.c): every conversion rounds to nearest
 * with ties up, as fx_rshift_round does, so both builds turn the same value into the same
 * integer. Exact ties of each conversion, then a sweep against a double-precision reference.
 */
#define ADCS_NUM_FLOAT 1

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "adcs/num.h"

/* The same ties as test_num_fixed.c: 0.0078125 A m^2 is exactly 7812.5 uA m^2 in float too. */
static void test_dipole_ties(void **st)
{
    (void)st;
    assert_int_equal(num_dipole_to_uAm2(0.0078125f), 7813);
    assert_int_equal(num_dipole_to_uAm2(-0.0078125f), -7812);
    assert_int_equal(num_dipole_to_uAm2(3.0f * 0.0078125f), 23438);
    assert_int_equal(num_dipole_to_uAm2(-3.0f * 0.0078125f), -23437);
    assert_int_equal(num_round_half_up(-0.5f), 0);
    assert_int_equal(num_round_half_up(2.5f), 3);
    assert_int_equal(num_round_half_up(-2.5f), -2);
}

/* Against the double reference of the same float product: floor(u + 1/2). */
static void test_dipole_sweep(void **st)
{
    (void)st;
    for (int k = -80000; k <= 80000; k += 7) {
        const float m = (float)k * 1e-4f;
        const float u = m * 1e6f;
        assert_int_equal(num_dipole_to_uAm2(m), (int32_t)floor((double)u + 0.5));
    }
}

static void test_field_norm_and_telemetry(void **st)
{
    (void)st;
    assert_int_equal(num_field_norm_to_nT(22565.5f), 22566);
    assert_int_equal(num_field_norm_to_nT(22565.49f), 22565);
    /* Q1.30 and Q3.28 telemetry: the fixed build's formats, ties up */
    assert_int_equal(num_unit_to_q30(-0.5f), -FX_ONE(FX_QUAT_FRAC) / 2);
    assert_int_equal(num_unit_to_q30(0x1p-31f), 1);  /* 0.5 LSB */
    assert_int_equal(num_unit_to_q30(-0x1p-31f), 0);
    assert_int_equal(num_rate_to_q28(0x1p-29f), 1);
    assert_int_equal(num_rate_to_q28(-0x1p-29f), 0);
    const quat_fx_t q = num_quat_to_q30(&(num_quat_t){1.0f, -0.5f, 0.25f, 0.0f});
    assert_int_equal(q.q0, FX_ONE(FX_QUAT_FRAC));
    assert_int_equal(q.q1, -FX_ONE(FX_QUAT_FRAC) / 2);
    assert_int_equal(q.q2, FX_ONE(FX_QUAT_FRAC) / 4);
    assert_int_equal(q.q3, 0);
}

/* The vector operations with the fixed build's shape: the shift is not used. */
static void test_vec3_shape(void **st)
{
    (void)st;
    const num_vec3_t a = {1.0f, 0.0f, 0.0f};
    const num_vec3_t b = {0.75f, 0.5f, -0.25f};
    num_vec3_t r;
    assert_int_equal(num_vec3_cross(&r, &a, &b, 30u), ADCS_OK);
    assert_true(r.x == 0.0f && r.y == 0.25f && r.z == 0.5f);
    num_t d;
    assert_int_equal(num_vec3_dot(&d, &a, &b, 30u), ADCS_OK);
    assert_true(d == 0.75f);
    assert_int_equal(num_vec3_dot(&d, &a, &b, 31u), ADCS_OK);
    assert_true(d == 0.75f);
    assert_int_equal(num_vec3_scale(&r, &b, 0.5f, 30u), ADCS_OK);
    assert_true(r.x == 0.375f && r.y == 0.25f && r.z == -0.125f);
    const num_vec3_t bad = {NAN, 0.0f, 0.0f};
    assert_int_equal(num_vec3_cross(&r, &a, &bad, 30u), ADCS_E_NAN);
}

/* The products the estimators share, the float twins of test_num_fixed.c's: num_mac is
 * acc + a b, num_unit_cross leaves r unwritten on a non-number (fl_vec3_cross), num_unit_dot
 * is written out (a non-number gives a non-number). */
static void test_unit_products(void **st)
{
    (void)st;
    assert_true(num_mac(5.0f, 0.5f, 0.5f) == 5.25f);
    const num_vec3_t x = {1.0f, 0.0f, 0.0f}, y = {0.0f, 1.0f, 0.0f};
    num_vec3_t r;
    num_unit_cross(&r, &x, &y);
    assert_true(r.x == 0.0f && r.y == 0.0f && r.z == 1.0f);
    const num_vec3_t bad = {NAN, 0.0f, 0.0f};
    num_unit_cross(&r, &x, &bad);
    assert_true(r.x == 0.0f && r.y == 0.0f && r.z == 1.0f);
    const num_vec3_t a = {0.5f, 0.5f, 0.0f}, b = {0.5f, -0.25f, 1.0f};
    assert_true(num_unit_dot(&a, &b) == 0.125f);
    assert_true(isnan(num_unit_dot(&a, &bad)));
}

/* The float twins of test_num_fixed.c's test_rotations; num_vec3_finite refuses a NaN and an
 * infinity. */
static void test_rotations(void **st)
{
    (void)st;
    const float c = 0.70710678f;
    const num_quat_t q = {c, 0.0f, 0.0f, c};
    const num_vec3_t x = {1.0f, 0.0f, 0.0f};
    num_vec3_t r;
    assert_int_equal(num_quat_rotate(&r, &q, &x), ADCS_OK);
    assert_true(fabsf(r.x) < 1e-6f && fabsf(r.y + 1.0f) < 1e-6f && r.z == 0.0f);
    const num_mat3_t m = {{{0.0f, 1.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    num_quat_t p;
    assert_int_equal(num_quat_from_mat(&p, &m), ADCS_OK);
    assert_true(fabsf(p.q0 - c) < 1e-6f && fabsf(p.q3 - c) < 1e-6f);
    const num_quat_t q2 = {2.0f, 0.0f, 0.0f, 0.0f};
    assert_int_equal(num_quat_normalize(&p, &q2), ADCS_OK);
    assert_true(p.q0 == 1.0f);
    const num_vec3_t x2 = {0.5f, 0.0f, 0.0f};
    assert_int_equal(num_vec3_normalize(&r, &x2), ADCS_OK);
    assert_true(r.x == 1.0f);
    assert_true(num_vec3_finite(&x));
    assert_false(num_vec3_finite(&(num_vec3_t){0.0f, NAN, 0.0f}));
    assert_false(num_vec3_finite(&(num_vec3_t){0.0f, 0.0f, INFINITY}));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotations),
        cmocka_unit_test(test_unit_products),
        cmocka_unit_test(test_vec3_shape),
        cmocka_unit_test(test_dipole_ties),
        cmocka_unit_test(test_dipole_sweep),
        cmocka_unit_test(test_field_norm_and_telemetry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
