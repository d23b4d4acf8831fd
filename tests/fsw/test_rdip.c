/*
 * The residual-dipole estimator (fsw/est, adcs/rdip.h), float and fixed point, on a synthetic
 * rigid body written here: Euler's equation (Wisniewski eq. 5.4) with the magnetic torque (5.6) of
 * the residual and a commanded dipole and the gravity gradient (5.12), integrated by RK4, a
 * dipole field seen along a circular polar orbit, a gyro with white noise and the small bias
 * an MEKF leaves,
 * a magnetometer with white noise and 1 nT quantisation. Every torque is in the estimator's
 * model, so it must find the residual dipole to within its own standard deviation; and float
 * and fixed must agree. (tests/sim/test_est_plant.c runs it on the plant.)
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/rdip.h"
#include "support/ref_math.h"
#include "support/ref_mekf.h"

#define DT 0.1
#if defined(__arm__)
#define STEPS 60000L /* QEMU: a little more than one orbit */
#else
#define STEPS 114000L
#endif

static const double J[3] = {0.0415, 0.0425, 0.0068};
static const double M_RES[3] = {0.002, -0.001, 0.005};

static void cross3(double r[3], const double a[3], const double b[3])
{
    const double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    r[0] = t[0];
    r[1] = t[1];
    r[2] = t[2];
}

typedef struct {
    double q[4], w[3], t;
} body_t;

static const double WO = 2.0 * REF_PI / 5677.0;

static void field_and_nadir_i(double t, double b_i_nT[3], double nadir_i[3])
{
    const double u = WO * t;
    const double r[3] = {cos(u), 0.0, sin(u)}; /* polar orbit in the x-z plane */
    const double mr = -r[2];
    for (int i = 0; i < 3; i++) {
        b_i_nT[i] = 20000.0 * (3.0 * mr * r[i] - (i == 2 ? -1.0 : 0.0));
        nadir_i[i] = -r[i];
    }
}

static void torque(double n[3], const body_t *s, const double w[3], const double m_cmd[3])
{
    double bi[3], ki[3], b[3], k[3];
    field_and_nadir_i(s->t, bi, ki);
    ref_rotate(b, s->q, bi);
    ref_rotate(k, s->q, ki);
    double jw[3] = {J[0] * w[0], J[1] * w[1], J[2] * w[2]}, wjw[3];
    cross3(wjw, w, jw);
    double jk[3] = {J[0] * k[0], J[1] * k[1], J[2] * k[2]}, kjk[3];
    cross3(kjk, k, jk);
    double m[3] = {M_RES[0] + m_cmd[0], M_RES[1] + m_cmd[1], M_RES[2] + m_cmd[2]}, mb[3];
    cross3(mb, m, b);
    for (int i = 0; i < 3; i++) {
        n[i] = (-wjw[i] + 3.0 * WO * WO * kjk[i] + mb[i] * 1e-9) / J[i];
    }
}

static void step(body_t *s, const double m_cmd[3])
{
    /* RK4 on the rate with the attitude held over the step, then the exact attitude step */
    double k1[3], k2[3], k3[3], k4[3], w2[3], w3[3], w4[3];
    torque(k1, s, s->w, m_cmd);
    for (int i = 0; i < 3; i++) {
        w2[i] = s->w[i] + 0.5 * DT * k1[i];
    }
    torque(k2, s, w2, m_cmd);
    for (int i = 0; i < 3; i++) {
        w3[i] = s->w[i] + 0.5 * DT * k2[i];
    }
    torque(k3, s, w3, m_cmd);
    for (int i = 0; i < 3; i++) {
        w4[i] = s->w[i] + DT * k3[i];
    }
    torque(k4, s, w4, m_cmd);
    double wm[3];
    for (int i = 0; i < 3; i++) {
        const double wn = s->w[i] + DT / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        wm[i] = 0.5 * (s->w[i] + wn);
        s->w[i] = wn;
    }
    const double n = sqrt(wm[0] * wm[0] + wm[1] * wm[1] + wm[2] * wm[2]), h = 0.5 * n * DT;
    const double e[4] = {cos(h), sin(h) / n * wm[0], sin(h) / n * wm[1], sin(h) / n * wm[2]};
    const double *a = s->q;
    const double q[4] = {a[0] * e[0] - a[1] * e[1] - a[2] * e[2] - a[3] * e[3],
                         a[0] * e[1] + e[0] * a[1] + a[2] * e[3] - a[3] * e[2],
                         a[0] * e[2] + e[0] * a[2] + a[3] * e[1] - a[1] * e[3],
                         a[0] * e[3] + e[0] * a[3] + a[1] * e[2] - a[2] * e[1]};
    const double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; i++) {
        s->q[i] = q[i] / qn;
    }
    s->t += DT;
}

