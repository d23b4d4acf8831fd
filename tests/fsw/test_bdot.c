/*
 * B-dot laws (fsw/ctrl/bdot_num.c): hand-computed cases, a double-precision reference, the
 * energy-rate sign over random states, float vs fixed agreement, parameter validation.
 * No files, no clock: runs on the emulated Cortex-M3 too.
 *
 * Tolerances: float vs double 1e-6 A m^2 + 1e-5 relative (single precision: the field's ulp
 * is 4e-3 nT at 40,000 nT, and the low-pass loses digits when dB/dt changes sign);
 * fixed vs double 2e-5 A m^2 + 1e-4 relative (dB/dt LSB 2.4e-4 nT/s against the 1e3..1e4 nT/s
 * of a tumble, gain factor in Q32, dipole LSB 6e-8 A m^2).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/bdot.h"
#include "adcs/qformat.h"

#define PI 3.14159265358979323846 /* M_PI is not in strict C11 (the target build) */

/* Component i of a vec3 (tests index axes in loops). */
#define AX(v, i) (*((i) == 0 ? &(v).x : (i) == 1 ? &(v).y : &(v).z))

/* The laws on arrays, through the vec3 API. */
static adcs_status_t fstep(bdot_float_state_t *s, const bdot_float_params_t *p, const float b[3],
                           int64_t t, const float w[3], float m[3])
{
    vec3_fl_t bv = {b[0], b[1], b[2]}, wv = {0, 0, 0}, mv = {9, 9, 9};
    if (w != NULL) {
        wv = (vec3_fl_t){w[0], w[1], w[2]};
    }
    adcs_status_t st = bdot_float_step(s, p, &bv, t, w != NULL ? &wv : NULL, &mv);
    m[0] = mv.x;
    m[1] = mv.y;
    m[2] = mv.z;
    return st;
}

static adcs_status_t xstep(bdot_fixed_state_t *s, const bdot_fixed_params_t *p, const int32_t b[3],
                           int64_t t, const int32_t w[3], int32_t m[3])
{
    vec3_fx_t bv = {b[0], b[1], b[2]}, wv = {0, 0, 0}, mv = {9, 9, 9};
    if (w != NULL) {
        wv = (vec3_fx_t){w[0], w[1], w[2]};
    }
    adcs_status_t st = bdot_fixed_step(s, p, &bv, t, w != NULL ? &wv : NULL, &mv);
    m[0] = mv.x;
    m[1] = mv.y;
    m[2] = mv.z;
    return st;
}

static int32_t q(double x, unsigned frac)
{
    return (int32_t)llround(x * (double)((int64_t)1 << frac));
}

static double dq(int32_t v, unsigned frac)
{
    return (double)v / (double)((int64_t)1 << frac);
}

/* |a - b| <= tol in double, printing both on failure (cmocka's float assert works in float). */
#define assert_near(a, b, tol) assert_near_at((double)(a), (double)(b), (double)(tol), __FILE__, __LINE__)
static void assert_near_at(double a, double b, double tol, const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s:%d: %.9g vs %.9g, |diff| %.3g > %.3g\n", file, line, a, b, fabs(a - b), tol);
        fail();
    }
}

static uint64_t lcg_state = 12345u;
static double urand(double lo, double hi)
{
    lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(lcg_state >> 11) / 9007199254740992.0;
}

static bdot_float_params_t fparams(void)
{
    bdot_float_params_t p = {
        .law = BDOT_LAW_DERIV,
        .sat = CTRL_SAT_PER_AXIS,
        .k_Nms = 1e-4f,
        .tau_s = 0.0f,
        .m_max_Am2 = {0.2f, 0.2f, 0.2f},
        .b_min_nT = 1000.0f,
        .deadband_nT_s = 5.0f,
        .dt_max_us = 5000000u,
    };
    return p;
}

static bdot_fixed_params_t xparams(const bdot_float_params_t *f)
{
    bdot_fixed_params_t p = {
        .law = f->law,
        .sat = f->sat,
        .k_nNms = (uint32_t)llround((double)f->k_Nms * 1e9),
        .tau_us = (uint32_t)llround((double)f->tau_s * 1e6),
        .b_min_nT = (int32_t)f->b_min_nT,
        .deadband_nT_s = q(f->deadband_nT_s, FX_FIELD_RATE_FRAC),
        .dt_max_us = f->dt_max_us,
    };
    for (int i = 0; i < 3; i++) {
        AX(p.m_max_Am2, i) = q(AX(f->m_max_Am2, i), FX_DIPOLE_FRAC);
    }
    return p;
}

