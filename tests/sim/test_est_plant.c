/*
 * Attitude determination and residual-dipole estimation in a realistic setting: the plant
 * library (sim/) with the 3U preset in its full environment (IGRF-14 degree 13, gravity
 * gradient, residual dipole, aerodynamic and solar-pressure torques, conical shadow), the
 * emulated magnetometer, attitude sensor (gyro only: the star tracker is not used) and coarse
 * sun sensor boards, their frames decoded by the flight drivers, and the flight units on top:
 * CSS least squares (adcs/drv_css.h), the onboard Sun model and shadow test (adcs/sun.h), the
 * truncated IGRF of the flight build (degree 8), TRIAD (adcs/triad.h) and the MEKF
 * (adcs/mekf.h) in float and fixed point on the same data, and the residual-dipole estimator
 * (adcs/rdip.h).
 *
 * Stand-ins (what the integrator's application supplies in flight): the position for the
 * IGRF reference and the shadow test is the plant's (the onboard orbit of fsw/adcs is not in
 * this loop), and the reference field is rotated from ECEF to ECI with the plant's Earth
 * rotation; the nadir for the gravity-gradient term of the dipole estimator comes from the
 * MEKF's attitude and the plant's position.
 *
 * Figures printed (the README quotes them): knowledge error RMS sunlit / in eclipse over the
 * second orbit, the time to CONVERGED and to an error below 2 deg for good, float against
 * fixed; the residual dipole against the scenario's after three orbits.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/drv.h"
#include "adcs/drv_css.h"
#include "adcs/igrf.h"
#include "adcs/mekf.h"
#include "adcs/rdip.h"
#include "adcs/sun.h"
#include "adcs/triad.h"
#include "sim/boards.h"
#include "sim/env_plant.h"
#include "sim/env_sun.h"
#include "sim/run.h"
#include "sim/scenario.h"

#define DEG (180.0 / M_PI)
/* Under AddressSanitizer (make SAN=asan unit-test) the runs are cut to a fraction of an orbit:
 * that build checks memory and undefined behaviour, the accuracy is checked by the plain one. */
#ifdef __SANITIZE_ADDRESS__
#define ORBIT_CYCLES 12000u
#define GOALS 0
#else
#define ORBIT_CYCLES 56770u
#define GOALS 1
#endif
#define Q30 1073741824.0
#define Q28 268435456.0
#define CYCLE_US 100000u

typedef struct {
    sim_run_t run;
    sim_scenario_t sc;
    sim_truth_t tr;
    double w_b[3];
    double sun_i_m[3];
    double nu;
    uint64_t t_k;
    uint8_t sync;
    sim_mag_board_t mag;
    sim_asb_board_t asb;
    sim_css_board_t css;
    drv_mag_t dmag;
    drv_asb_t dasb;
    drv_css_t dcss;
} h_t;

static void rot(double out[3], const double q[4], const double v[3])
{
    const double q0 = q[0], qv[3] = {q[1], q[2], q[3]};
    const double qq = qv[0] * qv[0] + qv[1] * qv[1] + qv[2] * qv[2];
    const double qd = qv[0] * v[0] + qv[1] * v[1] + qv[2] * v[2];
    const double c[3] = {v[1] * qv[2] - v[2] * qv[1], v[2] * qv[0] - v[0] * qv[2],
                         v[0] * qv[1] - v[1] * qv[0]};
    for (int i = 0; i < 3; i++) {
        out[i] = (q0 * q0 - qq) * v[i] + 2.0 * qd * qv[i] + 2.0 * q0 * c[i];
    }
}

static void unit(double v[3])
{
    const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++) {
        v[i] /= n;
    }
}

static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    const h_t *h = ctx;
    (void)t_us;
    memcpy(out->b_b_T, h->tr.b_b_T, sizeof(out->b_b_T));
    memset(out->i_coil_A, 0, sizeof(out->i_coil_A));
}

static void asb_truth(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    const h_t *h = ctx;
    (void)t_us;
    memcpy(out->q_bi, h->tr.q_bi, sizeof(out->q_bi));
    memcpy(out->w_bi_b, h->w_b, sizeof(out->w_bi_b));
}

