/*
 * Attitude kinematics and propagation (fsw/num/{fixed,float}/att.c), float and fixed, against the double
 * reference: eq. (4.27) and its consistency with the matrix kinematics (4.17), one-step
 * propagation against the closed form, the rate relative to LVLH (4.28) against a numerically
 * differentiated LVLH attitude, and the propagation accuracy over one orbit
 * (tests/fsw/support/ref_prop.c; the README figures are printed by adcs-propagation-accuracy).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/att.h"
#include "support/ref_math.h"
#include "support/ref_prop.h"

#define Q28 268435456.0
#define Q30 1073741824.0
#define N_RANDOM 1000
#define ARCSEC (REF_PI / (180.0 * 3600.0))

static ref_quat_t rq_fl(const quat_fl_t *q)
{
    const ref_quat_t r = {{q->q0, q->q1, q->q2, q->q3}};
    return r;
}

static ref_quat_t rq_fx(const quat_fx_t *q)
{
    const ref_quat_t r = {{q->q0 / Q30, q->q1 / Q30, q->q2 / Q30, q->q3 / Q30}};
    return r;
}

static double qmax(const ref_quat_t *a, const ref_quat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 4; i++) {
        d = fmax(d, fabs(a->q[i] - b->q[i]));
    }
    return d;
}

/* eq. (4.27) as printed: q0' = -1/2 <W, q>, q' = 1/2 q0 W - 1/2 W x q */
static ref_quat_t ref_qdot(const ref_quat_t *q, const double w[3])
{
    const double *v = &q->q[1];
    const ref_quat_t r = {{-0.5 * (w[0] * v[0] + w[1] * v[1] + w[2] * v[2]),
                           0.5 * q->q[0] * w[0] - 0.5 * (w[1] * v[2] - w[2] * v[1]),
                           0.5 * q->q[0] * w[1] - 0.5 * (w[2] * v[0] - w[0] * v[2]),
                           0.5 * q->q[0] * w[2] - 0.5 * (w[0] * v[1] - w[1] * v[0])}};
    return r;
}

/* S(w) A, S of eq. (4.9) */
static ref_mat_t ref_sa(const double w[3], const ref_mat_t *a)
{
    const ref_mat_t s = {{{0, w[2], -w[1]}, {-w[2], 0, w[0]}, {w[1], -w[0], 0}}};
    return ref_mat_mul(&s, a);
}

static void rand_w(uint64_t *s, double w[3], double lim)
{
    for (int i = 0; i < 3; i++) {
        w[i] = lround(ref_rand_uniform(s, -lim, lim) * Q28) / Q28; /* Q28-exact */
    }
}

/* (4.27) as printed, and (4.17): d/dt A(q) along q' equals S(W) A(q). */
static void test_kinematics(void **state)
{
    (void)state;
    uint64_t s = 41u;
    for (int n = 0; n < N_RANDOM; n++) {
        const ref_quat_t q = ref_rand_quat(&s);
        double w[3];
        rand_w(&s, w, 1.0);
        const ref_quat_t qd = ref_qdot(&q, w);
        const quat_fl_t fq = {(float)q.q[0], (float)q.q[1], (float)q.q[2], (float)q.q[3]};
        const vec3_fl_t fw = {(float)w[0], (float)w[1], (float)w[2]};
        quat_fl_t fd;
        assert_int_equal(fl_att_quat_deriv(&fd, &fq, &fw), ADCS_OK);
        ref_quat_t g = rq_fl(&fd);
        assert_true(qmax(&g, &qd) <= 1e-6);
        const quat_fx_t xq = {(int32_t)lround(q.q[0] * Q30), (int32_t)lround(q.q[1] * Q30),
                              (int32_t)lround(q.q[2] * Q30), (int32_t)lround(q.q[3] * Q30)};
        const vec3_fx_t xw = {(int32_t)lround(w[0] * Q28), (int32_t)lround(w[1] * Q28),
                              (int32_t)lround(w[2] * Q28)};
        quat_fx_t xd;
        assert_int_equal(fx_att_quat_deriv(&xd, &xq, &xw), ADCS_OK);
        g = rq_fx(&xd);
        assert_true(qmax(&g, &qd) <= 4.0 / Q30);

        /* central difference of A(q) along q' (A is quadratic in q: exact up to rounding) */
        const double e = 1e-4;
        ref_quat_t qp = q, qm = q;
        for (int i = 0; i < 4; i++) {
            qp.q[i] += e * qd.q[i];
            qm.q[i] -= e * qd.q[i];
        }
        const ref_mat_t ap = ref_quat_to_mat(&qp), am = ref_quat_to_mat(&qm);
        const ref_mat_t a = ref_quat_to_mat(&q), sa = ref_sa(w, &a);
        ref_mat_t adot;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                adot.m[i][j] = (ap.m[i][j] - am.m[i][j]) / (2 * e);
            }
        }
        assert_true(ref_mat_maxdiff(&adot, &sa) <= 1e-9);
        /* and the flight functions of (4.17) */
        mat3_fl_t fa, fad;
        mat3_fx_t xa, xad;
        assert_int_equal(fl_quat_to_mat(&fa, &fq), ADCS_OK);
        assert_int_equal(fl_att_mat_deriv(&fad, &fa, &fw), ADCS_OK);
        assert_int_equal(fx_quat_to_mat(&xa, &xq), ADCS_OK);
        assert_int_equal(fx_att_mat_deriv(&xad, &xa, &xw), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                assert_true(fabs(fad.m[i][j] - sa.m[i][j]) <= 2e-6);
                assert_true(fabs(xad.m[i][j] / Q30 - sa.m[i][j]) <= 16.0 / Q30);
            }
        }
    }
}

