/*
 * The application's attitude knowledge without a star tracker and its residual-dipole plumbing
 * (adcs/adcs_est.h), both builds, through the public API only.
 *
 * Truth (double, tests/fsw/support/ref_mekf.h): a tumbling body at about 0.6 deg/s with a
 * drawn gyro bias of the MEKF's initial sigma (5e-4 rad/s), the gyro's angle and rate random
 * walk of mekf_params_default, gyro samples quantised to the driver's 20 urad/s. The orbit is
 * the flight's own (orb_*_at: the onboard orbit is not under test here): a 500 km polar orbit
 * whose plane is normal to the Sun of 2026-03-20 (RAAN 90 deg), so the spacecraft is lit all
 * along. The Earth-fixed field is a centred dipole (30 uT at the equator) at the onboard
 * Earth-fixed position; the magnetometer reads A(q) R3(theta)^T b_e plus 0.3 deg of noise in
 * whole nT. The Sun is the onboard model's (adcs/sun.h, held by test_sun); the six photodiodes
 * of css_params_default read gain cos(angle) + dark plus 2 uA of noise, in the board's 4 uA
 * steps. Everything the estimator is given is what the application gives it.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_est.h"
#include "adcs/consts.h"
#include "adcs/orb.h"
#include "adcs/sun.h"
#include "support/ref_math.h"
#include "support/ref_mekf.h"

#define DEG (180.0 / REF_PI)
#define Q28 268435456.0
#define Q30 1073741824.0
#define CYCLE_US 100000u

/* what the photodiodes see this cycle */
typedef enum {
    CSS_TRUE,       /* the Sun */
    CSS_NONE,       /* no sample (board silent) */
    CSS_DARK,       /* every channel at dark current */
    CSS_TWO,        /* only two photodiodes lit (no vector) */
    CSS_NADIR,      /* a "sun" at nadir (Earth albedo dominating) */
    CSS_TILTED,     /* the Sun seen 40 deg away from where it is (a wrong vector) */
} css_case_t;

typedef struct {
    bool fixed;
    adcs_est_params_t p;
    know_params_t kp;
    orb_fixed_t ox;
    orb_float_t ol;
    orb_fixed_state_t sx;
    orb_float_state_t sl;
    adcs_est_fixed_t ex;
    adcs_est_float_t el;
    ref_truth_t tr;
    uint64_t rng;
    uint32_t k;               /* next cycle */
    uint32_t open, odd_open;  /* cycles without a fold since cycles() began, the odd ones (the sun's) */
    double q_true[4];         /* the truth at the last cycle */
    double gyro[3];           /* the gyro sample of the coming step */
    double sun_cos_min;       /* the least sub-satellite Sun cosine an albedo feed saw */
    drv_gyro_sample_t g;
    drv_mag_sample_t m;
    drv_css_sample_t css;
} run_t;

static run_t run_a, run_b;

static const adcs_est_common_t *com(const run_t *r)
{
    return r->fixed ? &r->ex.c : &r->el.c;
}

static mekf_flag_t flag(const run_t *r)
{
    return r->fixed ? r->ex.k.c.flag : r->el.k.c.flag;
}

static void est_q(const run_t *r, double q[4])
{
    if (r->fixed) {
        q[0] = r->ex.q_bi.q0 / Q30, q[1] = r->ex.q_bi.q1 / Q30;
        q[2] = r->ex.q_bi.q2 / Q30, q[3] = r->ex.q_bi.q3 / Q30;
    } else {
        q[0] = r->el.q_bi.q0, q[1] = r->el.q_bi.q1, q[2] = r->el.q_bi.q2, q[3] = r->el.q_bi.q3;
    }
}

/* the knowledge's bias [rad/s] */
static void est_bias(const run_t *r, double b[3])
{
    if (r->fixed) {
        b[0] = r->ex.k.bias_rad_s.x / Q28, b[1] = r->ex.k.bias_rad_s.y / Q28;
        b[2] = r->ex.k.bias_rad_s.z / Q28;
    } else {
        b[0] = r->el.k.bias_rad_s.x, b[1] = r->el.k.bias_rad_s.y, b[2] = r->el.k.bias_rad_s.z;
    }
}

static double att_err_deg(const run_t *r)
{
    double qe[4], d[3];
    est_q(r, qe);
    ref_att_error(d, r->q_true, qe);
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * DEG;
}

static bool valid(const run_t *r, uint64_t t)
{
    return r->fixed ? adcs_est_fixed_valid(&r->ex, &r->kp, t) : adcs_est_float_valid(&r->el, &r->kp, t);
}

/* the orbit's ascending node [rad] (the albedo runs: 0, the Sun near +x in the orbit's plane,
 * the sub-point at local noon; else pi/2, a dawn-dusk orbit whose sub-point is at the
 * terminator) */
static double run_raan_rad = 0.5 * REF_PI;

static void run_init(run_t *r, bool fixed, uint64_t seed)
{
    memset(r, 0, sizeof(*r));
    r->fixed = fixed;
    r->p = adcs_est_params_default;
    r->p.src = (uint8_t)ADCS_KNOW_SRC_MEKF;
    r->p.alb_q30 = 0; /* the synthetic photodiodes here carry no Earth albedo: no prediction */
    r->kp = know_params_default;
    const double mu = ADCS_MU_EARTH_M3_S2, a = 6878137.0, n = sqrt(mu / (a * a * a));
    const orb_uplink_t u = {
        .a_m = (int32_t)llround(a),
        .n_rev_day_q32 = (uint64_t)llround(n * 86400.0 / (2 * REF_PI) * 4294967296.0),
        .e_q30 = 0, .i_q28 = (int32_t)llround(0.5 * REF_PI * Q28),
        .raan_q28 = (int32_t)llround(run_raan_rad * Q28), .argp_q28 = 0, .m_q28 = 0,
        .t_epoch_us = 0, .era0_q28 = (int32_t)llround(0.5 * Q28), .j2 = 1u,
        .year0_q20 = (int32_t)(2026.21 * 1048576.0),
    };
    assert_int_equal(orb_fixed_init(&r->ox, &u), ADCS_OK);
    assert_int_equal(orb_float_init(&r->ol, &u), ADCS_OK);
    adcs_est_fixed_init(&r->ex);
    adcs_est_float_init(&r->el);
    const mekf_params_t *mp = &r->p.mekf;
    ref_truth_init(&r->tr, seed, mp->arw_nrad_sqrt_s * 1e-9, mp->rrw_prad_s_sqrt_s * 1e-12,
                   mp->bias0_sigma_nrad_s * 1e-9, 0.01);
    r->rng = seed * 7919u + 3u;
    r->sun_cos_min = 2.0;
}

/* The Earth-fixed dipole at r_e [nT]: B0 (R/r)^3 (3 (m.r^) r^ - m), m = -z. */
static void dipole_e(double b[3], const double r_e[3])
{
    const double rn = sqrt(r_e[0] * r_e[0] + r_e[1] * r_e[1] + r_e[2] * r_e[2]);
    const double s = 30000.0 * pow(6371200.0 / rn, 3.0);
    const double u[3] = {r_e[0] / rn, r_e[1] / rn, r_e[2] / rn};
    const double mr = -u[2];
    for (int i = 0; i < 3; i++) {
        b[i] = s * (3.0 * mr * u[i] - (i == 2 ? -1.0 : 0.0));
    }
}

