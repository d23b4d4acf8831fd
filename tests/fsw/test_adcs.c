/*
 * The ADCS application (fsw/adcs): the onboard orbit (orb.c, orb_num.c) against
 * closed forms in double, the attitude knowledge (know*.c) against the closed-form rotation at
 * a constant rate with outages, its bias estimate, and the application behind the flight core's
 * hook fed with frames: mode sequence, mode command, fallbacks counted in the core's
 * transitions. No files, no clock.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_app.h"
#include "adcs/adcs_icd.h"
#include "adcs/consts.h"
#include "adcs/drv.h"
#include "adcs/know.h"
#include "adcs/orb.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846 /* newlib in strict C11 does not define it */
#endif
#define MU ADCS_MU_EARTH_M3_S2
#define Q28 268435456.0
#define Q30 1073741824.0

static orb_uplink_t uplink(double a, double e, double i, double raan, double argp, double m,
                           uint8_t j2)
{
    const double n = sqrt(MU / (a * a * a));
    orb_uplink_t u = {
        .a_m = (int32_t)llround(a), .n_rev_day_q32 = (uint64_t)llround(n * 86400.0 / (2 * M_PI) * 4294967296.0),
        .e_q30 = (int32_t)llround(e * Q30), .i_q28 = (int32_t)llround(i * Q28),
        .raan_q28 = (int32_t)llround(raan * Q28), .argp_q28 = (int32_t)llround(argp * Q28),
        .m_q28 = (int32_t)llround(m * Q28), .t_epoch_us = 0, .era0_q28 = (int32_t)llround(0.5 * Q28),
        .j2 = j2, .year0_q20 = (int32_t)(2026.25 * 1048576.0),
    };
    return u;
}

static void test_orb_validate(void **state)
{
    (void)state;
    const orb_uplink_t good = uplink(6878137.0, 0.001, 1.7, 0.5, 0.1, 0.2, 1u);
    assert_int_equal(orb_uplink_validate(&good), ADCS_OK);
    assert_int_equal(orb_uplink_validate(NULL), ADCS_E_NULL);
    orb_uplink_t u = good;
    u.a_m = 6000000;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u = good;
    u.n_rev_day_q32 = good.n_rev_day_q32 * 102 / 100; /* 2 % off Kepler's third law */
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u.n_rev_day_q32 = good.n_rev_day_q32 * 1002 / 1000; /* 0.2 %: accepted */
    assert_int_equal(orb_uplink_validate(&u), ADCS_OK);
    u = good;
    u.e_q30 = (int32_t)(0.2 * Q30);
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u = good;
    u.i_q28 = -1;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u = good;
    u.j2 = 2u;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    u = good;
    u.year0_q20 = 1800 << 20;
    assert_int_equal(orb_uplink_validate(&u), ADCS_E_PARAM);
    orb_fixed_t of;
    assert_int_equal(orb_fixed_init(&of, &u), ADCS_E_PARAM);
}

/* Circular two-body orbit: position, LVLH and w_o against the closed form over two days
 * (the phases carry no state: any t is exact to the rate's LSB). */
static void test_orb_circular_closed_form(void **state)
{
    (void)state;
    const double a = 6878137.0, inc = 1.7, raan = 0.5, u0 = 0.3;
    const orb_uplink_t up = uplink(a, 0.0, inc, raan, 0.0, u0, 0u);
    orb_fixed_t of;
    orb_float_t ol;
    assert_int_equal(orb_fixed_init(&of, &up), ADCS_OK);
    assert_int_equal(orb_float_init(&ol, &up), ADCS_OK);
    const double n = (double)up.n_rev_day_q32 / 4294967296.0 * 2 * M_PI / 86400.0;
    const uint64_t ts[] = {0u, 1000000u, 1234567891u, 86400000000u, 172800000000u};
    for (size_t k = 0; k < sizeof(ts) / sizeof(ts[0]); k++) {
        const double t = (double)ts[k] * 1e-6, uu = u0 + n * t;
        const double r[3] = {cos(raan) * cos(uu) - sin(raan) * sin(uu) * cos(inc),
                             sin(raan) * cos(uu) + cos(raan) * sin(uu) * cos(inc), sin(uu) * sin(inc)};
        const double h[3] = {sin(raan) * sin(inc), -cos(raan) * sin(inc), cos(inc)};
        orb_fixed_state_t sx;
        orb_float_state_t sf;
        assert_int_equal(orb_fixed_at(&of, ts[k], &sx), ADCS_OK);
        assert_int_equal(orb_float_at(&ol, ts[k], &sf), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            /* fixed: phase to Q28 (3.7e-9 rad) and Q30 sin/cos; float: single precision */
            assert_true(fabs(sx.r_hat_i.x * (i == 0) / Q30 + sx.r_hat_i.y * (i == 1) / Q30 +
                             sx.r_hat_i.z * (i == 2) / Q30 - r[i]) < 1e-7);
            assert_true(fabs((double)(i == 0 ? sf.r_hat_i.x : i == 1 ? sf.r_hat_i.y : sf.r_hat_i.z) - r[i]) < 2e-6);
            /* LVLH: y_o = -h, z_o = -r (rows of A_oi) */
            assert_true(fabs(sx.a_oi.m[1][i] / Q30 + h[i]) < 1e-7);
            assert_true(fabs(sx.a_oi.m[2][i] / Q30 + r[i]) < 1e-7);
            assert_true(fabs((double)sf.a_oi.m[2][i] + r[i]) < 2e-6);
        }
        assert_true(fabs(sx.r_m - a) < 2.0);
        assert_true(fabs(sx.w_o_q28 / Q28 - n) < 1e-8);
        assert_true(fabs((double)sf.w_o_rad_s - n) < 1e-9);
        /* q_oi reproduces A_oi (eq. 3.32) */
        mat3_fx_t m;
        assert_int_equal(fx_quat_to_mat(&m, &sx.q_oi), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                assert_true(abs(m.m[i][j] - sx.a_oi.m[i][j]) < 64);
            }
        }
        /* Earth-fixed position: R3(theta) r_i with theta = 0.5 + w_E t */
        const double th = 0.5 + 7.292115146706979e-5 * t;
        const double xe = a * (cos(th) * r[0] + sin(th) * r[1]);
        assert_true(fabs(sx.r_e_m[0] - xe) < 5.0);
        assert_true(fabs((double)sf.r_e_m[0] - xe) < 30.0);
    }
}