/* One step against the closed form: exp map q exp(W dt/2) exactly, first order
 * normalise(q + dt q') of (4.26)/(4.27); steps up to the largest allowed rotation. */
static void test_one_step(void **state)
{
    (void)state;
    uint64_t s = 42u;
    double worst_fx = 0.0;
    for (int n = 0; n < N_RANDOM; n++) {
        const ref_quat_t q = ref_rand_quat(&s);
        double w[3];
        rand_w(&s, w, (n % 2) ? 0.01 : 1.1); /* slow and fast, |W| dt up to ~1.9 rad */
        const uint32_t dt_us = (uint32_t)(1000 + ref_rand_u64(&s) % 999000u);
        const double dt = dt_us * 1e-6;
        const double h[3] = {0.5 * w[0] * dt, 0.5 * w[1] * dt, 0.5 * w[2] * dt};
        const double x = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        const double k = (x > 0) ? sin(x) / x : 1.0;
        const ref_quat_t ex = {{cos(x), k * h[0], k * h[1], k * h[2]}};
        const ref_quat_t qe = ref_quat_mul(&q, &ex);
        const ref_quat_t qd = ref_qdot(&q, w);
        ref_quat_t q1;
        double nn = 0.0;
        for (int i = 0; i < 4; i++) {
            q1.q[i] = q.q[i] + dt * qd.q[i];
            nn += q1.q[i] * q1.q[i];
        }
        for (int i = 0; i < 4; i++) {
            q1.q[i] /= sqrt(nn);
        }

        const quat_fl_t fq = {(float)q.q[0], (float)q.q[1], (float)q.q[2], (float)q.q[3]};
        const vec3_fl_t fw = {(float)w[0], (float)w[1], (float)w[2]};
        quat_fl_t fr;
        assert_int_equal(fl_att_prop_exp(&fr, &fq, &fw, dt_us), ADCS_OK);
        ref_quat_t g = rq_fl(&fr);
        assert_true(qmax(&g, &qe) <= 2e-6);
        assert_int_equal(fl_att_prop_first_order(&fr, &fq, &fw, dt_us), ADCS_OK);
        g = rq_fl(&fr);
        assert_true(qmax(&g, &q1) <= 2e-6);

        const quat_fx_t xq = {(int32_t)lround(q.q[0] * Q30), (int32_t)lround(q.q[1] * Q30),
                              (int32_t)lround(q.q[2] * Q30), (int32_t)lround(q.q[3] * Q30)};
        const vec3_fx_t xw = {(int32_t)lround(w[0] * Q28), (int32_t)lround(w[1] * Q28),
                              (int32_t)lround(w[2] * Q28)};
        quat_fx_t xr;
        assert_int_equal(fx_att_prop_exp(&xr, &xq, &xw, dt_us), ADCS_OK);
        g = rq_fx(&xr);
        worst_fx = fmax(worst_fx, qmax(&g, &qe) * Q30);
        assert_true(qmax(&g, &qe) <= 6.0 / Q30);
        assert_int_equal(fx_att_prop_first_order(&xr, &xq, &xw, dt_us), ADCS_OK);
        g = rq_fx(&xr);
        assert_true(qmax(&g, &q1) <= 6.0 / Q30);
    }
    print_message("fx_att_prop_exp one step: worst %.2f LSB of Q1.30\n", worst_fx);
}

