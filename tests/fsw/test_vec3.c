/* 3-vectors (fsw/num/{fixed,float}/vec3.c), float and fixed, against double. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/vec3.h"
#include "support/ref_math.h"

#define Q30 1073741824.0
#define N_RANDOM 2000

static void test_float_ops(void **state)
{
    (void)state;
    uint64_t s = 1u;
    for (int i = 0; i < N_RANDOM; i++) {
        double a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = ref_rand_uniform(&s, -10.0, 10.0);
            b[k] = ref_rand_uniform(&s, -10.0, 10.0);
        }
        const vec3_fl_t va = {(float)a[0], (float)a[1], (float)a[2]};
        const vec3_fl_t vb = {(float)b[0], (float)b[1], (float)b[2]};
        vec3_fl_t r;
        float d;
        assert_int_equal(fl_vec3_add(&r, &va, &vb), ADCS_OK);
        assert_float_equal(r.y, a[1] + b[1], 1e-5);
        assert_int_equal(fl_vec3_sub(&r, &va, &vb), ADCS_OK);
        assert_float_equal(r.z, a[2] - b[2], 1e-5);
        assert_int_equal(fl_vec3_scale(&r, &va, 0.5f), ADCS_OK);
        assert_float_equal(r.x, 0.5 * a[0], 1e-6);
        assert_int_equal(fl_vec3_dot(&d, &va, &vb), ADCS_OK);
        assert_float_equal(d, a[0] * b[0] + a[1] * b[1] + a[2] * b[2], 1e-4);
        assert_int_equal(fl_vec3_cross(&r, &va, &vb), ADCS_OK);
        assert_float_equal(r.x, a[1] * b[2] - a[2] * b[1], 1e-4);
        assert_float_equal(r.y, a[2] * b[0] - a[0] * b[2], 1e-4);
        assert_float_equal(r.z, a[0] * b[1] - a[1] * b[0], 1e-4);
        const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        assert_int_equal(fl_vec3_norm(&d, &va), ADCS_OK);
        assert_float_equal(d, n, 1e-5 * n);
        assert_int_equal(fl_vec3_normalize(&r, &va), ADCS_OK);
        assert_float_equal(r.y, a[1] / n, 1e-6);
        /* aliasing: r = r x b */
        r = va;
        assert_int_equal(fl_vec3_cross(&r, &r, &vb), ADCS_OK);
        assert_float_equal(r.z, a[0] * b[1] - a[1] * b[0], 1e-4);
    }
}

static void test_float_errors(void **state)
{
    (void)state;
    const vec3_fl_t ok = {1.0f, 2.0f, 3.0f};
    const vec3_fl_t bad = {1.0f, NAN, 3.0f};
    const vec3_fl_t inf = {INFINITY, 0.0f, 0.0f};
    const vec3_fl_t zero = {0.0f, 0.0f, 0.0f};
    vec3_fl_t r = {7.0f, 7.0f, 7.0f};
    float d = 7.0f;
    assert_int_equal(fl_vec3_add(&r, &ok, &bad), ADCS_E_NAN);
    assert_int_equal(fl_vec3_sub(&r, &inf, &ok), ADCS_E_NAN);
    assert_int_equal(fl_vec3_scale(&r, &ok, NAN), ADCS_E_NAN);
    assert_int_equal(fl_vec3_dot(&d, &bad, &ok), ADCS_E_NAN);
    assert_int_equal(fl_vec3_cross(&r, &ok, &inf), ADCS_E_NAN);
    assert_int_equal(fl_vec3_norm(&d, &bad), ADCS_E_NAN);
    assert_int_equal(fl_vec3_normalize(&r, &bad), ADCS_E_NAN);
    assert_int_equal(fl_vec3_normalize(&r, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_vec3_set(&r, 0.0f, NAN, 0.0f), ADCS_E_NAN);
    assert_float_equal(r.x, 7.0f, 0.0); /* nothing written on error */
    assert_float_equal(d, 7.0f, 0.0);
    assert_int_equal(fl_vec3_add(0, &ok, &ok), ADCS_E_NULL);
    assert_int_equal(fl_vec3_dot(&d, 0, &ok), ADCS_E_NULL);
    assert_int_equal(fl_vec3_normalize(0, &ok), ADCS_E_NULL);
    assert_int_equal(fl_vec3_set(&r, 1.0f, 2.0f, 3.0f), ADCS_OK);
    assert_float_equal(r.z, 3.0f, 0.0);
}

static vec3_fx_t to_fx(const double v[3], double scale)
{
    const vec3_fx_t r = {(int32_t)lround(v[0] * scale), (int32_t)lround(v[1] * scale),
                         (int32_t)lround(v[2] * scale)};
    return r;
}

static void test_fixed_ops(void **state)
{
    (void)state;
    uint64_t s = 2u;
    for (int i = 0; i < N_RANDOM; i++) {
        double a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = ref_rand_uniform(&s, -1.0, 1.0);
            b[k] = ref_rand_uniform(&s, -1.0, 1.0);
        }
        const vec3_fx_t fa = to_fx(a, Q30), fb = to_fx(b, Q30);
        vec3_fx_t r;
        int32_t d;
        assert_int_equal(fx_vec3_add(&r, &fa, &fb), ADCS_OK);
        assert_true(fabs(r.x / Q30 - (a[0] + b[0])) <= 2.0 / Q30);
        assert_int_equal(fx_vec3_sub(&r, &fa, &fb), ADCS_OK);
        assert_true(fabs(r.y / Q30 - (a[1] - b[1])) <= 2.0 / Q30);
        assert_int_equal(fx_vec3_scale(&r, &fa, 1 << 29, 30), ADCS_OK); /* * 0.5 */
        assert_true(fabs(r.z / Q30 - 0.5 * a[2]) <= 1.0 / Q30);
        /* Q30 . Q30 >> 31 -> Q29 (the sum reaches 3) */
        assert_int_equal(fx_vec3_dot(&d, &fa, &fb, 31), ADCS_OK);
        assert_true(fabs(d / (Q30 / 2) - (a[0] * b[0] + a[1] * b[1] + a[2] * b[2])) <= 4.0 / Q30);
        assert_int_equal(fx_vec3_cross(&r, &fa, &fb, 30), ADCS_OK);
        assert_true(fabs(r.x / Q30 - (a[1] * b[2] - a[2] * b[1])) <= 4.0 / Q30);
        assert_true(fabs(r.y / Q30 - (a[2] * b[0] - a[0] * b[2])) <= 4.0 / Q30);
        assert_true(fabs(r.z / Q30 - (a[0] * b[1] - a[1] * b[0])) <= 4.0 / Q30);
        const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        assert_int_equal(fx_vec3_norm(&d, &fa), ADCS_OK);
        assert_true(fabs(d / Q30 - n) <= 2.0 / Q30);
        /* normalize: any input format (here Q30 scaled down by up to 2^20), Q30 out */
        const unsigned sh = (unsigned)(ref_rand_u64(&s) % 20u);
        const vec3_fx_t small = {fa.x >> sh, fa.y >> sh, fa.z >> sh};
        if (small.x != 0 || small.y != 0 || small.z != 0) {
            assert_int_equal(fx_vec3_normalize(&r, &small), ADCS_OK);
            const double ns = sqrt((double)small.x * small.x + (double)small.y * small.y +
                                   (double)small.z * small.z);
            assert_true(fabs(r.x / Q30 - small.x / ns) <= 4.0 / Q30);
            assert_true(fabs(r.z / Q30 - small.z / ns) <= 4.0 / Q30);
        }
    }
}

