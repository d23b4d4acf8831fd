/*
 * The MEKF (fsw/est, adcs/mekf.h), float and fixed point, against the double-precision
 * covariance-form reference of tests/fsw/support/ref_mekf.c and a synthetic truth:
 *   - a long run (two orbits at 10 Hz, magnetometer and sun vectors at 1 Hz, eclipse) where
 *     all three filters see the same data: float and fixed within stated bounds of the
 *     reference, all three within their own uncertainty of the truth;
 *   - one process-noise fold and one vector update against the reference's algebra;
 *   - the flags: converged in the long run; gated and diverged when the reference is wrong;
 *   - argument and parameter checks.
 * The Monte Carlo consistency check (NEES and NIS over 50 runs) is tests/fsw/test_mekf_mc.c.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/fxmath.h"
#include "adcs/mekf.h"
#include "support/figure.h"
#include "support/mekf_run.h"
#include "support/ref_math.h"

/* Two orbits on the host; a quarter of one on the ARM targets (QEMU), where the point is the
 * same fixed-point code giving the same numbers. */
#if defined(__arm__)
#define LONG_SPAN_S 1500.0
#else
#define LONG_SPAN_S 11400.0
#endif

static void test_long_run_against_the_reference(void **state)
{
    (void)state;
    /* ADCS_TARGET_SKIP_lm3s6965evb: this run's record (mekf_run_out_t) is 77 KB, more than
     * the board's 64 KiB of SRAM; it runs on mps2-an385 */
    static mekf_run_out_t o;
    const mekf_run_cfg_t c = {.seed = 7u, .span_s = LONG_SPAN_S, .dt_us = 100000u, .meas_every = 10u,
                              .sigma_mag_rad = 0.005, .sigma_sun_rad = 0.01, .rate_rad_s = 0.01,
                              .epoch_s = 20.0, .run_fixed = true, .run_float = true, .run_ref = true};
    mekf_run(&o, &c);
    double rms_fl = 0, rms_fx = 0, rms_ref = 0, nees_fl = 0, nees_fx = 0, nees_ref = 0;
    long n = 0;
    for (long e = o.epochs / 4; e < o.epochs; e++) {
        rms_fl += o.err_fl_deg[e] * o.err_fl_deg[e];
        rms_fx += o.err_fx_deg[e] * o.err_fx_deg[e];
        rms_ref += o.err_ref_deg[e] * o.err_ref_deg[e];
        nees_fl += o.nees_fl[e];
        nees_fx += o.nees_fx[e];
        nees_ref += o.nees_ref[e];
        n++;
    }
    print_message("%.0f s: rms error float %.4f fixed %.4f ref %.4f deg; mean NEES float %.2f "
                  "fixed %.2f ref %.2f; max |float-ref| %.5f |fixed-ref| %.5f |fixed-float| %.5f "
                  "deg; bias |fixed-float| %.2e rad/s; gated %ld/%ld/%ld of %ld; bad %ld; "
                  "flags %d %d; sat %u\n",
                  LONG_SPAN_S, sqrt(rms_fl / n), sqrt(rms_fx / n), sqrt(rms_ref / n), nees_fl / n, nees_fx / n,
                  nees_ref / n, o.max_fl_ref_deg, o.max_fx_ref_deg, o.max_fx_fl_deg,
                  o.max_bias_fx_fl, o.gated_fl, o.gated_fx, o.gated_ref, o.vectors, o.bad_status,
                  o.flag_fl, o.flag_fx, (unsigned)o.cnt_fx.saturations);
    assert_int_equal(o.bad_status, 0);
    /* the three filters see the same data: what separates them is their arithmetic (and the
     * reference's closed-form Phi and per-step noise against the flight's second-order Phi and
     * 1 s fold); measured 0.0002 / 0.00004 / 0.0002 deg */
    /* the README's figures (fig:mekf): float and fixed against the reference, held at their
     * size on every target (within 1.5 x the two-orbit host run's 0.000226 / 0.0000207 deg;
     * that run's values themselves are held by tests/py/test_figures.py, which reruns this) */
    figure_at_most("mekf_float_vs_ref_deg", o.max_fl_ref_deg, 0.0003);
    figure_at_most("mekf_fixed_vs_ref_deg", o.max_fx_ref_deg, 0.00003);
    figure_at_most("mekf_fixed_vs_float_deg", o.max_fx_fl_deg, 0.0003);
    figure_at_most("mekf_bias_fixed_vs_float_rad_s", o.max_bias_fx_fl, 3e-8);

    /* all three near the truth, consistent (mean NEES of 6 states near 6 in one run) */
    assert_true(sqrt(rms_fl / n) < 0.2 && sqrt(rms_fx / n) < 0.2);
    assert_true(nees_fl / n > 3.0 && nees_fl / n < 10.0);
    assert_true(nees_fx / n > 3.0 && nees_fx / n < 10.0);
    assert_true(o.gated_fx < 30 && o.gated_fl < 30);
    assert_int_equal(o.flag_fl, MEKF_CONVERGED);
    assert_int_equal(o.flag_fx, MEKF_CONVERGED);
    assert_int_equal(o.cnt_fx.saturations, 0u);
}

