/* One synthetic MEKF run (mekf_run.h). */
#include "mekf_run.h"

#include <math.h>
#include <string.h>

#include "ref_math.h"

#define DEG (180.0 / REF_PI)

void mekf_run_params(mekf_params_t *p, const mekf_run_cfg_t *c)
{
    (void)c;
    *p = mekf_params_default;
    p->att0_sigma_urad = 87266u;    /* 5 deg */
    p->bias0_sigma_nrad_s = 300000u;
}

static double q30(int32_t v)
{
    return (double)v / 1073741824.0;
}

static double nees_of(const double qt[4], const double bt[3], const double qe[4],
                      const double be[3], const double p[6][6])
{
    double x[6];
    ref_att_error(x, qt, qe);
    for (int i = 0; i < 3; i++) {
        x[3 + i] = (bt[i] - be[i]) * REF_MEKF_TB;
    }
    return ref_nees6(p, x);
}

static double err_deg(const double qt[4], const double qe[4])
{
    double d[3];
    ref_att_error(d, qt, qe);
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * DEG;
}

static void pf(double p[6][6], const float s[6][6])
{
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int k = 0; k < 6; k++) {
                a += (double)s[i][k] * (double)s[j][k];
            }
            p[i][j] = a;
        }
    }
}

static void px(double p[6][6], const int32_t s[6][6])
{
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int k = 0; k < 6; k++) {
                a += q30(s[i][k]) * q30(s[j][k]);
            }
            p[i][j] = a;
        }
    }
}