/* (4.28) against an independent construction: LVLH turns about its -y axis at w_o relative to
 * ECI (W_oi = (0, -w_o, 0) in {o}), the body at a constant W_pi; q_po = q_oi* q_pi (so that
 * A(q_po) = A(q_pi) A(q_oi)^T), and W_po = 2 (q_po* q_po')_vector from q' = 1/2 q W. */
static void test_rate_lvlh(void **state)
{
    (void)state;
    uint64_t s = 43u;
    const double w_o = PROP_ORBIT_RATE;
    for (int n = 0; n < 200; n++) {
        const ref_quat_t qoi0 = ref_rand_quat(&s), qpi0 = ref_rand_quat(&s);
        double wpi[3];
        rand_w(&s, wpi, 0.05);
        const double t = ref_rand_uniform(&s, 0.0, 5000.0), e = 1e-3;
        ref_quat_t qpo[3];
        for (int k = 0; k < 3; k++) {
            const double tk = t + (k - 1) * e;
            const double ho[3] = {0.0, -0.5 * w_o * tk, 0.0};
            const double hp[3] = {0.5 * wpi[0] * tk, 0.5 * wpi[1] * tk, 0.5 * wpi[2] * tk};
            const double xo = fabs(ho[1]), xp = sqrt(hp[0] * hp[0] + hp[1] * hp[1] + hp[2] * hp[2]);
            const ref_quat_t eo = {{cos(xo), 0.0, sin(xo) * (ho[1] < 0 ? -1.0 : 1.0), 0.0}};
            const ref_quat_t ep = {{cos(xp), sin(xp) / xp * hp[0], sin(xp) / xp * hp[1],
                                    sin(xp) / xp * hp[2]}};
            ref_quat_t qoi = ref_quat_mul(&qoi0, &eo), qpi = ref_quat_mul(&qpi0, &ep);
            qoi.q[1] = -qoi.q[1];
            qoi.q[2] = -qoi.q[2];
            qoi.q[3] = -qoi.q[3];
            qpo[k] = ref_quat_mul(&qoi, &qpi);
        }
        ref_quat_t dq, c = qpo[1];
        for (int i = 0; i < 4; i++) {
            dq.q[i] = (qpo[2].q[i] - qpo[0].q[i]) / (2 * e);
        }
        c.q[1] = -c.q[1];
        c.q[2] = -c.q[2];
        c.q[3] = -c.q[3];
        const ref_quat_t wq = ref_quat_mul(&c, &dq);
        const double wpo[3] = {2 * wq.q[1], 2 * wq.q[2], 2 * wq.q[3]};

        const quat_fl_t fq = {(float)qpo[1].q[0], (float)qpo[1].q[1], (float)qpo[1].q[2],
                              (float)qpo[1].q[3]};
        const vec3_fl_t fw = {(float)wpi[0], (float)wpi[1], (float)wpi[2]};
        vec3_fl_t fr;
        assert_int_equal(fl_att_rate_lvlh(&fr, &fw, &fq, (float)w_o), ADCS_OK);
        assert_float_equal(fr.x, wpo[0], 1e-8);
        assert_float_equal(fr.y, wpo[1], 1e-8);
        assert_float_equal(fr.z, wpo[2], 1e-8);
        const quat_fx_t xq = {
            (int32_t)lround(qpo[1].q[0] * Q30), (int32_t)lround(qpo[1].q[1] * Q30),
            (int32_t)lround(qpo[1].q[2] * Q30), (int32_t)lround(qpo[1].q[3] * Q30)};
        const vec3_fx_t xw = {(int32_t)lround(wpi[0] * Q28), (int32_t)lround(wpi[1] * Q28),
                              (int32_t)lround(wpi[2] * Q28)};
        vec3_fx_t xr;
        assert_int_equal(fx_att_rate_lvlh(&xr, &xw, &xq, (int32_t)lround(w_o * Q28)), ADCS_OK);
        assert_true(fabs(xr.x / Q28 - wpo[0]) <= 1e-8);
        assert_true(fabs(xr.y / Q28 - wpo[1]) <= 1e-8);
        assert_true(fabs(xr.z / Q28 - wpo[2]) <= 1e-8);
    }
}