static double q30(int32_t v)
{
    return (double)v / 1073741824.0;
}

/* Initialise float, fixed and reference alike; propagate at a constant rate over 2.5 s (two
 * folds, one partial), then one vector update: each covariance against the reference's. */
static void test_fold_and_update_against_the_reference_algebra(void **state)
{
    (void)state;
    mekf_params_t p = mekf_params_default;
    p.q_period_us = 100000u; /* fold every step: the reference adds Q every step */
    const double q0[4] = {0.8, 0.2, -0.5, 0.26};
    const double n = sqrt(0.64 + 0.04 + 0.25 + 0.0676);
    static mekf_float_t kf;
    static mekf_fixed_t kx;
    static ref_mekf_t kr;
    mekf_float_init(&kf);
    mekf_fixed_init(&kx);
    const quat_fl_t qf = {(float)(q0[0] / n), (float)(q0[1] / n), (float)(q0[2] / n), (float)(q0[3] / n)};
    const quat_fx_t qx = {(int32_t)lround(q0[0] / n * 1073741824.0), (int32_t)lround(q0[1] / n * 1073741824.0),
                          (int32_t)lround(q0[2] / n * 1073741824.0), (int32_t)lround(q0[3] / n * 1073741824.0)};
    const vec3_fl_t b0 = {0, 0, 0};
    const vec3_fx_t bx0 = {0, 0, 0};
    assert_int_equal(mekf_float_init_attitude(&kf, &p, &qf, &b0), ADCS_OK);
    assert_int_equal(mekf_fixed_init_attitude(&kx, &p, &qx, &bx0), ADCS_OK);
    const double b0d[3] = {0, 0, 0};
    ref_mekf_init(&kr, q0, b0d, p.att0_sigma_urad * 1e-6, p.bias0_sigma_nrad_s * 1e-9,
                  p.arw_nrad_sqrt_s * 1e-9, p.rrw_prad_s_sqrt_s * 1e-12, 16.0);
    const double w[3] = {0.02, -0.05, 0.03};
    const vec3_fl_t wf = {0.02f, -0.05f, 0.03f};
    const vec3_fx_t wx = {(int32_t)lround(0.02 * 268435456.0), (int32_t)lround(-0.05 * 268435456.0),
                          (int32_t)lround(0.03 * 268435456.0)};
    for (int k = 0; k < 25; k++) {
        assert_int_equal(mekf_float_propagate(&kf, &p, &wf, 100000u), ADCS_OK);
        assert_int_equal(mekf_fixed_propagate(&kx, &p, &wx, 100000u), ADCS_OK);
        ref_mekf_propagate(&kr, w, 0.1);
    }
    /* a vector measurement 1 deg off the prediction */
    double r[3] = {0.3, -0.4, 0.866}, h[3], m[3];
    ref_rotate(h, kr.q, r);
    m[0] = h[0] + 0.0174;
    m[1] = h[1];
    m[2] = h[2];
    const double mn = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    const vec3_fl_t mf = {(float)(m[0] / mn), (float)(m[1] / mn), (float)(m[2] / mn)};
    const vec3_fl_t rf = {0.3f, -0.4f, 0.866f};
    const vec3_fx_t mx = {(int32_t)lround(m[0] / mn * 1073741824.0), (int32_t)lround(m[1] / mn * 1073741824.0),
                          (int32_t)lround(m[2] / mn * 1073741824.0)};
    const vec3_fx_t rx = {(int32_t)lround(0.3 * 1073741824.0), (int32_t)lround(-0.4 * 1073741824.0),
                          (int32_t)lround(0.866 * 1073741824.0)};
    for (int pass = 0; pass < 2; pass++) {
        double worst_fl = 0.0, worst_fx = 0.0;
        for (int i = 0; i < 6; i++) {
            for (int j = 0; j < 6; j++) {
                double pfl = 0.0, pfx = 0.0;
                for (int k = 0; k < 6; k++) {
                    pfl += (double)kf.s[i][k] * kf.s[j][k];
                    pfx += q30(kx.s[i][k]) * q30(kx.s[j][k]);
                }
                const double scale = sqrt(kr.p[i][i] * kr.p[j][j]);
                worst_fl = fmax(worst_fl, fabs(pfl - kr.p[i][j]) / scale);
                worst_fx = fmax(worst_fx, fabs(pfx - kr.p[i][j]) / scale);
            }
        }
        print_message("%s: P against the reference, largest |dP_ij| / sqrt(P_ii P_jj): float "
                      "%.2e, fixed %.2e\n", pass == 0 ? "2.5 s of propagation" : "one update",
                      worst_fl, worst_fx);
        /* second-order against closed-form Phi (th = 0.006 rad per step): 1e-5 */
        assert_true(worst_fl < 6e-5 && worst_fx < 6e-5);
        if (pass == 0) {
            assert_int_equal(mekf_float_update(&kf, &p, MEKF_MEAS_SUN, &mf, &rf, 8727u), ADCS_OK);
            assert_int_equal(mekf_fixed_update(&kx, &p, MEKF_MEAS_SUN, &mx, &rx, 8727u), ADCS_OK);
            const double rd[3] = {0.3, -0.4, 0.866}, md[3] = {m[0] / mn, m[1] / mn, m[2] / mn};
            assert_true(ref_mekf_update(&kr, md, rd, 8727e-6));
            /* the same NIS (2 dof), and the same corrected attitude */
            assert_true(fabs(kf.c.last_nis_q16 / 65536.0 - kr.last_nis) < 0.01 * kr.last_nis + 0.01);
            assert_true(fabs(kx.c.last_nis_q16 / 65536.0 - kr.last_nis) < 0.01 * kr.last_nis + 0.01);
            double e[3];
            const double qfd[4] = {kf.q_bi.q0, kf.q_bi.q1, kf.q_bi.q2, kf.q_bi.q3};
            const double qxd[4] = {q30(kx.q_bi.q0), q30(kx.q_bi.q1), q30(kx.q_bi.q2), q30(kx.q_bi.q3)};
            ref_att_error(e, kr.q, qfd);
            assert_true(sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 2e-6);
            ref_att_error(e, kr.q, qxd);
            assert_true(sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 2e-6);
        }
    }
}