void mekf_run(mekf_run_out_t *o, const mekf_run_cfg_t *c)
{
    memset(o, 0, sizeof(*o));
    mekf_params_t p;
    mekf_run_params(&p, c);
    const double sv = p.arw_nrad_sqrt_s * 1e-9, su = p.rrw_prad_s_sqrt_s * 1e-12;
    const double att0 = p.att0_sigma_urad * 1e-6, bias0 = p.bias0_sigma_nrad_s * 1e-9;
    ref_truth_t t;
    ref_truth_init(&t, c->seed, sv, su, bias0, c->rate_rad_s);
    /* the initial estimate: the truth times an error drawn from the initial covariance */
    double dth[3];
    for (int i = 0; i < 3; i++) {
        dth[i] = att0 * ref_gauss(&t.rng);
    }
    double dq[4] = {1.0, 0.5 * dth[0], 0.5 * dth[1], 0.5 * dth[2]};
    const double dn = sqrt(dq[0] * dq[0] + dq[1] * dq[1] + dq[2] * dq[2] + dq[3] * dq[3]);
    /* q^ with A(q) = A(dq)^T A(q_true): q^ = q_true (x) dq* */
    const double dqc[4] = {dq[0] / dn, -dq[1] / dn, -dq[2] / dn, -dq[3] / dn};
    const double *a = t.q;
    const double q0[4] = {a[0] * dqc[0] - a[1] * dqc[1] - a[2] * dqc[2] - a[3] * dqc[3],
                          a[0] * dqc[1] + dqc[0] * a[1] + a[2] * dqc[3] - a[3] * dqc[2],
                          a[0] * dqc[2] + dqc[0] * a[2] + a[3] * dqc[1] - a[1] * dqc[3],
                          a[0] * dqc[3] + dqc[0] * a[3] + a[1] * dqc[2] - a[2] * dqc[1]};
    const double b0[3] = {0.0, 0.0, 0.0};
    static mekf_float_t kf;
    static mekf_fixed_t kx;
    static ref_mekf_t kr;
    mekf_float_init(&kf);
    mekf_fixed_init(&kx);
    const quat_fl_t qf = {(float)q0[0], (float)q0[1], (float)q0[2], (float)q0[3]};
    const quat_fx_t qx = {(int32_t)lround(q0[0] * 1073741824.0), (int32_t)lround(q0[1] * 1073741824.0),
                          (int32_t)lround(q0[2] * 1073741824.0), (int32_t)lround(q0[3] * 1073741824.0)};
    const vec3_fl_t bf = {0, 0, 0};
    const vec3_fx_t bx = {0, 0, 0};
    if (mekf_float_init_attitude(&kf, &p, &qf, &bf) != ADCS_OK ||
        mekf_fixed_init_attitude(&kx, &p, &qx, &bx) != ADCS_OK) {
        o->bad_status++;
        return;
    }
    ref_mekf_init(&kr, q0, b0, att0, bias0, sv, su, p.gate_nis_q16 / 65536.0);
    const double dt = c->dt_us * 1e-6;
    const long steps = lround(c->span_s / dt);
    const long per_epoch = lround(c->epoch_s / dt);
    double nis_sum_fl = 0.0, nis_sum_fx = 0.0;
    long nis_n = 0;
    for (long k = 1; k <= steps; k++) {
        double g[3];
        ref_truth_step(&t, dt, g);
        if (c->run_float) {
            const vec3_fl_t w = {(float)g[0], (float)g[1], (float)g[2]};
            o->bad_status += mekf_float_propagate(&kf, &p, &w, c->dt_us) != ADCS_OK;
        }
        if (c->run_fixed) {
            const vec3_fx_t w = {(int32_t)lround(g[0] * 268435456.0), (int32_t)lround(g[1] * 268435456.0),
                                 (int32_t)lround(g[2] * 268435456.0)};
            o->bad_status += mekf_fixed_propagate(&kx, &p, &w, c->dt_us) != ADCS_OK;
        }
        if (c->run_ref) {
            ref_mekf_propagate(&kr, g, dt);
        }
        if (k % (long)c->meas_every == 0) {
            for (int v = 0; v < 2; v++) {
                double r[3], m[3];
                const double sig = v == 0 ? c->sigma_mag_rad : c->sigma_sun_rad;
                if (v == 0) {
                    ref_truth_mag_ref(&t, r);
                } else if (ref_truth_sunlit(&t)) {
                    memcpy(r, t.sun_i, sizeof(r));
                } else {
                    continue;
                }
                ref_truth_measure(&t, m, r, sig);
                const uint32_t su_rad = (uint32_t)lround(sig * 1e6);
                const mekf_meas_t kind = v == 0 ? MEKF_MEAS_MAG : MEKF_MEAS_SUN;
                o->vectors++;
                nis_n++;
                if (c->run_float) {
                    const vec3_fl_t mf = {(float)m[0], (float)m[1], (float)m[2]};
                    const vec3_fl_t rf = {(float)r[0], (float)r[1], (float)r[2]};
                    const adcs_status_t st = mekf_float_update(&kf, &p, kind, &mf, &rf, su_rad);
                    o->gated_fl += st == ADCS_E_FLAG;
                    o->bad_status += st != ADCS_OK && st != ADCS_E_FLAG;
                    nis_sum_fl += kf.c.last_nis_q16 / 65536.0;
                }
                if (c->run_fixed) {
                    const vec3_fx_t mx = {(int32_t)lround(m[0] * 1073741824.0), (int32_t)lround(m[1] * 1073741824.0),
                                          (int32_t)lround(m[2] * 1073741824.0)};
                    const vec3_fx_t rx = {(int32_t)lround(r[0] * 1073741824.0), (int32_t)lround(r[1] * 1073741824.0),
                                          (int32_t)lround(r[2] * 1073741824.0)};
                    const adcs_status_t st = mekf_fixed_update(&kx, &p, kind, &mx, &rx, su_rad);
                    o->gated_fx += st == ADCS_E_FLAG;
                    o->bad_status += st != ADCS_OK && st != ADCS_E_FLAG;
                    nis_sum_fx += kx.c.last_nis_q16 / 65536.0;
                }
                if (c->run_ref) {
                    o->gated_ref += !ref_mekf_update(&kr, m, r, sig);
                }
            }
        }
        if (k % per_epoch == 0 && o->epochs < MEKF_RUN_MAX_EPOCHS) {
            const long e = o->epochs++;
            double pp[6][6];
            const double qfd[4] = {kf.q_bi.q0, kf.q_bi.q1, kf.q_bi.q2, kf.q_bi.q3};
            const double qxd[4] = {q30(kx.q_bi.q0), q30(kx.q_bi.q1), q30(kx.q_bi.q2), q30(kx.q_bi.q3)};
            const double bfd[3] = {kf.bias_rad_s.x, kf.bias_rad_s.y, kf.bias_rad_s.z};
            const double bxd[3] = {kx.bias_q36[0] / 68719476736.0, kx.bias_q36[1] / 68719476736.0,
                                   kx.bias_q36[2] / 68719476736.0};
            if (c->run_float) {
                pf(pp, kf.s);
                o->nees_fl[e] = nees_of(t.q, t.b, qfd, bfd, pp);
                o->err_fl_deg[e] = err_deg(t.q, qfd);
            }
            if (c->run_fixed) {
                px(pp, kx.s);
                o->nees_fx[e] = nees_of(t.q, t.b, qxd, bxd, pp);
                o->err_fx_deg[e] = err_deg(t.q, qxd);
            }
            if (c->run_ref) {
                o->nees_ref[e] = nees_of(t.q, t.b, kr.q, kr.b, kr.p);
                o->err_ref_deg[e] = err_deg(t.q, kr.q);
            }
            o->nis_fl[e] = nis_n > 0 ? nis_sum_fl / nis_n : 0.0;
            o->nis_fx[e] = nis_n > 0 ? nis_sum_fx / nis_n : 0.0;
            nis_sum_fl = nis_sum_fx = 0.0;
            nis_n = 0;
            if (e > 0) {
                if (c->run_float && c->run_ref) {
                    o->max_fl_ref_deg = fmax(o->max_fl_ref_deg, err_deg(kr.q, qfd));
                }
                if (c->run_fixed && c->run_ref) {
                    o->max_fx_ref_deg = fmax(o->max_fx_ref_deg, err_deg(kr.q, qxd));
                }
                if (c->run_fixed && c->run_float) {
                    o->max_fx_fl_deg = fmax(o->max_fx_fl_deg, err_deg(qfd, qxd));
                    for (int i = 0; i < 3; i++) {
                        o->max_bias_fx_fl = fmax(o->max_bias_fx_fl, fabs(bxd[i] - bfd[i]));
                    }
                }
            }
        }
    }
    o->flag_fl = kf.c.flag;
    o->flag_fx = kx.c.flag;
    o->cnt_fx = kx.c.cnt;
}