static void css_truth(void *ctx, uint64_t t_us, sim_css_truth_t *out)
{
    const h_t *h = ctx;
    (void)t_us;
    double s[3] = {h->sun_i_m[0] - h->tr.r_i_m[0], h->sun_i_m[1] - h->tr.r_i_m[1],
                   h->sun_i_m[2] - h->tr.r_i_m[2]};
    const double d = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    unit(s);
    rot(out->s_b, h->tr.q_bi, s);
    out->flux_au2 = (ENV_AU_M / d) * (ENV_AU_M / d);
    out->nu = h->nu;
    double n[3] = {-h->tr.r_i_m[0], -h->tr.r_i_m[1], -h->tr.r_i_m[2]};
    out->r_m = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    unit(n);
    rot(out->nadir_b, h->tr.q_bi, n);
}

static adcs_status_t tx_mag(void *ctx, const adcs_can_frame_t *f)
{
    h_t *h = ctx;
    (void)drv_mag_rx(&h->dmag, f, h->sync);
    return ADCS_OK;
}

static adcs_status_t tx_asb(void *ctx, const adcs_can_frame_t *f)
{
    h_t *h = ctx;
    (void)drv_asb_rx(&h->dasb, f, h->sync);
    return ADCS_OK;
}

static adcs_status_t tx_css(void *ctx, const adcs_can_frame_t *f)
{
    h_t *h = ctx;
    (void)drv_css_rx(&h->dcss, f, h->sync);
    return ADCS_OK;
}

static void setup(h_t *h, bool full_env, const double w_po[3], uint64_t seed, bool albedo)
{
    char err[256];
    memset(h, 0, sizeof(*h));
    assert_int_equal(sim_scenario_load(&h->sc, "sim/scenarios/cubesat-3u.scn", err, sizeof(err)),
                     ADCS_OK);
    h->sc.seed = seed;
    memcpy(h->sc.w_po0_p_rad_s, w_po, sizeof(h->sc.w_po0_p_rad_s));
    if (!full_env) {
        h->sc.torque_on[SIM_TQ_AERO] = false;
        h->sc.torque_on[SIM_TQ_SRP] = false;
    }
    assert_int_equal(sim_run_init(&h->run, &h->sc), ADCS_OK);
    sim_mag_params_t mp;
    sim_asb_params_t ap;
    sim_css_params_t cp;
    sim_mag_params_default(&mp);
    sim_asb_params_default(&ap);
    sim_css_params_default(&cp);
    cp.albedo = albedo;
    assert_int_equal(sim_mag_init(&h->mag, &mp, seed, mag_truth, h, (sim_tx_t){tx_mag, h}), ADCS_OK);
    assert_int_equal(sim_asb_init(&h->asb, &ap, seed, asb_truth, h, (sim_tx_t){tx_asb, h}), ADCS_OK);
    assert_int_equal(sim_css_init(&h->css, &cp, seed, css_truth, h, (sim_tx_t){tx_css, h}), ADCS_OK);
    drv_mag_init(&h->dmag);
    drv_asb_init(&h->dasb);
    drv_css_init(&h->dcss);
}

/* Truth at t_k, then the boards answer SYNC through the flight drivers. */
static void cycle_sensors(h_t *h, uint32_t k)
{
    h->t_k = (uint64_t)k * CYCLE_US;
    assert_int_equal(sim_plant_truth(&h->run.plant, &h->tr), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        h->w_b[i] = 0.0;
        for (int j = 0; j < 3; j++) {
            h->w_b[i] += h->run.plant.a_bp[i][j] * h->tr.w_pi_p_rad_s[j];
        }
    }
    assert_int_equal(env_sun_pos_i(h->sun_i_m, env_plant_days_tt(&h->sc.epoch, (double)h->t_k * 1e-6)),
                     ADCS_OK);
    assert_int_equal(env_shadow_fraction(&h->nu, h->tr.r_i_m, h->sun_i_m, ENV_SHADOW_CONICAL), ADCS_OK);
    sim_mag_tick(&h->mag, h->t_k);
    sim_asb_tick(&h->asb, h->t_k);
    sim_css_tick(&h->css, h->t_k);
    h->sync = drv_sync_counter_next(h->sync);
    drv_mag_new_cycle(&h->dmag);
    drv_asb_new_cycle(&h->dasb);
    drv_css_new_cycle(&h->dcss);
    adcs_can_frame_t s;
    drv_sync_encode(&s, h->sync);
    s.t_us = h->t_k + 166u;
    sim_mag_rx(&h->mag, &s);
    sim_asb_rx(&h->asb, &s);
    sim_css_rx(&h->css, &s);
}

