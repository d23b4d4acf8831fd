/* Propagation-accuracy scenarios (ref_prop.h). */
#include "ref_prop.h"

#include <math.h>

#include "adcs/att.h"
#include "ref_math.h"

#define Q28 268435456.0
#define Q30 1073741824.0

/* exp((0, h)) for a half rotation vector h */
static ref_quat_t qexp(const double h[3])
{
    const double x = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    const double k = (x > 0.0) ? sin(x) / x : 1.0;
    const ref_quat_t r = {{cos(x), k * h[0], k * h[1], k * h[2]}};
    return r;
}

/* The same algorithms as fsw/num/{fixed,float}/att.c in double precision: q+ = normalise(q (1 + d)). */
static ref_quat_t dprop(const ref_quat_t *q, const double w[3], double dt, prop_method_t m)
{
    const double h[3] = {0.5 * w[0] * dt, 0.5 * w[1] * dt, 0.5 * w[2] * dt};
    const ref_quat_t d = (m == PROP_EXP) ? qexp(h) : (ref_quat_t){{1.0, h[0], h[1], h[2]}};
    ref_quat_t r = ref_quat_mul(q, &d);
    const double n = sqrt(r.q[0] * r.q[0] + r.q[1] * r.q[1] + r.q[2] * r.q[2] + r.q[3] * r.q[3]);
    for (int i = 0; i < 4; i++) {
        r.q[i] /= n;
    }
    return r;
}

typedef struct {
    const prop_scenario_t *s;
    double axis[3];      /* constant rate: unit axis */
    ref_quat_t q_init;   /* constant rate: initial attitude as represented */
    double w_const[3];   /* constant rate: W as represented */
    double c0, s0;       /* coning: cos, sin of W t at the step start (recurrence) */
    double c1, s1;       /* ... and at its end */
    double cd, sd;       /* cos, sin of W dt */
} scen_t;

/* closed-form attitude at step k */
static ref_quat_t truth(const scen_t *c, long k)
{
    const double t = (double)k * (double)c->s->dt_us * 1e-6;
    if (c->s->kind == PROP_CASE_CONSTANT) {
        const double h[3] = {0.5 * c->w_const[0] * t, 0.5 * c->w_const[1] * t,
                             0.5 * c->w_const[2] * t};
        const ref_quat_t e = qexp(h);
        return ref_quat_mul(&c->q_init, &e);
    }
    const double a = c->s->cone_half_angle_rad, wt = c->s->rate_rad_s * t;
    const ref_quat_t q = {{cos(a / 2), sin(a / 2) * cos(wt), sin(a / 2) * sin(wt), 0.0}};
    return q;
}

/* mean body rate over step k (coning: advances the recurrence) */
static void step_rate(scen_t *c, double w[3])
{
    if (c->s->kind == PROP_CASE_CONSTANT) {
        w[0] = c->w_const[0];
        w[1] = c->w_const[1];
        w[2] = c->w_const[2];
        return;
    }
    const double a = c->s->cone_half_angle_rad, om = c->s->rate_rad_s;
    const double dt = (double)c->s->dt_us * 1e-6;
    c->c1 = c->c0 * c->cd - c->s0 * c->sd;
    c->s1 = c->s0 * c->cd + c->c0 * c->sd;
    /* (1/dt) int w dt: sin a (cos Wt1 - cos Wt0), sin a (sin Wt1 - sin Wt0), -2 W sin^2(a/2) dt */
    w[0] = sin(a) * (c->c1 - c->c0) / dt;
    w[1] = sin(a) * (c->s1 - c->s0) / dt;
    w[2] = -2.0 * om * sin(a / 2) * sin(a / 2);
    c->c0 = c->c1;
    c->s0 = c->s1;
}

