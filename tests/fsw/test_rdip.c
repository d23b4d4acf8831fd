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
#include <string.h>

#include <cmocka.h>

#include "adcs/rdip.h"
#include "support/ref_math.h"
#include "support/ref_mekf.h"

#define DT 0.1
/* The error per axis held at 1.5 times the largest measured (fsw/est/README.md: +0.05 -0.3
 * -0.4 % over two orbits on the host; +0.3 +0.8 -0.2 % over the shorter run on the target). */
#if defined(__arm__)
#define STEPS 60000L /* QEMU: a little more than one orbit */
#define REL_ERR_MAX 0.012
#else
#define STEPS 114000L
#define REL_ERR_MAX 0.0066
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
        /* within 3 of its own sigma (the interval noise model is conservative), and at the
         * claimed size */
        assert_true(fabs(mf[i] - M_RES[i]) < 3.0 * sf[i] + 2e-5);
        assert_true(fabs(mf[i] - M_RES[i]) < REL_ERR_MAX * fabs(M_RES[i]));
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

/* A symmetric positive-definite information matrix with every off-diagonal term set (so a
 * wrong cofactor changes the solution), its inverse's diagonal, and the dipole solved for. */
static const double L_SHAPE[3][3] = {{4.0, 1.0, 0.5}, {1.0, 3.0, -0.7}, {0.5, -0.7, 2.0}};
static const double M_SOLVE[3] = {0.002, -0.001, 0.005};

static double l_shape_inv_ii(int i)
{
    const double(*a)[3] = L_SHAPE;
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    return (a[j][j] * a[k][k] - a[j][k] * a[k][j]) / det;
}

/* sigma_y of the parameters in the normal equations' y units (float: 1e-9 N m s). */
static double sigma_y_nNms(const rdip_params_t *p) { return p->sigma_y_fnms * 1e-6; }

static void test_estimate_solves_the_normal_equations(void **state)
{
    (void)state;
    const rdip_params_t p = rdip_params_default;
    /* float: L of 1e14 nT^2 s^2 (the order of 100 intervals of the 3U), g = L m */
    static rdip_float_t ef;
    rdip_float_init(&ef);
    for (int i = 0; i < 3; i++) {
        ef.g[i] = 0.0f;
        for (int j = 0; j < 3; j++) {
            ef.l[i][j] = (float)(1e14 * L_SHAPE[i][j]);
            ef.g[i] += (float)(1e14 * L_SHAPE[i][j] * M_SOLVE[j]);
        }
    }
    ef.cnt.intervals = p.min_intervals;
    rdip_float_out_t of;
    assert_int_equal(rdip_float_estimate(&of, &ef, &p), ADCS_OK);
    const float mf[3] = {of.m_res_Am2.x, of.m_res_Am2.y, of.m_res_Am2.z};
    const float sf[3] = {of.sigma_Am2.x, of.sigma_Am2.y, of.sigma_Am2.z};
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(mf[i] - M_SOLVE[i]) < 1e-5 * fabs(M_SOLVE[i]) + 1e-9);
        const double sig = sigma_y_nNms(&p) * sqrt(l_shape_inv_ii(i) / 1e14);
        assert_true(fabs(sf[i] - sig) < 1e-4 * sig);
    }
    assert_true(of.valid); /* min_intervals in, every sigma (about 1e-4) below 2e-4 */
    ef.cnt.intervals = p.min_intervals - 1u;
    assert_int_equal(rdip_float_estimate(&of, &ef, &p), ADCS_OK);
    assert_false(of.valid);
    /* parameters out of their domain: refused before anything is solved */
    rdip_params_t bad = p;
    bad.min_intervals = 2u;
    assert_int_equal(rdip_float_estimate(&of, &ef, &bad), ADCS_E_PARAM);
    rdip_fixed_out_t ox;
    static rdip_fixed_t ex;
    rdip_fixed_init(&ex);
    ex.cnt.intervals = p.min_intervals;
    assert_int_equal(rdip_fixed_estimate(&ox, &ex, &bad), ADCS_E_PARAM);
    /* fixed: y in N m s Q32, so g = L m 2^32 1e-9; at the scale of 100 intervals and at one of
     * 1e-8 of it (L below 2^30: not shifted, the quotients scaled up by their exponent) */
    const double scales[2] = {1e14, 1e6};
    for (int s = 0; s < 2; s++) {
        rdip_fixed_init(&ex);
        for (int i = 0; i < 3; i++) {
            double g = 0.0;
            for (int j = 0; j < 3; j++) {
                ex.l[i][j] = llround(scales[s] * L_SHAPE[i][j]);
                g += scales[s] * L_SHAPE[i][j] * M_SOLVE[j] * 4.294967296;
            }
            ex.g[i] = llround(g);
        }
        ex.cnt.intervals = p.min_intervals;
        assert_int_equal(rdip_fixed_estimate(&ox, &ex, &p), ADCS_OK);
        const int32_t mx[3] = {ox.m_res_Am2.x, ox.m_res_Am2.y, ox.m_res_Am2.z};
        for (int i = 0; i < 3; i++) {
            const double sig = 1e6 * sigma_y_nNms(&p) * sqrt(l_shape_inv_ii(i) / scales[s]);
            print_message("fixed, L x %.0e: m[%d] %.7f (truth %.4f), sigma %u uA m^2 (%.0f)\n",
                          scales[s], i, mx[i] / 16777216.0, M_SOLVE[i],
                          (unsigned)ox.sigma_uAm2[i], sig);
            assert_true(fabs(mx[i] / 16777216.0 - M_SOLVE[i]) < 1e-3 * fabs(M_SOLVE[i]));
            assert_true(fabs(ox.sigma_uAm2[i] - sig) < 0.01 * sig + 1.0);
        }
        assert_true(ox.valid == (s == 0));
    }
}

