/*
 * Euler angles (fsw/num/{fixed,float}/euler.c), float and fixed: each sequence reproduces the references' printed
 * matrix term by term (lecture notes eq. 3.37; textbook matrix before eq. 6.150 for 1-2-3 and
 * problem 6.10(a) for 2-3-1), the quaternion of problem 6.11(a) and its inverse 6.11(b); angles
 * round-trip through matrix and quaternion; the singular case follows euler.h.
 *
 * Tolerances: matrix entries float 2e-6, fixed 8 LSB of Q1.30; angles (middle angle within
 * 1.5 rad, where the conversion's conditioning 1/cos stays below 15) float 2e-6 rad, fixed
 * 3e-8 rad (measured worst: 3.5e-7 and 7.5e-9).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/euler.h"
#include "support/ref_math.h"

#define Q28 268435456.0
#define Q30 1073741824.0
#define N_RANDOM 1000
#define TOL_M_FL 2e-6
#define TOL_M_FX (8.0 / Q30)
#define TOL_A_FL 2e-6
#define TOL_A_FX 3e-8

/* The references' printed matrices, typed from the books; a1, a2, a3 as euler.h names them. */
static ref_mat_t seed_matrix(euler_seq_t seq, double a1, double a2, double a3)
{
    ref_mat_t r;
    if (seq == EULER_SEQ_ZXY) { /* (3.37): phi = a1, theta = a2, psi = a3 */
        const double cf = cos(a1), sf = sin(a1), ct = cos(a2), st = sin(a2), cp = cos(a3),
                     sp = sin(a3);
        const ref_mat_t m = {{{cp * cf - st * sp * sf, cp * sf + st * sp * cf, -ct * sp},
                              {-ct * sf, ct * cf, st},
                              {sp * cf + st * cp * sf, sp * sf - st * cp * cf, ct * cp}}};
        r = m;
    } else if (seq == EULER_SEQ_123) { /* C1(t1) <- C2(t2) <- C3(t3) */
        const double c1 = cos(a1), s1 = sin(a1), c2 = cos(a2), s2 = sin(a2), c3 = cos(a3),
                     s3 = sin(a3);
        const ref_mat_t m = {{{c2 * c3, c2 * s3, -s2},
                              {s1 * s2 * c3 - c1 * s3, s1 * s2 * s3 + c1 * c3, s1 * c2},
                              {c1 * s2 * c3 + s1 * s3, c1 * s2 * s3 - s1 * c3, c1 * c2}}};
        r = m;
    } else { /* problem 6.10(a): C1(t1) <- C3(t3) <- C2(t2) */
        const double c1 = cos(a1), s1 = sin(a1), c2 = cos(a2), s2 = sin(a2), c3 = cos(a3),
                     s3 = sin(a3);
        const ref_mat_t m = {{{c2 * c3, s3, -s2 * c3},
                              {-c1 * c2 * s3 + s1 * s2, c1 * c3, c1 * s2 * s3 + s1 * c2},
                              {s1 * c2 * s3 + c1 * s2, -s1 * c3, -s1 * s2 * s3 + c1 * c2}}};
        r = m;
    }
    return r;
}

static double mdiff_fl(const mat3_fl_t *a, const ref_mat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d = fmax(d, fabs(a->m[i][j] - b->m[i][j]));
        }
    }
    return d;
}

static double mdiff_fx(const mat3_fx_t *a, const ref_mat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d = fmax(d, fabs(a->m[i][j] / Q30 - b->m[i][j]));
        }
    }
    return d;
}

/* random angles: middle angle (a2 for ZXY and 123, a3 for 231) within +-lim */
static void rand_angles(uint64_t *s, euler_seq_t seq, double lim, double a[3])
{
    for (int i = 0; i < 3; i++) {
        a[i] = lround(ref_rand_uniform(s, -REF_PI, REF_PI) * Q28) / Q28; /* Q28-exact */
    }
    const int mid = (seq == EULER_SEQ_231) ? 2 : 1;
    a[mid] = lround(ref_rand_uniform(s, -lim, lim) * Q28) / Q28;
}

