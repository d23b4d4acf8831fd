/*
 * Unit tests of the fixed-point formats and saturating primitives (fsw/include/adcs/qformat.h):
 * exact cases at the edges of int32, and random cases held against a double-precision reference
 * with a stated tolerance. Runs on the host (also under ASan/UBSan), on the emulated Cortex-M3
 * and under qemu-arm.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "adcs/qformat.h"

/* Random cases per property: enough to hit every shift and sign combination many times, small
 * enough for the emulated Cortex-M3 (double arithmetic in software there). */
#define N_RANDOM 20000

/* xorshift64* (Vigna 2016): a fixed seed, so every run and every target sees the same cases. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static uint64_t rng_u64(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545f4914f6cdd1du;
}
static int32_t rng_i32(void) { return (int32_t)(uint32_t)(rng_u64() >> 32); }

/* An int32 with a random number of significant bits, so small and large magnitudes both occur. */
static int32_t rng_i32_scaled(void)
{
    unsigned bits = (unsigned)(rng_u64() >> 59); /* 0..31 */
    return (int32_t)(rng_i32() >> bits);
}

#define assert_near(x, ref, tol)                                                               \
    do {                                                                                       \
        double x_ = (x), ref_ = (ref), tol_ = (tol);                                           \
        if (!(fabs(x_ - ref_) <= tol_)) {                                                      \
            print_error("%s = %.17g, reference %.17g, tolerance %.3g\n", #x, x_, ref_, tol_); \
            fail();                                                                            \
        }                                                                                      \
    } while (0)

static void test_sat32_edges(void **state)
{
    (void)state;
    bool sat = false;
    assert_true(fx_sat32(INT32_MAX, &sat) == INT32_MAX);
    assert_true(fx_sat32(INT32_MIN, &sat) == INT32_MIN);
    assert_true(fx_sat32(0, &sat) == 0);
    assert_false(sat); /* in range: the flag is left alone */
    assert_true(fx_sat32((int64_t)INT32_MAX + 1, &sat) == INT32_MAX);
    assert_true(sat);
    sat = false;
    assert_true(fx_sat32((int64_t)INT32_MIN - 1, &sat) == INT32_MIN);
    assert_true(sat);
    sat = true; /* the flag is sticky: an in-range call never clears it */
    assert_true(fx_sat32(-5, &sat) == -5);
    assert_true(sat);
    assert_true(fx_sat32(INT64_MAX, NULL) == INT32_MAX); /* NULL flag allowed */
    assert_true(fx_sat32(INT64_MIN, NULL) == INT32_MIN);
}

static void test_rshift_round_half_up(void **state)
{
    (void)state;
    assert_true(fx_rshift_round(12345, 0) == 12345);
    assert_true(fx_rshift_round(3, 1) == 2);   /*  1.5  ->  2 */
    assert_true(fx_rshift_round(-3, 1) == -1); /* -1.5  -> -1 (half up, not away from zero) */
    assert_true(fx_rshift_round(5, 2) == 1);   /*  1.25 ->  1 */
    assert_true(fx_rshift_round(-5, 2) == -1); /* -1.25 -> -1 */
    assert_true(fx_rshift_round(7, 2) == 2);   /*  1.75 ->  2 */
    assert_true(fx_rshift_round(-7, 2) == -2); /* -1.75 -> -2 */
    assert_true(fx_rshift_round((int64_t)1 << 61, 62) == 1); /* 0.5 at the largest shift */
    assert_true(fx_rshift_round(-((int64_t)1 << 61), 62) == 0);
}

/* Against floor(v / 2^s + 1/2) in double, exact for |v| < 2^50. */
static void test_rshift_round_random(void **state)
{
    (void)state;
    for (int i = 0; i < N_RANDOM; i++) {
        int64_t v = (int64_t)(rng_u64() >> 14) - ((int64_t)1 << 49);
        unsigned s = (unsigned)(rng_u64() >> 58) % 50u;
        double ref = floor(ldexp((double)v, -(int)s) + 0.5);
        assert_true((double)fx_rshift_round(v, s) == ref);
    }
}

static void test_mul_exact(void **state)
{
    (void)state;
    bool sat = false;
    const int32_t one = FX_ONE(FX_QUAT_FRAC);
    assert_true(fx_mul(one, one, FX_QUAT_FRAC, &sat) == one);
    assert_true(fx_mul(one / 2, -one / 2, FX_QUAT_FRAC, &sat) == -one / 4);
    assert_true(fx_mul(1, 1, 1, &sat) == 1);   /*  0.5 LSB rounds up */
    assert_true(fx_mul(-1, 1, 1, &sat) == 0);  /* -0.5 LSB rounds up to 0 */
    assert_false(sat);
    /* (-2) * (-2) = 4 does not fit Q1.30: clipped to the largest value, flagged. */
    assert_true(fx_mul(INT32_MIN, INT32_MIN, FX_QUAT_FRAC, &sat) == INT32_MAX);
    assert_true(sat);
    sat = false;
    assert_true(fx_mul(INT32_MIN, INT32_MAX, FX_QUAT_FRAC, &sat) == INT32_MIN);
    assert_true(sat);
}

/* Q1.30 x Q3.28 -> Q3.28 (a quaternion component times a rate) and Q1.30 x Q1.30 -> Q1.30:
 * within half an LSB of the exact product (plus the double reference's own 2^-53 relative
 * error, below 1e-6 LSB here), flagged exactly when the exact product leaves int32. */
static void test_mul_random(void **state)
{
    (void)state;
    static const unsigned shifts[] = {FX_QUAT_FRAC, FX_UNIT_FRAC, 20u, 12u, 1u};
    for (int i = 0; i < N_RANDOM; i++) {
        int32_t a = rng_i32_scaled();
        int32_t b = rng_i32_scaled();
        unsigned s = shifts[(unsigned)(rng_u64() >> 61) % (sizeof shifts / sizeof shifts[0])];
        double exact = ldexp((double)a * (double)b, -(int)s);
        bool sat = false;
        int32_t r = fx_mul(a, b, s, &sat);
        if (exact > (double)INT32_MAX + 0.5) {
            assert_true(sat);
            assert_true(r == INT32_MAX);
        } else if (exact < (double)INT32_MIN - 0.5) {
            assert_true(sat);
            assert_true(r == INT32_MIN);
        } else if (exact < (double)INT32_MAX - 1.0 && exact > (double)INT32_MIN + 1.0) {
            assert_false(sat);
            assert_near((double)r, exact, 0.5 + 1e-6);
        }
    }
}

static void test_add_sub(void **state)
{
    (void)state;
    bool sat = false;
    assert_true(fx_add(INT32_MAX - 1, 1, &sat) == INT32_MAX);
    assert_true(fx_sub(INT32_MIN + 1, 1, &sat) == INT32_MIN);
    assert_false(sat);
    assert_true(fx_add(INT32_MAX, 1, &sat) == INT32_MAX);
    assert_true(sat);
    sat = false;
    assert_true(fx_add(INT32_MIN, -1, &sat) == INT32_MIN);
    assert_true(sat);
    sat = false;
    assert_true(fx_sub(0, INT32_MIN, &sat) == INT32_MAX); /* -(-2^31) does not fit */
    assert_true(sat);
    sat = false;
    assert_true(fx_sub(INT32_MIN, 1, &sat) == INT32_MIN);
    assert_true(sat);
    for (int i = 0; i < N_RANDOM; i++) {
        int32_t a = rng_i32(), b = rng_i32();
        int64_t sum = (int64_t)a + b, dif = (int64_t)a - b;
        bool s1 = false, s2 = false;
        int32_t rs = fx_add(a, b, &s1), rd = fx_sub(a, b, &s2);
        assert_true(s1 == (sum > INT32_MAX || sum < INT32_MIN));
        assert_true(s2 == (dif > INT32_MAX || dif < INT32_MIN));
        assert_true(rs == (sum > INT32_MAX ? INT32_MAX : sum < INT32_MIN ? INT32_MIN : (int32_t)sum));
        assert_true(rd == (dif > INT32_MAX ? INT32_MAX : dif < INT32_MIN ? INT32_MIN : (int32_t)dif));
    }
}

static void test_convert(void **state)
{
    (void)state;
    bool sat = false;
    /* 1.0 rad/s from Q3.28 to Q1.30 and back: exact. */
    assert_true(fx_convert(FX_ONE(28), 28, 30, &sat) == FX_ONE(30));
    assert_true(fx_convert(FX_ONE(30), 30, 28, &sat) == FX_ONE(28));
    assert_true(fx_convert(-12345, 30, 30, &sat) == -12345);
    /* Q30 -> Q28 drops two bits, rounding half up: 6/4 = 1.5 -> 2, -6/4 -> -1. */
    assert_true(fx_convert(6, 30, 28, &sat) == 2);
    assert_true(fx_convert(-6, 30, 28, &sat) == -1);
    assert_false(sat);
    /* 7.5 in Q3.28 does not fit Q1.30 ([-2, 2)): clipped, flagged. */
    assert_true(fx_convert(7 * FX_ONE(28) + FX_ONE(27), 28, 30, &sat) == INT32_MAX);
    assert_true(sat);
    for (int i = 0; i < N_RANDOM; i++) {
        int32_t v = rng_i32_scaled();
        unsigned from = (unsigned)(rng_u64() >> 59), to = (unsigned)(rng_u64() >> 59);
        double exact = ldexp((double)v, (int)to - (int)from); /* exact in double */
        double ref = to >= from ? exact : floor(exact + 0.5);
        bool s = false;
        int32_t r = fx_convert(v, from, to, &s);
        if (ref > (double)INT32_MAX || ref < (double)INT32_MIN) {
            assert_true(s);
            assert_true(r == (ref > 0.0 ? INT32_MAX : INT32_MIN));
        } else {
            assert_false(s);
            assert_true((double)r == ref);
        }
    }
}

/* The ranges and resolutions qformat.h promises for each physical quantity. */
static void test_format_ranges(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846;
    assert_true(ldexp((double)INT32_MAX, -FX_QUAT_FRAC) >= 1.0);     /* unit quaternion + headroom */
    assert_true(ldexp((double)INT32_MAX, -FX_UNIT_FRAC) >= 1.0);
    assert_true(ldexp((double)INT32_MAX, -FX_ANGLE_FRAC) > pi);      /* +-pi fits */
    assert_true(ldexp((double)INT32_MAX, -FX_RATE_FRAC) * 180.0 / pi > 458.0); /* +-458 deg/s */
    assert_true(ldexp((double)INT32_MAX, -FX_FIELD_FRAC) > 70000.0); /* Earth's field [nT] */
    assert_true(ldexp((double)INT32_MAX, -FX_DIPOLE_FRAC) > 100.0);  /* torquer dipoles [A m^2] */
    assert_near(ldexp(1.0, -FX_QUAT_FRAC), 9.3e-10, 0.05e-10);       /* LSBs as documented */
    assert_near(ldexp(1.0, -FX_ANGLE_FRAC), 3.7e-9, 0.05e-9);
    assert_near(ldexp(1.0, -FX_FIELD_FRAC), 2.4e-4, 0.05e-4);
    assert_near(ldexp(1.0, -FX_DIPOLE_FRAC), 6.0e-8, 0.05e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sat32_edges),
        cmocka_unit_test(test_rshift_round_half_up),
        cmocka_unit_test(test_rshift_round_random),
        cmocka_unit_test(test_mul_exact),
        cmocka_unit_test(test_mul_random),
        cmocka_unit_test(test_add_sub),
        cmocka_unit_test(test_convert),
        cmocka_unit_test(test_format_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