/* J2 secular rates against Vallado's formulas in double. */
static void test_orb_j2_rates(void **state)
{
    (void)state;
    const double a = 6878137.0, e = 0.01, inc = 97.4 * M_PI / 180.0;
    const orb_uplink_t up = uplink(a, e, inc, 0.0, 0.0, 0.0, 1u);
    orb_fixed_t of;
    orb_float_t ol;
    assert_int_equal(orb_fixed_init(&of, &up), ADCS_OK);
    assert_int_equal(orb_float_init(&ol, &up), ADCS_OK);
    const double n = sqrt(MU / (a * a * a)), p = a * (1 - e * e);
    const double K = 1.5 * 1.08263e-3 * pow(ADCS_R_EARTH_M / p, 2) * n, c = cos(inc);
    const double raan_dot = -K * c, argp_dot = 0.5 * K * (5 * c * c - 1);
    const double m_dot = n + 0.5 * K * sqrt(1 - e * e) * (3 * c * c - 1);
    const double s = 2 * M_PI * 1e6 / 18446744073709551616.0; /* turn/us Q64 -> rad/s */
    const orb_t *o[2] = {&of.o, &ol.o};
    for (int k = 0; k < 2; k++) {
        assert_true(fabs(o[k]->raan_dot * s - raan_dot) < 1e-6 * fabs(raan_dot) + 1e-13);
        assert_true(fabs(o[k]->argp_dot * s - argp_dot) < 1e-6 * fabs(argp_dot) + 1e-13);
        assert_true(fabs(o[k]->m_dot * s - m_dot) < 1e-9 * m_dot);
    }
    /* sun-synchronous: the node drifts about +0.986 deg/day at this inclination */
    assert_true(fabs(raan_dot * 86400.0 * 180.0 / M_PI - 0.99) < 0.05);
}

/* ---- knowledge ---- */

static drv_quat_sample_t quat_of(double angle, const double ax[3])
{
    const double s = sin(angle / 2);
    drv_quat_sample_t q = {{(int32_t)llround(cos(angle / 2) * Q30), (int32_t)llround(s * ax[0] * Q30),
                            (int32_t)llround(s * ax[1] * Q30), (int32_t)llround(s * ax[2] * Q30)}, 1u, 0u};
    return q;
}

/* Constant rate about a fixed axis: q_bi(t) = (cos(wt/2), sin(wt/2) axis) in both frames. A
 * fix at 0, then 20 s of propagation (10 Hz) with an outage: error against the closed form,
 * the flag and the uncertainty growth; a gyro silence makes it uncertain. */
static void test_know_propagation_outage(void **state)
{
    (void)state;
    const double w = 0.05, ax[3] = {0.6, 0.0, 0.8};
    know_fixed_t kx;
    know_float_t kl;
    know_fixed_init(&kx);
    know_float_init(&kl);
    know_params_t p = know_params_default;
    assert_int_equal(know_params_validate(&p), ADCS_OK);
    const drv_gyro_sample_t g = {{(int32_t)llround(w * ax[0] * 1e6), 0, (int32_t)llround(w * ax[2] * 1e6)}, 1u, false, 0u};
    const drv_quat_sample_t q0 = quat_of(0.0, ax);
    for (uint32_t k = 0u; k <= 200u; k++) {
        const uint64_t t = (uint64_t)k * 100000u;
        const drv_quat_sample_t *fix = k == 0u ? &q0 : NULL;
        assert_int_equal(know_fixed_update(&kx, &p, t, &g, fix), ADCS_OK);
        assert_int_equal(know_float_update(&kl, &p, t, &g, fix), ADCS_OK);
        if (k == 0u) {
            assert_int_equal(kx.c.flag, KNOW_FIX);
            continue;
        }
        assert_int_equal(kx.c.flag, KNOW_PROPAGATED);
        assert_int_equal(kl.c.flag, KNOW_PROPAGATED);
        assert_int_equal(kx.c.unc_urad, p.st_sigma_urad + (uint32_t)(k * 100u * p.gyro_bias_urad_s / 1000u));
        const double ang = w * (double)k * 0.1;
        const double ref[4] = {cos(ang / 2), sin(ang / 2) * ax[0], 0.0, sin(ang / 2) * ax[2]};
        /* rotation error ~ 2 |q - q_ref| (both q0 > 0 here): exact rate, so what is left is the
         * fixed point's Q1.30 rounding and float's 2^-24 per step over 200 steps */
        const double ex = 2 * sqrt(pow(kx.q_bi.q0 / Q30 - ref[0], 2) + pow(kx.q_bi.q1 / Q30 - ref[1], 2) +
                                   pow(kx.q_bi.q2 / Q30, 2) + pow(kx.q_bi.q3 / Q30 - ref[3], 2));
        const double el = 2 * sqrt(pow(kl.q_bi.q0 - ref[0], 2) + pow(kl.q_bi.q1 - ref[1], 2) +
                                   pow(kl.q_bi.q2, 2) + pow(kl.q_bi.q3 - ref[3], 2));
        assert_true(ex < 1e-7);
        assert_true(el < 2e-5);
    }
    /* beyond unc_max the flag turns uncertain: 35 mrad at 200 urad/s is 175 s */
    p.unc_max_urad = 4000u; /* 20 s x 200 urad/s = 4000 + 20 */
    assert_int_equal(know_fixed_update(&kx, &p, 20100000u, &g, NULL), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_UNCERTAIN);
    /* a fix restores it; then the gyro goes silent: uncertain after gyro_max_age_us */
    assert_int_equal(know_fixed_update(&kx, &p, 20200000u, &g, &q0), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_FIX);
    assert_int_equal(know_fixed_update(&kx, &p, 20500000u, NULL, NULL), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_PROPAGATED);
    assert_int_equal(know_fixed_update(&kx, &p, 20800000u, NULL, NULL), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_UNCERTAIN);
    /* a gap above KNOW_PROP_MAX_STEPS s drops the estimate */
    assert_int_equal(know_fixed_update(&kx, &p, 40000000u, &g, NULL), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_NONE);
    assert_int_equal(kx.c.cnt.dropped, 1u);
    p.bias_shift = 0u;
    assert_int_equal(know_fixed_update(&kx, &p, 40100000u, &g, NULL), ADCS_E_PARAM);
}

