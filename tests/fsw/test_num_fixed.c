/*
 * Unit tests of the fixed half of the number system of the one-source units (adcs/num.h with
 * ADCS_NUM_FIXED; its twin is test_num_float.c): every conversion rounds to nearest
 * with ties up, as fx_rshift_round does, so both builds turn the same value into the same
 * integer. Exact ties of each conversion, then a sweep against a double-precision reference.
 */
#define ADCS_NUM_FIXED 1

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include <math.h>

#include "adcs/num.h"

/* A dipole of 0.0078125 A m^2 (131072 in Q7.24) is exactly 7812.5 uA m^2: a tie. */
static void test_dipole_ties(void **st)
{
    (void)st;
    assert_int_equal(num_dipole_to_uAm2(131072), 7813);
    assert_int_equal(num_dipole_to_uAm2(-131072), -7812);
    assert_int_equal(num_dipole_to_uAm2(3 * 131072), 23438);
    assert_int_equal(num_dipole_to_uAm2(-3 * 131072), -23437);
    assert_int_equal(num_dipole_to_uAm2(0), 0);
}

/* Every dipole the coils can hold (+-8 A m^2), every 4099th LSB: the double reference
 * floor(m 1e6 / 2^24 + 1/2) is exact (m 1e6 < 2^53). */
static void test_dipole_sweep(void **st)
{
    (void)st;
    const int32_t lim = 8 * FX_ONE(FX_DIPOLE_FRAC);
    for (int32_t m = -lim; m <= lim; m += 4099) {
        const double ref = floor((double)m * 1e6 / (double)FX_ONE(FX_DIPOLE_FRAC) + 0.5);
        assert_int_equal(num_dipole_to_uAm2(m), (int32_t)ref);
    }
}

/* |B| [Q19.12] -> nT: 0.5 nT is a tie (rounded up), 0.49 is not. */
static void test_field_norm(void **st)
{
    (void)st;
    assert_int_equal(num_field_norm_to_nT(22565 * FX_ONE(FX_FIELD_FRAC) + FX_ONE(FX_FIELD_FRAC) / 2), 22566);
    assert_int_equal(num_field_norm_to_nT(22565 * FX_ONE(FX_FIELD_FRAC) + FX_ONE(FX_FIELD_FRAC) / 2 - 1), 22565);
    for (int32_t n = 0; n < 70000 * FX_ONE(FX_FIELD_FRAC); n += 7919) {
        assert_int_equal(num_field_norm_to_nT(n), (int32_t)floor((double)n / FX_ONE(FX_FIELD_FRAC) + 0.5));
    }
}

/* urad/s -> Q3.28: against the double reference; no value is a tie. */
static void test_rate(void **st)
{
    (void)st;
    for (int32_t w = -7000000; w <= 7000000; w += 997) { /* within +-8 rad/s of Q3.28 */
        const double x = (double)w * (double)FX_ONE(FX_RATE_FRAC) / 1e6;
        assert_true(fabs(x - floor(x) - 0.5) > 1e-9);
        assert_int_equal(num_rate_from_urad_s(w), (int32_t)floor(x + 0.5));
    }
}

/* The vector operations of one shape for both builds: the shift changes the format here, as
 * the adcs/vec3.h kernels it calls. a [Q1.30] x b [Q3.28] >> 30 -> [Q3.28]. */
static void test_vec3_shape(void **st)
{
    (void)st;
    const num_vec3_t a = {1 << 30, 0, 0};
    const num_vec3_t b = {3 << 26, 1 << 27, -(1 << 26)}; /* (0.75, 0.5, -0.25) in Q28 */
    num_vec3_t r;
    assert_int_equal(num_vec3_cross(&r, &a, &b, 30u), ADCS_OK);
    assert_int_equal(r.x, 0);
    assert_int_equal(r.y, 1 << 26);
    assert_int_equal(r.z, 1 << 27);
    num_t d;
    assert_int_equal(num_vec3_dot(&d, &a, &b, 30u), ADCS_OK);
    assert_int_equal(d, 3 << 26);
    assert_int_equal(num_vec3_dot(&d, &a, &b, 31u), ADCS_OK); /* one more shift halves it */
    assert_int_equal(d, 3 << 25);
    assert_int_equal(num_vec3_scale(&r, &b, 1 << 29, 30u), ADCS_OK); /* x 0.5 [Q30] */
    assert_int_equal(r.x, 3 << 25);
    assert_int_equal(r.y, 1 << 26);
    assert_int_equal(r.z, -(1 << 25));
}