/* The flight IGRF (degree 8) at the true position, ECI, unit. */
static void mag_ref_i(const h_t *h, double r_i[3])
{
    igrf_field_float_t b;
    const float re[3] = {(float)h->tr.r_e_m[0], (float)h->tr.r_e_m[1], (float)h->tr.r_e_m[2]};
    const float year = (float)sim_time_decimal_year(&h->sc.epoch, (int64_t)h->t_k);
    assert_int_equal(igrf_ecef_float(&b, &igrf_tab_float_n08, 8u, year, re), ADCS_OK);
    double a_ei[3][3];
    sim_frames_ecef_from_eci(&h->run.plant.frames, (int64_t)h->t_k, a_ei);
    for (int i = 0; i < 3; i++) {
        r_i[i] = a_ei[0][i] * b.e_nT[0] + a_ei[1][i] * b.e_nT[1] + a_ei[2][i] * b.e_nT[2];
    }
    unit(r_i);
}

static double q_err_deg(const double qt[4], const double qe[4])
{
    const double d = fabs(qt[0] * qe[0] + qt[1] * qe[1] + qt[2] * qe[2] + qt[3] * qe[3]);
    /* 2 asin |vec(qe* qt)| is better conditioned than 2 acos |<qt, qe>| near 0 */
    const double s = sqrt(fmax(0.0, 1.0 - d * d));
    return 2.0 * atan2(s, d) * DEG;
}

typedef struct {
    mekf_float_t kf;
    mekf_fixed_t kx;
    bool init;
    double t_init_s, t_conv_fl_s, t_conv_fx_s, t_good_s;
    double sum_lit_fl, sum_lit_fx, sum_ecl_fl, sum_ecl_fx, max_fl_fx;
    long n_lit, n_ecl, sun_used, mag_used;
    sun_params_t sunp;
} est_t;

#define SIG_MAG_URAD 8700u   /* 0.5 deg: noise, bias, drift, IGRF truncation */
#define SIG_SUN_URAD 26000u  /* 1.5 deg: misalignment 0.5-1 deg, gain errors, quantisation */
/* with Earth albedo on the photodiodes: a nadir-facing one reads up to 25 % of the Sun */
#define SIG_SUN_ALB_URAD 87000u /* 5 deg */

