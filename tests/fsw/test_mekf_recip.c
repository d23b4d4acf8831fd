/*
 * The fixed MEKF's reciprocal (mekf_k_recip of fsw/est/mekf_fixed.h, private to the MEKF and
 * included here directly: it is a static inline, reached by no public function alone).
 *
 * Its specification (the header's comment): x > 0 is shifted into [2^31, 2^32) by sh = clz(x);
 * d = x / 2^32 in [1/2, 1) is taken as d31 = x >> 1 [Q31]; 1/d [Q30] is the linear seed
 * 48/17 - 32/17 d refined by four Newton-Raphson steps y <- y + y (1 - d y), each of two
 * 32 x 32 -> 64 products truncated toward minus infinity (e = 2^61 - d31 y [Q61], then
 * y += (y (e >> 31)) >> 30); m = y, clipped to INT32_MAX (only d = 1/2 gives 2^31).
 *
 * ref_recip below is that specification written independently: its seed constants derived from
 * 48/17 and 32/17 (nearest and upward, as the header's 3031741621 and 2021161081), every
 * truncation an explicit floor division, the step count a parameter. The pinned table holds
 * inputs where the number of steps matters: a fifth step would move m by one unit there (a
 * seeded scan, 528 of 200,000 drawn x; 2.8 M of the 2^30 values of d31). Each entry is checked
 * against the specification at four steps and shown to differ from it at five, and the flight
 * function must give the four-step value, bit for bit. Drawn inputs (a printed seed,
 * ADCS_RECIP_SEED reproduces) check the same over the whole range, and the accuracy the
 * four steps reach: floor(2^61 / d31) - m in [0, 2] (Newton-Raphson on 1/d approaches from
 * below, and every truncation is downward; 2 only near d = 1/2, scanned 500,000 d31).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

/* the header is written for the fixed compilation of fsw/est/mekf_num.c (adcs/num.h asks which) */
#define ADCS_NUM_FIXED 1
#include "../../fsw/est/mekf_fixed.h"

/* floor(v / 2^k) for any sign, by division (not by the arithmetic shift the flight code uses) */
static int64_t floor_div_pow2(int64_t v, unsigned k)
{
    const int64_t p = (int64_t)1 << k;
    return v >= 0 ? v / p : -((-v + p - 1) / p);
}

/* The specification of mekf_k_recip at a given number of Newton-Raphson steps. */
static int32_t ref_recip(uint32_t x, int steps, unsigned *sh)
{
    unsigned s = 0u;
    while ((x & 0x80000000u) == 0u) {
        x <<= 1;
        s++;
    }
    *sh = s;
    const int64_t d31 = (int64_t)(x >> 1);
    const int64_t c0 = ((int64_t)48 * ((int64_t)1 << 30) + 8) / 17;  /* 48/17 [Q30], nearest */
    const int64_t c1 = ((int64_t)32 * ((int64_t)1 << 30) + 16) / 17; /* 32/17 [Q30], upward */
    int64_t y = c0 - floor_div_pow2(d31 * c1, 31u);
    for (int i = 0; i < steps; i++) {
        const int64_t e = ((int64_t)1 << 61) - d31 * y;
        y += floor_div_pow2(y * floor_div_pow2(e, 31u), 30u);
    }
    return y > INT32_MAX ? INT32_MAX : (int32_t)y;
}

/* x; m after four steps (the specification); floor(2^61 / d31). The first four lie near
 * d = 1/2, where the seed is worst and four steps stop two units below the floor. */
static const struct {
    uint32_t x;
    int32_t m4;
    int64_t floor_q61;
} pinned[] = {
    {2154761303u, 2140230572, 2140230574}, {2156271922u, 2138731190, 2138731192},
    {2166700236u, 2128437491, 2128437493}, {2156290321u, 2138712942, 2138712944},
    {3058872255u, 1507642566, 1507642567}, {3230055651u, 1427741969, 1427741970},
    {3264287209u, 1412769686, 1412769687}, {3225344204u, 1429827554, 1429827555},
    {3249077526u, 1419383187, 1419383188}, {3035334014u, 1519333949, 1519333950},
    {3108466927u, 1483588574, 1483588575}, {3438127846u, 1341336396, 1341336397},
};