/* A constant gyro bias is estimated from the fixes (2 Hz) of the true attitude. */
static void test_know_bias(void **state)
{
    (void)state;
    const double w = 0.02, ax[3] = {0.0, 1.0, 0.0}, bias[3] = {2e-4, -1e-4, 5e-5};
    know_fixed_t kx;
    know_float_t kl;
    know_fixed_init(&kx);
    know_float_init(&kl);
    const know_params_t p = know_params_default;
    for (uint32_t k = 0u; k <= 600u; k++) {
        const uint64_t t = (uint64_t)k * 100000u;
        const drv_gyro_sample_t g = {{(int32_t)llround(bias[0] * 1e6), (int32_t)llround((w + bias[1]) * 1e6),
                                      (int32_t)llround(bias[2] * 1e6)}, 1u, false, 0u};
        const drv_quat_sample_t q = quat_of(w * (double)k * 0.1, ax);
        const drv_quat_sample_t *fix = k % 5u == 0u ? &q : NULL;
        assert_int_equal(know_fixed_update(&kx, &p, t, &g, fix), ADCS_OK);
        assert_int_equal(know_float_update(&kl, &p, t, &g, fix), ADCS_OK);
    }
    const double bx[3] = {kx.bias_rad_s.x / Q28, kx.bias_rad_s.y / Q28, kx.bias_rad_s.z / Q28};
    const double bl[3] = {kl.bias_rad_s.x, kl.bias_rad_s.y, kl.bias_rad_s.z};
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(bx[i] - bias[i]) < 5e-6);
        assert_true(fabs(bl[i] - bias[i]) < 5e-6);
    }
    assert_true(kx.c.cnt.bias_updates > 100u);
}

/* A fix 5 mrad off a fresh estimate is rejected (a bad fix); the same fix after a bridge long
 * enough for the uncertainty to cover it (3 x unc above 5 mrad: 9 s at 200 urad/s) is taken. */
static void test_know_fix_gate(void **state)
{
    (void)state;
    const double ax[3] = {1.0, 0.0, 0.0};
    const know_params_t p = know_params_default;
    const drv_gyro_sample_t g = {{0, 0, 0}, 1u, false, 0u};
    const drv_quat_sample_t q0 = quat_of(0.0, ax), bad = quat_of(0.005, ax);
    know_fixed_t kx;
    know_float_t kl;
    know_fixed_init(&kx);
    know_float_init(&kl);
    assert_int_equal(know_fixed_update(&kx, &p, 0u, &g, &q0), ADCS_OK);
    assert_int_equal(know_float_update(&kl, &p, 0u, &g, &q0), ADCS_OK);
    assert_int_equal(know_fixed_update(&kx, &p, 500000u, &g, &bad), ADCS_OK);
    assert_int_equal(know_float_update(&kl, &p, 500000u, &g, &bad), ADCS_OK);
    assert_int_equal(kx.c.cnt.rejected_fixes, 1u);
    assert_int_equal(kl.c.cnt.rejected_fixes, 1u);
    assert_int_equal(kx.c.flag, KNOW_PROPAGATED);
    assert_int_equal(kx.q_bi.q1, 0);
    for (uint32_t k = 2u; k <= 20u; k++) { /* 10 s bridged */
        assert_int_equal(know_fixed_update(&kx, &p, (uint64_t)k * 500000u, &g, NULL), ADCS_OK);
        assert_int_equal(know_float_update(&kl, &p, (uint64_t)k * 500000u, &g, NULL), ADCS_OK);
    }
    assert_int_equal(know_fixed_update(&kx, &p, 10500000u, &g, &bad), ADCS_OK);
    assert_int_equal(know_float_update(&kl, &p, 10500000u, &g, &bad), ADCS_OK);
    assert_int_equal(kx.c.flag, KNOW_FIX);
    assert_int_equal(kl.c.flag, KNOW_FIX);
    assert_int_equal(kx.q_bi.q1, bad.q_si[1]);
    assert_int_equal(kx.c.cnt.rejected_fixes, 1u);
    /* a gated fix does not move the bias */
    assert_int_equal(kx.bias_rad_s.x, 0);
}

/* ---- the application behind the core ---- */

static adcs_app_fixed_t app_x;
static adcs_app_float_t app_l;
static fsw_core_t core;
/* the application's knowledge source (est.src) core_with_app builds it with */
static uint8_t est_src = ADCS_KNOW_SRC_TRACKER;

/* The application's tables both builds are tested with (the 3U's). */
static adcs_app_common_params_t common_params(void)
{
    adcs_app_common_params_t c = {
        .mode = adcs_app_mode_params_10hz, .know = know_params_default,
        .uplink = uplink(6878137.0, 0.001, 97.4 * M_PI / 180, 0.0, 0.0, 0.0, 1u), .mag_tol_pct = 100u,
        .est = adcs_est_params_default,
    };
    c.est.src = est_src;
    return c;
}

static adcs_app_fixed_params_t fixed_params(void)
{
    const int32_t lim = 3355443;
    const adcs_app_fixed_params_t p = {
        .c = common_params(),
        .point = {.inertia_kgm2 = {43516, 44564, 7130}, .k_Am2_per_radsnT = 13422,
                  .sat = CTRL_SAT_SCALE, .m_max_Am2 = {lim, lim, lim}},
        .bdot = {.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 9631u,
                 .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000, .dt_max_us = 300000u},
    };
    return p;
}

static adcs_app_float_params_t float_params(void)
{
    const adcs_app_float_params_t p = {
        .c = common_params(),
        .point = {.inertia_kgm2 = {0.0415f, 0.0425f, 0.0068f}, .k_Am2_per_radsnT = 5e-5f,
                  .sat = CTRL_SAT_SCALE, .m_max_Am2 = {0.2f, 0.2f, 0.2f}},
        .bdot = {.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = 9.631e-6f,
                 .m_max_Am2 = {0.2f, 0.2f, 0.2f}, .b_min_nT = 1000.0f, .dt_max_us = 300000u},
    };
    return p;
}

static void core_with_app(bool fixed)
{
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    cfg.need_gyro = true;
    cfg.law_owns_mode = true;
    if (fixed) {
        const adcs_app_fixed_params_t p = fixed_params();
        assert_int_equal(adcs_app_fixed_init(&app_x, &p), ADCS_OK);
        adcs_app_fixed_params_t bad = p;
        bad.c.mag_tol_pct = 0u;
        static adcs_app_fixed_t spare;
        assert_int_equal(adcs_app_fixed_init(&spare, &bad), ADCS_E_PARAM);
        bad = p;
        bad.c.uplink.a_m = 1;
        assert_int_equal(adcs_app_fixed_init(&spare, &bad), ADCS_E_PARAM);
        cfg.law = adcs_app_fixed;
        cfg.law_ctx = &app_x;
    } else {
        const adcs_app_float_params_t p = float_params();
        assert_int_equal(adcs_app_float_init(&app_l, &p), ADCS_OK);
        cfg.law = adcs_app_float;
        cfg.law_ctx = &app_l;
    }
    assert_int_equal(fsw_core_init(&core, &cfg), ADCS_OK);
}