/* One cycle of the flight side; returns the float filter's error [deg] (or -1 before init). */
static double flight_cycle(h_t *h, est_t *e, const mekf_params_t *p, uint32_t sig_sun)
{
    const double t_s = (double)h->t_k * 1e-6;
    /* references */
    double rm[3];
    mag_ref_i(h, rm);
    vec3_fl_t sun_fl;
    vec3_fx_t sun_fx;
    float dist_fl;
    int32_t dist_fx;
    assert_int_equal(sun_float_eci(&sun_fl, &dist_fl, &e->sunp, h->t_k), ADCS_OK);
    assert_int_equal(sun_fixed_eci(&sun_fx, &dist_fx, &e->sunp, h->t_k), ADCS_OK);
    const float rpos[3] = {(float)h->tr.r_i_m[0], (float)h->tr.r_i_m[1], (float)h->tr.r_i_m[2]};
    float vis;
    assert_int_equal(sun_float_visible(&vis, rpos, &sun_fl), ADCS_OK);
    /* measurements */
    css_sun_float_t cf;
    css_sun_fixed_t cx;
    assert_int_equal(css_float_sun(&cf, &h->dcss.sample, &css_params_default), ADCS_OK);
    assert_int_equal(css_fixed_sun(&cx, &h->dcss.sample, &css_params_default), ADCS_OK);
    const bool sun_ok = h->dcss.fresh && cf.valid && cx.valid && vis >= 0.99f;
    const bool mag_ok = h->dmag.fresh && !h->dmag.sample.coils_active;
    const int32_t *bm = h->dmag.sample.b_s_nT;
    const vec3_fl_t mb_fl = {(float)bm[0], (float)bm[1], (float)bm[2]};
    const vec3_fx_t mb_fx = {bm[0], bm[1], bm[2]};
    const vec3_fl_t rm_fl = {(float)rm[0], (float)rm[1], (float)rm[2]};
    const vec3_fx_t rm_fx = {(int32_t)lround(rm[0] * Q30), (int32_t)lround(rm[1] * Q30),
                             (int32_t)lround(rm[2] * Q30)};
    if (!e->init && mag_ok && sun_ok) {
        quat_fl_t qf;
        quat_fx_t qx;
        const vec3_fl_t zf = {0, 0, 0};
        const vec3_fx_t zx = {0, 0, 0};
        if (fl_triad(&qf, &mb_fl, &cf.s_b, &rm_fl, &sun_fl) == ADCS_OK &&
            fx_triad(&qx, &mb_fx, &cx.s_b, &rm_fx, &sun_fx) == ADCS_OK) {
            assert_int_equal(mekf_float_init_attitude(&e->kf, p, &qf, &zf), ADCS_OK);
            assert_int_equal(mekf_fixed_init_attitude(&e->kx, p, &qx, &zx), ADCS_OK);
            e->init = true;
            e->t_init_s = t_s;
        }
    }
    double err = -1.0;
    if (e->init) {
        /* the schedule of adcs/mekf.h: at most one vector a cycle (the Cortex-M3 budget), none
         * in the cycle whose propagation folds the process noise; the sun on odd cycles when
         * it is seen, the magnetometer otherwise */
        const bool fold = mekf_fold_due(&e->kx.c, p, CYCLE_US);
        const bool odd = ((h->t_k / CYCLE_US) & 1u) != 0u;
        const bool use_sun = !fold && sun_ok && odd;
        const bool use_mag = !fold && mag_ok && !use_sun;
        if (use_mag) {
            (void)mekf_float_update(&e->kf, p, MEKF_MEAS_MAG, &mb_fl, &rm_fl, SIG_MAG_URAD);
            (void)mekf_fixed_update(&e->kx, p, MEKF_MEAS_MAG, &mb_fx, &rm_fx, SIG_MAG_URAD);
            e->mag_used++;
        }
        if (use_sun) {
            (void)mekf_float_update(&e->kf, p, MEKF_MEAS_SUN, &cf.s_b, &sun_fl, sig_sun);
            (void)mekf_fixed_update(&e->kx, p, MEKF_MEAS_SUN, &cx.s_b, &sun_fx, sig_sun);
            e->sun_used++;
        }
        const double qf[4] = {e->kf.q_bi.q0, e->kf.q_bi.q1, e->kf.q_bi.q2, e->kf.q_bi.q3};
        const double qx[4] = {e->kx.q_bi.q0 / Q30, e->kx.q_bi.q1 / Q30, e->kx.q_bi.q2 / Q30,
                              e->kx.q_bi.q3 / Q30};
        err = q_err_deg(h->tr.q_bi, qf);
        const double err_fx = q_err_deg(h->tr.q_bi, qx);
        e->max_fl_fx = fmax(e->max_fl_fx, q_err_deg(qf, qx));
        if (e->t_conv_fl_s < 0.0 && e->kf.c.flag == MEKF_CONVERGED) {
            e->t_conv_fl_s = t_s;
        }
        if (e->t_conv_fx_s < 0.0 && e->kx.c.flag == MEKF_CONVERGED) {
            e->t_conv_fx_s = t_s;
        }
        if (err > 2.0 || err_fx > 2.0) {
            e->t_good_s = -1.0;
        } else if (e->t_good_s < 0.0) {
            e->t_good_s = t_s;
        }
        if (t_s > 5677.0) {
            if (h->nu >= 1.0) {
                e->sum_lit_fl += err * err;
                e->sum_lit_fx += err_fx * err_fx;
                e->n_lit++;
            } else if (h->nu <= 0.0) {
                e->sum_ecl_fl += err * err;
                e->sum_ecl_fx += err_fx * err_fx;
                e->n_ecl++;
            }
        }
        /* propagate to t_k+1 with this cycle's gyro */
        if (h->dasb.gyro_fresh) {
            const int32_t *g = h->dasb.gyro.w_bi_g_urad_s;
            const vec3_fl_t wf = {(float)g[0] * 1e-6f, (float)g[1] * 1e-6f, (float)g[2] * 1e-6f};
            const vec3_fx_t wx = {(int32_t)lround(g[0] * 1e-6 * Q28), (int32_t)lround(g[1] * 1e-6 * Q28),
                                  (int32_t)lround(g[2] * 1e-6 * Q28)};
            assert_int_equal(mekf_float_propagate(&e->kf, p, &wf, CYCLE_US), ADCS_OK);
            assert_int_equal(mekf_fixed_propagate(&e->kx, p, &wx, CYCLE_US), ADCS_OK);
        }
    }
    return err;
}

