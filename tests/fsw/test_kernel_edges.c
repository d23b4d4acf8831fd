/*
 * Edges of the flight kernels' documented behaviour that the other tests do not reach (found by
 * make mutation: each case here kills a mutant that every other test let through). The truth is
 * the header's statement each case quotes, never the code's current output.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/bdot.h"
#include "adcs/igrf.h"
#include "adcs/igrf.h"
#include "adcs/mat3.h"
#include "adcs/pointing.h"
#include "adcs/quat.h"
#include "adcs/rdip.h"

/* mat3.h / quat.h: the identity is exactly E (Q1.30 one on the diagonal, zero elsewhere). */
static void test_identities_exact(void **state)
{
    (void)state;
    mat3_fx_t mx;
    mat3_fl_t mf;
    memset(&mx, 0x5a, sizeof mx);
    memset(&mf, 0x5a, sizeof mf);
    assert_int_equal(fx_mat3_identity(&mx), ADCS_OK);
    assert_int_equal(fl_mat3_identity(&mf), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_int_equal(mx.m[i][j], i == j ? (1 << 30) : 0);
            assert_true(mf.m[i][j] == (i == j ? 1.0f : 0.0f));
        }
    }
    quat_fx_t qx;
    quat_fl_t qf;
    memset(&qx, 0x5a, sizeof qx);
    memset(&qf, 0x5a, sizeof qf);
    assert_int_equal(fx_quat_identity(&qx), ADCS_OK);
    assert_int_equal(fl_quat_identity(&qf), ADCS_OK);
    assert_int_equal(qx.q0, 1 << 30);
    assert_int_equal(qx.q1, 0);
    assert_int_equal(qx.q2, 0);
    assert_int_equal(qx.q3, 0);
    assert_true(qf.q0 == 1.0f && qf.q1 == 0.0f && qf.q2 == 0.0f && qf.q3 == 0.0f);
}

/* igrf.h: the last node of a table (epoch0 + step (K - 1)) must stay inside Q11.20 years, below
 * 2048; only the header's fields are read by the check. */
static void test_igrf_table_span(void **state)
{
    (void)state;
    const struct {
        int16_t epoch0, step;
        uint8_t k;
        adcs_status_t want;
    } c[] = {
        {2041, 5, 2, ADCS_OK},     {2042, 5, 2, ADCS_E_PARAM}, {2026, 10, 3, ADCS_OK},
        {2027, 10, 3, ADCS_E_PARAM}, {1900, 5, 28, ADCS_OK},  {2000, 2, 24, ADCS_OK},
        {2000, 2, 25, ADCS_E_PARAM},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        igrf_tab_fixed_t t = igrf_tab_fixed_n08;
        t.epoch0_yr = c[i].epoch0;
        t.step_yr = c[i].step;
        t.n_epochs = c[i].k;
        print_message("epoch0 %d step %d K %u: last node %d\n", c[i].epoch0, c[i].step,
                      (unsigned)c[i].k, c[i].epoch0 + c[i].step * (c[i].k - 1));
        assert_int_equal(igrf_tab_check_fixed(&t), c[i].want);
    }
}

/* igrf_float.h: a non-finite position component, any of the three, is ADCS_E_NAN. */
static void test_igrf_float_nan_each(void **state)
{
    (void)state;
    const float bad[2] = {NAN, INFINITY};
    for (int k = 0; k < 2; k++) {
        for (int c = 0; c < 3; c++) {
            float r[3] = {6778137.0f, 0.0f, 0.0f};
            r[c] = bad[k];
            igrf_field_float_t b;
            assert_int_equal(igrf_ecef_float(&b, &igrf_tab_float_n08, 8u, 2026.0f, r),
                             ADCS_E_NAN);
        }
    }
}

/* pointing.h: "q_po must have |q| within 1 +- 0.01": |q| = 0.9901 and 1.0099 are accepted,
 * 0.9894 and 1.0104 refused (ADCS_E_ZERO_NORM), in both number systems. */