static void test_hand_derivative(void **st)
{
    (void)st;
    bdot_float_params_t p = fparams();
    bdot_fixed_params_t px = xparams(&p);
    bdot_float_state_t s;
    bdot_fixed_state_t sx;
    bdot_float_init(&s);
    bdot_fixed_init(&sx);
    float b0[3] = {20000.0f, 0.0f, 0.0f};
    float b1[3] = {20010.0f, -5.0f, 3.0f};
    int32_t b0x[3], b1x[3], mx[3];
    for (int i = 0; i < 3; i++) {
        b0x[i] = q(b0[i], FX_FIELD_FRAC);
        b1x[i] = q(b1[i], FX_FIELD_FRAC);
    }
    float m[3];
    assert_int_equal(fstep(&s, &p, b0, 1000000, NULL, m), ADCS_E_STALE);
    assert_true(m[0] == 0.0f && m[1] == 0.0f && m[2] == 0.0f);
    assert_int_equal(xstep(&sx, &px, b0x, 1000000, NULL, mx), ADCS_E_STALE);
    assert_true(mx[0] == 0 && mx[1] == 0 && mx[2] == 0);
    assert_int_equal(fstep(&s, &p, b1, 1500000, NULL, m), ADCS_OK);
    assert_int_equal(xstep(&sx, &px, b1x, 1500000, NULL, mx), ADCS_OK);
    /* dB/dt = (20, -10, 6) nT/s over 0.5 s; |B|^2 = 20010^2 + 25 + 9 nT^2;
     * m = -k 1e9 dB/dt / |B|^2 = -1e5 (20, -10, 6) / 400400134. */
    const double b2 = 20010.0 * 20010.0 + 25.0 + 9.0;
    const double want[3] = {-1e5 * 20.0 / b2, 1e5 * 10.0 / b2, -1e5 * 6.0 / b2};
    assert_near(AX(s.dbdt_nT_s, 0), 20.0, 1e-3);
    assert_near(AX(s.dbdt_nT_s, 1), -10.0, 1e-3);
    assert_near(AX(s.dbdt_nT_s, 2), 6.0, 1e-3);
    assert_int_equal(AX(sx.dbdt_nT_s, 0), 20 << 12);
    assert_int_equal(AX(sx.dbdt_nT_s, 1), -10 * 4096);
    assert_int_equal(AX(sx.dbdt_nT_s, 2), 6 << 12);
    for (int i = 0; i < 3; i++) {
        assert_near(m[i], want[i], 1e-5 * fabs(want[i]) + 1e-9);
        assert_near(dq(mx[i], FX_DIPOLE_FRAC), want[i], 2e-7);
    }
    assert_int_equal(bdot_float_dbdt_norm_nT_s(&s), 23u); /* |(20,-10,6)| = 23.15 */
    assert_int_equal(bdot_fixed_dbdt_norm_nT_s(&sx), 23u);
}