void ref_prop_run(prop_result_t *r, const prop_scenario_t *s, prop_method_t m, prop_num_t n)
{
    scen_t c = {0};
    c.s = s;
    const double dt = (double)s->dt_us * 1e-6;
    const long steps = lround(s->span_s / dt);
    c.c0 = 1.0;
    c.s0 = 0.0;
    c.cd = cos(s->rate_rad_s * dt);
    c.sd = sin(s->rate_rad_s * dt);
    /* initial attitude and, for the constant case, the rate as the number system holds them */
    ref_quat_t q0;
    if (s->kind == PROP_CASE_CONSTANT) {
        double ax[3] = {0.3, -0.5, 0.81};
        const double q_ax[3] = {1.0, 2.0, -3.0};
        const double nq = sqrt(14.0), ang = 0.7;
        const ref_quat_t qi = {{cos(ang / 2), sin(ang / 2) * q_ax[0] / nq,
                                sin(ang / 2) * q_ax[1] / nq, sin(ang / 2) * q_ax[2] / nq}};
        q0 = qi;
        if (s->seed != 0u) {
            uint64_t rs = s->seed * 0x9e3779b97f4a7c15ull;
            const ref_quat_t qa = ref_rand_quat(&rs); /* a uniform axis: its vector part */
            for (int i = 0; i < 3; i++) {
                ax[i] = qa.q[i + 1];
            }
            q0 = ref_rand_quat(&rs);
        }
        const double na = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
        for (int i = 0; i < 3; i++) {
            c.axis[i] = ax[i] / na;
            c.w_const[i] = s->rate_rad_s * c.axis[i];
        }
    } else {
        q0 = truth(&c, 0);
    }
    quat_fl_t qf = {(float)q0.q[0], (float)q0.q[1], (float)q0.q[2], (float)q0.q[3]};
    quat_fx_t qx = {(int32_t)lround(q0.q[0] * Q30), (int32_t)lround(q0.q[1] * Q30),
                    (int32_t)lround(q0.q[2] * Q30), (int32_t)lround(q0.q[3] * Q30)};
    ref_quat_t qd = q0;
    vec3_fl_t wf = {0.0f, 0.0f, 0.0f};
    vec3_fx_t wx = {0, 0, 0};
    if (s->kind == PROP_CASE_CONSTANT) {
        /* the closed form uses the rate and the start exactly as represented */
        if (n == PROP_FLOAT) {
            wf.x = (float)c.w_const[0]; wf.y = (float)c.w_const[1]; wf.z = (float)c.w_const[2];
            c.w_const[0] = wf.x; c.w_const[1] = wf.y; c.w_const[2] = wf.z;
            const ref_quat_t t = {{qf.q0, qf.q1, qf.q2, qf.q3}};
            c.q_init = t;
        } else if (n == PROP_FIXED) {
            wx.x = (int32_t)lround(c.w_const[0] * Q28);
            wx.y = (int32_t)lround(c.w_const[1] * Q28);
            wx.z = (int32_t)lround(c.w_const[2] * Q28);
            c.w_const[0] = wx.x / Q28; c.w_const[1] = wx.y / Q28; c.w_const[2] = wx.z / Q28;
            const ref_quat_t t = {{qx.q0 / Q30, qx.q1 / Q30, qx.q2 / Q30, qx.q3 / Q30}};
            c.q_init = t;
        } else {
            c.q_init = q0;
        }
        /* normalise the represented start (the closed form is that of a unit quaternion) */
        double nn = 0.0;
        for (int i = 0; i < 4; i++) {
            nn += c.q_init.q[i] * c.q_init.q[i];
        }
        for (int i = 0; i < 4; i++) {
            c.q_init.q[i] /= sqrt(nn);
        }
    }
    r->steps = steps;
    r->bad_status = 0;
    r->max_err_rad = 0.0;
    ref_quat_t cur = q0;
    for (long k = 0; k < steps; k++) {
        double w[3];
        step_rate(&c, w);
        int st = 0;
        if (n == PROP_FLOAT) {
            if (s->kind == PROP_CASE_CONING) {
                wf.x = (float)w[0]; wf.y = (float)w[1]; wf.z = (float)w[2];
            }
            st = (m == PROP_EXP) ? fl_att_prop_exp(&qf, &qf, &wf, s->dt_us)
                                 : fl_att_prop_first_order(&qf, &qf, &wf, s->dt_us);
        } else if (n == PROP_FIXED) {
            if (s->kind == PROP_CASE_CONING) {
                wx.x = (int32_t)lround(w[0] * Q28);
                wx.y = (int32_t)lround(w[1] * Q28);
                wx.z = (int32_t)lround(w[2] * Q28);
            }
            st = (m == PROP_EXP) ? fx_att_prop_exp(&qx, &qx, &wx, s->dt_us)
                                 : fx_att_prop_first_order(&qx, &qx, &wx, s->dt_us);
        } else {
            qd = dprop(&qd, w, dt, m);
        }
        if (st != 0) {
            r->bad_status++;
        }
        if ((k + 1) % 100 == 0 || k + 1 == steps) {
            if (n == PROP_FLOAT) {
                const ref_quat_t t = {{qf.q0, qf.q1, qf.q2, qf.q3}};
                cur = t;
            } else if (n == PROP_FIXED) {
                const ref_quat_t t = {{qx.q0 / Q30, qx.q1 / Q30, qx.q2 / Q30, qx.q3 / Q30}};
                cur = t;
            } else {
                cur = qd;
            }
            const ref_quat_t tq = truth(&c, k + 1);
            const double e = ref_quat_angle(&cur, &tq);
            r->max_err_rad = fmax(r->max_err_rad, e);
            r->att_err_rad = e;
        }
    }
    r->norm_err = sqrt(cur.q[0] * cur.q[0] + cur.q[1] * cur.q[1] + cur.q[2] * cur.q[2] +
                       cur.q[3] * cur.q[3]) - 1.0;
}

void ref_prop_ensemble(prop_stats_t *st, const prop_scenario_t *s, prop_method_t m, prop_num_t n,
                       int trials)
{
    double sum = 0.0, sum2 = 0.0, mx = 0.0;
    long bad = 0;
    for (int k = 1; k <= trials; k++) {
        prop_scenario_t c = *s;
        c.seed = (uint64_t)k;
        prop_result_t r;
        ref_prop_run(&r, &c, m, n);
        sum += r.att_err_rad;
        sum2 += r.att_err_rad * r.att_err_rad;
        mx = fmax(mx, r.att_err_rad);
        bad += r.bad_status;
    }
    st->trials = trials;
    st->mean_rad = sum / trials;
    st->rms_rad = sqrt(sum2 / trials);
    st->max_rad = mx;
    st->bad_status = bad;
}

double ref_prop_first_order_loss(double rate_rad_s, double dt_s, long steps)
{
    const double h = 0.5 * rate_rad_s * dt_s;
    return (double)steps * 2.0 * (h - atan(h));
}

double ref_prop_coning_drift(double cone_rate, double half_angle, double dt_s, long steps)
{
    const double x = cone_rate * dt_s;
    return (double)steps * 0.5 * sin(half_angle) * sin(half_angle) * (x - sin(x));
}