static void test_pointing_norm_window(void **state)
{
    (void)state;
    const pointing_float_params_t pf = {
        .inertia_kgm2 = {0.030f, 0.032f, 0.008f},
        .k_Am2_per_radsnT = 0.001f, /* small enough that no axis saturates */
        .sat = CTRL_SAT_PER_AXIS,
        .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    };
    pointing_fixed_params_t px = {
        .inertia_kgm2 = {(int32_t)(0.030 * (1 << 20)), (int32_t)(0.032 * (1 << 20)),
                         (int32_t)(0.008 * (1 << 20))},
        .k_Am2_per_radsnT = (int32_t)(0.001 * (1 << 28)),
        .sat = CTRL_SAT_PER_AXIS,
        .m_max_Am2 = {(int32_t)(0.2 * (1 << 24)), (int32_t)(0.2 * (1 << 24)),
                      (int32_t)(0.2 * (1 << 24))},
    };
    assert_int_equal(pointing_float_params_validate(&pf), ADCS_OK);
    assert_int_equal(pointing_fixed_params_validate(&px), ADCS_OK);
    const struct {
        double norm;
        adcs_status_t want;
    } c[] = {{0.9901, ADCS_OK}, {1.0099, ADCS_OK}, {0.9894, ADCS_E_ZERO_NORM},
             {1.0104, ADCS_E_ZERO_NORM}, {1.0, ADCS_OK}};
    const vec3_fl_t wf = {1e-3f, -2e-3f, 5e-4f}, bf = {20000.0f, -5000.0f, 30000.0f};
    const vec3_fx_t wx = {(int32_t)(1e-3 * (1 << 28)), (int32_t)(-2e-3 * (1 << 28)),
                          (int32_t)(5e-4 * (1 << 28))};
    const vec3_fx_t bx = {20000 << 12, -5000 * (1 << 12), 30000 << 12};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        /* A unit rotation about a tilted axis, scaled to the norm. */
        const double u[4] = {0.8, 0.36, -0.48, 0.0};
        const double s = c[i].norm;
        const quat_fl_t qf = {(float)(u[0] * s), (float)(u[1] * s), (float)(u[2] * s), 0.0f};
        const quat_fx_t qx = {(int32_t)lround(u[0] * s * 1073741824.0),
                              (int32_t)lround(u[1] * s * 1073741824.0),
                              (int32_t)lround(u[2] * s * 1073741824.0), 0};
        vec3_fl_t mf;
        vec3_fx_t mx;
        print_message("|q| = %.4f\n", s);
        assert_int_equal(pointing_float_step(&pf, &wf, &qf, 1.1e-3f, &bf, &mf), c[i].want);
        assert_int_equal(pointing_fixed_step(&px, &wx, &qx, (int32_t)(1.1e-3 * (1 << 28)), &bx,
                                             &mx),
                         c[i].want);
    }
}

/* bdot.h: bdot_*_gain_ag is ADCS_E_RANGE for n outside (0, 0.01] rad/s: a negative or zero
 * orbit rate is refused, the edges inside accepted. */
static void test_bdot_gain_range(void **state)
{
    (void)state;
    float k;
    assert_int_equal(bdot_float_gain_ag(-1e-3f, 0.5f, 0.01f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(0.0f, 0.5f, 0.01f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(0.0101f, 0.5f, 0.01f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(0.01f, 0.5f, 0.01f, &k), ADCS_OK);
    assert_int_equal(bdot_float_gain_ag(1.1e-3f, 0.5f, 0.01f, &k), ADCS_OK);
    uint32_t kx;
    const int32_t n1 = (int32_t)(1e-3 * (1 << 28));
    assert_int_equal(bdot_fixed_gain_ag(-n1, 1 << 27, 1 << 14, &kx), ADCS_E_RANGE);
    assert_int_equal(bdot_fixed_gain_ag(0, 1 << 27, 1 << 14, &kx), ADCS_E_RANGE);
    assert_int_equal(bdot_fixed_gain_ag(n1, 1 << 27, 1 << 14, &kx), ADCS_OK);
}

/* rdip.h / vec3.h: the estimate refuses a NULL argument, each in turn, and writes nothing. */
static void test_rdip_estimate_null(void **state)
{
    (void)state;
    const rdip_params_t p = rdip_params_default;
    rdip_float_t ef;
    rdip_fixed_t ex;
    rdip_float_init(&ef);
    rdip_fixed_init(&ex);
    rdip_float_out_t of;
    rdip_fixed_out_t ox;
    assert_int_equal(rdip_float_estimate(NULL, &ef, &p), ADCS_E_NULL);
    assert_int_equal(rdip_float_estimate(&of, NULL, &p), ADCS_E_NULL);
    assert_int_equal(rdip_float_estimate(&of, &ef, NULL), ADCS_E_NULL);
    assert_int_equal(rdip_fixed_estimate(NULL, &ex, &p), ADCS_E_NULL);
    assert_int_equal(rdip_fixed_estimate(&ox, NULL, &p), ADCS_E_NULL);
    assert_int_equal(rdip_fixed_estimate(&ox, &ex, NULL), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identities_exact),   cmocka_unit_test(test_igrf_table_span),
        cmocka_unit_test(test_igrf_float_nan_each), cmocka_unit_test(test_pointing_norm_window),
        cmocka_unit_test(test_bdot_gain_range),    cmocka_unit_test(test_rdip_estimate_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