static void test_filter_step_response(void **st)
{
    (void)st;
    /* tau = 1.5 s, dt = 0.5 s: a = dt/(tau + dt) = 0.25. dB/dt 100 nT/s for two steps (seeds the
     * filter), then 500 nT/s: y = 100 + 0.25 (500 - 100) = 200, then 200 + 0.25 * 300 = 275. */
    bdot_float_params_t p = fparams();
    p.tau_s = 1.5f;
    bdot_fixed_params_t px = xparams(&p);
    bdot_float_state_t s;
    bdot_fixed_state_t sx;
    bdot_float_init(&s);
    bdot_fixed_init(&sx);
    double bx = 30000.0;
    const double rate[5] = {0.0, 100.0, 100.0, 500.0, 500.0};
    const double want[5] = {0.0, 100.0, 100.0, 200.0, 275.0};
    for (int k = 0; k < 5; k++) {
        bx += rate[k] * 0.5;
        float b[3] = {(float)bx, 1000.0f, -2000.0f};
        int32_t bq[3] = {q(bx, 12), q(1000.0, 12), q(-2000.0, 12)};
        float m[3];
        int32_t mx[3];
        int64_t t = 2000000 + 500000 * (int64_t)k;
        adcs_status_t a = fstep(&s, &p, b, t, NULL, m);
        adcs_status_t ax = xstep(&sx, &px, bq, t, NULL, mx);
        if (k == 0) {
            assert_int_equal(a, ADCS_E_STALE);
            assert_int_equal(ax, ADCS_E_STALE);
            continue;
        }
        assert_int_equal(a, ADCS_OK);
        assert_int_equal(ax, ADCS_OK);
        assert_near(AX(s.dbdt_nT_s, 0), want[k], 0.02);
        assert_near(dq(AX(sx.dbdt_nT_s, 0), 12), want[k], 1e-3);
        assert_near(AX(s.dbdt_nT_s, 1), 0.0, 1e-3);
        assert_int_equal(AX(sx.dbdt_nT_s, 2), 0);
    }
}

static void test_gap_and_time_faults_restart(void **st)
{
    (void)st;
    bdot_float_params_t p = fparams();
    bdot_fixed_params_t px = xparams(&p);
    bdot_float_state_t s;
    bdot_fixed_state_t sx;
    bdot_float_init(&s);
    bdot_fixed_init(&sx);
    float b[3] = {20000.0f, 0.0f, 0.0f}, m[3];
    int32_t bq[3] = {q(20000.0, 12), 0, 0}, mx[3];
    const int64_t t[5] = {0, 1000000, 7000000 /* gap 6 s > 5 s */, 8000000, 8000000 /* same */};
    const adcs_status_t want[5] = {ADCS_E_STALE, ADCS_OK, ADCS_E_STALE, ADCS_OK, ADCS_E_STALE};
    for (int k = 0; k < 5; k++) {
        b[0] += 10.0f;
        bq[0] += 10 << 12;
        assert_int_equal(fstep(&s, &p, b, t[k], NULL, m), want[k]);
        assert_int_equal(xstep(&sx, &px, bq, t[k], NULL, mx), want[k]);
    }
    assert_int_equal(s.resets, 2u);
    assert_int_equal(sx.resets, 2u);
    /* 1 us after the last sample is a derivative, not a gap (time moved forward) */
    b[0] += 0.001f;
    bq[0] += 4;
    assert_int_not_equal(fstep(&s, &p, b, 8000001, NULL, m), ADCS_E_STALE);
    assert_int_not_equal(xstep(&sx, &px, bq, 8000001, NULL, mx), ADCS_E_STALE);
    assert_int_equal(s.resets, 2u);
    assert_int_equal(sx.resets, 2u);
    bdot_float_reset(&s);
    bdot_fixed_reset(&sx);
    assert_int_equal(fstep(&s, &p, b, 9000000, NULL, m), ADCS_E_STALE);
    assert_int_equal(xstep(&sx, &px, bq, 9000000, NULL, mx), ADCS_E_STALE);
    /* Weak field: no command. */
    float weak[3] = {500.0f, 0.0f, 0.0f};
    int32_t weakq[3] = {q(500.0, 12), 0, 0};
    assert_int_equal(fstep(&s, &p, weak, 10000000, NULL, m), ADCS_E_RANGE);
    assert_int_equal(xstep(&sx, &px, weakq, 10000000, NULL, mx), ADCS_E_RANGE);
    assert_true(m[0] == 0.0f && mx[0] == 0);
    float nan3[3] = {NAN, 0.0f, 0.0f};
    assert_int_equal(fstep(&s, &p, nan3, 11000000, NULL, m), ADCS_E_NAN);
}