static void test_seed_matrices_and_round_trip(void **state)
{
    (void)state;
    const euler_seq_t seqs[3] = {EULER_SEQ_ZXY, EULER_SEQ_123, EULER_SEQ_231};
    uint64_t s = 31u;
    for (int k = 0; k < 3; k++) {
        const euler_seq_t seq = seqs[k];
        double worst_fx = 0.0, worst_fl = 0.0;
        for (int n = 0; n < N_RANDOM; n++) {
            double a[3];
            rand_angles(&s, seq, 1.5, a);
            const ref_mat_t ref = seed_matrix(seq, a[0], a[1], a[2]);
            /* float: to_mat term by term, to_quat gives the same matrix, both round-trip */
            const euler_fl_t e = {(float)a[0], (float)a[1], (float)a[2]};
            mat3_fl_t m;
            assert_int_equal(fl_euler_to_mat(&m, &e, seq), ADCS_OK);
            assert_true(mdiff_fl(&m, &ref) <= TOL_M_FL);
            quat_fl_t q;
            assert_int_equal(fl_euler_to_quat(&q, &e, seq), ADCS_OK);
            mat3_fl_t mq;
            assert_int_equal(fl_quat_to_mat(&mq, &q), ADCS_OK);
            assert_true(mdiff_fl(&mq, &ref) <= TOL_M_FL);
            euler_fl_t r;
            assert_int_equal(fl_euler_from_mat(&r, &m, seq), ADCS_OK);
            const double d = fmax(fabs(r.a1 - a[0]), fmax(fabs(r.a2 - a[1]), fabs(r.a3 - a[2])));
            worst_fl = fmax(worst_fl, d);
            assert_true(d <= TOL_A_FL);
            assert_int_equal(fl_euler_from_quat(&r, &q, seq), ADCS_OK);
            assert_float_equal(r.a1, a[0], TOL_A_FL);
            assert_float_equal(r.a2, a[1], TOL_A_FL);
            assert_float_equal(r.a3, a[2], TOL_A_FL);

            /* fixed */
            const euler_fx_t x = {(int32_t)lround(a[0] * Q28), (int32_t)lround(a[1] * Q28),
                                  (int32_t)lround(a[2] * Q28)};
            mat3_fx_t xm, xmq;
            assert_int_equal(fx_euler_to_mat(&xm, &x, seq), ADCS_OK);
            assert_true(mdiff_fx(&xm, &ref) <= TOL_M_FX);
            quat_fx_t xq;
            assert_int_equal(fx_euler_to_quat(&xq, &x, seq), ADCS_OK);
            assert_int_equal(fx_quat_to_mat(&xmq, &xq), ADCS_OK);
            assert_true(mdiff_fx(&xmq, &ref) <= TOL_M_FX);
            euler_fx_t xr;
            assert_int_equal(fx_euler_from_mat(&xr, &xm, seq), ADCS_OK);
            const double dx = fmax(fabs(xr.a1 / Q28 - a[0]),
                                   fmax(fabs(xr.a2 / Q28 - a[1]), fabs(xr.a3 / Q28 - a[2])));
            worst_fx = fmax(worst_fx, dx);
            assert_true(dx <= TOL_A_FX);
            assert_int_equal(fx_euler_from_quat(&xr, &xq, seq), ADCS_OK);
            assert_true(fabs(xr.a1 / Q28 - a[0]) <= TOL_A_FX);
            assert_true(fabs(xr.a2 / Q28 - a[1]) <= TOL_A_FX);
            assert_true(fabs(xr.a3 / Q28 - a[2]) <= TOL_A_FX);
        }
        print_message("seq %d: angle round trip worst float %.2e rad, fixed %.2e rad\n", k,
                      worst_fl, worst_fx);
    }
}

/* Problem 6.11(a) (scalar last, q4) and its inverse 6.11(b) for the 2-3-1 sequence. */
static void test_problem_6_11(void **state)
{
    (void)state;
    uint64_t s = 32u;
    for (int n = 0; n < N_RANDOM; n++) {
        double a[3];
        for (int i = 0; i < 3; i++) { /* within +-pi/2 so the one-argument atan of (b) holds */
            a[i] = ref_rand_uniform(&s, -1.5, 1.5);
        }
        const double c1 = cos(a[0] / 2), s1 = sin(a[0] / 2), c2 = cos(a[1] / 2),
                     s2 = sin(a[1] / 2), c3 = cos(a[2] / 2), s3 = sin(a[2] / 2);
        const double q1 = c1 * s2 * s3 + s1 * c2 * c3, q2 = c1 * s2 * c3 + s1 * c2 * s3,
                     q3 = c1 * c2 * s3 - s1 * s2 * c3, q4 = c1 * c2 * c3 - s1 * s2 * s3;
        const euler_fl_t e = {(float)a[0], (float)a[1], (float)a[2]};
        quat_fl_t q;
        assert_int_equal(fl_euler_to_quat(&q, &e, EULER_SEQ_231), ADCS_OK);
        assert_float_equal(q.q0, q4, 2e-6);
        assert_float_equal(q.q1, q1, 2e-6);
        assert_float_equal(q.q2, q2, 2e-6);
        assert_float_equal(q.q3, q3, 2e-6);
        const euler_fx_t x = {(int32_t)lround(a[0] * Q28), (int32_t)lround(a[1] * Q28),
                              (int32_t)lround(a[2] * Q28)};
        quat_fx_t xq;
        assert_int_equal(fx_euler_to_quat(&xq, &x, EULER_SEQ_231), ADCS_OK);
        assert_true(fabs(xq.q0 / Q30 - q4) <= 1e-8 && fabs(xq.q2 / Q30 - q2) <= 1e-8);
        /* (b) */
        const double t1 = atan(2 * (q1 * q4 - q2 * q3) / (1 - 2 * q1 * q1 - 2 * q3 * q3));
        const double t2 = atan(2 * (q2 * q4 - q1 * q3) / (1 - 2 * q2 * q2 - 2 * q3 * q3));
        const double t3 = asin(2 * (q1 * q2 + q3 * q4));
        euler_fl_t r;
        const quat_fl_t qs = {(float)q4, (float)q1, (float)q2, (float)q3};
        assert_int_equal(fl_euler_from_quat(&r, &qs, EULER_SEQ_231), ADCS_OK);
        assert_float_equal(r.a1, t1, TOL_A_FL);
        assert_float_equal(r.a2, t2, TOL_A_FL);
        assert_float_equal(r.a3, t3, TOL_A_FL);
        assert_float_equal(t1, a[0], 1e-9);
    }
}

