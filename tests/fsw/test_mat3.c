/* 3x3 matrices (fsw/num/{fixed,float}/mat3.c), float and fixed, against double; S(v) of eq. (4.9). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "adcs/mat3.h"
#include "support/ref_math.h"

#define Q30 1073741824.0
#define N_RANDOM 1000

static ref_mat_t rand_rot(uint64_t *s)
{
    const ref_quat_t q = ref_rand_quat(s);
    return ref_quat_to_mat(&q);
}

static mat3_fl_t to_fl(const ref_mat_t *a)
{
    mat3_fl_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = (float)a->m[i][j];
        }
    }
    return r;
}

static mat3_fx_t to_fx(const ref_mat_t *a)
{
    mat3_fx_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = (int32_t)lround(a->m[i][j] * Q30);
        }
    }
    return r;
}

static double diff_fl(const mat3_fl_t *a, const ref_mat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d = fmax(d, fabs(a->m[i][j] - b->m[i][j]));
        }
    }
    return d;
}

static double diff_fx(const mat3_fx_t *a, const ref_mat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d = fmax(d, fabs(a->m[i][j] / Q30 - b->m[i][j]));
        }
    }
    return d;
}

/* S(v) is printed as eq. (4.9) and satisfies S(v) w = w x v (fsw/README.md). */
static void test_skew(void **state)
{
    (void)state;
    const vec3_fl_t v = {1.0f, 2.0f, 3.0f}, w = {-0.5f, 4.0f, 0.25f};
    mat3_fl_t s;
    assert_int_equal(fl_mat3_skew(&s, &v), ADCS_OK);
    const float printed[3][3] = {{0, 3, -2}, {-3, 0, 1}, {2, -1, 0}}; /* (4.9) with v = 1,2,3 */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_float_equal(s.m[i][j], printed[i][j], 0.0);
        }
    }
    vec3_fl_t sw, wxv;
    assert_int_equal(fl_mat3_mul_vec(&sw, &s, &w), ADCS_OK);
    assert_int_equal(fl_vec3_cross(&wxv, &w, &v), ADCS_OK);
    assert_float_equal(sw.x, wxv.x, 1e-6);
    assert_float_equal(sw.y, wxv.y, 1e-6);
    assert_float_equal(sw.z, wxv.z, 1e-6);

    const vec3_fx_t vf = {1 << 28, 2 << 28, 3 << 28}; /* Q28 */
    mat3_fx_t sf;
    assert_int_equal(fx_mat3_skew(&sf, &vf), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_int_equal(sf.m[i][j], (int32_t)(printed[i][j] * (1 << 28)));
        }
    }
    const vec3_fx_t vmin = {INT32_MIN, 0, 0};
    assert_int_equal(fx_mat3_skew(&sf, &vmin), ADCS_E_SATURATED);
    assert_int_equal(sf.m[2][1], INT32_MAX);
}

static void test_float_ops(void **state)
{
    (void)state;
    uint64_t s = 11u;
    for (int i = 0; i < N_RANDOM; i++) {
        const ref_mat_t a = rand_rot(&s), b = rand_rot(&s);
        const mat3_fl_t fa = to_fl(&a), fb = to_fl(&b);
        mat3_fl_t r;
        const ref_mat_t ab = ref_mat_mul(&a, &b), at = ref_mat_transpose(&a);
        assert_int_equal(fl_mat3_mul(&r, &fa, &fb), ADCS_OK);
        assert_true(diff_fl(&r, &ab) < 1e-6);
        r = fa;
        assert_int_equal(fl_mat3_mul(&r, &r, &fb), ADCS_OK); /* aliasing */
        assert_true(diff_fl(&r, &ab) < 1e-6);
        assert_int_equal(fl_mat3_transpose(&r, &fa), ADCS_OK);
        assert_true(diff_fl(&r, &at) < 1e-7); /* the float rounding of a only */
        float d;
        assert_int_equal(fl_mat3_det(&d, &fa), ADCS_OK);
        assert_float_equal(d, 1.0, 1e-6);
        const vec3_fl_t v = {0.3f, -0.7f, 0.2f};
        vec3_fl_t mv, tv;
        assert_int_equal(fl_mat3_mul_vec(&mv, &fa, &v), ADCS_OK);
        assert_int_equal(fl_mat3_tmul_vec(&tv, &fa, &mv), ADCS_OK); /* A^T A v = v */
        assert_float_equal(tv.x, v.x, 1e-6);
        assert_float_equal(tv.y, v.y, 1e-6);
        assert_float_equal(tv.z, v.z, 1e-6);
        assert_float_equal(mv.y, a.m[1][0] * 0.3f - a.m[1][1] * 0.7f + a.m[1][2] * 0.2f, 1e-6);
        assert_int_equal(fl_mat3_add_scaled(&r, &fa, &fb, -2.0f), ADCS_OK);
        assert_float_equal(r.m[2][1], a.m[2][1] - 2.0 * b.m[2][1], 1e-6);
    }
    mat3_fl_t e, r;
    assert_int_equal(fl_mat3_identity(&e), ADCS_OK);
    e.m[1][2] = NAN;
    assert_int_equal(fl_mat3_mul(&r, &e, &e), ADCS_E_NAN);
    assert_int_equal(fl_mat3_transpose(&r, &e), ADCS_E_NAN);
    float d;
    assert_int_equal(fl_mat3_det(&d, &e), ADCS_E_NAN);
    assert_int_equal(fl_mat3_mul(0, &e, &e), ADCS_E_NULL);
}