static void test_saturation_modes(void **st)
{
    (void)st;
    /* A large rate so that the unsaturated dipole is (-0.5, 0.25, -0.1) A m^2 x scale. */
    for (int mode = 0; mode < 2; mode++) {
        bdot_float_params_t p = fparams();
        p.sat = (ctrl_sat_t)mode;
        AX(p.m_max_Am2, 1) = 0.1f;
        bdot_fixed_params_t px = xparams(&p);
        bdot_float_state_t s;
        bdot_fixed_state_t sx;
        bdot_float_init(&s);
        bdot_fixed_init(&sx);
        /* |B| = 25000 nT; dB/dt d gives m = -1e5 d / 6.25e8 = -1.6e-4 d; d = (3125, -1562.5, 625)
         * -> m = (-0.5, 0.25, -0.1). */
        const double d[3] = {3125.0, -1562.5, 625.0};
        float b0[3] = {25000.0f, 0.0f, 0.0f}, b1[3], m[3];
        int32_t b0q[3], b1q[3], mx[3];
        for (int i = 0; i < 3; i++) {
            b1[i] = b0[i] + (float)(d[i] * 1e-3); /* 1 ms apart */
            b0q[i] = q(b0[i], 12);
            b1q[i] = q(b1[i], 12);
        }
        assert_int_equal(fstep(&s, &p, b0, 0, NULL, m), ADCS_E_STALE);
        assert_int_equal(xstep(&sx, &px, b0q, 0, NULL, mx), ADCS_E_STALE);
        assert_int_equal(fstep(&s, &p, b1, 1000, NULL, m), ADCS_E_SATURATED);
        assert_int_equal(xstep(&sx, &px, b1q, 1000, NULL, mx), ADCS_E_SATURATED);
        assert_int_equal(s.saturations, 1u);
        double raw[3];
        double b2 = 0.0;
        for (int i = 0; i < 3; i++) {
            b2 += (double)b1[i] * b1[i];
        }
        for (int i = 0; i < 3; i++) {
            raw[i] = -1e5 * (double)AX(s.dbdt_nT_s, i) / b2;
        }
        if (mode == CTRL_SAT_PER_AXIS) {
            const double want[3] = {-0.2, 0.1, raw[2]};
            for (int i = 0; i < 3; i++) {
                assert_near(m[i], want[i], 1e-6);
                assert_near(dq(mx[i], 24), want[i], 2e-3 * fabs(want[i]) + 1e-6);
            }
        } else {
            /* Direction kept: the limiting axis is y (0.25 -> 0.1: factor 0.4, x -> -0.2). */
            double f = 0.1 / fabs(raw[1]);
            for (int i = 0; i < 3; i++) {
                assert_near(m[i], f * raw[i], 1e-6);
                assert_near(dq(mx[i], 24), f * raw[i], 2e-3 * fabs(f * raw[i]) + 1e-6);
            }
            assert_true(fabs(m[1]) <= 0.1f && fabs(dq(mx[1], 24)) <= 0.1);
        }
    }
}

static void test_bang_bang(void **st)
{
    (void)st;
    bdot_float_params_t p = fparams();
    p.law = BDOT_LAW_BANG;
    p.deadband_nT_s = 50.0f;
    AX(p.m_max_Am2, 2) = 0.15f;
    bdot_fixed_params_t px = xparams(&p);
    bdot_float_state_t s;
    bdot_fixed_state_t sx;
    bdot_float_init(&s);
    bdot_fixed_init(&sx);
    /* dB/dt = (+300, -30, -200) nT/s -> m = (-0.2, 0 (deadband), +0.15). */
    float b0[3] = {10000.0f, 20000.0f, -30000.0f};
    float b1[3] = {10300.0f, 19970.0f, -30200.0f};
    int32_t b0q[3], b1q[3], mx[3];
    for (int i = 0; i < 3; i++) {
        b0q[i] = q(b0[i], 12);
        b1q[i] = q(b1[i], 12);
    }
    float m[3];
    fstep(&s, &p, b0, 0, NULL, m);
    xstep(&sx, &px, b0q, 0, NULL, mx);
    assert_int_equal(fstep(&s, &p, b1, 1000000, NULL, m), ADCS_OK);
    assert_int_equal(xstep(&sx, &px, b1q, 1000000, NULL, mx), ADCS_OK);
    assert_near(m[0], -0.2, 1e-7);
    assert_near(m[1], 0.0, 0.0);
    assert_near(m[2], 0.15, 1e-7);
    assert_int_equal(mx[0], -AX(px.m_max_Am2, 0));
    assert_int_equal(mx[1], 0);
    assert_int_equal(mx[2], AX(px.m_max_Am2, 2));
}

