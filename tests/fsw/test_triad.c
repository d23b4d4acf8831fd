/*
 * TRIAD (fsw/est, adcs/triad.h), float and fixed point, against the true attitude on
 * noise-free pairs and against a double-precision TRIAD written here from Shuster & Oh (1981) on
 * noisy ones; the degenerate pair. (tests/py/test_triad.py holds both against the ahrs
 * package's TRIAD and QUEST on hypothesis-drawn inputs; this file also runs on the target.)
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/triad.h"
#include "support/ref_math.h"

static void unit3(double v[3])
{
    const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++) {
        v[i] /= n;
    }
}

static void cross3(double r[3], const double a[3], const double b[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* A = sum t_k s_k^T with the triads of (b1, b2) and (r1, r2) */
static ref_mat_t triad_ref(const double b1[3], const double b2[3], const double r1[3],
                           const double r2[3])
{
    double t[3][3], s[3][3];
    for (int i = 0; i < 3; i++) {
        t[0][i] = b1[i];
        s[0][i] = r1[i];
    }
    unit3(t[0]);
    unit3(s[0]);
    cross3(t[1], t[0], b2);
    cross3(s[1], s[0], r2);
    unit3(t[1]);
    unit3(s[1]);
    cross3(t[2], t[0], t[1]);
    cross3(s[2], s[0], s[1]);
    ref_mat_t a;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            a.m[r][c] = t[0][r] * s[0][c] + t[1][r] * s[1][c] + t[2][r] * s[2][c];
        }
    }
    return a;
}

static void mat_vec(double out[3], const ref_mat_t *a, const double v[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = a->m[i][0] * v[0] + a->m[i][1] * v[1] + a->m[i][2] * v[2];
    }
}

static void test_triad_against_truth_and_reference(void **state)
{
    (void)state;
    uint64_t st = 42u;
    double worst_fl = 0.0, worst_fx = 0.0, worst_ref_fl = 0.0, worst_ref_fx = 0.0;
    int done = 0;
    for (int n = 0; n < 400; n++) {
        const ref_quat_t q = ref_rand_quat(&st);
        const ref_mat_t a = ref_quat_to_mat(&q);
        double r1[3], r2[3], b1[3], b2[3];
        for (int i = 0; i < 3; i++) {
            r1[i] = ref_rand_uniform(&st, -1.0, 1.0);
            r2[i] = ref_rand_uniform(&st, -1.0, 1.0);
        }
        unit3(r1);
        unit3(r2);
        double c[3];
        cross3(c, r1, r2);
        if (sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) < 0.2) {
            continue;
        }
        mat_vec(b1, &a, r1);
        mat_vec(b2, &a, r2);
        const int noisy = n % 2;
        for (int i = 0; i < 3 && noisy; i++) {
            b1[i] += ref_rand_uniform(&st, -0.02, 0.02);
            b2[i] += ref_rand_uniform(&st, -0.02, 0.02);
        }
        const ref_mat_t want = noisy ? triad_ref(b1, b2, r1, r2) : a;
        const vec3_fl_t fb1 = {(float)b1[0], (float)b1[1], (float)b1[2]},
                        fb2 = {(float)b2[0], (float)b2[1], (float)b2[2]},
                        fr1 = {(float)r1[0], (float)r1[1], (float)r1[2]},
                        fr2 = {(float)r2[0], (float)r2[1], (float)r2[2]};
        const double s = 536870912.0; /* 2^29 */
        const vec3_fx_t xb1 = {(int32_t)lround(b1[0] * s), (int32_t)lround(b1[1] * s), (int32_t)lround(b1[2] * s)},
                        xb2 = {(int32_t)lround(b2[0] * s), (int32_t)lround(b2[1] * s), (int32_t)lround(b2[2] * s)},
                        xr1 = {(int32_t)lround(r1[0] * s), (int32_t)lround(r1[1] * s), (int32_t)lround(r1[2] * s)},
                        xr2 = {(int32_t)lround(r2[0] * s), (int32_t)lround(r2[1] * s), (int32_t)lround(r2[2] * s)};
        quat_fl_t qf;
        quat_fx_t qx;
        assert_int_equal(fl_triad(&qf, &fb1, &fb2, &fr1, &fr2), ADCS_OK);
        assert_int_equal(fx_triad(&qx, &xb1, &xb2, &xr1, &xr2), ADCS_OK);
        const ref_quat_t rf = {{qf.q0, qf.q1, qf.q2, qf.q3}};
        const ref_quat_t rx = {{qx.q0 / 1073741824.0, qx.q1 / 1073741824.0, qx.q2 / 1073741824.0,
                                qx.q3 / 1073741824.0}};
        const ref_mat_t af = ref_quat_to_mat(&rf), ax = ref_quat_to_mat(&rx);
        const double ef = ref_mat_angle(&af, &want), ex = ref_mat_angle(&ax, &want);
        if (noisy) {
            worst_ref_fl = fmax(worst_ref_fl, ef);
            worst_ref_fx = fmax(worst_ref_fx, ex);
        } else {
            worst_fl = fmax(worst_fl, ef);
            worst_fx = fmax(worst_fx, ex);
        }
        done++;
    }
    print_message("TRIAD, %d pairs: noise-free against the truth float %.2e fixed %.2e rad; noisy "
                  "against the double TRIAD float %.2e fixed %.2e rad\n",
                  done, worst_fl, worst_fx, worst_ref_fl, worst_ref_fx);
    assert_true(done > 250);
    /* at the claimed size (fsw/est/README.md: 3.0e-7 float, 8.1e-9 fixed; measured 3.03e-7 /
     * 3.25e-7 and 8.11e-9 / 7.28e-9): 1.5x worse fails */
    assert_true(worst_fl < 4.5e-7 && worst_ref_fl < 4.5e-7);
    assert_true(worst_fx < 1.2e-8 && worst_ref_fx < 1.2e-8);
}

static void test_degenerate_pairs(void **state)
{
    (void)state;
    quat_fl_t qf;
    quat_fx_t qx;
    const vec3_fl_t a = {1, 0, 0}, b = {1, 0.05f, 0}, c = {0, 1, 0}, z = {0, 0, 0};
    assert_int_equal(fl_triad(&qf, &a, &b, &a, &c), ADCS_E_SINGULAR);
    assert_int_equal(fl_triad(&qf, &a, &c, &a, &b), ADCS_E_SINGULAR);
    assert_int_equal(fl_triad(&qf, &z, &c, &a, &c), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_triad(0, &a, &c, &a, &c), ADCS_E_NULL);
    const vec3_fx_t xa = {1 << 30, 0, 0}, xb = {1 << 30, 1 << 24, 0}, xc = {0, 1 << 30, 0};
    assert_int_equal(fx_triad(&qx, &xa, &xb, &xa, &xc), ADCS_E_SINGULAR);
    assert_int_equal(fx_triad(&qx, &xa, &xc, &xa, &xc), ADCS_OK);
    assert_int_equal(qx.q0, 1 << 30);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triad_against_truth_and_reference),
        cmocka_unit_test(test_degenerate_pairs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