static void test_errors(void **state)
{
    (void)state;
    const quat_fl_t q = {1, 0, 0, 0}, qz = {0, 0, 0, 0}, qn = {1, NAN, 0, 0};
    const vec3_fl_t w = {0.1f, 0, 0}, wn = {0, INFINITY, 0}, wbig = {3.0f, 0, 0};
    quat_fl_t r = {7, 7, 7, 7};
    assert_int_equal(fl_att_prop_exp(&r, &qn, &w, 100000u), ADCS_E_NAN);
    assert_int_equal(fl_att_prop_exp(&r, &q, &wn, 100000u), ADCS_E_NAN);
    assert_int_equal(fl_att_prop_exp(&r, &qz, &w, 100000u), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_att_prop_first_order(&r, &q, &w, 0u), ADCS_E_RANGE);
    assert_int_equal(fl_att_prop_exp(&r, &q, &w, ATT_DT_MAX_US + 1u), ADCS_E_RANGE);
    assert_int_equal(fl_att_prop_exp(&r, &q, &wbig, 1000000u), ADCS_E_RANGE); /* 3 rad */
    assert_true(r.q0 == 7.0f);
    assert_int_equal(fl_att_prop_exp(0, &q, &w, 1000u), ADCS_E_NULL);
    vec3_fl_t v;
    assert_int_equal(fl_att_rate_lvlh(&v, &w, &qz, 0.001f), ADCS_E_ZERO_NORM);
    assert_int_equal(fl_att_quat_deriv(&r, &qn, &w), ADCS_E_NAN);

    const quat_fx_t xq = {1 << 30, 0, 0, 0}, xz = {0, 0, 0, 0};
    const vec3_fx_t xw = {1 << 27, 0, 0}, xbig = {3 << 28, 0, 0};
    quat_fx_t xr;
    assert_int_equal(fx_att_prop_exp(&xr, &xq, &xbig, 1000000u), ADCS_E_RANGE);
    assert_int_equal(fx_att_prop_first_order(&xr, &xq, &xw, 0u), ADCS_E_RANGE);
    assert_int_equal(fx_att_prop_exp(&xr, &xz, &xw, 1000u), ADCS_E_ZERO_NORM);
    assert_int_equal(fx_att_prop_exp(0, &xq, &xw, 1000u), ADCS_E_NULL);
    /* saturation is reported: |q| = 2 does not survive a step in Q1.30 */
    const quat_fx_t x2 = {INT32_MAX, INT32_MAX, 0, 0};
    assert_int_equal(fx_att_prop_first_order(&xr, &x2, &xw, 1000000u), ADCS_E_SATURATED);
    const vec3_fx_t wmax = {INT32_MAX, INT32_MAX, INT32_MAX};
    quat_fx_t xd;
    assert_int_equal(fx_att_quat_deriv(&xd, &x2, &wmax), ADCS_E_SATURATED);
}

/* Propagation over one 95-minute orbit at 10 Hz (ref_prop.h). Bounds:
 *  - fixed exp map, constant rate: 0.3 arcsec. Sources: the increment's
 *    block format (at 10 deg/s Q36, <= 2^-36 rad per step systematic, 0.17 arcsec over 57,000
 *    steps at worst) and the walk of the Q1.30 rounding (one rounding per component and step,
 *    sqrt(57,000) * 1e-9 rad = 0.05 arcsec if independent; successive roundings are
 *    correlated, and over random axes and starts the end error has rms 0.15 / 0.19 arcsec:
 *    test_accuracy_ensemble). This axis and start measure 0.018 (orbit rate) and 0.089 arcsec
 *    (10 deg/s), largest over the span 0.083 and 0.094; the step with a renormalised result of
 *    before measured 0.26 and 0.022 here, one other draw of the same walk.
 *  - float exp map: 15 arcsec, five times the random walk of single-precision rounding
 *    (sqrt(57,000) * 6e-8 rad = 3 arcsec). Measured 0.30 and 4.4 arcsec.
 *  - first order at 10 deg/s: the predicted N 2 (h - atan h) ~ N (|w| dt)^3 / 12 = 5209 arcsec
 *    (1.45 deg) within the same implementation bounds.
 *  - coning (half-angle 10 deg, cone rate 10 deg/s), exp map with the mean rate: the predicted
 *    coning drift 157.1 arcsec within 0.5 arcsec in double, within 5 arcsec in fixed and 15 in
 *    float. Fixed measures 153.9: 1.2 arcsec come from the Q3.28 quantisation of the constant
 *    part of the rate (the double copy fed the same quantised rates gives 155.8), 1.9 from
 *    rounding q to Q1.30 every step: q3 stays near zero with sub-LSB increments, and a
 *    correctly rounded q3 (checked: the fixed step equals the exactly rounded step on average)
 *    loses them in a correlated way, 0.09 LSB per step.
 *  - norm error at the end: fixed 2e-9, float 3e-7. */