static void test_bcross_hand(void **st)
{
    (void)st;
    bdot_float_params_t p = fparams();
    p.law = BDOT_LAW_BCROSS;
    bdot_fixed_params_t px = xparams(&p);
    bdot_float_state_t s;
    bdot_fixed_state_t sx;
    bdot_float_init(&s);
    bdot_fixed_init(&sx);
    /* W = (0, 0, 0.1) rad/s, B = (30000, 0, 0) nT: W x B = (0, 3000, 0);
     * m = k 1e9 (W x B) / |B|^2 = 1e5 * 3000 / 9e8 = 0.3333 -> clipped to 0.2 per axis. */
    float w[3] = {0.0f, 0.0f, 0.1f}, b[3] = {30000.0f, 0.0f, 0.0f}, m[3];
    int32_t wq[3] = {0, 0, q(0.1, 28)}, bq[3] = {q(30000.0, 12), 0, 0}, mx[3];
    assert_int_equal(fstep(&s, &p, b, 0, w, m), ADCS_E_SATURATED);
    assert_int_equal(xstep(&sx, &px, bq, 0, wq, mx), ADCS_E_SATURATED);
    assert_near(m[1], 0.2, 1e-7);
    assert_int_equal(mx[1], AX(px.m_max_Am2, 1));
    AX(p.m_max_Am2, 1) = 1.0f;
    px = xparams(&p);
    assert_int_equal(fstep(&s, &p, b, 1, w, m), ADCS_OK);
    assert_int_equal(xstep(&sx, &px, bq, 1, wq, mx), ADCS_OK);
    assert_near(m[0], 0.0, 1e-9);
    assert_near(m[1], 1.0 / 3.0, 1e-6);
    assert_near(m[2], 0.0, 1e-9);
    assert_near(dq(mx[1], 24), 1.0 / 3.0, 1e-6);
    assert_int_equal(fstep(&s, &p, b, 2, NULL, m), ADCS_E_NULL);
}