static void est_init(est_t *e, const h_t *h)
{
    memset(e, 0, sizeof(*e));
    mekf_float_init(&e->kf);
    mekf_fixed_init(&e->kx);
    e->t_conv_fl_s = e->t_conv_fx_s = e->t_good_s = -1.0;
    e->sunp.tt_j2000_us_at_t0 = llround(env_plant_days_tt(&h->sc.epoch, 0.0) * 86400e6);
}

static void run_two_orbits(bool albedo)
{
    static h_t h;
    static est_t e;
    const double w_po[3] = {0.05, -0.03, 0.02}; /* the preset's tumble: 3.4 deg/s */
    setup(&h, true, w_po, 1u, albedo);
    est_init(&e, &h);
    const mekf_params_t *p = &mekf_params_default;
    const uint32_t n = 2u * ORBIT_CYCLES;
    for (uint32_t k = 0u; k < n; k++) {
        cycle_sensors(&h, k);
        (void)flight_cycle(&h, &e, p, albedo ? SIG_SUN_ALB_URAD : SIG_SUN_URAD);
        assert_int_equal(sim_plant_step_to(&h.run.plant, (int64_t)(h.t_k + CYCLE_US)), ADCS_OK);
    }
    const double lit_fl = sqrt(e.sum_lit_fl / (double)e.n_lit), lit_fx = sqrt(e.sum_lit_fx / (double)e.n_lit);
    const double ecl_fl = sqrt(e.sum_ecl_fl / (double)e.n_ecl), ecl_fx = sqrt(e.sum_ecl_fx / (double)e.n_ecl);
    print_message("MEKF, 3U full environment, CSS albedo %s, tumbling 3.4 deg/s, two orbits: "
                  "TRIAD start at "
                  "%.1f s; CONVERGED at %.1f s (float) / %.1f s (fixed); error below 2 deg for "
                  "good from %.1f s; second orbit: sunlit RMS %.3f / %.3f deg (%ld cycles), "
                  "eclipse RMS %.3f / %.3f deg (%ld cycles) (float / fixed); |float - fixed| max "
                  "%.4f deg; vectors used: mag %ld, sun %ld; gated mag %u / %u, sun %u / %u; "
                  "flags %d / %d, NIS watch %.2f\n",
                  albedo ? "on" : "off", e.t_init_s, e.t_conv_fl_s, e.t_conv_fx_s, e.t_good_s, lit_fl, lit_fx, e.n_lit,
                  ecl_fl, ecl_fx, e.n_ecl, e.max_fl_fx, e.mag_used, e.sun_used,
                  e.kf.c.cnt.gated[MEKF_MEAS_MAG], e.kx.c.cnt.gated[MEKF_MEAS_MAG],
                  e.kf.c.cnt.gated[MEKF_MEAS_SUN], e.kx.c.cnt.gated[MEKF_MEAS_SUN], e.kf.c.flag,
                  e.kx.c.flag, e.kx.c.nis_ewma_q16 / 65536.0);
    /* the run starts in eclipse (the first sun vector comes at the first sunlit cycle) */
    assert_true(e.init && e.t_init_s < 1200.0);
    if (!GOALS) {
        return;
    }
    assert_true(e.t_conv_fl_s >= 0.0 && e.t_conv_fl_s < 5677.0);
    assert_true(e.t_conv_fx_s >= 0.0 && e.t_conv_fx_s < 5677.0);
    assert_true(e.t_good_s >= 0.0 && e.t_good_s < 5677.0);
    assert_true(e.n_lit > 20000 && e.n_ecl > 10000);
    /* the goals (sunlit 2 deg, eclipse 5 deg, float and fixed within 0.1 deg); measured without
     * albedo 0.21 / 0.19 / 0.05 deg, with 0.36 / 0.19 / 0.05 deg */
    assert_true(lit_fl <= 2.0 && lit_fx <= 2.0);
    assert_true(ecl_fl <= 5.0 && ecl_fx <= 5.0);
    assert_true(e.max_fl_fx <= 0.1);
    if (!albedo) {
        assert_true(lit_fl <= 0.5 && ecl_fl <= 0.5);
    }
    assert_int_equal(e.kx.c.flag, MEKF_CONVERGED);
    assert_int_equal(e.kx.c.cnt.saturations, 0u);
}