static void test_pinned_where_the_step_count_matters(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof pinned / sizeof pinned[0]; i++) {
        unsigned sh;
        const uint32_t x = pinned[i].x;
        /* the table is the specification's, and these inputs tell four steps from five */
        assert_int_equal(ref_recip(x, 4, &sh), pinned[i].m4);
        assert_int_equal(ref_recip(x, 5, &sh), pinned[i].m4 + 1);
        assert_int_equal(((int64_t)1 << 61) / (int64_t)(x >> 1), pinned[i].floor_q61);
        const mekf_recip_t r = mekf_k_recip(x);
        assert_int_equal(r.sh, 0u);
        assert_int_equal(r.m, pinned[i].m4);
        /* a smaller x (sh = 12): its top 19 bits, shifted down */
        const uint32_t xs = (x & ~0x1FFFu) >> 12;
        const mekf_recip_t rs = mekf_k_recip(xs);
        assert_int_equal(rs.sh, 12u);
        assert_int_equal(rs.m, ref_recip(xs, 4, &sh));
        assert_int_equal(sh, 12u);
    }
}

static void test_edges(void **state)
{
    (void)state;
    const uint32_t xs[] = {1u, 2u, 3u, 0x7FFFFFFFu, 0x80000000u, 0x80000001u, 0xFFFFFFFEu, 0xFFFFFFFFu};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        unsigned sh;
        const int32_t m = ref_recip(xs[i], 4, &sh);
        const mekf_recip_t r = mekf_k_recip(xs[i]);
        assert_int_equal(r.sh, sh);
        assert_int_equal(r.m, m);
    }
    /* d = 1/2: 1/d = 2 is 2^31 [Q30], one above int32: clipped */
    assert_int_equal(mekf_k_recip(0x80000000u).m, INT32_MAX);
    assert_int_equal(mekf_k_recip(1u).m, INT32_MAX);
}