/* v rotated by deg in the plane of v and w, the way that changes v . w the most. */
static void tilt(double v[3], const double w[3], double deg)
{
    const double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double vw = (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / wn;
    double u[3], un = 0.0; /* the unit part of w normal to v */
    for (int i = 0; i < 3; i++) {
        u[i] = w[i] / wn - vw * v[i];
        un += u[i] * u[i];
    }
    un = sqrt(un);
    const double a = deg / DEG, th = acos(vw);
    /* towards w or away from it, whichever moves the angle further from 0 and 180 deg */
    const double sg = fabs(cos(th - a) - vw) > fabs(cos(th + a) - vw) ? 1.0 : -1.0;
    for (int i = 0; i < 3; i++) {
        v[i] = v[i] * cos(a) + sg * u[i] / un * sin(a);
    }
}

typedef struct {
    bool gyro, mag, mag_ok, b_e;
    css_case_t css;
    bool wrong_era;           /* the negative control: the field measured with R3(theta) b_e */
    bool albedo;              /* the Earth's albedo on the photodiodes (albedo_uA) */
} feed_t;

static const feed_t ALL = {true, true, true, true, CSS_TRUE, false, false};

/* When set, called in cycle_at after the measurements, before the estimator's cycle. */
static void (*cycle_edit)(run_t *r);

/* One cycle at t = k cycle: the measurements of the truth at t, the estimator's cycle, then
 * the truth one cycle on. Returns the estimator's status. */
static adcs_status_t cycle_at(run_t *r, const feed_t *f, uint64_t t)
{
    memcpy(r->q_true, r->tr.q, sizeof(r->q_true));
    double g[3];
    ref_truth_step(&r->tr, CYCLE_US * 1e-6, g); /* the sample of [t, t + cycle] */
    for (int i = 0; i < 3; i++) {
        r->g.w_bi_g_urad_s[i] = 20 * (int32_t)lround(g[i] * 1e6 / 20.0);
    }
    r->g.t_us = t + 400u;
    /* the onboard orbit at t, both builds' (the truth's position) */
    assert_int_equal(orb_fixed_at(&r->ox, t, &r->sx), ADCS_OK);
    assert_int_equal(orb_float_at(&r->ol, t, &r->sl), ADCS_OK);
    double r_e[3], b_e[3];
    for (int i = 0; i < 3; i++) {
        r_e[i] = r->fixed ? (double)r->sx.r_e_m[i] : (double)r->sl.r_e_m[i];
    }
    dipole_e(b_e, r_e);
    const double c = r->fixed ? r->sx.cos_era_q30 / Q30 : r->sl.cos_era;
    const double s = r->fixed ? r->sx.sin_era_q30 / Q30 : r->sl.sin_era;
    /* b_i = R3(theta)^T b_e, the rotation that takes the onboard r_e to its r_i */
    const double sg = f->wrong_era ? -1.0 : 1.0;
    const double b_i[3] = {c * b_e[0] - sg * s * b_e[1], sg * s * b_e[0] + c * b_e[1], b_e[2]};
    const double r_i0 = c * r_e[0] - s * r_e[1], r_i1 = s * r_e[0] + c * r_e[1];
    const double r_i[2] = {r->fixed ? (double)r->sx.r_i_m[0] : (double)r->sl.r_i_m[0],
                           r->fixed ? (double)r->sx.r_i_m[1] : (double)r->sl.r_i_m[1]};
    assert_true(fabs(r_i0 - r_i[0]) < 50.0 && fabs(r_i1 - r_i[1]) < 50.0);
    double m_b[3];
    ref_truth_measure(&r->tr, m_b, b_i, 0.3 / DEG);
    const double bn = sqrt(b_i[0] * b_i[0] + b_i[1] * b_i[1] + b_i[2] * b_i[2]);
    for (int i = 0; i < 3; i++) {
        r->m.b_s_nT[i] = (int32_t)lround(m_b[i] * bn);
    }
    r->m.t_us = t + 11000u;
    /* the Sun, body frame, as the case has it */
    vec3_fl_t s_if;
    float au;
    assert_int_equal(sun_float_eci(&s_if, &au, &r->p.sun, t), ADCS_OK);
    double s_i[3] = {s_if.x, s_if.y, s_if.z}, s_b[3];
    if (f->css == CSS_NADIR) {
        const double *rh = r->fixed ? (const double[3]){r->sx.r_hat_i.x / Q30, r->sx.r_hat_i.y / Q30,
                                                         r->sx.r_hat_i.z / Q30}
                                    : (const double[3]){r->sl.r_hat_i.x, r->sl.r_hat_i.y, r->sl.r_hat_i.z};
        for (int i = 0; i < 3; i++) {
            s_i[i] = -rh[i];
        }
    } else if (f->css == CSS_TILTED) {
        tilt(s_i, b_i, 40.0);
    }
    ref_rotate(s_b, r->q_true, s_i);
    /* the Earth's albedo per photodiode, the flight's model in double (fsw/adcs/est_num.c,
     * albedo_correct: a max(0, s_i . r_hat_i) F(x_k) gain_k, F Howell's view factor of a sphere
     * to a plate with its quadratic join), from the truth's nadir and the onboard orbit */
    double alb[DRV_CSS_MAX] = {0};
    if (f->albedo) {
        const double rh[3] = {r->fixed ? r->sx.r_hat_i.x / Q30 : r->sl.r_hat_i.x,
                              r->fixed ? r->sx.r_hat_i.y / Q30 : r->sl.r_hat_i.y,
                              r->fixed ? r->sx.r_hat_i.z / Q30 : r->sl.r_hat_i.z};
        const double rm = r->fixed ? (double)r->sx.r_m : (double)r->sl.r_m;
        const double sun_cos = s_i[0] * rh[0] + s_i[1] * rh[1] + s_i[2] * rh[2];
        const double n_i[3] = {-rh[0], -rh[1], -rh[2]};
        double nb[3];
        ref_rotate(nb, r->q_true, n_i);
        const double sr = SUN_R_EARTH_M / rm, a = adcs_est_params_default.alb_q30 / Q30;
        r->sun_cos_min = fmin(r->sun_cos_min, sun_cos);
        for (int j = 0; j < DRV_CSS_MAX && sun_cos > 0.0; j++) {
            double x = 0.0;
            for (int i = 0; i < 3; i++) {
                x += r->p.css.normal_b_q30[j][i] / Q30 * nb[i];
            }
            const double F = x >= sr ? sr * sr * x : (x <= -sr ? 0.0 : sr * sr * (x + sr) * (x + sr) / (4.0 * sr));
            alb[j] = a * sun_cos * F * r->p.css.gain_uA[j];
        }
    }
    const css_params_t *cp = &r->p.css;
    int lit = 0;
    for (int j = 0; j < DRV_CSS_MAX; j++) {
        double cosa = 0.0;
        for (int i = 0; i < 3; i++) {
            cosa += cp->normal_b_q30[j][i] / Q30 * s_b[i];
        }
        double ua = cp->dark_uA + (cosa > 0.0 ? cp->gain_uA[j] * cosa : 0.0) + alb[j] + 2.0 * ref_gauss(&r->rng);
        if (f->css == CSS_DARK || (f->css == CSS_TWO && lit >= 2)) {
            ua = cp->dark_uA;
        }
        lit += ua > cp->dark_uA + cp->lit_min_uA;
        r->css.i_uA[j] = 4 * (int32_t)lround((ua < 0.0 ? 0.0 : ua) / 4.0);
    }
    r->css.t_us = t + 5000u;
    if (cycle_edit != NULL) {
        cycle_edit(r); /* one cycle's orbit state and photodiodes set by the test */
    }
    fsw_law_in_t in = {.t_us = t, .cycle = r->k, .mode = FSW_MODE_DETUMBLE, .mode_cmd = FSW_MODE_CMD_NONE};
    in.gyro = f->gyro ? &r->g : NULL;
    in.mag = f->mag ? &r->m : NULL;
    in.css = f->css == CSS_NONE ? NULL : &r->css;
    r->k++;
    if (r->fixed) {
        const vec3_fx_t be = {(int32_t)lround(b_e[0] * 4096.0), (int32_t)lround(b_e[1] * 4096.0),
                              (int32_t)lround(b_e[2] * 4096.0)};
        return adcs_est_fixed_know(&r->ex, &r->p, &r->kp, &in, f->mag_ok, &r->sx, f->b_e ? &be : NULL);
    }
    const vec3_fl_t be = {(float)b_e[0], (float)b_e[1], (float)b_e[2]};
    return adcs_est_float_know(&r->el, &r->p, &r->kp, &in, f->mag_ok, &r->sl, f->b_e ? &be : NULL);
}

static adcs_status_t cycle(run_t *r, const feed_t *f)
{
    return cycle_at(r, f, (uint64_t)r->k * CYCLE_US);
}

static uint32_t folds(const run_t *r)
{
    return r->fixed ? r->ex.k.c.cnt.q_folds : r->el.k.c.cnt.q_folds;
}

/* n cycles of f; the largest attitude error over them [deg] */
static double cycles(run_t *r, const feed_t *f, uint32_t n)
{
    double worst = 0.0;
    r->open = r->odd_open = 0u;
    for (uint32_t j = 0; j < n; j++) {
        const uint32_t k = r->k, f0 = folds(r);
        assert_int_equal(cycle(r, f), ADCS_OK);
        r->open += folds(r) == f0;
        r->odd_open += (k & 1u) != 0u && folds(r) == f0;
        const double e = att_err_deg(r);
        worst = e > worst ? e : worst;
    }
    return worst;
}

/*
 * From nothing to CONVERGED: the first cycle with both vectors starts the filter from a TRIAD
 * within a few degrees (the magnetometer's 0.3 deg and the least squares' error); then one
 * vector a cycle, the sun on odd cycles, the magnetometer on even ones, none in a folding
 * cycle, every one counted; CONVERGED after conv_updates (100) vectors, and the attitude
 * within 0.5 deg of the truth over the next 60 s (the vectors' sigmas are 0.5 and 1.5 deg: the
 * filter averages them; 0.18 deg measured on this truth), the bias within 1.5e-5 rad/s of the
 * truth (the initial sigma is 5e-4; 6.5e-6 measured).
 */
static void converge(run_t *r)
{
    const adcs_est_common_t *c = com(r);
    uint32_t j = 0u;
    for (; j < 100u && c->cnt.triad == 0u; j++) {
        assert_int_equal(cycle(r, &ALL), ADCS_OK);
    }
    /* the cycles before had no sun vector (fewer than three photodiodes lit) */
    assert_int_equal(c->cnt.css_invalid, j - 1u);
    assert_true(j < 100u);
    assert_int_equal(c->cnt.triad, 1u);
    assert_int_equal(c->vec, EST_VEC_TRIAD);
    assert_int_equal(flag(r), MEKF_CONVERGING);
    const double e0 = att_err_deg(r);
    print_message("%s: TRIAD start %.2f deg from the truth\n", r->fixed ? "fixed" : "float", e0);
    assert_true(e0 < 2.0);
    assert_false(valid(r, (uint64_t)(r->k - 1u) * CYCLE_US));
    (void)cycles(r, &ALL, 299u);
    assert_int_equal(flag(r), MEKF_CONVERGED);
    assert_true(valid(r, (uint64_t)(r->k - 1u) * CYCLE_US));
    assert_int_equal(c->cnt.triad, 1u);
    assert_int_equal(c->cnt.dropped + c->cnt.gated + c->cnt.update_errors + c->cnt.prop_errors, 0u);
    assert_int_equal(c->cnt.sun_errors + c->cnt.ref_errors + c->cnt.css_dark, 0u);
    assert_int_equal(c->cnt.sun_rejected, 0u);
    /* one vector in every cycle but the folding ones: the sun in the odd ones that have a sun
     * vector (three photodiodes lit), else the magnetometer */
    const uint32_t inv = c->cnt.css_invalid - (j - 1u);
    assert_int_equal(c->cnt.sun_updates + inv, r->odd_open);
    assert_int_equal(c->cnt.mag_updates + c->cnt.sun_updates, r->open);
    print_message("%s: %lu vectors in 299 cycles (%lu folds), %lu sun, %lu odd cycles without a sun vector\n",
                  r->fixed ? "fixed" : "float", (unsigned long)r->open, (unsigned long)(299u - r->open),
                  (unsigned long)c->cnt.sun_updates, (unsigned long)inv);
    assert_true(c->cnt.sun_updates > 0u && c->cnt.mag_updates > 0u);
    assert_int_equal(c->cnt.cycles, 299u + j);
    assert_true(c->lit);
    const double worst = cycles(r, &ALL, 600u);
    double b[3], d = 0.0;
    est_bias(r, b);
    for (int i = 0; i < 3; i++) {
        d = fmax(d, fabs(b[i] - r->tr.b[i]));
    }
    print_message("%s: CONVERGED, worst %.3f deg over 60 s, bias error %.2e rad/s (truth %.2e %.2e %.2e)\n",
                  r->fixed ? "fixed" : "float", worst, d, r->tr.b[0], r->tr.b[1], r->tr.b[2]);
    assert_true(worst < 0.3);
    assert_true(d < 1.5e-5);
    fsw_est_tlm_t t;
    if (r->fixed) {
        adcs_est_fixed_tlm(&r->ex, &r->p, &t);
    } else {
        adcs_est_float_tlm(&r->el, &r->p, &t);
    }
    assert_int_equal(t.src, ADCS_KNOW_SRC_MEKF);
    assert_int_equal(t.filter, MEKF_CONVERGED);
    assert_true(t.lit);
    assert_int_equal(t.vec, c->vec);
    assert_true(t.nis_q16 < r->p.mekf.nis_max_q16);
    assert_int_equal(t.rdip, 0u); /* no estimate yet */
    assert_int_equal(adcs_est_know_flag(flag(r), c->vec), c->vec == EST_VEC_NONE ? KNOW_PROPAGATED : KNOW_FIX);
}

/*
 * The Earth's albedo on the photodiodes (the flight's own model, cycle_at), predicted and
 * subtracted by the estimator (fsw/adcs/est_num.c albedo_correct): with the prediction on
 * (gate cosine -1: never gated) the filter converges and holds the same 0.3 deg over 60 s as
 * without albedo (converge; 0.197 deg measured, 0.175 without albedo); gated (gate cosine 1: a
 * photodiode that sees the Earth is left out whenever the sub-point is lit) no sun vector is
 * formed at local noon (only the zenith photodiode is left).
 * Negative control: the same albedo with the prediction off (alb 0) leaves its share in the
 * least squares and the filter does not hold 0.3 deg (0.515 deg measured: the sun vector is
 * biased towards nadir).
 */
static double albedo_run(bool fixed, int32_t alb_q30, int32_t gate_q30, uint32_t *sun_updates)
{
    run_t *r = &run_a;
    run_raan_rad = 0.0;
    run_init(r, fixed, 2u);
    run_raan_rad = 0.5 * REF_PI;
    r->p.alb_q30 = alb_q30;
    r->p.alb_gate_q30 = gate_q30;
    assert_int_equal(adcs_est_params_validate(&r->p), ADCS_OK);
    feed_t f = ALL;
    f.albedo = true;
    (void)cycles(r, &f, 300u);
    const double worst = cycles(r, &f, 600u);
    *sun_updates = com(r)->cnt.sun_updates;
    print_message("%s, albedo a %.2f, gate cosine %.2f: worst %.3f deg over 60 s, flag %d, %lu sun "
                  "updates, sub-point Sun cosine >= %.3f\n", fixed ? "fixed" : "float",
                  alb_q30 / Q30, gate_q30 / Q30, worst, flag(r), (unsigned long)*sun_updates,
                  r->sun_cos_min);
    /* the sub-point was lit throughout: every cycle carried albedo */
    assert_true(r->sun_cos_min > 0.05);
    return flag(r) == MEKF_CONVERGED ? worst : 180.0;
}

static void albedo(bool fixed)
{
    const int32_t a = adcs_est_params_default.alb_q30, one = (int32_t)Q30;
    uint32_t n_pred, n_gate, n_off;
    const double pred = albedo_run(fixed, a, -one, &n_pred);
    const double gated = albedo_run(fixed, a, one, &n_gate);
    const double off = albedo_run(fixed, 0, -one, &n_off);
    assert_true(pred < 0.3);
    assert_true(n_pred > 200u);
    /* gated: at local noon from 500 km every photodiode but the zenith one sees the Earth
     * (x > -sin rho, sin rho 0.93): fewer than three left, no sun vector at all (the filter
     * on the magnetometer alone has not converged in the 90 s) */
    assert_int_equal(n_gate, 0u);
    assert_true(gated >= 180.0);
    /* the negative control */
    assert_true(off > 0.3);
}

static void test_albedo_fixed(void **state)
{
    (void)state;
    albedo(true);
}

static void test_albedo_float(void **state)
{
    (void)state;
    albedo(false);
}

/*
 * The albedo prediction at its edges, one crafted cycle each after a start (the estimator's
 * orbit state and photodiodes of that cycle set by the test, the gate cosine 1: a photodiode
 * that sees the Earth is left out whenever the sub-point is lit; fsw/adcs/est_num.c
 * albedo_correct, E_k = a max(0, s_i . r_hat_i) F(x_k), x_k = n_k . nadir_b):
 *  - the sub-satellite Sun cosine at 0 (its Q15 value, the integer dot product of the held
 *    Sun and r_hat_i as the flight forms it): the sub-point is dark, nothing is predicted and
 *    the three lit photodiodes give a sun vector to the filter (the control);
 *  - the same at 1/32768, the least lit cosine: lit, gated, and from 500 km at most one of
 *    the three (x_k <= -sin rho = -0.93) is left: no sun vector;
 *  - below the surface (r = 6000 km: a perigee of a = 6500 km, e = 0.1 is accepted by
 *    orb_uplink_validate; the shadow test runs once in EST_SUN_PERIOD_CYCLES, the cycle here
 *    is between two), where the Earth's angular radius is taken as 90 deg (sin rho = 1, the
 *    header's "1 at or below the surface"): nadir_b on a body diagonal, the three photodiodes
 *    facing away from the Earth at x_k = -0.577 > -1 see it too and are left out: no sun vector
 *    (with sin rho 0.5 they would be kept).
 */
enum { EDIT_COS, EDIT_BELOW };
static struct {
    int kind;
    int32_t gate_q30; /* the gate cosine of the crafted cycle */
    double r_m;       /* EDIT_BELOW's radius [m] */
    bool sun_feed;    /* EDIT_BELOW's photodiodes: the estimate's Sun (else the diagonal's three) */
    int32_t c_target, c_got;
    double x_lit;  /* the largest x_k of the lit photodiodes */
} edit;

/* The Q15 sub-satellite Sun cosine the flight forms of r_hat (double) in r's number system, and
 * r_hat as the orbit state holds it. */
static int32_t edit_cos_q15(const run_t *r, const double rh[3], int64_t rq[3])
{
    int64_t su[3];
    if (r->fixed) {
        su[0] = r->ex.sun_i.x, su[1] = r->ex.sun_i.y, su[2] = r->ex.sun_i.z;
        for (int i = 0; i < 3; i++) {
            rq[i] = (int32_t)llround(rh[i] * Q30);
        }
    } else {
        su[0] = (int32_t)(r->el.sun_i.x * 1073741824.0f);
        su[1] = (int32_t)(r->el.sun_i.y * 1073741824.0f);
        su[2] = (int32_t)(r->el.sun_i.z * 1073741824.0f);
        for (int i = 0; i < 3; i++) {
            rq[i] = (int32_t)((float)rh[i] * 1073741824.0f);
        }
    }
    return (int32_t)((su[0] * rq[0] + su[1] * rq[1] + su[2] * rq[2]) >> 45);
}

static void edit_set_rhat(run_t *r, const double rh[3], double r_m)
{
    if (r->fixed) {
        r->sx.r_hat_i = (vec3_fx_t){(int32_t)llround(rh[0] * Q30), (int32_t)llround(rh[1] * Q30),
                                    (int32_t)llround(rh[2] * Q30)};
        r->sx.r_m = (int32_t)llround(r_m);
    } else {
        r->sl.r_hat_i = (vec3_fl_t){(float)rh[0], (float)rh[1], (float)rh[2]};
        r->sl.r_m = (float)r_m;
    }
}

/* the photodiodes lit by a Sun along the unit dir (body), gain max(0, n_k . dir) above dark;
 * x_lit the largest n_k . nb of the lit ones */
static void edit_css(run_t *r, const double dir[3], const double nb[3])
{
    const css_params_t *cp = &r->p.css;
    edit.x_lit = -2.0;
    for (int j = 0; j < (int)cp->n_sensors; j++) {
        double d = 0.0, x = 0.0;
        for (int i = 0; i < 3; i++) {
            d += cp->normal_b_q30[j][i] / Q30 * dir[i];
            x += cp->normal_b_q30[j][i] / Q30 * nb[i];
        }
        const bool lit = d > 0.0;
        const double ua = cp->dark_uA + (lit ? cp->gain_uA[j] * d : 0.0);
        r->css.i_uA[j] = 4 * (int32_t)lround(ua / 4.0);
        if (lit) {
            edit.x_lit = fmax(edit.x_lit, x);
        }
    }
}

static void edit_cycle(run_t *r)
{
    double q[4], rh[3], s[3];
    est_q(r, q);
    const double qc[4] = {q[0], -q[1], -q[2], -q[3]};
    if (r->fixed) {
        rh[0] = r->sx.r_hat_i.x / Q30, rh[1] = r->sx.r_hat_i.y / Q30, rh[2] = r->sx.r_hat_i.z / Q30;
        s[0] = r->ex.sun_i.x / Q30, s[1] = r->ex.sun_i.y / Q30, s[2] = r->ex.sun_i.z / Q30;
    } else {
        rh[0] = r->sl.r_hat_i.x, rh[1] = r->sl.r_hat_i.y, rh[2] = r->sl.r_hat_i.z;
        s[0] = r->el.sun_i.x, s[1] = r->el.sun_i.y, s[2] = r->el.sun_i.z;
    }
    int64_t rq[3];
    if (edit.kind == EDIT_BELOW) {
        /* nadir_b = -oct / sqrt 3 for the body diagonal oct whose r_hat_i is nearest the Sun */
        double best = -2.0, best_rh[3] = {0}, best_oct[3] = {0};
        for (int o = 0; o < 8; o++) {
            const double oct[3] = {o & 1 ? -1.0 : 1.0, o & 2 ? -1.0 : 1.0, o & 4 ? -1.0 : 1.0};
            const double zb[3] = {oct[0] / sqrt(3.0), oct[1] / sqrt(3.0), oct[2] / sqrt(3.0)};
            double ri[3];
            ref_rotate(ri, qc, zb); /* body -> ECI */
            const double c = ri[0] * s[0] + ri[1] * s[1] + ri[2] * s[2];
            if (c > best) {
                best = c;
                memcpy(best_rh, ri, sizeof best_rh);
                memcpy(best_oct, oct, sizeof best_oct);
            }
        }
        edit_set_rhat(r, best_rh, edit.r_m);
        edit.c_got = edit_cos_q15(r, best_rh, rq);
        const double nb[3] = {-best_oct[0] / sqrt(3.0), -best_oct[1] / sqrt(3.0), -best_oct[2] / sqrt(3.0)};
        double dir[3] = {-nb[0], -nb[1], -nb[2]};
        if (edit.sun_feed) {
            ref_rotate(dir, q, s);
        }
        edit_css(r, dir, nb);
        return;
    }
    /* r_hat normal to the Sun, then moved towards it by t until its Q15 cosine is c_target */
    const double rs = rh[0] * s[0] + rh[1] * s[1] + rh[2] * s[2];
    double u[3], un = 0.0;
    for (int i = 0; i < 3; i++) {
        u[i] = rh[i] - rs * s[i];
        un += u[i] * u[i];
    }
    un = sqrt(un);
    edit.c_got = -99;
    double v[3] = {0};
    for (int k = 0; k < 4000 && edit.c_got != edit.c_target; k++) {
        const double t = (edit.c_target + 0.5) / 32768.0 + (k & 1 ? 1 : -1) * (k / 2) * 0.001 / 32768.0;
        for (int i = 0; i < 3; i++) {
            v[i] = u[i] / un + t * s[i];
        }
        edit.c_got = edit_cos_q15(r, v, rq);
    }
    edit_set_rhat(r, v, r->fixed ? (double)r->sx.r_m : (double)r->sl.r_m);
    double nb[3];
    const double mv[3] = {-v[0], -v[1], -v[2]};
    ref_rotate(nb, q, mv);
    /* the three photodiodes on the side away from the Earth */
    const double k3 = 1.0 / sqrt(3.0);
    const double oct[3] = {nb[0] < 0 ? k3 : -k3, nb[1] < 0 ? k3 : -k3, nb[2] < 0 ? k3 : -k3};
    edit_css(r, oct, nb);
}

/* One crafted odd cycle (the sun's, between two runs of the Sun model, not folding): whether
 * the photodiodes gave the filter a vector (1), none (0). */
static int edit_run(run_t *r, int kind, int32_t c_target)
{
    const adcs_est_common_t *c = com(r);
    for (int tries = 0; tries < 40; tries++) {
        if ((r->k & 1u) == 0u || !c->have_sun || c->sun_cycles + 1u >= EST_SUN_PERIOD_CYCLES) {
            assert_int_equal(cycle(r, &ALL), ADCS_OK);
            continue;
        }
        const uint32_t f0 = folds(r);
        const uint32_t in0 = c->cnt.sun_updates + c->cnt.gated + c->cnt.update_errors;
        const uint32_t no0 = c->cnt.css_dark + c->cnt.css_invalid, rej0 = c->cnt.sun_rejected;
        const adcs_est_params_t keep = r->p;
        r->p.alb_q30 = adcs_est_params_default.alb_q30;
        r->p.alb_gate_q30 = edit.gate_q30;
        edit.kind = kind;
        edit.c_target = c_target;
        cycle_edit = edit_cycle;
        assert_int_equal(cycle(r, &ALL), ADCS_OK);
        cycle_edit = NULL;
        r->p = keep;
        if (folds(r) != f0) {
            continue; /* a folding cycle takes no vector: the next odd one */
        }
        const uint32_t in = c->cnt.sun_updates + c->cnt.gated + c->cnt.update_errors - in0;
        const uint32_t no = c->cnt.css_dark + c->cnt.css_invalid - no0;
        print_message("%s albedo edge %s: Q15 sub-point cosine %d (wanted %d), lit photodiodes' largest "
                      "x %.3f: %u vector(s) to the filter, %u refused samples\n",
                      r->fixed ? "fixed" : "float", kind == EDIT_BELOW ? "below the surface" : "cosine",
                      (int)edit.c_got, (int)c_target, edit.x_lit, (unsigned)in, (unsigned)no);
        if (kind == EDIT_COS) {
            assert_int_equal(edit.c_got, c_target);
        } else {
            assert_true(edit.c_got > 16384); /* lit: r_hat_i within 60 deg of the Sun */
        }
        assert_int_equal(c->cnt.sun_rejected, rej0);
        assert_int_equal(in + no, 1u);
        return (int)in;
    }
    fail_msg("no odd cycle without a fold between two Sun model runs in 40");
    return -1;
}

static void albedo_edges(bool fixed)
{
    run_t *r = &run_a;
    edit.gate_q30 = (int32_t)Q30;
    edit.r_m = 6.0e6;
    run_init(r, fixed, 2u);
    (void)cycles(r, &ALL, 300u);
    assert_true(flag(r) == MEKF_CONVERGING || flag(r) == MEKF_CONVERGED);
    /* the control: a dark sub-point, the vector goes in */
    assert_int_equal(edit_run(r, EDIT_COS, 0), 1);
    /* the largest dark cosine (-1/32768): dark, nothing predicted nor gated */
    assert_int_equal(edit_run(r, EDIT_COS, -1), 1);
    /* the least lit cosine: gated; from 500 km the x_k of the three lit exceed -sin rho */
    assert_int_equal(edit_run(r, EDIT_COS, 1), 0);
    /* below the surface: sin rho = 1, every photodiode off the nadir's exact opposite is out */
    assert_int_equal(edit_run(r, EDIT_BELOW, 0), 0);
    assert_true(edit.x_lit > -0.6 && edit.x_lit < -0.55);
    /* the control again after both (the filter still takes a vector) */
    assert_int_equal(edit_run(r, EDIT_COS, 0), 1);
}

/* Below the surface the prediction does not depend on the depth (sin rho = 1 at or below it):
 * the same crafted cycle (gate off, nadir_b on a body diagonal, the photodiodes corrected; the
 * photodiodes lit by the estimate's own Sun, so that the filter takes the vector) at r = 6000 km
 * and at r = R gives the same estimate to the last bit; the control, the same cycle at 6878 km
 * (sin rho 0.93), another one. */
static run_t run_c;
static void albedo_below_any_depth(bool fixed)
{
    run_init(&run_a, fixed, 2u);
    (void)cycles(&run_a, &ALL, 300u);
    memcpy(&run_b, &run_a, sizeof run_b);
    memcpy(&run_c, &run_a, sizeof run_c);
    edit.gate_q30 = -(int32_t)Q30;
    edit.sun_feed = true;
    run_t *rs[3] = {&run_a, &run_b, &run_c};
    const double r_m[3] = {6.0e6, SUN_R_EARTH_M, 6878137.0};
    double q[3][4];
    uint32_t nis[3], gated[3];
    for (int i = 0; i < 3; i++) {
        edit.r_m = r_m[i];
        assert_int_equal(edit_run(rs[i], EDIT_BELOW, 0), 1);
        est_q(rs[i], q[i]);
        fsw_est_tlm_t t;
        if (fixed) {
            adcs_est_fixed_tlm(&rs[i]->ex, &rs[i]->p, &t);
        } else {
            adcs_est_float_tlm(&rs[i]->el, &rs[i]->p, &t);
        }
        nis[i] = t.nis_q16;
        gated[i] = com(rs[i])->cnt.gated;
        print_message("%s below-the-surface cycle at r = %.0f m: NIS %u (Q16), %u gated\n",
                      fixed ? "fixed" : "float", r_m[i], (unsigned)nis[i], (unsigned)gated[i]);
        assert_int_equal(gated[i], gated[0]);
    }
    edit.gate_q30 = (int32_t)Q30;
    edit.r_m = 6.0e6;
    edit.sun_feed = false;
    print_message("%s: q after the cycle at 6000 km %.9f %.9f %.9f %.9f, at R %.9f %.9f %.9f %.9f, "
                  "at 6878 km %.9f %.9f %.9f %.9f\n", fixed ? "fixed" : "float", q[0][0], q[0][1], q[0][2],
                  q[0][3], q[1][0], q[1][1], q[1][2], q[1][3], q[2][0], q[2][1], q[2][2], q[2][3]);
    assert_memory_equal(q[0], q[1], sizeof q[0]);
    assert_memory_not_equal(q[0], q[2], sizeof q[0]);
}

static void test_albedo_below_any_depth_fixed(void **state)
{
    (void)state;
    albedo_below_any_depth(true);
}

static void test_albedo_below_any_depth_float(void **state)
{
    (void)state;
    albedo_below_any_depth(false);
}

static void test_albedo_edges_fixed(void **state)
{
    (void)state;
    albedo_edges(true);
}

static void test_albedo_edges_float(void **state)
{
    (void)state;
    albedo_edges(false);
}

/* The negative control of converge's bounds: a magnetometer that measures the field rotated the
 * wrong way about the pole (R3(theta) b_e for R3(theta)^T b_e: the references 2 theta apart)
 * must fail them: the filter does not hold 0.3 deg over the same 60 s. */
static void wrong_reference(bool fixed)
{
    run_t *r = &run_a;
    run_init(r, fixed, 2u);
    feed_t f = ALL;
    f.wrong_era = true;
    (void)cycles(r, &f, 300u);
    const double worst = cycles(r, &f, 600u);
    print_message("%s, field rotated the wrong way: worst %.1f deg, flag %d, %lu gated\n",
                  fixed ? "fixed" : "float", worst, flag(r), (unsigned long)com(r)->cnt.gated);
    assert_true(worst > 0.3 || flag(r) != MEKF_CONVERGED);
}

static void test_wrong_reference(void **state)
{
    (void)state;
    wrong_reference(true);
    wrong_reference(false);
}

static void test_converge_fixed(void **state)
{
    (void)state;
    run_init(&run_a, true, 2u);
    converge(&run_a);
}

static void test_converge_float(void **state)
{
    (void)state;
    run_init(&run_a, false, 2u);
    converge(&run_a);
}

/* The two builds on the same truth and the same samples agree to 0.002 deg (their arithmetic
 * differs, the data do not; 0.0001 deg measured). */
static void test_fixed_float_agree(void **state)
{
    (void)state;
    run_init(&run_a, true, 5u);
    run_init(&run_b, false, 5u);
    double worst = 0.0;
    for (uint32_t j = 0; j < 600u; j++) {
        assert_int_equal(cycle(&run_a, &ALL), ADCS_OK);
        assert_int_equal(cycle(&run_b, &ALL), ADCS_OK);
        double qa[4], qb[4];
        est_q(&run_a, qa);
        est_q(&run_b, qb);
        const ref_quat_t a = {{qa[0], qa[1], qa[2], qa[3]}}, b = {{qb[0], qb[1], qb[2], qb[3]}};
        if (j >= 300u) {
            worst = fmax(worst, ref_quat_angle(&a, &b) * DEG);
        }
    }
    print_message("fixed vs float, the last 30 s: %.4f deg flags %d %d\n", worst, flag(&run_a), flag(&run_b));
    assert_int_equal(flag(&run_a), MEKF_CONVERGED);
    assert_int_equal(flag(&run_b), MEKF_CONVERGED);
    assert_true(worst < 0.002);
}

/*
 * What stops a running filter (step 1): a gyro silent for longer than gyro_max_age_us (500 ms)
 * drops it at the first cycle past the age (the sixth silent cycle), once; the knowledge is
 * not valid; with the gyro back the next cycle with both vectors starts a new TRIAD. A gap of
 * more than MEKF_PROP_MAX_STEPS x MEKF_DT_MAX_US between cycles drops it too.
 */
static void outages(bool fixed)
{
    run_t *r = &run_a;
    run_init(r, fixed, 8u);
    (void)cycles(r, &ALL, 200u);
    assert_int_equal(flag(r), MEKF_CONVERGED);
    const adcs_est_common_t *c = com(r);
    feed_t nogyro = ALL;
    nogyro.gyro = false;
    uint32_t j = 0u;
    for (; j < 20u && flag(r) != MEKF_NONE; j++) {
        assert_int_equal(cycle(r, &nogyro), ADCS_OK);
    }
    assert_int_equal(j, 6u); /* last sample at k, silent k+1..k+5: 500 ms is still fresh */
    assert_int_equal(flag(r), MEKF_NONE);
    assert_int_equal(c->cnt.dropped, 1u);
    assert_false(valid(r, (uint64_t)(r->k - 1u) * CYCLE_US));
    (void)cycles(r, &nogyro, 3u);
    assert_int_equal(c->cnt.dropped, 1u); /* counted once */
    assert_int_equal(c->cnt.triad, 1u);
    assert_int_equal(cycle(r, &ALL), ADCS_OK);
    assert_int_equal(c->cnt.triad, 2u);
    assert_true(att_err_deg(r) < 4.0);
    (void)cycles(r, &ALL, 150u);
    assert_int_equal(flag(r), MEKF_CONVERGED);
    /* a gap of 10.1 s (the gyro's last sample is too old as well: one drop) */
    r->k += 100u;
    assert_int_equal(cycle(r, &nogyro), ADCS_OK);
    assert_int_equal(flag(r), MEKF_NONE);
    assert_int_equal(c->cnt.dropped, 2u);
    /* exactly 10 s with the gyro fresh is propagated (the bound is in) */
    run_init(r, fixed, 8u);
    (void)cycles(r, &ALL, 200u);
    const uint64_t t = (uint64_t)(r->k - 1u) * CYCLE_US + (uint64_t)MEKF_PROP_MAX_STEPS * MEKF_DT_MAX_US;
    r->kp.gyro_max_age_us = 10000000u;
    assert_int_equal(cycle_at(r, &ALL, t), ADCS_OK);
    assert_int_equal(c->cnt.dropped, 0u);
    assert_int_not_equal(flag(r), MEKF_NONE);
    assert_int_equal(cycle_at(r, &ALL, t + (uint64_t)MEKF_PROP_MAX_STEPS * MEKF_DT_MAX_US + 1u), ADCS_OK);
    assert_int_equal(c->cnt.dropped, 1u);
}

static void test_outages_fixed(void **state)
{
    (void)state;
    outages(true);
}

static void test_outages_float(void **state)
{
    (void)state;
    outages(false);
}

/*
 * The vectors a running filter is refused (steps 3 and 5), each counted, and what it takes
 * instead: no sun sensor sample: the magnetometer every non-folding cycle; a dark sample
 * (css_dark) or two lit photodiodes (css_invalid): counted on the odd cycles that would take the
 * sun, the magnetometer taken instead; a "sun" at nadir (inside the Earth's disc): rejected;
 * no field reference (b_e NULL): ref_errors and no vector; the magnetometer not passed by the
 * application's checks: no vector.
 */
static void refusals(bool fixed)
{
    run_t *r = &run_a;
    run_init(r, fixed, 3u);
    (void)cycles(r, &ALL, 200u);
    assert_int_equal(flag(r), MEKF_CONVERGED);
    const adcs_est_common_t *c = com(r);
    static const css_case_t cs[] = {CSS_NONE, CSS_DARK, CSS_TWO, CSS_NADIR};
    for (size_t i = 0; i < sizeof(cs) / sizeof(cs[0]); i++) {
        const adcs_est_counters_t b = c->cnt;
        const uint32_t f0 = 0u;
        feed_t f = ALL;
        f.css = cs[i];
        const double worst = cycles(r, &f, 40u);
        (void)f0;
        assert_int_equal(c->cnt.sun_updates, b.sun_updates);
        assert_int_equal(c->cnt.mag_updates - b.mag_updates, r->open);
        /* every odd non-folding cycle offered the sun vector, and counted why it had none */
        const uint32_t odd = r->odd_open, inv = c->cnt.css_invalid - b.css_invalid;
        const uint32_t dark = c->cnt.css_dark - b.css_dark, rej = c->cnt.sun_rejected - b.sun_rejected;
        assert_true(odd >= 16u);
        switch (cs[i]) {
        case CSS_NONE:
            assert_int_equal(inv + dark + rej, 0u);
            break;
        case CSS_DARK:
            assert_int_equal(dark, odd);
            assert_int_equal(inv + rej, 0u);
            break;
        case CSS_TWO:
            assert_int_equal(inv, odd);
            assert_int_equal(dark + rej, 0u);
            break;
        default: /* the nadir "sun": rejected, or without three photodiodes lit */
            assert_int_equal(rej + inv, odd);
            assert_true(rej > odd / 2u);
            assert_int_equal(dark, 0u);
            break;
        }
        assert_true(worst < 0.5); /* the magnetometer and the gyro carry it */
        assert_int_equal(flag(r), MEKF_CONVERGED);
    }
    /* no field reference: the magnetometer is never taken, each try counted */
    const adcs_est_counters_t b = c->cnt;
    feed_t f = ALL;
    f.b_e = false;
    (void)cycles(r, &f, 20u);
    assert_int_equal(c->cnt.mag_updates, b.mag_updates);
    assert_int_equal(c->cnt.ref_errors - b.ref_errors, r->open - (c->cnt.sun_updates - b.sun_updates));
    /* the magnetometer refused by the application: only sun vectors */
    f = ALL;
    f.mag_ok = false;
    const adcs_est_counters_t b2 = c->cnt;
    (void)cycles(r, &f, 20u);
    assert_int_equal(c->cnt.mag_updates, b2.mag_updates);
    assert_int_equal(c->cnt.sun_updates - b2.sun_updates + c->cnt.css_invalid - b2.css_invalid, r->odd_open);
    assert_int_equal(c->cnt.ref_errors, b2.ref_errors);
}

static void test_refusals_fixed(void **state)
{
    (void)state;
    refusals(true);
}

static void test_refusals_float(void **state)
{
    (void)state;
    refusals(false);
}

/*
 * No start from a pair whose angle is not the references' (step 3: a sun vector 40 deg off
 * changes m_b . s_b by far more than 0.1): counted as rejected, the filter stays NONE; without
 * the magnetometer, without the gyro or without the sun no start is tried at all.
 */
static void no_start(bool fixed)
{
    run_t *r = &run_a;
    run_init(r, fixed, 4u);
    const adcs_est_common_t *c = com(r);
    feed_t f = ALL;
    f.css = CSS_TILTED;
    (void)cycles(r, &f, 10u);
    assert_int_equal(flag(r), MEKF_NONE);
    assert_int_equal(c->cnt.triad, 0u);
    assert_int_equal(c->cnt.sun_rejected, 10u);
    const feed_t none[] = {{true, false, true, true, CSS_TRUE, false, false}, {true, true, false, true, CSS_TRUE, false, false},
                           {false, true, true, true, CSS_TRUE, false, false}, {true, true, true, true, CSS_NONE, false, false},
                           {true, true, true, false, CSS_TRUE, false, false}};
    for (size_t i = 0; i < sizeof(none) / sizeof(none[0]); i++) {
        run_init(r, fixed, 4u);
        (void)cycles(r, &none[i], 10u);
        assert_int_equal(flag(r), MEKF_NONE);
        assert_int_equal(c->cnt.triad + c->cnt.sun_rejected + c->cnt.triad_failed, 0u);
        assert_int_equal(c->cnt.cycles, 10u);
        assert_int_equal(c->cnt.ref_errors, none[i].b_e ? 0u : 10u);
        fsw_est_tlm_t t;
        if (fixed) {
            adcs_est_fixed_tlm(&r->ex, &r->p, &t);
        } else {
            adcs_est_float_tlm(&r->el, &r->p, &t);
        }
        assert_int_equal(t.filter, MEKF_NONE);
        assert_int_equal(t.vec, EST_VEC_NONE);
    }
    /* NULL arguments: refused, nothing counted */
    fsw_law_in_t in = {.t_us = 0u};
    if (fixed) {
        assert_int_equal(adcs_est_fixed_know(NULL, &r->p, &r->kp, &in, true, &r->sx, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_fixed_know(&r->ex, NULL, &r->kp, &in, true, &r->sx, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_fixed_know(&r->ex, &r->p, NULL, &in, true, &r->sx, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_fixed_know(&r->ex, &r->p, &r->kp, NULL, true, &r->sx, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_fixed_know(&r->ex, &r->p, &r->kp, &in, true, NULL, NULL), ADCS_E_NULL);
    } else {
        assert_int_equal(adcs_est_float_know(NULL, &r->p, &r->kp, &in, true, &r->sl, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_float_know(&r->el, NULL, &r->kp, &in, true, &r->sl, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_float_know(&r->el, &r->p, NULL, &in, true, &r->sl, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_float_know(&r->el, &r->p, &r->kp, NULL, true, &r->sl, NULL), ADCS_E_NULL);
        assert_int_equal(adcs_est_float_know(&r->el, &r->p, &r->kp, &in, true, NULL, NULL), ADCS_E_NULL);
    }
    assert_int_equal(c->cnt.cycles, 10u);
}

static void test_no_start_fixed(void **state)
{
    (void)state;
    no_start(true);
}

static void test_no_start_float(void **state)
{
    (void)state;
    no_start(false);
}

/*
 * The residual-dipole cycle (adcs_est_*_rdip) behind a converged MEKF: a cycle is offered to the
 * estimator as valid only when the application says so (use) and both the magnetometer and the
 * gyro are there; each offered cycle counted (rdip_steps), a solution each time a new interval
 * closes from the third on (rdip_solves), none refused; the telemetry says estimating (1) or
 * valid (2), never subtracted (3) with rdip_on false. NULL arguments are refused.
 */
static void rdip_cycles(bool fixed)
{
    run_t *r = &run_a;
    run_init(r, fixed, 2u);
    (void)cycles(r, &ALL, 300u);
    assert_int_equal(flag(r), MEKF_CONVERGED);
    const adcs_est_common_t *c = com(r);
    const int32_t m_cmd[3] = {20000, -10000, 5000};
    uint32_t offered = 0u;
    for (uint32_t j = 0u; j < 1000u; j++) {
        assert_int_equal(cycle(r, &ALL), ADCS_OK);
        /* not usable for 3 s, then no magnetometer for 1 s: the windows they fall in are lost */
        const bool use = j < 100u || j >= 130u, mag = j < 200u || j >= 210u;
        fsw_law_in_t in = {.t_us = (uint64_t)(r->k - 1u) * CYCLE_US, .gyro = &r->g, .mag = mag ? &r->m : NULL};
        adcs_status_t st;
        if (fixed) {
            st = adcs_est_fixed_rdip(&r->ex, &r->p, &in, use, true, &r->ex.q_bi, &r->ex.w_bi_b_rad_s, &r->sx,
                                     m_cmd, (j & 1u) != 0u);
        } else {
            st = adcs_est_float_rdip(&r->el, &r->p, &in, use, true, &r->el.q_bi, &r->el.w_bi_b_rad_s, &r->sl,
                                     m_cmd, (j & 1u) != 0u);
        }
        assert_int_equal(st, ADCS_OK);
        offered += use && mag;
    }
    print_message("%s: %lu cycles offered, %lu intervals, %lu solutions, valid %d\n", fixed ? "fixed" : "float",
                  (unsigned long)offered, (unsigned long)c->rdip_intervals,
                  (unsigned long)c->cnt.rdip_solves, c->rdip_valid);
    assert_int_equal(c->cnt.rdip_steps, offered);
    assert_int_equal(c->cnt.rdip_errors, 0u);
    const uint32_t n = c->rdip_intervals;
    assert_true(n >= 3u);
    assert_int_equal(c->cnt.rdip_solves, n - 2u);
    assert_true(c->rdip_have);
    fsw_est_tlm_t t;
    if (fixed) {
        adcs_est_fixed_tlm(&r->ex, &r->p, &t);
    } else {
        adcs_est_float_tlm(&r->el, &r->p, &t);
    }
    assert_int_equal(t.rdip, c->rdip_valid ? 2u : 1u);
    int32_t m[3];
    assert_false(fixed ? adcs_est_fixed_m_res(&r->ex, &r->p, m) : adcs_est_float_m_res(&r->el, &r->p, m));
    /* the estimator emptied: no intervals, no solution */
    if (fixed) {
        adcs_est_fixed_rdip_reset(&r->ex);
    } else {
        adcs_est_float_rdip_reset(&r->el);
    }
    assert_int_equal(c->rdip_intervals, 0u);
    assert_false(c->rdip_have);
    fsw_law_in_t in = {.t_us = 0u};
    if (fixed) {
        assert_int_equal(adcs_est_fixed_rdip(&r->ex, &r->p, &in, true, true, NULL, &r->ex.w_bi_b_rad_s, &r->sx,
                                             m_cmd, true), ADCS_E_NULL);
        assert_int_equal(adcs_est_fixed_rdip(&r->ex, &r->p, &in, true, true, &r->ex.q_bi, &r->ex.w_bi_b_rad_s,
                                             &r->sx, NULL, true), ADCS_E_NULL);
    } else {
        assert_int_equal(adcs_est_float_rdip(&r->el, &r->p, &in, true, true, NULL, &r->el.w_bi_b_rad_s, &r->sl,
                                             m_cmd, true), ADCS_E_NULL);
        assert_int_equal(adcs_est_float_rdip(NULL, &r->p, &in, true, true, &r->el.q_bi, &r->el.w_bi_b_rad_s,
                                             &r->sl, m_cmd, true), ADCS_E_NULL);
    }
}

static void test_rdip_fixed(void **state)
{
    (void)state;
    rdip_cycles(true);
}

static void test_rdip_float(void **state)
{
    (void)state;
    rdip_cycles(false);
}

/*
 * The dipole subtracted from a pulse (adcs_est_*_m_res): the valid solution times cycle / pulse,
 * rounded half away from zero, clipped to +-INT32_MAX; nothing without rdip_on, without a valid
 * solution or with no pulse. And what OBC_EST says of it: 2 valid, 3 valid and subtracted.
 * 0.01 A m^2 x 100 ms / 65 ms = 15384.6 uA m^2.
 */
static void test_m_res(void **state)
{
    (void)state;
    static adcs_est_float_t el;
    static adcs_est_fixed_t ex;
    adcs_est_float_init(&el);
    adcs_est_fixed_init(&ex);
    adcs_est_params_t p = adcs_est_params_default;
    p.rdip_on = true;
    el.m_res_Am2 = (vec3_fl_t){0.01f, -0.02f, 0.003f};
    ex.m_res_Am2 = (vec3_fx_t){167772, -335544, 50332}; /* the same in Q7.24 (rounded down) */
    int32_t m[3] = {1, 1, 1};
    assert_false(adcs_est_float_m_res(&el, &p, m)); /* no solution yet */
    assert_false(adcs_est_fixed_m_res(&ex, &p, m));
    assert_int_equal(m[0], 1);
    el.c.rdip_have = el.c.rdip_valid = true;
    ex.c.rdip_have = ex.c.rdip_valid = true;
    assert_true(adcs_est_float_m_res(&el, &p, m));
    assert_int_equal(m[0], 15385);
    assert_int_equal(m[1], -30769);
    assert_int_equal(m[2], 4615);
    assert_true(adcs_est_fixed_m_res(&ex, &p, m));
    assert_int_equal(m[0], 15385);
    assert_int_equal(m[1], -30769);
    assert_int_equal(m[2], 4615);
    fsw_est_tlm_t t;
    adcs_est_float_tlm(&el, &p, &t);
    assert_int_equal(t.rdip, 3u);
    assert_int_equal(t.m_res_uAm2[0], 10000);
    assert_int_equal(t.m_res_uAm2[1], -20000);
    assert_int_equal(t.src, ADCS_KNOW_SRC_TRACKER);
    assert_int_equal(t.filter + t.vec + t.nis_q16, 0u); /* the tracker: no MEKF fields */
    p.rdip_on = false;
    adcs_est_fixed_tlm(&ex, &p, &t);
    assert_int_equal(t.rdip, 2u);
    assert_false(adcs_est_float_m_res(&el, &p, m));
    p.rdip_on = true;
    p.pulse_us = 0u;
    assert_false(adcs_est_fixed_m_res(&ex, &p, m));
    /* clipped: 0.1 A m^2 over a 1 us pulse of a 10 s cycle is 10^12 uA m^2 */
    p.pulse_us = 1u;
    p.cycle_us = 10000000u;
    el.m_res_Am2 = (vec3_fl_t){0.1f, -0.1f, 0.0f};
    assert_true(adcs_est_float_m_res(&el, &p, m));
    assert_int_equal(m[0], INT32_MAX);
    assert_int_equal(m[1], -INT32_MAX);
    assert_int_equal(m[2], 0);
    el.c.rdip_valid = false;
    assert_false(adcs_est_float_m_res(&el, &p, m));
    adcs_est_float_tlm(&el, &p, &t);
    assert_int_equal(t.rdip, 1u);
}

/* The tables' ranges (adcs_est_params_validate), each limit on both sides. */
static void test_params(void **state)
{
    (void)state;
    assert_int_equal(adcs_est_params_validate(NULL), ADCS_E_NULL);
    const adcs_est_params_t d = adcs_est_params_default;
    assert_int_equal(adcs_est_params_validate(&d), ADCS_OK);
    struct {
        uint32_t *f;
        uint32_t in, out;
    } u[4];
    static adcs_est_params_t p;
    u[0].f = &p.sig_mag_urad, u[0].in = 10u, u[0].out = 9u;
    u[1].f = &p.sig_sun_urad, u[1].in = 1000000u, u[1].out = 1000001u;
    u[2].f = &p.cycle_us, u[2].in = 10000000u, u[2].out = 10000001u;
    u[3].f = &p.sig_mag_urad, u[3].in = 1000000u, u[3].out = 1000001u;
    for (int i = 0; i < 4; i++) {
        p = d;
        *u[i].f = u[i].in;
        assert_int_equal(adcs_est_params_validate(&p), ADCS_OK);
        p = d;
        *u[i].f = u[i].out;
        assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    }
    p = d;
    p.sig_sun_urad = 9u;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.cycle_us = 9999u;
    p.pulse_us = 0u;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.lit_min_q30 = (1 << 20) - 1;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    p.lit_min_q30 = 1 << 20;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_OK);
    p.lit_min_q30 = FX_ONE(FX_UNIT_FRAC) + 1;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.pulse_us = p.cycle_us;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_OK);
    p = d;
    p.mekf.gate_nis_q16 = 0u;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
    p = d;
    p.rdip.window_steps = 0u;
    assert_int_equal(adcs_est_params_validate(&p), ADCS_E_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_converge_fixed),
        cmocka_unit_test(test_converge_float),
        cmocka_unit_test(test_fixed_float_agree),
        cmocka_unit_test(test_outages_fixed),
        cmocka_unit_test(test_outages_float),
        cmocka_unit_test(test_refusals_fixed),
        cmocka_unit_test(test_refusals_float),
        cmocka_unit_test(test_no_start_fixed),
        cmocka_unit_test(test_no_start_float),
        cmocka_unit_test(test_wrong_reference),
        cmocka_unit_test(test_albedo_fixed),
        cmocka_unit_test(test_albedo_float),
        cmocka_unit_test(test_albedo_edges_fixed),
        cmocka_unit_test(test_albedo_edges_float),
        cmocka_unit_test(test_albedo_below_any_depth_fixed),
        cmocka_unit_test(test_albedo_below_any_depth_float),
        cmocka_unit_test(test_rdip_fixed),
        cmocka_unit_test(test_rdip_float),
        cmocka_unit_test(test_m_res),
        cmocka_unit_test(test_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