/* The products of Q1.30 quantities the estimators share: num_mac keeps the Q2.60 product whole,
 * num_unit_cross and num_unit_dot round it back to Q1.30 (to nearest, ties up). */
static void test_unit_products(void **st)
{
    (void)st;
    const num_t h = 1 << 29; /* 0.5 */
    assert_true(num_mac(5, h, h) == 5 + ((int64_t)1 << 58));
    assert_true(num_mac(0, -h, 3) == -3 * (int64_t)h);
    const num_vec3_t x = {1 << 30, 0, 0}, y = {0, 1 << 30, 0};
    num_vec3_t r;
    num_unit_cross(&r, &x, &y);
    assert_int_equal(r.x, 0);
    assert_int_equal(r.y, 0);
    assert_int_equal(r.z, 1 << 30);
    const num_vec3_t a = {h, h, 0}, b = {h, -(1 << 28), 1};
    assert_int_equal(num_unit_dot(&a, &b), (1 << 28) - (1 << 27)); /* 0.25 - 0.125 */
    /* 1 LSB x 0.5: a half LSB of Q1.30, a tie, rounds up; x -0.5 rounds up to 0 */
    const num_vec3_t one = {1, 0, 0}, half = {h, 0, 0}, mhalf = {-h, 0, 0};
    assert_int_equal(num_unit_dot(&one, &half), 1);
    assert_int_equal(num_unit_dot(&one, &mhalf), 0);
}

/* The layer's rotations and normalisations under their num_ names: a quarter turn about z
 * (A(q) v = q* v q: a frame rotation) takes x to -y, its matrix A(q) gives q back, 2x normalises to x, a fixed-point vector is always
 * a number. */
static void test_rotations(void **st)
{
    (void)st;
    const int32_t c = 759250125; /* cos 45 deg [Q1.30] */
    const num_quat_t q = {c, 0, 0, c};
    const num_vec3_t x = {1 << 30, 0, 0};
    num_vec3_t r;
    assert_int_equal(num_quat_rotate(&r, &q, &x), ADCS_OK);
    assert_true(abs(r.x) <= 2 && abs(r.y + (1 << 30)) <= 2 && r.z == 0);
    const num_mat3_t m = {{{0, 1 << 30, 0}, {-(1 << 30), 0, 0}, {0, 0, 1 << 30}}};
    num_quat_t p;
    assert_int_equal(num_quat_from_mat(&p, &m), ADCS_OK);
    assert_true(abs(p.q0 - c) <= 2 && p.q1 == 0 && p.q2 == 0 && abs(p.q3 - c) <= 2);
    const num_quat_t q2 = {2 * c, 0, 0, 0};
    assert_int_equal(num_quat_normalize(&p, &q2), ADCS_OK);
    assert_true(abs(p.q0 - (1 << 30)) <= 1);
    const num_vec3_t x2 = {1 << 29, 0, 0};
    assert_int_equal(num_vec3_normalize(&r, &x2), ADCS_OK);
    assert_true(abs(r.x - (1 << 30)) <= 1 && r.y == 0 && r.z == 0);
    assert_true(num_vec3_finite(&x));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotations),
        cmocka_unit_test(test_unit_products),
        cmocka_unit_test(test_vec3_shape),
        cmocka_unit_test(test_dipole_ties),
        cmocka_unit_test(test_dipole_sweep),
        cmocka_unit_test(test_field_norm),
        cmocka_unit_test(test_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