static void test_gain_ag(void **st)
{
    (void)st;
    /* n = 1.1e-3 rad/s, J_min = 0.002 kg m^2: xi = 0 -> k = 2 n J = 4.4e-6 N m s; xi = pi/2 ->
     * 8.8e-6; xi = 30 deg -> 2 n (1.5) J = 6.6e-6; xi = 97.4 deg (SSO) -> 2 n (1 + 0.99167) J. */
    const double xi[4] = {0.0, PI / 2.0, PI / 6.0, 97.4 * PI / 180.0};
    const double want[4] = {4.4e-6, 8.8e-6, 6.6e-6, 4.4e-6 * (1.0 + sin(97.4 * PI / 180.0))};
    for (int i = 0; i < 4; i++) {
        float k;
        uint32_t kx;
        assert_int_equal(bdot_float_gain_ag(1.1e-3f, (float)xi[i], 0.002f, &k), ADCS_OK);
        assert_near(k, want[i], 1e-6 * want[i] * 10.0);
        assert_int_equal(bdot_fixed_gain_ag(q(1.1e-3, 28), q(xi[i], 28), q(0.002, 20), &kx), ADCS_OK);
        /* Inputs quantised: J_min to 7e-5 relative (0.002 kg m^2 = 2097.15 LSB), k to 1 nN m s. */
        assert_near((double)kx * 1e-9, want[i], 2e-4 * want[i]);
    }
    float k;
    uint32_t kx;
    assert_int_equal(bdot_float_gain_ag(0.0f, 0.0f, 0.002f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(1e-3f, -0.1f, 0.002f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(1e-3f, 0.1f, 0.0f, &k), ADCS_E_RANGE);
    assert_int_equal(bdot_float_gain_ag(1e-3f, 0.1f, 0.002f, NULL), ADCS_E_NULL);
    assert_int_equal(bdot_fixed_gain_ag(0, 0, q(0.002, 20), &kx), ADCS_E_RANGE);
    assert_int_equal(bdot_fixed_gain_ag(q(1e-3, 28), q(-0.1, 28), q(0.002, 20), &kx), ADCS_E_RANGE);
    assert_int_equal(bdot_fixed_gain_ag(q(1e-3, 28), q(0.1, 28), 0, &kx), ADCS_E_RANGE);
    /* 2 * 0.01 * 2 * 2000 = 80 N m s > 2^30 nN m s: saturates. */
    assert_int_equal(bdot_fixed_gain_ag(q(0.01, 28), q(PI / 2, 28), q(2000.0, 20), &kx), ADCS_E_SATURATED);
    assert_int_equal(kx, 1u << 30);
}

/* Random sequences: float and fixed against a double reference of the same law; and the
 * kinetic-energy rate of the (B-cross) command W . (m x B) <= 0. */
static void test_random_vs_double(void **st)
{
    (void)st;
    double worst_f = 0.0, worst_x = 0.0;
    for (int trial = 0; trial < 300; trial++) {
        bdot_float_params_t p = fparams();
        p.law = (trial % 3 == 2) ? BDOT_LAW_BCROSS : BDOT_LAW_DERIV;
        p.sat = (trial % 2) ? CTRL_SAT_SCALE : CTRL_SAT_PER_AXIS;
        p.k_Nms = (float)urand(1e-6, 1e-4);
        p.tau_s = (float)urand(0.0, 3.0);
        bdot_fixed_params_t px = xparams(&p);
        bdot_float_state_t s;
        bdot_fixed_state_t sx;
        bdot_float_init(&s);
        bdot_fixed_init(&sx);
        double y[3] = {0, 0, 0}, bprev[3] = {0, 0, 0};
        int64_t t = 0;
        double b[3];
        for (int i = 0; i < 3; i++) {
            b[i] = urand(-40000.0, 40000.0);
        }
        double w[3] = {urand(-0.3, 0.3), urand(-0.3, 0.3), urand(-0.3, 0.3)};
        for (int k = 0; k < 8; k++) {
            int64_t dt = (int64_t)urand(1e5, 1.5e6);
            t += dt;
            for (int i = 0; i < 3; i++) {
                b[i] += urand(-3000.0, 3000.0) * (double)dt * 1e-6;
            }
            float bf[3] = {(float)b[0], (float)b[1], (float)b[2]};
            int32_t bq[3] = {q(bf[0], 12), q(bf[1], 12), q(bf[2], 12)};
            float wf[3] = {(float)w[0], (float)w[1], (float)w[2]};
            int32_t wq[3] = {q(wf[0], 28), q(wf[1], 28), q(wf[2], 28)};
            float m[3];
            int32_t mx[3];
            adcs_status_t a = fstep(&s, &p, bf, t, wf, m);
            adcs_status_t ax = xstep(&sx, &px, bq, t, wq, mx);
            /* Reference: the same law in double on the float inputs. */
            double bd[3] = {bf[0], bf[1], bf[2]};
            double b2 = bd[0] * bd[0] + bd[1] * bd[1] + bd[2] * bd[2];
            double ref[3];
            bool ref_ok = true;
            if (p.law == BDOT_LAW_DERIV) {
                if (k == 0) {
                    ref_ok = false;
                } else {
                    double dts = (double)dt * 1e-6, aa = dts / ((double)p.tau_s + dts);
                    for (int i = 0; i < 3; i++) {
                        double d = (bd[i] - bprev[i]) / dts;
                        y[i] = (k == 1) ? d : y[i] + aa * (d - y[i]);
                        ref[i] = -(double)p.k_Nms * 1e9 * y[i] / b2;
                    }
                }
            } else {
                double c[3] = {w[1] * bd[2] - w[2] * bd[1], w[2] * bd[0] - w[0] * bd[2],
                               w[0] * bd[1] - w[1] * bd[0]};
                for (int i = 0; i < 3; i++) {
                    ref[i] = (double)p.k_Nms * 1e9 * c[i] / b2;
                }
            }
            for (int i = 0; i < 3; i++) {
                bprev[i] = bd[i];
            }
            if (!ref_ok) {
                assert_int_equal(a, ADCS_E_STALE);
                assert_int_equal(ax, ADCS_E_STALE);
                continue;
            }
            /* Saturate the reference the same way. */
            double f = 1.0;
            bool sat = false;
            for (int i = 0; i < 3; i++) {
                double lim = (double)AX(p.m_max_Am2, i);
                if (fabs(ref[i]) > lim) {
                    sat = true;
                    if (p.sat == CTRL_SAT_PER_AXIS) {
                        ref[i] = ref[i] > 0 ? lim : -lim;
                    } else if (lim / fabs(ref[i]) < f) {
                        f = lim / fabs(ref[i]);
                    }
                }
            }
            if (p.sat == CTRL_SAT_SCALE) {
                for (int i = 0; i < 3; i++) {
                    ref[i] *= f;
                }
            }
            assert_int_equal(a, sat ? ADCS_E_SATURATED : ADCS_OK);
            for (int i = 0; i < 3; i++) {
                double ef = fabs((double)m[i] - ref[i]);
                double ex = fabs(dq(mx[i], 24) - ref[i]);
                worst_f = fmax(worst_f, ef / (1e-6 + fabs(ref[i])));
                worst_x = fmax(worst_x, ex / (2e-5 + fabs(ref[i])));
                assert_near(m[i], ref[i], 1e-5 * fabs(ref[i]) + 1e-6);
                assert_near(dq(mx[i], 24), ref[i], 2e-5 + 1e-4 * fabs(ref[i]));
            }
            if (p.law == BDOT_LAW_BCROSS) {
                /* W . (m x B) = m . (B x W) <= 0 for both builds. */
                double bxw[3] = {bd[1] * w[2] - bd[2] * w[1], bd[2] * w[0] - bd[0] * w[2],
                                 bd[0] * w[1] - bd[1] * w[0]};
                double pf = 0.0, px_ = 0.0;
                for (int i = 0; i < 3; i++) {
                    pf += (double)m[i] * bxw[i];
                    px_ += dq(mx[i], 24) * bxw[i];
                }
                assert_true(pf <= 1e-9);
                assert_true(px_ <= 1e-9);
            }
        }
    }
    print_message("bdot random: worst float err/(1e-6+|m|) %.3g, worst fixed err/(2e-5+|m|) %.3g\n",
                  worst_f, worst_x);
}

static void test_validation(void **st)
{
    (void)st;
    bdot_float_params_t g = fparams();
    bdot_fixed_params_t gx = xparams(&g);
    assert_int_equal(bdot_float_params_validate(&g), ADCS_OK);
    assert_int_equal(bdot_fixed_params_validate(&gx), ADCS_OK);
    assert_int_equal(bdot_float_params_validate(NULL), ADCS_E_NULL);
    assert_int_equal(bdot_fixed_params_validate(NULL), ADCS_E_NULL);
    for (int f = 0; f < 10; f++) {
        bdot_float_params_t p = g;
        bdot_fixed_params_t px = gx;
        switch (f) {
        case 0: p.law = (bdot_law_t)3; px.law = (bdot_law_t)3; break;
        case 1: p.sat = (ctrl_sat_t)2; px.sat = (ctrl_sat_t)2; break;
        case 2: p.k_Nms = -1e-6f; px.k_nNms = (1u << 30) + 1u; break;
        case 3: p.tau_s = 101.0f; px.tau_us = 100000001u; break;
        case 4: AX(p.m_max_Am2, 0) = 0.0f; AX(px.m_max_Am2, 0) = 0; break;
        case 5: AX(p.m_max_Am2, 2) = 101.0f; AX(px.m_max_Am2, 2) = -5; break;
        case 6: p.b_min_nT = 50.0f; px.b_min_nT = 20001; break;
        case 7: p.deadband_nT_s = -1.0f; px.deadband_nT_s = -1; break;
        case 8: p.dt_max_us = 999u; px.dt_max_us = 60000001u; break;
        default: p.k_Nms = NAN; AX(px.m_max_Am2, 1) = INT32_MAX; break;
        }
        assert_int_equal(bdot_float_params_validate(&p), ADCS_E_PARAM);
        assert_int_equal(bdot_fixed_params_validate(&px), ADCS_E_PARAM);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_derivative),
        cmocka_unit_test(test_filter_step_response),
        cmocka_unit_test(test_gap_and_time_faults_restart),
        cmocka_unit_test(test_saturation_modes),
        cmocka_unit_test(test_bang_bang),
        cmocka_unit_test(test_bcross_hand),
        cmocka_unit_test(test_gain_ag),
        cmocka_unit_test(test_random_vs_double),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