/* A magnetometer whose reference is wrong by 40 deg: every vector gated, then DIVERGED. */
static void test_wrong_reference_is_gated_then_diverged(void **state)
{
    (void)state;
    const mekf_params_t *p = &mekf_params_default;
    static mekf_fixed_t kx;
    static mekf_float_t kf;
    mekf_fixed_init(&kx);
    mekf_float_init(&kf);
    const quat_fx_t qx = {1 << 30, 0, 0, 0};
    const quat_fl_t qf = {1, 0, 0, 0};
    const vec3_fx_t bx = {0, 0, 0};
    const vec3_fl_t bf = {0, 0, 0};
    assert_int_equal(mekf_fixed_init_attitude(&kx, p, &qx, &bx), ADCS_OK);
    assert_int_equal(mekf_float_init_attitude(&kf, p, &qf, &bf), ADCS_OK);
    assert_int_equal(kx.c.flag, MEKF_CONVERGING);
    /* first converge on good data: the true attitude is the identity */
    const vec3_fx_t r1 = {1 << 30, 0, 0}, r2 = {0, 1 << 30, 0};
    const vec3_fl_t f1 = {1, 0, 0}, f2 = {0, 1, 0};
    const vec3_fx_t w = {0, 0, 0};
    const vec3_fl_t wf = {0, 0, 0};
    for (int k = 0; k < 300; k++) {
        assert_int_equal(mekf_fixed_propagate(&kx, p, &w, 100000u), ADCS_OK);
        assert_int_equal(mekf_float_propagate(&kf, p, &wf, 100000u), ADCS_OK);
        assert_int_equal(mekf_fixed_update(&kx, p, MEKF_MEAS_MAG, k % 2 ? &r1 : &r2, k % 2 ? &r1 : &r2, 5000u), ADCS_OK);
        assert_int_equal(mekf_float_update(&kf, p, MEKF_MEAS_MAG, k % 2 ? &f1 : &f2, k % 2 ? &f1 : &f2, 5000u), ADCS_OK);
    }
    assert_int_equal(kx.c.flag, MEKF_CONVERGED);
    assert_int_equal(kf.c.flag, MEKF_CONVERGED);
    /* now a reference 40 deg away from what the sensor sees */
    const vec3_fx_t bad = {(int32_t)(0.766 * 1073741824.0), (int32_t)(0.643 * 1073741824.0), 0};
    const vec3_fl_t badf = {0.766f, 0.643f, 0.0f};
    uint32_t k = 0u;
    for (; k < 200u && kx.c.flag != MEKF_DIVERGED; k++) {
        assert_int_equal(mekf_fixed_update(&kx, p, MEKF_MEAS_MAG, &r1, &bad, 5000u), ADCS_E_FLAG);
        assert_int_equal(mekf_float_update(&kf, p, MEKF_MEAS_MAG, &f1, &badf, 5000u), ADCS_E_FLAG);
    }
    assert_int_equal(kx.c.flag, MEKF_DIVERGED);
    assert_int_equal(kf.c.flag, MEKF_DIVERGED);
    /* the NIS watch goes first (it sees the gated vectors), before gated_max */
    assert_true(k <= p->gated_max);
    assert_int_equal(kx.c.cnt.gated[MEKF_MEAS_MAG], k);
    /* the estimate did not move */
    assert_true(kx.q_bi.q0 > (1 << 30) - 2000);
    /* re-initialisation clears it */
    assert_int_equal(mekf_fixed_init_attitude(&kx, p, &qx, &bx), ADCS_OK);
    assert_int_equal(kx.c.flag, MEKF_CONVERGING);
    assert_int_equal(kx.c.cnt.inits, 2u);
}