static void test_fixed_ops(void **state)
{
    (void)state;
    uint64_t s = 12u;
    double worst = 0.0;
    for (int i = 0; i < N_RANDOM; i++) {
        const ref_mat_t a = rand_rot(&s), b = rand_rot(&s);
        const mat3_fx_t fa = to_fx(&a), fb = to_fx(&b);
        mat3_fx_t r;
        const ref_mat_t ab = ref_mat_mul(&a, &b);
        assert_int_equal(fx_mat3_mul(&r, &fa, &fb), ADCS_OK);
        worst = fmax(worst, diff_fx(&r, &ab) * Q30);
        assert_true(diff_fx(&r, &ab) <= 2.0 / Q30);
        assert_int_equal(fx_mat3_transpose(&r, &fa), ADCS_OK);
        assert_int_equal(r.m[0][2], fa.m[2][0]);
        int32_t d;
        assert_int_equal(fx_mat3_det(&d, &fa), ADCS_OK);
        assert_true(fabs(d / Q30 - 1.0) <= 4.0 / Q30);
        const vec3_fx_t v = {3 << 26, -(7 << 26), 2 << 26}; /* any format (Q28 here) */
        vec3_fx_t mv, tv;
        assert_int_equal(fx_mat3_mul_vec(&mv, &fa, &v), ADCS_OK);
        assert_true(fabs(mv.y - (a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z)) <= 2.0);
        assert_int_equal(fx_mat3_tmul_vec(&tv, &fa, &mv), ADCS_OK);
        assert_true(abs(tv.x - v.x) <= 4 && abs(tv.y - v.y) <= 4 && abs(tv.z - v.z) <= 4);
        assert_int_equal(fx_mat3_add_scaled(&r, &fa, &fb, -(1 << 29), 30), ADCS_OK); /* -0.5 */
        assert_true(fabs(r.m[2][1] / Q30 - (a.m[2][1] - 0.5 * b.m[2][1])) <= 2.0 / Q30);
    }
    print_message("fx_mat3_mul worst error %.2f LSB of Q1.30\n", worst);
    mat3_fx_t e, r;
    assert_int_equal(fx_mat3_identity(&e), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        e.m[i][i] = INT32_MAX; /* ~2 E */
    }
    assert_int_equal(fx_mat3_mul(&r, &e, &e), ADCS_E_SATURATED); /* 4 E */
    assert_int_equal(r.m[0][0], INT32_MAX);
    assert_int_equal(fx_mat3_mul(&r, 0, &e), ADCS_E_NULL);
}

/* fx_mat3_add_scaled writes its nine elements and nothing before or after them: r sits between
 * two guard words, and a and b carry words of their own there. */
static void test_fixed_writes_only_r(void **state)
{
    (void)state;
    struct guarded {
        int32_t before;
        mat3_fx_t m;
        int32_t after;
    };
    _Static_assert(offsetof(struct guarded, m) == sizeof(int32_t), "no padding before m");
    struct guarded r = {0x5A5A5A5A, {{{0}}}, 0x5A5A5A5A};
    struct guarded a = {0, {{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}}, 0};
    struct guarded b = {0, {{{10, 20, 30}, {40, 50, 60}, {70, 80, 90}}}, 0};
    assert_int_equal(fx_mat3_add_scaled(&r.m, &a.m, &b.m, 1 << 29, 30), ADCS_OK); /* + 0.5 b */
    assert_int_equal(r.before, 0x5A5A5A5A);
    assert_int_equal(r.after, 0x5A5A5A5A);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_int_equal(r.m.m[i][j], a.m.m[i][j] + b.m.m[i][j] / 2);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_skew),
        cmocka_unit_test(test_float_ops),
        cmocka_unit_test(test_fixed_ops),
        cmocka_unit_test(test_fixed_writes_only_r),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