/* Gimbal lock: middle angle +-pi/2 gives ADCS_E_SINGULAR, first angle 0, same matrix; just
 * beside it the general branch still reproduces the matrix. */
static void test_singularity(void **state)
{
    (void)state;
    const euler_seq_t seqs[3] = {EULER_SEQ_ZXY, EULER_SEQ_123, EULER_SEQ_231};
    uint64_t s = 33u;
    for (int k = 0; k < 3; k++) {
        const euler_seq_t seq = seqs[k];
        for (int n = 0; n < 200; n++) {
            double a[3];
            rand_angles(&s, seq, 1.0, a);
            const int mid = (seq == EULER_SEQ_231) ? 2 : 1;
            const double sign = (n & 1) ? 1.0 : -1.0;
            const double off = (n % 4 < 2) ? 0.0 : 1e-4 * sign; /* at or beside the lock */
            a[mid] = sign * (REF_PI / 2) - off;
            const ref_mat_t ref = seed_matrix(seq, a[0], a[1], a[2]);
            mat3_fl_t m;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    m.m[i][j] = (float)ref.m[i][j];
                }
            }
            euler_fl_t r;
            const adcs_status_t st = fl_euler_from_mat(&r, &m, seq);
            if (off == 0.0) {
                assert_int_equal(st, ADCS_E_SINGULAR);
                const float first =
                    (seq == EULER_SEQ_ZXY) ? r.a1 : (seq == EULER_SEQ_123) ? r.a3 : r.a2;
                assert_true(first == 0.0f);
            } else {
                assert_int_equal(st, ADCS_OK);
            }
            mat3_fl_t back;
            assert_int_equal(fl_euler_to_mat(&back, &r, seq), ADCS_OK);
            assert_true(mdiff_fl(&back, &ref) <= 4 * TOL_M_FL);

            mat3_fx_t xm;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    xm.m[i][j] = (int32_t)lround(ref.m[i][j] * Q30);
                }
            }
            euler_fx_t xr;
            const adcs_status_t xst = fx_euler_from_mat(&xr, &xm, seq);
            if (off == 0.0) {
                assert_int_equal(xst, ADCS_E_SINGULAR);
                const int32_t first =
                    (seq == EULER_SEQ_ZXY) ? xr.a1 : (seq == EULER_SEQ_123) ? xr.a3 : xr.a2;
                assert_int_equal(first, 0);
            } else {
                assert_int_equal(xst, ADCS_OK);
            }
            mat3_fx_t xback;
            assert_int_equal(fx_euler_to_mat(&xback, &xr, seq), ADCS_OK);
            assert_true(mdiff_fx(&xback, &ref) <= 4 * TOL_M_FX);
        }
    }
}

static void test_errors(void **state)
{
    (void)state;
    const euler_fl_t e = {0.1f, NAN, 0.3f}, ok = {0.1f, 0.2f, 0.3f};
    mat3_fl_t m;
    quat_fl_t q;
    euler_fl_t r;
    assert_int_equal(fl_euler_to_mat(&m, &e, EULER_SEQ_ZXY), ADCS_E_NAN);
    assert_int_equal(fl_euler_to_quat(&q, &e, EULER_SEQ_123), ADCS_E_NAN);
    assert_int_equal(fl_euler_to_mat(&m, &ok, (euler_seq_t)7), ADCS_E_RANGE);
    assert_int_equal(fl_euler_to_mat(0, &ok, EULER_SEQ_ZXY), ADCS_E_NULL);
    (void)fl_mat3_identity(&m);
    m.m[2][2] = INFINITY;
    assert_int_equal(fl_euler_from_mat(&r, &m, EULER_SEQ_231), ADCS_E_NAN);
    const quat_fl_t z = {0, 0, 0, 0};
    assert_int_equal(fl_euler_from_quat(&r, &z, EULER_SEQ_231), ADCS_E_ZERO_NORM);
    const euler_fx_t x = {1, 2, 3};
    mat3_fx_t xm;
    assert_int_equal(fx_euler_to_mat(&xm, &x, (euler_seq_t)3), ADCS_E_RANGE);
    assert_int_equal(fx_euler_from_mat(0, &xm, EULER_SEQ_ZXY), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seed_matrices_and_round_trip),
        cmocka_unit_test(test_problem_6_11),
        cmocka_unit_test(test_singularity),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
