/* Fixed-point scalar primitives (fsw/num/fixed/scalar.c) against libm in double. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "adcs/fxmath.h"
#include "support/ref_math.h"

#define Q28 268435456.0
#define Q30 1073741824.0
#define N_RANDOM 4000

static void test_isqrt64(void **state)
{
    (void)state;
    assert_int_equal(fx_isqrt64(0u), 0u);
    assert_int_equal(fx_isqrt64(1u), 1u);
    assert_int_equal(fx_isqrt64(3u), 1u);
    assert_int_equal(fx_isqrt64(4u), 2u);
    assert_int_equal(fx_isqrt64(UINT64_MAX), 4294967295u);
    assert_int_equal(fx_isqrt64((uint64_t)1 << 60), 1u << 30);
    uint64_t s = 0x1234567u;
    for (int i = 0; i < N_RANDOM; i++) {
        const uint64_t v = ref_rand_u64(&s) >> (ref_rand_u64(&s) % 64u);
        const uint64_t r = fx_isqrt64(v);
        assert_true(r * r <= v); /* floor: r^2 <= v < (r + 1)^2 */
        if (r < 4294967295u) {
            assert_true((r + 1u) * (r + 1u) > v);
        }
    }
}

/* Exact floor at the edges of every normalisation step (powers of 4 and their neighbours,
 * squares and their neighbours), where the Newton start and the fix-ups change behaviour. */
static void test_isqrt64_edges(void **state)
{
    (void)state;
    for (unsigned k = 0u; k < 32u; k++) {
        const uint64_t p = (uint64_t)1 << (2u * k); /* 4^k */
        for (int d = -2; d <= 2; d++) {
            const uint64_t v = p + (uint64_t)(int64_t)d;
            const uint64_t r = fx_isqrt64(v);
            assert_true(r * r <= v);
            assert_true(r == 4294967295u || (r + 1u) * (r + 1u) > v);
        }
    }
    uint64_t s = 77u;
    for (int i = 0; i < N_RANDOM; i++) {
        const uint64_t q = ref_rand_u64(&s) >> (32u + ref_rand_u64(&s) % 32u); /* a root */
        for (int d = -1; d <= 1; d++) {
            const uint64_t v = q * q + (uint64_t)(int64_t)d;
            if (q == 0u) {
                continue;
            }
            const uint64_t r = fx_isqrt64(v);
            assert_int_equal(r, (d < 0) ? q - 1u : q);
        }
    }
}

/* 1/sqrt(v) = y / 2^shift: y in [2^30, 2^31), 31 <= shift <= 62, relative error < 4e-9, for v
 * of every magnitude (the IGRF position reciprocals use r^2 of 2^45..2^55 and rho^2 from 1). */
static void test_rsqrt64(void **state)
{
    (void)state;
    unsigned sh = 99u;
    assert_int_equal(fx_rsqrt64(0u, &sh), 0u);
    assert_int_equal(sh, 0u);
    uint64_t s = 0xfeedu;
    double worst = 0.0;
    for (int i = 0; i < N_RANDOM + 64; i++) {
        uint64_t v;
        if (i < 32) {
            v = (uint64_t)1 << (2 * i); /* powers of 4: y = 2^30 exactly */
        } else if (i < 64) {
            v = ((uint64_t)1 << (2 * (i - 32) + 1)) - 1u;
        } else {
            v = ref_rand_u64(&s) >> (ref_rand_u64(&s) % 64u);
        }
        if (v == 0u) {
            v = 1u;
        }
        const uint32_t y = fx_rsqrt64(v, &sh);
        assert_true(y >= (1u << 30) && y < (1u << 31));
        assert_true(sh >= 31u && sh <= 62u);
        const double got = (double)y / ldexp(1.0, (int)sh);
        const double e = fabs(got * sqrt((double)v) - 1.0);
        worst = fmax(worst, e);
        assert_true(e < 4e-9);
    }
    print_message("fx_rsqrt64 worst relative error %.2e\n", worst);
}