/* xorshift32: a fixed recurrence, so a seed names a draw on every target */
static uint32_t draw(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

#define RECIP_DRAWS 20000

static void test_drawn(void **state)
{
    (void)state;
    uint32_t seed = 0x5EED2026u;
    const char *env = getenv("ADCS_RECIP_SEED");
    if (env != NULL && env[0] != '\0') {
        seed = (uint32_t)strtoul(env, NULL, 0);
    }
    assert_true(seed != 0u);
    printf("mekf_k_recip: %d drawn x from seed 0x%08lx (ADCS_RECIP_SEED reproduces)\n",
           RECIP_DRAWS, (unsigned long)seed);
    uint32_t s = seed;
    int64_t lo = INT64_MAX, hi = INT64_MIN;
    unsigned shifted = 0u, matters = 0u;
    for (int i = 0; i < RECIP_DRAWS; i++) {
        uint32_t x = draw(&s);
        if ((i & 3) == 3) {
            x >>= (draw(&s) % 31u); /* a quarter of the draws below 2^31 */
        }
        if (x == 0u) {
            continue;
        }
        unsigned sh;
        const int32_t m = ref_recip(x, 4, &sh);
        const mekf_recip_t r = mekf_k_recip(x);
        assert_int_equal(r.sh, sh);
        assert_int_equal(r.m, m);
        shifted += sh > 0u;
        matters += ref_recip(x, 5, &sh) != m;
        const uint32_t xn = x << sh;
        if (xn != 0x80000000u) {
            const int64_t err = ((int64_t)1 << 61) / (int64_t)(xn >> 1) - m;
            lo = err < lo ? err : lo;
            hi = err > hi ? err : hi;
            assert_true(m > (1 << 30));
        }
    }
    printf("mekf_k_recip: floor(2^61/d31) - m in [%lld, %lld]; %u of the draws shifted, %u where a "
           "fifth step would differ\n", (long long)lo, (long long)hi, shifted, matters);
    assert_true(lo >= 0 && hi <= 2);
    /* the draw reached below 2^31 and the inputs where the step count matters */
    assert_true(shifted > RECIP_DRAWS / 8);
    assert_true(matters > 0u);
}

/* num / den [Q30] through the reciprocal (mekf_k_div_q30: 0 <= num <= den): within 2 LSB of
 * the quotient (the reciprocal's [0, 2] below, then a truncating product) and never above it;
 * a den at or above 2^32 is shifted down with num first; den <= 0 gives 0, num > den at most 1.0. */
static void test_div_q30(void **state)
{
    (void)state;
    static const int64_t cases[][2] = {
        {0, 1},          {1, 3},          {2, 3},          {12345, 67890},
        {1, 1},          {999999, 1000000}, {(int64_t)1 << 40, ((int64_t)1 << 41) + 12345},
        {((int64_t)3 << 50) + 7, (int64_t)1 << 52}, {4611686018427387903LL, 4611686018427387904LL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const int64_t num = cases[i][0], den = cases[i][1];
        /* the exact floor(num 2^30 / den), by long division in 64 bits */
        uint64_t q = 0u, rem = 0u;
        const uint64_t n = (uint64_t)num, dd = (uint64_t)den;
        for (int b = 63 + 30; b >= 0; b--) {
            rem = (rem << 1) | (b >= 30 ? (n >> (b - 30)) & 1u : 0u);
            q <<= 1;
            if (rem >= dd) {
                rem -= dd;
                q |= 1u;
            }
        }
        const int32_t got = mekf_k_div_q30(num, den);
        if ((uint64_t)got > q || q - (uint64_t)got > 2u) {
            fail_msg("%lld / %lld: %ld against floor %llu", (long long)num, (long long)den, (long)got,
                     (unsigned long long)q);
        }
    }
    assert_int_equal(mekf_k_div_q30(5, 0), 0);
    assert_int_equal(mekf_k_div_q30(5, -7), 0);
    assert_int_equal(mekf_k_div_q30(7, 5), (int32_t)MEKF_Q30);
    /* num just above den after the shift down: at most 1.0, at most 2 LSB below */
    const int32_t near1 = mekf_k_div_q30((int64_t)1 << 45, ((int64_t)1 << 45) - 1);
    assert_true(near1 <= (int32_t)MEKF_Q30 && near1 >= (int32_t)MEKF_Q30 - 2);
}

/* The saturating narrowing counts what it clips, with its sign; the NIS report saturates. */
static void test_saturation_counted(void **state)
{
    (void)state;
    static mekf_fixed_t k;
    memset(&k, 0, sizeof k);
    assert_int_equal(mekf_k_sat32(INT32_MAX, &k), INT32_MAX);
    assert_int_equal(mekf_k_sat32(INT32_MIN, &k), INT32_MIN);
    assert_int_equal(k.c.cnt.saturations, 0u);
    assert_int_equal(mekf_k_sat32((int64_t)INT32_MAX + 1, &k), INT32_MAX);
    assert_int_equal(mekf_k_sat32((int64_t)INT32_MIN - 1, &k), INT32_MIN);
    assert_int_equal(k.c.cnt.saturations, 2u);
    assert_true(mekf_k_usable(ADCS_OK));
    assert_true(mekf_k_usable(ADCS_E_SATURATED));
    assert_false(mekf_k_usable(ADCS_E_PARAM));
    /* NIS [Q16] = (eta1^2 + eta2^2) >> 16, eta [Q16]: 3^2 + 4^2 = 25 */
    assert_int_equal(mekf_k_nis_q16((int64_t)3 << 16, (int64_t)4 << 16), 25u << 16);
    assert_int_equal(mekf_k_nis_q16((int64_t)1 << 31, 0), UINT32_MAX);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pinned_where_the_step_count_matters),
        cmocka_unit_test(test_edges),
        cmocka_unit_test(test_drawn),
        cmocka_unit_test(test_div_q30),
        cmocka_unit_test(test_saturation_counted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