static void test_arguments_and_parameters(void **state)
{
    (void)state;
    static mekf_fixed_t kx;
    static mekf_float_t kf;
    mekf_fixed_init(&kx);
    mekf_float_init(&kf);
    const mekf_params_t *p = &mekf_params_default;
    assert_int_equal(mekf_params_validate(p), ADCS_OK);
    mekf_params_t bad = *p;
    bad.bias0_sigma_nrad_s = 4000000u; /* x 256 s above 1 rad: outside the square root's format */
    assert_int_equal(mekf_params_validate(&bad), ADCS_E_PARAM);
    bad = *p;
    bad.conv_sigma_urad = bad.div_sigma_urad;
    assert_int_equal(mekf_params_validate(&bad), ADCS_E_PARAM);
    const vec3_fx_t w = {0, 0, 0}, v = {1 << 30, 0, 0}, z = {0, 0, 0};
    const vec3_fl_t wf = {0, 0, 0}, vf = {1, 0, 0}, nanv = {NAN, 0, 0};
    /* not initialised */
    assert_int_equal(mekf_fixed_propagate(&kx, p, &w, 100000u), ADCS_E_STATE);
    assert_int_equal(mekf_float_update(&kf, p, MEKF_MEAS_SUN, &vf, &vf, 1000u), ADCS_E_STATE);
    const quat_fx_t qx = {1 << 30, 0, 0, 0};
    const quat_fl_t qf = {1, 0, 0, 0}, q0 = {0, 0, 0, 0};
    assert_int_equal(mekf_float_init_attitude(&kf, p, &q0, &wf), ADCS_E_ZERO_NORM);
    assert_int_equal(mekf_fixed_init_attitude(&kx, p, &qx, &w), ADCS_OK);
    assert_int_equal(mekf_float_init_attitude(&kf, p, &qf, &wf), ADCS_OK);
    assert_int_equal(mekf_fixed_propagate(&kx, p, &w, 0u), ADCS_E_RANGE);
    assert_int_equal(mekf_fixed_propagate(&kx, p, &w, 10000001u), ADCS_E_RANGE);
    assert_int_equal(mekf_float_propagate(&kf, p, &nanv, 100000u), ADCS_E_NAN);
    assert_int_equal(mekf_fixed_propagate(0, p, &w, 100000u), ADCS_E_NULL);
    assert_int_equal(mekf_fixed_update(&kx, p, MEKF_MEAS_MAG, &z, &v, 1000u), ADCS_E_ZERO_NORM);
    assert_int_equal(mekf_fixed_update(&kx, p, MEKF_MEAS_MAG, &v, &v, 5u), ADCS_E_RANGE);
    assert_int_equal(mekf_fixed_update(&kx, p, MEKF_MEAS_N, &v, &v, 1000u), ADCS_E_PARAM);
    assert_int_equal(mekf_float_update(&kf, p, MEKF_MEAS_MAG, &nanv, &vf, 1000u), ADCS_E_NAN);
    assert_int_equal(kx.c.cnt.rejected[MEKF_MEAS_MAG], 2u);
    /* a 3.5 s gap is split into whole steps of at most 1 s */
    assert_int_equal(mekf_fixed_propagate(&kx, p, &w, 3500000u), ADCS_OK);
    assert_int_equal(kx.c.cnt.propagations, 4u);
}