static void test_residual_dipole_of_a_synthetic_body(void **state)
{
    (void)state;
    static rdip_float_t ef;
    static rdip_fixed_t ex;
    rdip_float_init(&ef);
    rdip_fixed_init(&ex);
    rdip_params_t p = rdip_params_default;
    body_t s = {{0.9, 0.3, -0.2, 0.245}, {0.004, -0.003, 0.006}, 0.0};
    const double qn = sqrt(0.81 + 0.09 + 0.04 + 0.245 * 0.245);
    for (int i = 0; i < 4; i++) {
        s.q[i] /= qn;
    }
    uint64_t rng = 99u;
    for (long k = 0; k < STEPS; k++) {
        /* a square-wave command on x and z (the estimator must take it out) */
        const double mc = ((k / 3000) % 2) ? 0.01 : -0.01;
        const double m_cmd[3] = {mc, 0.0, -mc};
        double bi[3], ki[3], b[3], nad[3];
        field_and_nadir_i(s.t, bi, ki);
        ref_rotate(b, s.q, bi);
        ref_rotate(nad, s.q, ki);
        double w[3];
        for (int i = 0; i < 3; i++) {
            /* the rate less the MEKF's bias: what is left of the bias (1e-6 rad/s here) enters
             * through the gyroscopic term w x J b, not only through the rate difference */
            w[i] = s.w[i] + 1e-6 * (i + 1) + 1.4e-4 * ref_gauss(&rng);
            b[i] = round(b[i] + 14.0 * ref_gauss(&rng));
        }
        const vec3_fl_t wf = {(float)w[0], (float)w[1], (float)w[2]};
        const vec3_fl_t bf = {(float)b[0], (float)b[1], (float)b[2]};
        const vec3_fl_t mf = {(float)m_cmd[0], (float)m_cmd[1], (float)m_cmd[2]};
        const vec3_fl_t nf = {(float)nad[0], (float)nad[1], (float)nad[2]};
        const vec3_fx_t wx = {(int32_t)lround(w[0] * 268435456.0), (int32_t)lround(w[1] * 268435456.0),
                              (int32_t)lround(w[2] * 268435456.0)};
        const int32_t bx[3] = {(int32_t)b[0], (int32_t)b[1], (int32_t)b[2]};
        const vec3_fx_t mx = {(int32_t)lround(m_cmd[0] * 16777216.0), 0, (int32_t)lround(m_cmd[2] * 16777216.0)};
        const vec3_fx_t nx = {(int32_t)lround(nad[0] * 1073741824.0), (int32_t)lround(nad[1] * 1073741824.0),
                              (int32_t)lround(nad[2] * 1073741824.0)};
        assert_int_equal(rdip_float_step(&ef, &p, &wf, &bf, &mf, &nf, (float)WO, 100000u, true), ADCS_OK);
        assert_int_equal(rdip_fixed_step(&ex, &p, &wx, bx, &mx, &nx, (int32_t)lround(WO * 268435456.0),
                                         100000u, true), ADCS_OK);
        step(&s, m_cmd);
    }
    rdip_float_out_t of;
    rdip_fixed_out_t ox;
    assert_int_equal(rdip_float_estimate(&of, &ef, &p), ADCS_OK);
    assert_int_equal(rdip_fixed_estimate(&ox, &ex, &p), ADCS_OK);
    const double mf[3] = {of.m_res_Am2.x, of.m_res_Am2.y, of.m_res_Am2.z};
    const double sf[3] = {of.sigma_Am2.x, of.sigma_Am2.y, of.sigma_Am2.z};
    const double mx[3] = {ox.m_res_Am2.x / 16777216.0, ox.m_res_Am2.y / 16777216.0, ox.m_res_Am2.z / 16777216.0};
    print_message("synthetic body, %ld steps, %u intervals: float (%.6f %.6f %.6f) sigma (%.1e %.1e "
                  "%.1e), fixed (%.6f %.6f %.6f) sigma (%u %u %u) uA m^2; truth (%.4f %.4f %.4f)\n",
                  STEPS, (unsigned)of.intervals, mf[0], mf[1], mf[2], sf[0], sf[1], sf[2], mx[0], mx[1],
                  mx[2], (unsigned)ox.sigma_uAm2[0], (unsigned)ox.sigma_uAm2[1],
                  (unsigned)ox.sigma_uAm2[2], M_RES[0], M_RES[1], M_RES[2]);
    for (int i = 0; i < 3; i++) {
        /* within 3 of its own sigma (the interval noise model is conservative), and 10 % */
        assert_true(fabs(mf[i] - M_RES[i]) < 3.0 * sf[i] + 2e-5);
        assert_true(fabs(mf[i] - M_RES[i]) < 0.1 * fabs(M_RES[i]));
        assert_true(fabs(mx[i] - mf[i]) < 1e-5);
        assert_true(fabs(ox.sigma_uAm2[i] * 1e-6 - sf[i]) < 0.05 * sf[i] + 2e-6);
    }
    assert_true(of.valid == ox.valid);
}