static void test_accuracy_orbit(void **state)
{
    (void)state;
    const double dt = PROP_DT_US * 1e-6;
    const long n = lround(PROP_SPAN_S / dt);
    prop_result_t r;
    const double rates[2] = {PROP_ORBIT_RATE, PROP_10DEG_S};
    /* README table (end errors, arcsec): exp fixed 0.018 / 0.089, exp float 0.30 / 4.4; the
     * fixed step's largest error over the run held to its 0.3 arcsec goal at both rates (its
     * ensemble over random axes is test_prop_ensemble's), the float's to 10x (at 10 deg/s: its
     * 15 arcsec budget above, 3.4x) */
    const double fixed_max_arcsec[2] = {0.3, 0.3};
    const double float_max_arcsec[2] = {3.0, 15.0};
    for (int k = 0; k < 2; k++) {
        const prop_scenario_t c = {PROP_CASE_CONSTANT, rates[k], 0.0, PROP_SPAN_S, PROP_DT_US, 0u};
        ref_prop_run(&r, &c, PROP_EXP, PROP_FIXED);
        print_message("constant %.3g rad/s exp fixed: %.3f arcsec (max %.3f), norm %.1e\n",
                      rates[k], r.att_err_rad / ARCSEC, r.max_err_rad / ARCSEC, r.norm_err);
        assert_int_equal(r.steps, n);
        assert_int_equal(r.bad_status, 0);
        assert_true(r.max_err_rad <= fixed_max_arcsec[k] * ARCSEC);
        assert_true(fabs(r.norm_err) <= 2e-9);
        ref_prop_run(&r, &c, PROP_EXP, PROP_FLOAT);
        print_message("constant %.3g rad/s exp float: %.3f arcsec (max %.3f), norm %.1e\n",
                      rates[k], r.att_err_rad / ARCSEC, r.max_err_rad / ARCSEC, r.norm_err);
        assert_int_equal(r.bad_status, 0);
        assert_true(r.max_err_rad <= float_max_arcsec[k] * ARCSEC);
        assert_true(fabs(r.norm_err) <= 3e-7);
        const double loss = ref_prop_first_order_loss(rates[k], dt, n);
        ref_prop_run(&r, &c, PROP_FIRST_ORDER, PROP_FIXED);
        print_message("constant %.3g rad/s first order fixed: %.3f arcsec (expected %.3f)\n",
                      rates[k], r.att_err_rad / ARCSEC, loss / ARCSEC);
        assert_int_equal(r.bad_status, 0);
        assert_true(fabs(r.att_err_rad - loss) <= 2.0 * ARCSEC);
        ref_prop_run(&r, &c, PROP_FIRST_ORDER, PROP_FLOAT);
        assert_int_equal(r.bad_status, 0);
        assert_true(fabs(r.att_err_rad - loss) <= 15.0 * ARCSEC);
    }
    /* the per-step loss is (|w| dt)^3 / 12 to 1e-4 at 10 deg/s and 10 Hz */
    const double x = PROP_10DEG_S * dt;
    assert_true(fabs(ref_prop_first_order_loss(PROP_10DEG_S, dt, 1) / (x * x * x / 12) - 1) < 1e-4);

    const prop_scenario_t cone = {PROP_CASE_CONING, PROP_10DEG_S, PROP_CONE_HALF_ANGLE,
                                  PROP_SPAN_S, PROP_DT_US, 0u};
    const double drift = ref_prop_coning_drift(PROP_10DEG_S, PROP_CONE_HALF_ANGLE, dt, n);
    ref_prop_run(&r, &cone, PROP_EXP, PROP_DOUBLE);
    print_message("coning exp double: %.3f arcsec (predicted %.3f)\n", r.att_err_rad / ARCSEC,
                  drift / ARCSEC);
    assert_true(fabs(r.att_err_rad - drift) <= 0.5 * ARCSEC);
    ref_prop_run(&r, &cone, PROP_EXP, PROP_FIXED);
    print_message("coning exp fixed: %.3f arcsec\n", r.att_err_rad / ARCSEC);
    assert_int_equal(r.bad_status, 0);
    assert_true(fabs(r.att_err_rad - drift) <= 5.0 * ARCSEC);
    assert_true(fabs(r.norm_err) <= 2e-9);
    ref_prop_run(&r, &cone, PROP_EXP, PROP_FLOAT);
    print_message("coning exp float: %.3f arcsec\n", r.att_err_rad / ARCSEC);
    assert_int_equal(r.bad_status, 0);
    assert_true(fabs(r.att_err_rad - drift) <= 15.0 * ARCSEC);
    assert_true(fabs(r.norm_err) <= 3e-7);
    /* at the orbit rate the coning drift is negligible (4e-5 arcsec): fixed within 2 arcsec */
    const prop_scenario_t cone_o = {PROP_CASE_CONING, PROP_ORBIT_RATE, PROP_CONE_HALF_ANGLE,
                                    PROP_SPAN_S, PROP_DT_US, 0u};
    ref_prop_run(&r, &cone_o, PROP_EXP, PROP_FIXED);
    assert_true(r.max_err_rad <= 2.0 * ARCSEC);
}