static void test_fixed_torque_clipped_with_its_sign(void **state)
{
    (void)state;
    /* the gyroscopic torque at the top of the parameters' ranges (w_max 0.2 rad/s, J_ii up to
     * 4 kg m^2): J = diag(4, 2, 0.1), w = (0.14, -0.14, 0) rad/s gives w x Jw = +0.0392 N m about
     * z, clipped to +2^-6 N m (counted) */
    static rdip_fixed_t ex;
    rdip_fixed_init(&ex);
    rdip_params_t p = rdip_params_default;
    p.w_max_urad_s = 200000u;
    memset(p.j_b_q20, 0, sizeof p.j_b_q20);
    p.j_b_q20[0][0] = 4 << 20;
    p.j_b_q20[1][1] = 2 << 20;
    p.j_b_q20[2][2] = 104858;
    assert_int_equal(rdip_params_validate(&p), ADCS_OK);
    const vec3_fx_t w = {(int32_t)lround(0.14 * 268435456.0), (int32_t)lround(-0.14 * 268435456.0), 0};
    const vec3_fx_t z = {0, 0, 0}, k = {0, 0, 1 << 30};
    const int32_t b[3] = {0, 0, 0};
    assert_int_equal(rdip_fixed_step(&ex, &p, &w, b, &z, &k, 297000, 100000u, true), ADCS_OK);
    assert_int_equal(ex.cnt.steps, 1u);
    assert_int_equal(ex.cnt.saturations, 1u);
    /* 2^-6 N m [Q56] over 0.1 s [N m s, Q46]: 2^40 / 10 */
    print_message("clipped: t1 = (%lld %lld %lld) [Q46 N m s]\n", (long long)ex.t1[0],
                  (long long)ex.t1[1], (long long)ex.t1[2]);
    assert_true(ex.t1[2] > 0);
    assert_true(fabs((double)ex.t1[2] - 0x1p40 / 10.0) < 0.01 * 0x1p40 / 10.0);
}

static void test_float_rate_norm_and_numbers(void **state)
{
    (void)state;
    static rdip_float_t ef;
    rdip_float_init(&ef);
    const rdip_params_t *p = &rdip_params_default;
    const vec3_fl_t slow = {0.001f, 0.0f, 0.0f}, fast_y = {0.0f, 0.1f, 0.0f}, z = {0, 0, 0},
                    k = {0, 0, 1}, b = {20000.0f, 0.0f, 10000.0f};
    const float wo = 0.0011f;
    assert_int_equal(rdip_float_step(&ef, p, &slow, &b, &z, &k, wo, 100000u, true), ADCS_OK);
    assert_int_equal(ef.cnt.steps, 1u);
    /* 0.1 rad/s about y alone is above w_max (0.05 rad/s): not used, the window dropped */
    assert_int_equal(rdip_float_step(&ef, p, &fast_y, &b, &z, &k, wo, 100000u, true), ADCS_OK);
    assert_int_equal(ef.cnt.skipped_fast, 1u);
    assert_int_equal(ef.cnt.dropped_windows, 1u);
    assert_int_equal(rdip_float_step(&ef, p, &slow, &b, &z, &k, wo, 100000u, true), ADCS_OK);
    assert_int_equal(ef.cnt.steps, 2u);
    /* an orbit rate that is no number: the step is not used and the window is dropped */
    assert_int_equal(rdip_float_step(&ef, p, &slow, &b, &z, &k, NAN, 100000u, true), ADCS_OK);
    assert_int_equal(ef.cnt.steps, 2u);
    assert_int_equal(ef.cnt.dropped_windows, 2u);
    assert_int_equal(ef.n, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_residual_dipole_of_a_synthetic_body),
        cmocka_unit_test(test_fast_steps_and_gaps_drop_windows),
        cmocka_unit_test(test_estimate_solves_the_normal_equations),
        cmocka_unit_test(test_fixed_torque_clipped_with_its_sign),
        cmocka_unit_test(test_float_rate_norm_and_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