static void test_fast_steps_and_gaps_drop_windows(void **state)
{
    (void)state;
    static rdip_fixed_t ex;
    rdip_fixed_init(&ex);
    const rdip_params_t *p = &rdip_params_default;
    const vec3_fx_t slow = {268435, 0, 0}, fast = {26843546, 0, 0}, z = {0, 0, 0}, k = {0, 0, 1 << 30};
    const int32_t b[3] = {20000, 0, 10000};
    for (int i = 0; i < 250; i++) {
        assert_int_equal(rdip_fixed_step(&ex, p, &slow, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    }
    assert_int_equal(ex.cnt.intervals, 1u);
    assert_int_equal(rdip_fixed_step(&ex, p, &fast, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    assert_int_equal(ex.cnt.skipped_fast, 1u);
    assert_int_equal(ex.cnt.dropped_windows, 1u);
    /* the rate's norm is every axis's: 0.1 rad/s about y, then about z, are too fast as well
     * (w_max 0.05 rad/s), 0.04 rad/s about z is not */
    const vec3_fx_t fast_y = {0, 26843546, 0}, fast_z = {0, 0, 26843546}, slow_z = {0, 0, 10737418};
    assert_int_equal(rdip_fixed_step(&ex, p, &fast_y, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    assert_int_equal(rdip_fixed_step(&ex, p, &fast_z, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    assert_int_equal(ex.cnt.skipped_fast, 3u);
    assert_int_equal(rdip_fixed_step(&ex, p, &slow_z, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    assert_int_equal(ex.cnt.skipped_fast, 3u);
    assert_int_equal(rdip_fixed_step(&ex, p, &slow, b, &z, &k, 297000, 100000u, false), ADCS_OK);
    rdip_fixed_out_t o;
    assert_int_equal(rdip_fixed_estimate(&o, &ex, p), ADCS_E_STATE);
    assert_false(o.valid);
    assert_int_equal(rdip_fixed_step(&ex, p, &slow, b, &z, &k, 297000, 0u, true), ADCS_E_RANGE);
    rdip_params_t bad = *p;
    bad.window_steps = 101u;
    assert_int_equal(rdip_params_validate(&bad), ADCS_E_PARAM);
    bad = *p;
    bad.j_b_q20[0][1] = 5;
    assert_int_equal(rdip_params_validate(&bad), ADCS_E_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_residual_dipole_of_a_synthetic_body),
        cmocka_unit_test(test_fast_steps_and_gaps_drop_windows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