/*
 * The flag's state machine (adcs/mekf.h, mekf_common_flag) at each bound of mekf_params_t:
 * DIVERGED above div_sigma, at gated_max gated vectors in a row or above nis_div (and it stays
 * so, as NONE does, until a new start); CONVERGED at conv_sigma or below with conv_updates
 * vectors and the NIS watch at nis_max or below; back to CONVERGING from CONVERGED above either.
 */
static void test_flag_state_machine(void **state)
{
    (void)state;
    const mekf_params_t *p = &mekf_params_default;
    mekf_common_t c;
    const mekf_common_t ok = {.flag = MEKF_CONVERGING, .att_sigma_max_urad = p->conv_sigma_urad,
                              .updates = p->conv_updates, .nis_ewma_q16 = p->nis_max_q16};
    c = ok;
    mekf_common_flag(&c, p);
    assert_int_equal(c.flag, MEKF_CONVERGED); /* every bound is in */
    const struct {
        uint32_t sigma, updates, nis, gated;
        mekf_flag_t from, want;
    } t[] = {
        {p->conv_sigma_urad + 1u, p->conv_updates, p->nis_max_q16, 0u, MEKF_CONVERGING, MEKF_CONVERGING},
        {p->conv_sigma_urad, p->conv_updates - 1u, p->nis_max_q16, 0u, MEKF_CONVERGING, MEKF_CONVERGING},
        {p->conv_sigma_urad, p->conv_updates, p->nis_max_q16 + 1u, 0u, MEKF_CONVERGING, MEKF_CONVERGING},
        {p->div_sigma_urad, 0u, p->nis_div_q16, p->gated_max - 1u, MEKF_CONVERGING, MEKF_CONVERGING},
        {p->div_sigma_urad + 1u, 0u, 0u, 0u, MEKF_CONVERGING, MEKF_DIVERGED},
        {0u, 0u, 0u, p->gated_max, MEKF_CONVERGING, MEKF_DIVERGED},
        {0u, 0u, p->nis_div_q16 + 1u, 0u, MEKF_CONVERGED, MEKF_DIVERGED},
        {p->conv_sigma_urad + 1u, p->conv_updates, 0u, 0u, MEKF_CONVERGED, MEKF_CONVERGING},
        {0u, 0u, p->nis_max_q16 + 1u, 0u, MEKF_CONVERGED, MEKF_CONVERGING},
        {p->conv_sigma_urad, 0u, p->nis_max_q16, 0u, MEKF_CONVERGED, MEKF_CONVERGED}, /* kept */
        {0u, p->conv_updates, 0u, 0u, MEKF_DIVERGED, MEKF_DIVERGED},
        {0u, p->conv_updates, 0u, 0u, MEKF_NONE, MEKF_NONE},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        c = ok;
        c.att_sigma_max_urad = t[i].sigma;
        c.updates = t[i].updates;
        c.nis_ewma_q16 = t[i].nis;
        c.gated_run = t[i].gated;
        c.flag = t[i].from;
        mekf_common_flag(&c, p);
        print_message("flag case %zu: %d -> %d\n", i, (int)t[i].from, (int)c.flag);
        assert_int_equal(c.flag, t[i].want);
    }
    /* the NIS watch (mekf_common_vector): an EWMA over 2^nis_shift vectors of each NIS clipped
     * at 2 nis_div, so one outlier moves it by at most 2 nis_div / 2^shift, and a run of NIS
     * above nis_div diverges the filter, gated or not */
    mekf_common_reset(&c);
    const uint32_t w0 = c.nis_ewma_q16;
    mekf_common_vector(&c, p, MEKF_MEAS_SUN, UINT32_MAX, false);
    assert_int_equal(c.nis_ewma_q16, w0 + ((2u * p->nis_div_q16 - w0) >> p->nis_shift));
    assert_int_equal(c.gated_run, 1u);
    assert_int_equal(c.cnt.gated[MEKF_MEAS_SUN], 1u);
    mekf_common_reset(&c);
    uint32_t k = 0u;
    for (; k < 200u && c.flag != MEKF_DIVERGED; k++) {
        mekf_common_vector(&c, p, MEKF_MEAS_MAG, 3u * p->nis_div_q16, true);
    }
    print_message("NIS 3 nis_div, applied: DIVERGED after %u vectors\n", (unsigned)k);
    assert_int_equal(c.flag, MEKF_DIVERGED);
    assert_true(c.nis_ewma_q16 > p->nis_div_q16 && c.nis_ewma_q16 <= 2u * p->nis_div_q16);
    assert_true(k > 10u && k < 100u); /* an EWMA over 32, not one vector (21 measured) */

    /* a reset keeps the counters, counts the start and starts CONVERGING at the NIS's mean */
    c = ok;
    c.cnt.inits = 4u;
    c.cnt.applied[MEKF_MEAS_MAG] = 9u;
    c.updates = 7u;
    mekf_common_reset(&c);
    assert_int_equal(c.cnt.inits, 5u);
    assert_int_equal(c.cnt.applied[MEKF_MEAS_MAG], 9u);
    assert_int_equal(c.updates, 0u);
    assert_int_equal(c.flag, MEKF_CONVERGING);
    assert_int_equal(c.nis_ewma_q16, 2u * 65536u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_long_run_against_the_reference),
        cmocka_unit_test(test_fold_and_update_against_the_reference_algebra),
        cmocka_unit_test(test_wrong_reference_is_gated_then_diverged),
        cmocka_unit_test(test_arguments_and_parameters),
        cmocka_unit_test(test_flag_state_machine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