/* |sin/cos error| <= 2 LSB of Q1.30 against the exact value of the Q28 input. */
static void test_sincos(void **state)
{
    (void)state;
    int32_t s, c;
    assert_int_equal(fx_sincos(0, &c, 0), ADCS_E_NULL);
    assert_int_equal(fx_sincos(&s, &c, 0), ADCS_OK);
    assert_int_equal(s, 0);
    assert_int_equal(c, 1 << 30);
    const int32_t edges[] = {INT32_MIN, INT32_MAX, FX_PI_Q28, -FX_PI_Q28, FX_HALF_PI_Q28,
                             -FX_HALF_PI_Q28, FX_HALF_PI_Q28 / 2, 1, -1};
    uint64_t st = 42u;
    double worst = 0.0;
    for (int i = 0; i < N_RANDOM + 9; i++) {
        const int32_t a = (i < 9) ? edges[i] : (int32_t)ref_rand_u64(&st);
        assert_int_equal(fx_sincos(&s, &c, a), ADCS_OK);
        const double x = (double)a / Q28;
        const double es = fabs(s / Q30 - sin(x)) * Q30, ec = fabs(c / Q30 - cos(x)) * Q30;
        worst = fmax(worst, fmax(es, ec));
        assert_true(es <= 2.0);
        assert_true(ec <= 2.0);
        assert_int_equal(fx_sincos_half(&s, &c, a), ADCS_OK);
        assert_true(fabs(s / Q30 - sin(0.5 * x)) * Q30 <= 2.0);
        assert_true(fabs(c / Q30 - cos(0.5 * x)) * Q30 <= 2.0);
    }
    print_message("fx_sincos worst error %.2f LSB of Q1.30\n", worst);
}

/* |atan2 error| <= 2 LSB of Q3.28 for inputs of any scale. */
static void test_atan2(void **state)
{
    (void)state;
    int32_t a;
    assert_int_equal(fx_atan2(0, 1, 1), ADCS_E_NULL);
    assert_int_equal(fx_atan2(&a, 0, 0), ADCS_OK);
    assert_int_equal(a, 0);
    assert_int_equal(fx_atan2(&a, 0, -5), ADCS_OK);
    assert_true(abs(a - FX_PI_Q28) <= 2);
    assert_int_equal(fx_atan2(&a, 7, 0), ADCS_OK);
    assert_true(abs(a - FX_HALF_PI_Q28) <= 2);
    assert_int_equal(fx_atan2(&a, -7, 0), ADCS_OK);
    assert_true(abs(a + FX_HALF_PI_Q28) <= 2);
    assert_int_equal(fx_atan2(&a, INT64_MAX, INT64_MIN), ADCS_OK); /* clipped, 3 pi / 4 */
    assert_true(fabs(a / Q28 - 0.75 * REF_PI) * Q28 <= 2.0);
    uint64_t st = 7u;
    double worst = 0.0;
    for (int i = 0; i < N_RANDOM; i++) {
        const unsigned sh = (unsigned)(ref_rand_u64(&st) % 40u);
        const int64_t y = ((int64_t)(int32_t)ref_rand_u64(&st)) * ((int64_t)1 << sh) / 2;
        const int64_t x = ((int64_t)(int32_t)ref_rand_u64(&st)) * ((int64_t)1 << sh) / 2;
        assert_int_equal(fx_atan2(&a, y, x), ADCS_OK);
        const double e = fabs(a / Q28 - atan2((double)y, (double)x)) * Q28;
        worst = fmax(worst, e);
        assert_true(e <= 2.0);
    }
    print_message("fx_atan2 worst error %.2f LSB of Q3.28\n", worst);
}

static void test_asin(void **state)
{
    (void)state;
    int32_t a;
    assert_int_equal(fx_asin(0, 0), ADCS_E_NULL);
    assert_int_equal(fx_asin(&a, (1 << 30) + 5), ADCS_E_SATURATED);
    assert_true(abs(a - FX_HALF_PI_Q28) <= 2);
    assert_int_equal(fx_asin(&a, -(1 << 30) - 5), ADCS_E_SATURATED);
    assert_true(abs(a + FX_HALF_PI_Q28) <= 2);
    uint64_t st = 99u;
    for (int i = 0; i < N_RANDOM; i++) {
        /* |s| <= 0.999: away from the ill-conditioned end asin' = 1/sqrt(1 - s^2) <= 22 */
        const double s = ref_rand_uniform(&st, -0.999, 0.999);
        const int32_t sq = (int32_t)lround(s * Q30);
        assert_int_equal(fx_asin(&a, sq), ADCS_OK);
        /* the root of 1 - s^2 is floor()ed: 1 LSB of cos, times |tan| <= 22.3 */
        const double e = fabs(a / Q28 - asin(sq / Q30)) * Q28;
        assert_true(e <= 8.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isqrt64),
        cmocka_unit_test(test_isqrt64_edges),
        cmocka_unit_test(test_rsqrt64),
        cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_atan2),
        cmocka_unit_test(test_asin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