static void test_mekf_two_orbits_full_environment(void **state)
{
    (void)state;
    run_two_orbits(false);
}

static void test_mekf_two_orbits_with_albedo(void **state)
{
    (void)state;
    run_two_orbits(true);
}

/* The residual dipole over three orbits: the MEKF as above gives the rate less its bias and
 * the attitude for the nadir; no coil command (m_cmd = 0). */
static void run_rdip(bool full_env, double rel_out[2][3], double sig_out[2][3], uint32_t *n_int)
{
    static h_t h;
    static est_t e;
    static rdip_float_t rf;
    static rdip_fixed_t rx;
    const double w_po[3] = {0.004, -0.002, 0.003}; /* slow, as in pointing */
    setup(&h, full_env, w_po, 3u, false);
    est_init(&e, &h);
    rdip_float_init(&rf);
    rdip_fixed_init(&rx);
    const mekf_params_t *p = &mekf_params_default;
    const rdip_params_t *rp = &rdip_params_default;
    const uint32_t n = 3u * ORBIT_CYCLES;
    for (uint32_t k = 0u; k < n; k++) {
        cycle_sensors(&h, k);
        (void)flight_cycle(&h, &e, p, SIG_SUN_URAD);
        const bool ok = e.init && h.dasb.gyro_fresh && h.dmag.fresh && e.kx.c.flag == MEKF_CONVERGED;
        const int32_t *g = h.dasb.gyro.w_bi_g_urad_s;
        double nad_i[3] = {-h.tr.r_i_m[0], -h.tr.r_i_m[1], -h.tr.r_i_m[2]}, nf[3], nx[3];
        unit(nad_i);
        const double qf[4] = {e.kf.q_bi.q0, e.kf.q_bi.q1, e.kf.q_bi.q2, e.kf.q_bi.q3};
        const double qx[4] = {e.kx.q_bi.q0 / Q30, e.kx.q_bi.q1 / Q30, e.kx.q_bi.q2 / Q30, e.kx.q_bi.q3 / Q30};
        rot(nf, qf, nad_i);
        rot(nx, qx, nad_i);
        const double *r = h.tr.r_i_m, *v = h.tr.v_i_m_s;
        const double hx = r[1] * v[2] - r[2] * v[1], hy = r[2] * v[0] - r[0] * v[2],
                     hz = r[0] * v[1] - r[1] * v[0];
        const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        const double w_o = sqrt(hx * hx + hy * hy + hz * hz) / r2;
        const vec3_fl_t wf = {(float)(g[0] * 1e-6) - e.kf.bias_rad_s.x, (float)(g[1] * 1e-6) - e.kf.bias_rad_s.y,
                              (float)(g[2] * 1e-6) - e.kf.bias_rad_s.z};
        const vec3_fx_t wx = {(int32_t)lround(g[0] * 1e-6 * Q28) - e.kx.bias_rad_s.x,
                              (int32_t)lround(g[1] * 1e-6 * Q28) - e.kx.bias_rad_s.y,
                              (int32_t)lround(g[2] * 1e-6 * Q28) - e.kx.bias_rad_s.z};
        const int32_t *bm = h.dmag.sample.b_s_nT;
        const vec3_fl_t bf = {(float)bm[0], (float)bm[1], (float)bm[2]};
        const vec3_fl_t zf = {0, 0, 0};
        const vec3_fx_t zx = {0, 0, 0};
        const vec3_fl_t nadf = {(float)nf[0], (float)nf[1], (float)nf[2]};
        const vec3_fx_t nadx = {(int32_t)lround(nx[0] * Q30), (int32_t)lround(nx[1] * Q30),
                                (int32_t)lround(nx[2] * Q30)};
        assert_int_equal(rdip_float_step(&rf, rp, &wf, &bf, &zf, &nadf, (float)w_o, CYCLE_US, ok), ADCS_OK);
        assert_int_equal(rdip_fixed_step(&rx, rp, &wx, bm, &zx, &nadx, (int32_t)lround(w_o * Q28),
                                         CYCLE_US, ok), ADCS_OK);
        assert_int_equal(sim_plant_step_to(&h.run.plant, (int64_t)(h.t_k + CYCLE_US)), ADCS_OK);
    }
    rdip_float_out_t of;
    rdip_fixed_out_t ox;
    assert_int_equal(rdip_float_estimate(&of, &rf, rp), ADCS_OK);
    assert_int_equal(rdip_fixed_estimate(&ox, &rx, rp), ADCS_OK);
    const double *m = h.sc.env.m_res_b_Am2;
    const double ef[3] = {of.m_res_Am2.x, of.m_res_Am2.y, of.m_res_Am2.z};
    const double ex[3] = {ox.m_res_Am2.x / 16777216.0, ox.m_res_Am2.y / 16777216.0, ox.m_res_Am2.z / 16777216.0};
    const double sf[3] = {of.sigma_Am2.x, of.sigma_Am2.y, of.sigma_Am2.z};
    for (int i = 0; i < 3; i++) {
        rel_out[0][i] = (ef[i] - m[i]) / fabs(m[i]);
        rel_out[1][i] = (ex[i] - m[i]) / fabs(m[i]);
        sig_out[0][i] = sf[i];
        sig_out[1][i] = ox.sigma_uAm2[i] * 1e-6;
    }
    *n_int = of.intervals;
    print_message("MEKF in the same run (slow rotation, orbits 2-3): sunlit RMS %.3f / %.3f deg, "
                  "eclipse RMS %.3f / %.3f deg (float / fixed)\n",
                  sqrt(e.sum_lit_fl / (double)(e.n_lit > 0 ? e.n_lit : 1)),
                  sqrt(e.sum_lit_fx / (double)(e.n_lit > 0 ? e.n_lit : 1)),
                  sqrt(e.sum_ecl_fl / (double)(e.n_ecl > 0 ? e.n_ecl : 1)),
                  sqrt(e.sum_ecl_fx / (double)(e.n_ecl > 0 ? e.n_ecl : 1)));
    print_message("residual dipole, 3U, %s, 3 orbits (%u intervals of 10 s; valid %d / %d): truth "
                  "(%.5f %.5f %.5f) A m^2; float (%.5f %.5f %.5f) sigma (%.1e %.1e %.1e); fixed "
                  "(%.5f %.5f %.5f) sigma (%.1e %.1e %.1e); error per axis float %+.1f %+.1f %+.1f "
                  "%%, fixed %+.1f %+.1f %+.1f %%\n",
                  full_env ? "full environment" : "gravity gradient + residual dipole",
                  of.intervals, of.valid, ox.valid, m[0], m[1], m[2], ef[0], ef[1], ef[2], sf[0],
                  sf[1], sf[2], ex[0], ex[1], ex[2], sig_out[1][0], sig_out[1][1], sig_out[1][2],
                  100 * rel_out[0][0], 100 * rel_out[0][1], 100 * rel_out[0][2],
                  100 * rel_out[1][0], 100 * rel_out[1][1], 100 * rel_out[1][2]);
}

static void test_residual_dipole_three_orbits(void **state)
{
    (void)state;
    double rel[2][3], sig[2][3];
    uint32_t n;
    run_rdip(false, rel, sig, &n);
    if (!GOALS) {
        return;
    }
    assert_true(n > 1000u);
    for (int f = 0; f < 2; f++) {
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(rel[f][i]) <= 0.10);
        }
    }
}

static void test_residual_dipole_full_environment(void **state)
{
    (void)state;
    double rel[2][3], sig[2][3];
    uint32_t n;
    run_rdip(true, rel, sig, &n);
    if (!GOALS) {
        return;
    }
    assert_true(n > 1000u);
    /* measured -3.0 / +4.2 / +3.7 %: the aerodynamic and solar torques are not in the model */
    for (int f = 0; f < 2; f++) {
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(rel[f][i]) <= 0.10);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mekf_two_orbits_full_environment),
        cmocka_unit_test(test_mekf_two_orbits_with_albedo),
        cmocka_unit_test(test_residual_dipole_three_orbits),
        cmocka_unit_test(test_residual_dipole_full_environment),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