/* The closed form of the coning body rate (ref_prop.h) is W = 2 q* q' of its attitude. */
/* One run's end error is one draw of the Q1.30 rounding walk (test_accuracy_orbit's single
 * axis and start): over PROP_ENSEMBLE_TRIALS constant-rate orbits with random axes and starts
 * the fixed exponential map's end error has rms 0.15 (orbit rate) and 0.19 arcsec (10 deg/s),
 * largest 0.25 and 0.44 (adcs-propagation-accuracy prints them; the step with a renormalised
 * result of before measured 0.16 / 0.27 rms, 0.32 / 0.81 largest). Held to twice that. */
static void test_accuracy_ensemble(void **state)
{
    (void)state;
    const double rates[2] = {PROP_ORBIT_RATE, PROP_10DEG_S};
    const double rms_max[2] = {0.3 * ARCSEC, 0.4 * ARCSEC};
    const double max_max[2] = {0.5 * ARCSEC, 0.9 * ARCSEC};
    for (int k = 0; k < 2; k++) {
        const prop_scenario_t c = {PROP_CASE_CONSTANT, rates[k], 0.0, PROP_SPAN_S, PROP_DT_US, 0u};
        prop_stats_t st;
        ref_prop_ensemble(&st, &c, PROP_EXP, PROP_FIXED, PROP_ENSEMBLE_TRIALS);
        print_message("constant %.3g rad/s exp fixed over %d runs: mean %.3f rms %.3f largest "
                      "%.3f arcsec\n",
                      rates[k], st.trials, st.mean_rad / ARCSEC, st.rms_rad / ARCSEC,
                      st.max_rad / ARCSEC);
        assert_int_equal(st.bad_status, 0);
        assert_true(st.rms_rad <= rms_max[k]);
        assert_true(st.max_rad <= max_max[k]);
        assert_true(st.rms_rad > 0.01 * ARCSEC); /* a walk of Q1.30 roundings, not zero */
    }
}

static void test_coning_closed_form(void **state)
{
    (void)state;
    const double a = PROP_CONE_HALF_ANGLE, om = 0.3, e = 1e-5;
    for (int k = 0; k < 50; k++) {
        const double t = 0.37 * k;
        ref_quat_t q[3];
        for (int j = 0; j < 3; j++) {
            const double wt = om * (t + (j - 1) * e);
            const ref_quat_t v = {{cos(a / 2), sin(a / 2) * cos(wt), sin(a / 2) * sin(wt), 0.0}};
            q[j] = v;
        }
        ref_quat_t dq, c = q[1];
        for (int i = 0; i < 4; i++) {
            dq.q[i] = (q[2].q[i] - q[0].q[i]) / (2 * e);
        }
        c.q[1] = -c.q[1];
        c.q[2] = -c.q[2];
        c.q[3] = -c.q[3];
        const ref_quat_t w = ref_quat_mul(&c, &dq);
        assert_true(fabs(w.q[0]) < 1e-9);
        assert_true(fabs(2 * w.q[1] - (-om * sin(a) * sin(om * t))) < 1e-8);
        assert_true(fabs(2 * w.q[2] - (om * sin(a) * cos(om * t))) < 1e-8);
        assert_true(fabs(2 * w.q[3] - (-2 * om * sin(a / 2) * sin(a / 2))) < 1e-8);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kinematics),
        cmocka_unit_test(test_one_step),
        cmocka_unit_test(test_rate_lvlh),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_coning_closed_form),
        cmocka_unit_test(test_accuracy_orbit),
        cmocka_unit_test(test_accuracy_ensemble),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