/*
 * The application's contract (adcs/adcs_app.h): NULL arguments refused; a table that fails
 * its unit's validation (the pointing law's inertia order, the B-dot gain, the uplink, the
 * mode manager's) refuses the initialisation and, while running, the set, counted in
 * param_refused, the running tables kept. Both builds.
 */
static void app_contract(bool fixed)
{
    static adcs_app_fixed_t ax;
    static adcs_app_float_t al;
    const adcs_app_fixed_params_t px = fixed_params();
    const adcs_app_float_params_t pl = float_params();
    fsw_law_in_t in = {.t_us = 0u, .mode_cmd = FSW_MODE_CMD_NONE};
    fsw_law_out_t out;
    if (fixed) {
        assert_int_equal(adcs_app_fixed_init(NULL, &px), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed_init(&ax, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed_init(&ax, &px), ADCS_OK);
        assert_int_equal(adcs_app_fixed_set_params(NULL, &px), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed_set_params(&ax, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed(NULL, &in, &out), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed(&ax, NULL, &out), ADCS_E_NULL);
        assert_int_equal(adcs_app_fixed(&ax, &in, NULL), ADCS_E_NULL);
    } else {
        assert_int_equal(adcs_app_float_init(NULL, &pl), ADCS_E_NULL);
        assert_int_equal(adcs_app_float_init(&al, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_app_float_init(&al, &pl), ADCS_OK);
        assert_int_equal(adcs_app_float_set_params(NULL, &pl), ADCS_E_NULL);
        assert_int_equal(adcs_app_float_set_params(&al, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_app_float(NULL, &in, &out), ADCS_E_NULL);
        assert_int_equal(adcs_app_float(&al, NULL, &out), ADCS_E_NULL);
        assert_int_equal(adcs_app_float(&al, &in, NULL), ADCS_E_NULL);
    }
    for (int bad = 0; bad < 4; bad++) {
        adcs_app_fixed_params_t bx = px;
        adcs_app_float_params_t bl = pl;
        switch (bad) {
        case 0: /* I_x above I_y */
            bx.point.inertia_kgm2.x = bx.point.inertia_kgm2.y + 1;
            bl.point.inertia_kgm2.x = 0.05f;
            break;
        case 1: /* a B-dot limit of zero */
            bx.bdot.m_max_Am2.y = 0;
            bl.bdot.m_max_Am2.y = 0.0f;
            break;
        case 2: /* an uplink without Kepler's third law */
            bx.c.uplink.n_rev_day_q32 += bx.c.uplink.n_rev_day_q32 / 50u;
            bl.c.uplink.n_rev_day_q32 += bl.c.uplink.n_rev_day_q32 / 50u;
            break;
        default: /* the mode manager without hysteresis */
            bx.c.mode.rate_exit = bx.c.mode.rate_enter;
            bl.c.mode.rate_exit = bl.c.mode.rate_enter;
            break;
        }
        if (fixed) {
            static adcs_app_fixed_t spare;
            assert_int_equal(adcs_app_fixed_init(&spare, &bx), ADCS_E_PARAM);
            assert_int_equal(adcs_app_fixed_set_params(&ax, &bx), ADCS_E_PARAM);
            assert_int_equal(ax.c.cnt.param_refused, (uint32_t)bad + 1u);
            assert_memory_equal(&ax.p, &px, sizeof(px));
        } else {
            static adcs_app_float_t spare;
            assert_int_equal(adcs_app_float_init(&spare, &bl), ADCS_E_PARAM);
            assert_int_equal(adcs_app_float_set_params(&al, &bl), ADCS_E_PARAM);
            assert_int_equal(al.c.cnt.param_refused, (uint32_t)bad + 1u);
            assert_memory_equal(&al.p, &pl, sizeof(pl));
        }
    }
}

static void test_app_contract_fixed(void **state)
{
    (void)state;
    app_contract(true);
}

static void test_app_contract_float(void **state)
{
    (void)state;
    app_contract(false);
}

static uint8_t last_att_valid; /* OBC_TLM's ATT_VALID of the last cycle */

/* One cycle k: SYNC step, then the frames (gyro, quaternion, magnetometer as asked), the
 * optional mode command first. Returns the MTQ_CMD enable bit sent. */
static bool cycle(uint32_t k, bool mag, bool asb, int mode_cmd)
{
    adcs_can_frame_t out[8], in[4];
    uint32_t n = 0u, n_in = 0u;
    const uint64_t t = (uint64_t)k * 100000u;
    assert_int_equal(fsw_core_step(&core, t, NULL, 0u, out, 8u, &n), ADCS_OK);
    const uint8_t sync = core.sync_counter, ctr = (uint8_t)(k & 0x0Fu);
    if (mode_cmd >= 0) {
        assert_int_equal(drv_mode_cmd_encode(&in[n_in++], (uint8_t)mode_cmd, (uint8_t)(k & 0x0Fu)), ADCS_OK);
    }
    if (asb) {
        struct adcs_icd_asb_gyro_t g = {50, -30, 20, sync, ctr, 1, 0}; /* 0.07 deg/s */
        in[n_in] = (adcs_can_frame_t){.id = ADCS_ICD_ASB_GYRO_FRAME_ID, .dlc = 8, .t_us = t + 400u};
        (void)adcs_icd_asb_gyro_pack(in[n_in++].data, &g, 8);
        struct adcs_icd_asb_quat_t q = {1000, -2000, 3000, sync, ctr, 1};
        in[n_in] = (adcs_can_frame_t){.id = ADCS_ICD_ASB_QUAT_FRAME_ID, .dlc = 8, .t_us = t + 800u};
        (void)adcs_icd_asb_quat_pack(in[n_in++].data, &q, 8);
    }
    if (mag) {
        /* about 30 uT, moving a little every cycle (never stuck) */
        struct adcs_icd_mag_meas_t m = {(int16_t)(10000 + (int)(k % 50u)), -6000, 8000, sync, ctr, 0, 0, 1};
        in[n_in] = (adcs_can_frame_t){.id = ADCS_ICD_MAG_MEAS_FRAME_ID, .dlc = 8, .t_us = t + 11000u};
        (void)adcs_icd_mag_meas_pack(in[n_in++].data, &m, 8);
    }
    assert_int_equal(fsw_core_step(&core, t + 12000u, in, n_in, out, 8u, &n), ADCS_OK);
    /* the deadline (20 ms) closes a window still waiting for a silent board */
    uint32_t n2 = 0u;
    assert_int_equal(fsw_core_step(&core, t + 21000u, NULL, 0u, out + n, 8u - n, &n2), ADCS_OK);
    n += n2;
    bool enable = false, tlm = false;
    for (uint32_t i = 0u; i < n; i++) {
        if (out[i].id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
            struct adcs_icd_mtq_cmd_t c;
            (void)adcs_icd_mtq_cmd_unpack(&c, out[i].data, out[i].dlc);
            enable = c.mtq_cmd_enable != 0u;
        }
        if (out[i].id == ADCS_ICD_OBC_TLM_FRAME_ID) {
            struct adcs_icd_obc_tlm_t o;
            (void)adcs_icd_obc_tlm_unpack(&o, out[i].data, out[i].dlc);
            assert_int_equal(o.obc_tlm_mode, core.mode);
            /* attitude valid while the star tracker's last sample is within the board timeout */
            if (asb) {
                assert_int_equal(o.obc_tlm_att_valid, 1u);
            }
            last_att_valid = o.obc_tlm_att_valid;
            assert_int_equal(o.obc_tlm_transitions, core.transitions & 0xFFu);
            tlm = true;
        }
    }
    assert_true(tlm); /* telemetry every cycle, whatever the mode */
    return enable;
}

static void app_sequence(bool fixed)
{
    core_with_app(fixed);
    const adcs_app_common_t *c = fixed ? &app_x.c : &app_l.c;
    uint32_t k = 0u;
    /* SAFE for safe_min_cycles (20) with good samples: coils off, then DETUMBLE */
    for (; k < 40u && core.mode == FSW_MODE_SAFE; k++) {
        assert_false(cycle(k, true, true, -1));
    }
    print_message("SAFE -> DETUMBLE after %lu cycles\n", (unsigned long)k);
    assert_int_equal(k, 20u);
    assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
    assert_int_equal(core.transitions, 1u);
    /* B-dot drives the coils from the second sample on */
    assert_true(cycle(k++, true, true, -1));
    /* the rate (0.07 deg/s) is below 0.5 deg/s: POINTING after 60 s of dwell */
    for (uint32_t j = 0u; j < 700u && core.mode == FSW_MODE_DETUMBLE; j++) {
        (void)cycle(k++, true, true, -1);
    }
    assert_int_equal(core.mode, FSW_MODE_POINTING);
    assert_int_equal(core.transitions, 2u);
    assert_int_equal(c->mode.transitions[ADCS_MODE_DETUMBLE][ADCS_MODE_POINTING], 1u);
    assert_true(cycle(k++, true, true, -1));
    /* attitude board silent: DETUMBLE after exactly att_loss_cycles (100) */
    uint32_t j = 0u;
    for (; j < 200u && core.mode == FSW_MODE_POINTING; j++) {
        (void)cycle(k++, true, false, -1);
    }
    assert_int_equal(j, 100u);
    assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
    assert_int_equal(last_att_valid, 0u); /* 10 s silent: past the 3 s board timeout */
    /* magnetometer silent: SAFE after exactly mag_loss_cycles (10), coils off */
    for (j = 0u; j < 50u && core.mode == FSW_MODE_DETUMBLE; j++) {
        (void)cycle(k++, false, true, -1);
    }
    assert_int_equal(j, 10u);
    assert_int_equal(core.mode, FSW_MODE_SAFE);
    assert_false(cycle(k++, false, true, -1));
    /* ground command SAFE -> DETUMBLE (held), then AUTO (3) releases */
    (void)cycle(k++, true, true, FSW_MODE_DETUMBLE);
    assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
    assert_true(c->mode.hold);
    (void)cycle(k++, true, true, FSW_MODE_SCRIPTED);
    assert_false(c->mode.hold);
    /* POINTING refused without attitude: counted, mode kept */
    (void)cycle(k++, true, false, FSW_MODE_POINTING);
    assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
    assert_int_equal(c->cnt.cmd_rejected, 1u);
    uint32_t sum = 0u;
    for (int f = 0; f < 3; f++) {
        for (int t = 0; t < 3; t++) {
            sum += c->mode.transitions[f][t];
        }
    }
    assert_int_equal(sum, core.transitions);
    assert_int_equal(c->cnt.igrf_errors, 0u);
    assert_int_equal(c->cnt.orb_errors, 0u);
}

static void test_app_sequence_fixed(void **state)
{
    (void)state;
    app_sequence(true);
}

static void test_app_sequence_float(void **state)
{
    (void)state;
    app_sequence(false);
}

/*
 * A new parameter set while the application runs (a commit while operational): the mode
 * manager's state and the knowledge are kept, what the changed tables need is re-initialised
 * (the orbit on a new uplink, the B-dot filter on new B-dot tables, the residual-dipole
 * estimator on new tables, the new source's knowledge on a source change), a refused set
 * changes nothing. The one-source application is the same for both builds; both are run.
 */
#define SET_PARAMS(fixed, app, params) \
    ((fixed) ? adcs_app_fixed_set_params(&app_x, (const adcs_app_fixed_params_t *)(params)) \
             : adcs_app_float_set_params(&app_l, (const adcs_app_float_params_t *)(params)))

static void app_set_params(bool fixed)
{
    core_with_app(fixed);
    adcs_app_common_t *c = fixed ? &app_x.c : &app_l.c;
    const know_common_t *kc = fixed ? &app_x.know.c : &app_l.know.c;
    uint32_t k = 0u;
    for (; k < 800u && core.mode != FSW_MODE_POINTING; k++) {
        (void)cycle(k, true, true, -1);
    }
    assert_int_equal(core.mode, FSW_MODE_POINTING);
    for (uint32_t j = 0u; j < 20u; j++) {
        (void)cycle(k++, true, true, -1);
    }
    const uint32_t transitions = core.transitions;
    const mode_state_t mode_before = c->mode;
    const know_common_t know_before = *kc;
    const uint32_t fixes = kc->cnt.fixes;
    /* every table changed but the source: gain, dwell, uplink (the node), B-dot gain, the
     * residual-dipole window */
    static adcs_app_fixed_params_t px;
    static adcs_app_float_params_t pl;
    void *np = fixed ? (void *)&px : (void *)&pl;
    if (fixed) {
        px = app_x.p;
        px.point.k_Am2_per_radsnT *= 2;
        px.bdot.k_nNms += 100u;
    } else {
        pl = app_l.p;
        pl.point.k_Am2_per_radsnT *= 2.0f;
        pl.bdot.k_Nms *= 1.01f;
    }
    adcs_app_common_params_t *npc = fixed ? &px.c : &pl.c;
    npc->mode.exit_dwell_cycles += 10u;
    npc->uplink.raan_q28 += 1000000;
    npc->est.rdip.window_steps = 200u;
    const uint32_t bdot_commanded = fixed ? app_x.bdot.cnt.commanded : app_l.bdot.cnt.commanded;
    assert_true(bdot_commanded > 0u);
    assert_int_equal(SET_PARAMS(fixed, app, np), ADCS_OK);
    assert_int_equal(c->cnt.param_sets, 1u);
    /* the mode manager and the knowledge are as they were; the new tables are in */
    assert_memory_equal(&c->mode, &mode_before, sizeof(mode_before));
    assert_memory_equal(kc, &know_before, sizeof(know_before));
    assert_int_equal(fixed ? app_x.bdot.cnt.commanded : app_l.bdot.cnt.commanded, bdot_commanded);
    if (fixed) {
        assert_int_equal(app_x.p.point.k_Am2_per_radsnT, px.point.k_Am2_per_radsnT);
        assert_int_equal(app_x.orb.o.up.raan_q28, px.c.uplink.raan_q28);
        assert_int_equal(app_x.est.c.rdip_intervals, 0u);
        assert_int_equal(app_x.est.rd.cnt.steps, 0u);
    } else {
        assert_true(app_l.p.point.k_Am2_per_radsnT == pl.point.k_Am2_per_radsnT);
        assert_int_equal(app_l.orb.o.up.raan_q28, pl.c.uplink.raan_q28);
        assert_int_equal(app_l.est.rd.cnt.steps, 0u);
    }
    /* it keeps pointing on the next cycles: no transition, the fixes go on */
    for (uint32_t j = 0u; j < 50u; j++) {
        assert_true(cycle(k++, true, true, -1));
    }
    assert_int_equal(core.mode, FSW_MODE_POINTING);
    assert_int_equal(core.transitions, transitions);
    assert_true(kc->cnt.fixes > fixes);
    /* a refused set changes nothing */
    static adcs_app_fixed_params_t bx;
    static adcs_app_float_params_t bl;
    void *bp = fixed ? (void *)&bx : (void *)&bl;
    if (fixed) {
        bx = app_x.p;
        bx.c.mag_tol_pct = 0u;
    } else {
        bl = app_l.p;
        bl.c.est.mekf.gate_nis_q16 = 0u;
    }
    static unsigned char before[sizeof(adcs_app_fixed_t) > sizeof(adcs_app_float_t)
                                    ? sizeof(adcs_app_fixed_t) : sizeof(adcs_app_float_t)];
    const size_t sz = fixed ? sizeof(app_x) : sizeof(app_l);
    memcpy(before, fixed ? (void *)&app_x : (void *)&app_l, sz);
    assert_int_equal(SET_PARAMS(fixed, app, bp), ADCS_E_PARAM);
    assert_int_equal(c->cnt.param_refused, 1u);
    c->cnt.param_refused = 0u; /* the only change */
    assert_memory_equal(before, fixed ? (void *)&app_x : (void *)&app_l, sz);
    /* the knowledge source changed to the MEKF: it starts from nothing (no sun sensor board
     * here: no TRIAD), and the mode manager treats the unconverged filter as a silent attitude
     * board: DETUMBLE after exactly att_loss_cycles (100) */
    if (fixed) {
        px = app_x.p;
        px.c.est.src = (uint8_t)ADCS_KNOW_SRC_MEKF;
    } else {
        pl = app_l.p;
        pl.c.est.src = (uint8_t)ADCS_KNOW_SRC_MEKF;
    }
    assert_int_equal(SET_PARAMS(fixed, app, np), ADCS_OK);
    assert_int_equal(core.mode, FSW_MODE_POINTING);
    uint32_t j = 0u;
    for (; j < 200u && core.mode == FSW_MODE_POINTING; j++) {
        (void)cycle(k++, true, true, -1);
    }
    assert_int_equal(j, 100u);
    assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
    assert_int_equal(fixed ? app_x.est.k.c.flag : app_l.est.k.c.flag, MEKF_NONE);
    assert_int_equal(c->tlm.know, KNOW_NONE);
    assert_int_equal(c->tlm.est.src, 1u);
    assert_int_equal(c->tlm.est.filter, 0u);
}

static void test_app_set_params_keeps_the_mode_fixed(void **state)
{
    (void)state;
    app_set_params(true);
}

static void test_app_set_params_keeps_the_mode_float(void **state)
{
    (void)state;
    app_set_params(false);
}

/* The dictionary's defaults of the estimation tables are the units' own (one home each:
 * adcs/mekf.h, adcs/drv_css.h, adcs/rdip.h); the 3U's inertia is the pointing law's. */
static void test_est_defaults(void **state)
{
    (void)state;
    const adcs_est_params_t *e = &adcs_est_params_default;
    assert_int_equal(adcs_est_params_validate(e), ADCS_OK);
    assert_memory_equal(&e->mekf, &mekf_params_default, sizeof(e->mekf));
    assert_memory_equal(&e->css, &css_params_default, sizeof(e->css));
    assert_memory_equal(&e->rdip, &rdip_params_default, sizeof(e->rdip));
    adcs_est_params_t bad = *e;
    bad.pulse_us = bad.cycle_us + 1u;
    assert_int_equal(adcs_est_params_validate(&bad), ADCS_E_PARAM);
    bad = *e;
    bad.src = 2u;
    assert_int_equal(adcs_est_params_validate(&bad), ADCS_E_PARAM);
    bad = *e;
    bad.css.n_sensors = 0u;
    assert_int_equal(adcs_est_params_validate(&bad), ADCS_E_PARAM);
    assert_int_equal(adcs_est_know_flag(MEKF_CONVERGED, EST_VEC_MAG), KNOW_FIX);
    assert_int_equal(adcs_est_know_flag(MEKF_CONVERGED, EST_VEC_NONE), KNOW_PROPAGATED);
    assert_int_equal(adcs_est_know_flag(MEKF_CONVERGING, EST_VEC_SUN), KNOW_UNCERTAIN);
    assert_int_equal(adcs_est_know_flag(MEKF_DIVERGED, EST_VEC_NONE), KNOW_UNCERTAIN);
    assert_int_equal(adcs_est_know_flag(MEKF_NONE, EST_VEC_NONE), KNOW_NONE);
}

/*
 * The application's integer steps (adcs/adcs_app.h): the parameter range of mag_tol_pct
 * (1 .. 100), the ground's command mapping (OBC_MODE_CMD_MODE 0 SAFE, 1 DETUMBLE, 2 POINTING,
 * 3 releases the hold; anything else none), and step 3, the fresh-sample test: missing,
 * COILS_ACTIVE, saturated, and |B| within | |B| - |B_exp| | <= tol |B_exp| / 100, at the
 * closed-form boundary of a 3-4-5 field (|B| = 50,000 nT exactly).
 */
static void test_app_common_mag(void **state)
{
    (void)state;
    adcs_app_common_params_t p = {
        .mode = adcs_app_mode_params_10hz, .know = know_params_default,
        .uplink = uplink(6878137.0, 0.001, 97.4 * M_PI / 180, 0.0, 0.0, 0.0, 1u),
        .mag_tol_pct = 10u, .est = adcs_est_params_default,
    };
    assert_int_equal(adcs_app_common_params_validate(NULL), ADCS_E_NULL);
    assert_int_equal(adcs_app_common_params_validate(&p), ADCS_OK);
    const uint32_t tol[4] = {0u, 1u, 100u, 101u};
    const adcs_status_t tol_st[4] = {ADCS_E_PARAM, ADCS_OK, ADCS_OK, ADCS_E_PARAM};
    for (int k = 0; k < 4; k++) {
        p.mag_tol_pct = tol[k];
        assert_int_equal(adcs_app_common_params_validate(&p), tol_st[k]);
    }
    p.mag_tol_pct = 10u;

    assert_int_equal(adcs_app_mode_cmd(0u), MODE_CMD_SAFE);
    assert_int_equal(adcs_app_mode_cmd(1u), MODE_CMD_DETUMBLE);
    assert_int_equal(adcs_app_mode_cmd(2u), MODE_CMD_POINTING);
    assert_int_equal(adcs_app_mode_cmd(3u), MODE_CMD_AUTO);
    assert_int_equal(adcs_app_mode_cmd(4u), MODE_CMD_NONE);
    assert_int_equal(adcs_app_mode_cmd(FSW_MODE_CMD_NONE), MODE_CMD_NONE);

    static adcs_app_common_t c;
    assert_int_equal(adcs_app_common_init(NULL, &p), ADCS_E_NULL);
    assert_int_equal(adcs_app_common_init(&c, NULL), ADCS_E_NULL);
    p.mag_tol_pct = 0u;
    assert_int_equal(adcs_app_common_init(&c, &p), ADCS_E_PARAM);
    p.mag_tol_pct = 10u;
    assert_int_equal(adcs_app_common_init(&c, &p), ADCS_OK);

    /* 3-4-5 fields of norm 50,000 nT, never the same twice running (not stuck) */
    static const int32_t b345[6][3] = {{30000, 40000, 0},  {0, -30000, 40000}, {40000, 0, -30000},
                                       {-30000, 0, 40000}, {0, 40000, 30000},  {-40000, -30000, 0}};
    drv_mag_sample_t m;
    memset(&m, 0, sizeof(m));
    fsw_law_in_t in;
    memset(&in, 0, sizeof(in));
    in.mode_cmd = FSW_MODE_CMD_NONE;
    /* b_exp: |diff| * 100 <= 10 * b_exp  <=>  b_exp >= 45455 (below) or <= 55555 (above) */
    const struct {
        int32_t b_exp;
        bool coils, sat, present, ok;
    } cs[] = {
        {50000, false, false, true, true},  {45455, false, false, true, true},
        {45454, false, false, true, false}, {55555, false, false, true, true},
        {55556, false, false, true, false}, {0, false, false, true, true}, /* no reference */
        {50000, true, false, true, false},  {50000, false, true, true, false},
        {50000, false, false, false, false},
    };
    uint32_t used = 0u, implausible = 0u, flagged = 0u, missing = 0u;
    for (size_t k = 0; k < sizeof(cs) / sizeof(cs[0]); k++) {
        memcpy(m.b_s_nT, b345[k % 6u], sizeof(m.b_s_nT));
        m.coils_active = cs[k].coils;
        m.saturated = cs[k].sat;
        in.mag = cs[k].present ? &m : NULL;
        const bool ok = adcs_app_common_mag(&c, &p, &in, cs[k].b_exp);
        assert_int_equal(ok, cs[k].ok);
        assert_int_equal(c.tlm.mag_ok, cs[k].ok);
        assert_int_equal(c.tlm.b_exp_nT, cs[k].b_exp);
        const bool plain = cs[k].present && !cs[k].coils && !cs[k].sat;
        assert_int_equal(c.tlm.b_meas_nT, plain ? 50000 : 0);
        used += ok;
        implausible += plain && !ok;
        flagged += cs[k].present && !plain;
        missing += !cs[k].present;
    }
    assert_int_equal(c.cnt.mag_used, used);
    assert_int_equal(c.cnt.mag_implausible, implausible);
    assert_int_equal(c.cnt.mag_flagged, flagged);
    assert_int_equal(c.cnt.mag_missing, missing);
    assert_int_equal(c.cnt.mag_stuck, 0u);
    assert_int_equal(used, 4u);
    assert_int_equal(implausible, 2u);
    /* the bound itself is in: tol 25 %, |B_exp| 40,000 nT, | |B| - |B_exp| | = 10,000 exactly */
    p.mag_tol_pct = 25u;
    in.mag = &m;
    m.coils_active = m.saturated = false;
    memcpy(m.b_s_nT, b345[3], sizeof(m.b_s_nT));
    assert_true(adcs_app_common_mag(&c, &p, &in, 40000));
    memcpy(m.b_s_nT, b345[4], sizeof(m.b_s_nT));
    assert_false(adcs_app_common_mag(&c, &p, &in, 39999));
    p.mag_tol_pct = 10u;
    /* the same sample again and again is taken as stuck (CTRL_LAW_STUCK_CYCLES identical) */
    in.mag = &m;
    m.coils_active = m.saturated = false;
    for (uint32_t k = 0u; k < CTRL_LAW_STUCK_CYCLES + 2u; k++) {
        (void)adcs_app_common_mag(&c, &p, &in, 50000);
    }
    assert_true(c.cnt.mag_stuck > 0u);
    assert_false(c.tlm.mag_ok);
}

/*
 * The knowledge source (adcs/adcs_est.h, est.src): the same bus as app_sequence's (gyro, star
 * tracker, magnetometer; no sun sensor board). With the star tracker the application reaches
 * POINTING (the control: the data do carry attitude); with the MEKF it must not: a TRIAD start
 * needs both vectors (step 4), so without sun vectors the filter stays NONE, the knowledge is
 * never valid, attitude is never fresh and DETUMBLE is never left; a POINTING command is
 * refused. OBC_EST says MEKF, filter NONE, no TRIAD, every cycle counted.
 */
static void mekf_without_sun(bool fixed)
{
    for (int pass = 0; pass < 2; pass++) {
        est_src = pass == 0 ? ADCS_KNOW_SRC_TRACKER : ADCS_KNOW_SRC_MEKF;
        core_with_app(fixed);
        const adcs_app_common_t *c = fixed ? &app_x.c : &app_l.c;
        uint32_t k = 0u;
        for (; k < 40u && core.mode == FSW_MODE_SAFE; k++) {
            (void)cycle(k, true, true, -1);
        }
        assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
        for (uint32_t j = 0u; j < 700u && core.mode == FSW_MODE_DETUMBLE; j++) {
            (void)cycle(k++, true, true, -1);
        }
        assert_int_equal(c->tlm.est.src, est_src);
        if (est_src == ADCS_KNOW_SRC_TRACKER) {
            assert_int_equal(core.mode, FSW_MODE_POINTING);
            continue;
        }
        assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
        assert_int_equal(c->tlm.est.filter, MEKF_NONE);
        assert_int_equal(c->est_cnt.triad, 0u);
        assert_int_equal(c->est_cnt.mag_updates + c->est_cnt.sun_updates, 0u);
        assert_true(c->est_cnt.cycles >= k - 20u);
        (void)cycle(k++, true, true, FSW_MODE_POINTING);
        assert_int_equal(core.mode, FSW_MODE_DETUMBLE);
        assert_int_equal(c->cnt.cmd_rejected, 1u);
    }
    est_src = ADCS_KNOW_SRC_TRACKER;
}

static void test_mekf_without_sun_fixed(void **state)
{
    (void)state;
    mekf_without_sun(true);
}

static void test_mekf_without_sun_float(void **state)
{
    (void)state;
    mekf_without_sun(false);
}

/* A law that always drives the coils, and never sets the mode. */
static adcs_status_t always_on(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    (void)ctx;
    (void)in;
    memset(out, 0, sizeof(*out));
    out->m_uAm2[0] = 100000;
    out->enable = true;
    return ADCS_OK;
}

/* SAFE forces the coils off whatever the law commands (adcs/fsw_core.h law_owns_mode: the law
 * runs in SAFE too); the same law drives them in DETUMBLE (the control). */
static void test_safe_forces_the_coils_off(void **state)
{
    (void)state;
    for (int mode = FSW_MODE_SAFE; mode <= FSW_MODE_DETUMBLE; mode++) {
        fsw_core_config_t cfg;
        fsw_core_config_default(&cfg);
        cfg.law_owns_mode = true;
        cfg.law = always_on;
        cfg.initial_mode = (uint8_t)mode;
        assert_int_equal(fsw_core_init(&core, &cfg), ADCS_OK);
        uint32_t commands = 0u;
        for (uint32_t k = 0u; k < 5u; k++) {
            adcs_can_frame_t out[8];
            uint32_t n = 0u, n2 = 0u;
            const uint64_t t = (uint64_t)k * 100000u;
            assert_int_equal(fsw_core_step(&core, t, NULL, 0u, out, 8u, &n), ADCS_OK);
            assert_int_equal(fsw_core_step(&core, t + 21000u, NULL, 0u, out + n, 8u - n, &n2), ADCS_OK);
            for (uint32_t i = 0u; i < n + n2; i++) {
                if (out[i].id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
                    struct adcs_icd_mtq_cmd_t c;
                    (void)adcs_icd_mtq_cmd_unpack(&c, out[i].data, out[i].dlc);
                    assert_int_equal(c.mtq_cmd_enable, mode == FSW_MODE_SAFE ? 0u : 1u);
                    commands++;
                }
            }
        }
        assert_int_equal(commands, 5u);
    }
}

/* A frame stamped after the command phase, handed in with others in one step, closes the
 * window and is still taken (stale for this cycle, counted), and so is the one after it. */
static void test_late_frames_are_taken_stale(void **state)
{
    (void)state;
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    assert_int_equal(fsw_core_init(&core, &cfg), ADCS_OK);
    adcs_can_frame_t out[8], in[2];
    uint32_t n = 0u;
    assert_int_equal(fsw_core_step(&core, 0u, NULL, 0u, out, 8u, &n), ADCS_OK);
    const uint8_t sync = core.sync_counter;
    for (int i = 0; i < 2; i++) {
        struct adcs_icd_mag_meas_t m = {10000, -6000, 8000, sync, (uint8_t)i, 0, 0, 1};
        in[i] = (adcs_can_frame_t){.id = ADCS_ICD_MAG_MEAS_FRAME_ID, .dlc = 8,
                                   .t_us = 25000u + (uint64_t)i * 1000u}; /* after the 20 ms */
        (void)adcs_icd_mag_meas_pack(in[i].data, &m, 8);
    }
    const uint32_t stale0 = fsw_core_stale(&core), rej0 = fsw_core_rejected(&core);
    assert_int_equal(fsw_core_step(&core, 30000u, in, 2u, out, 8u, &n), ADCS_OK);
    print_message("late frames: stale %lu -> %lu, rejected %lu -> %lu\n", (unsigned long)stale0,
                  (unsigned long)fsw_core_stale(&core), (unsigned long)rej0,
                  (unsigned long)fsw_core_rejected(&core));
    assert_int_equal(fsw_core_rejected(&core) - rej0, 2u);
    assert_int_equal(fsw_core_stale(&core) - stale0, 2u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orb_validate),
        cmocka_unit_test(test_orb_circular_closed_form),
        cmocka_unit_test(test_orb_j2_rates),
        cmocka_unit_test(test_know_propagation_outage),
        cmocka_unit_test(test_know_bias),
        cmocka_unit_test(test_know_fix_gate),
        cmocka_unit_test(test_app_sequence_fixed),
        cmocka_unit_test(test_app_sequence_float),
        cmocka_unit_test(test_app_set_params_keeps_the_mode_fixed),
        cmocka_unit_test(test_app_set_params_keeps_the_mode_float),
        cmocka_unit_test(test_est_defaults),
        cmocka_unit_test(test_app_common_mag),
        cmocka_unit_test(test_mekf_without_sun_fixed),
        cmocka_unit_test(test_mekf_without_sun_float),
        cmocka_unit_test(test_app_contract_fixed),
        cmocka_unit_test(test_app_contract_float),
        cmocka_unit_test(test_safe_forces_the_coils_off),
        cmocka_unit_test(test_late_frames_are_taken_stale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