static void test_fixed_saturation(void **state)
{
    (void)state;
    const vec3_fx_t big = {INT32_MAX, INT32_MIN, INT32_MAX};
    const vec3_fx_t zero = {0, 0, 0};
    vec3_fx_t r;
    int32_t d;
    assert_int_equal(fx_vec3_add(&r, &big, &big), ADCS_E_SATURATED);
    assert_int_equal(r.x, INT32_MAX);
    assert_int_equal(r.y, INT32_MIN);
    assert_int_equal(fx_vec3_sub(&r, &zero, &big), ADCS_E_SATURATED);
    assert_int_equal(r.y, INT32_MAX);
    assert_int_equal(fx_vec3_dot(&d, &big, &big, 0), ADCS_E_SATURATED);
    assert_int_equal(d, INT32_MAX);
    /* 3 * 2^62 leaves int64: the sum saturates at 2^63 - 1, 2 after the shift */
    assert_int_equal(fx_vec3_dot(&d, &big, &big, 62), ADCS_E_SATURATED);
    assert_int_equal(d, 2);
    assert_int_equal(fx_vec3_cross(&r, &big, &zero, 30), ADCS_OK);
    assert_int_equal(fx_vec3_norm(&d, &big), ADCS_E_SATURATED);
    assert_int_equal(d, INT32_MAX);
    assert_int_equal(fx_vec3_normalize(&r, &zero), ADCS_E_ZERO_NORM);
    assert_int_equal(fx_vec3_normalize(&r, &big), ADCS_OK);
    assert_true(fabs(r.y / Q30 + 1.0 / sqrt(3.0)) <= 4.0 / Q30);
    assert_int_equal(fx_vec3_scale(&r, &big, 1, 63), ADCS_E_RANGE);
    assert_int_equal(fx_vec3_add(0, &big, &big), ADCS_E_NULL);
    assert_int_equal(fx_vec3_set(&r, 1, 2, 3), ADCS_OK);
    assert_int_equal(r.z, 3);
}

/* A shift of 0 is a plain integer product, exact for either sign (no rounding term: the
 * rounding half of shift - 1 does not exist). */
static void test_fixed_shift_zero(void **state)
{
    (void)state;
    const vec3_fx_t a = {-2, 5, 0}, b = {3, 0, -7};
    int32_t d;
    assert_int_equal(fx_vec3_dot(&d, &a, &b, 0u), ADCS_OK);
    assert_int_equal(d, -6);
    vec3_fx_t c;
    assert_int_equal(fx_vec3_cross(&c, &a, &b, 0u), ADCS_OK);
    assert_int_equal(c.x, -35); /* 5 * -7 - 0 * 0 */
    assert_int_equal(c.y, -14); /* 0 * 3 - -2 * -7 */
    assert_int_equal(c.z, -15); /* -2 * 0 - 5 * 3 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_float_ops),
        cmocka_unit_test(test_float_errors),
        cmocka_unit_test(test_fixed_ops),
        cmocka_unit_test(test_fixed_saturation),
        cmocka_unit_test(test_fixed_shift_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
