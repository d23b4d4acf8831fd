/* Double-precision reference MEKF and synthetic truth (ref_mekf.h). */
#include "ref_mekf.h"

#include <math.h>
#include <string.h>

#include "ref_math.h"

/* Hamilton product of eq. (3.12). */
static void qmul(double r[4], const double a[4], const double b[4])
{
    const double t[4] = {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                         a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
                         a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
                         a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1]};
    memcpy(r, t, sizeof(t));
}

static void qnorm(double q[4])
{
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; i++) {
        q[i] /= n;
    }
}

void ref_rotate(double out[3], const double q[4], const double v[3])
{
    /* A(q) of eq. (3.32): (q0^2 - |q|^2) v + 2 (q . v) q + 2 q0 (v x q) */
    const double q0 = q[0], qv[3] = {q[1], q[2], q[3]};
    const double qq = qv[0] * qv[0] + qv[1] * qv[1] + qv[2] * qv[2];
    const double qd = qv[0] * v[0] + qv[1] * v[1] + qv[2] * v[2];
    const double c[3] = {v[1] * qv[2] - v[2] * qv[1], v[2] * qv[0] - v[0] * qv[2],
                         v[0] * qv[1] - v[1] * qv[0]};
    for (int i = 0; i < 3; i++) {
        out[i] = (q0 * q0 - qq) * v[i] + 2.0 * qd * qv[i] + 2.0 * q0 * c[i];
    }
}

void ref_att_error(double dth[3], const double qt[4], const double qe[4])
{
    /* A(dq) = A(qt) A(qe)^T: dq = qe* (x) qt in the product of (3.12) (fsw/README.md) */
    const double qc[4] = {qe[0], -qe[1], -qe[2], -qe[3]};
    double dq[4];
    qmul(dq, qc, qt);
    const double s = dq[0] < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; i++) {
        dth[i] = 2.0 * s * dq[i + 1];
    }
}

double ref_gauss(uint64_t *state)
{
    /* Box-Muller on two uniforms of ref_rand_uniform */
    double u1 = ref_rand_uniform(state, 0.0, 1.0);
    const double u2 = ref_rand_uniform(state, 0.0, 1.0);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(2.0 * REF_PI * u2);
}

static void cross_mat(double m[3][3], const double v[3])
{
    m[0][0] = 0.0;
    m[0][1] = -v[2];
    m[0][2] = v[1];
    m[1][0] = v[2];
    m[1][1] = 0.0;
    m[1][2] = -v[0];
    m[2][0] = -v[1];
    m[2][1] = v[0];
    m[2][2] = 0.0;
}

void ref_mekf_init(ref_mekf_t *f, const double q[4], const double b[3], double att0, double bias0,
                   double sv, double su, double gate)
{
    memset(f, 0, sizeof(*f));
    memcpy(f->q, q, sizeof(f->q));
    qnorm(f->q);
    memcpy(f->b, b, sizeof(f->b));
    for (int i = 0; i < 3; i++) {
        f->p[i][i] = att0 * att0;
        f->p[i + 3][i + 3] = bias0 * REF_MEKF_TB * bias0 * REF_MEKF_TB;
    }
    f->sv = sv;
    f->su = su;
    f->gate = gate;
}

void ref_mekf_propagate(ref_mekf_t *f, const double w_meas[3], double dt)
{
    const double w[3] = {w_meas[0] - f->b[0], w_meas[1] - f->b[1], w_meas[2] - f->b[2]};
    const double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    /* q <- q exp(w dt / 2) */
    double e[4] = {1.0, 0.0, 0.0, 0.0};
    if (wn > 0.0) {
        const double h = 0.5 * wn * dt, s = sin(h) / wn;
        e[0] = cos(h);
        e[1] = s * w[0];
        e[2] = s * w[1];
        e[3] = s * w[2];
    }
    qmul(f->q, f->q, e);
    qnorm(f->q);
    double x[3][3], xx[3][3];
    cross_mat(x, w);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            xx[i][j] = x[i][0] * x[0][j] + x[i][1] * x[1][j] + x[i][2] * x[2][j];
        }
    }
    double c1, c2, c3, c4; /* sin(wt)/w, (1-cos)/w^2, (1-cos)/w^2, (wt - sin)/w^3 */
    const double wt = wn * dt;
    if (wt > 1e-4) {
        c1 = sin(wt) / wn;
        c2 = (1.0 - cos(wt)) / (wn * wn);
        c3 = c2;
        c4 = (wt - sin(wt)) / (wn * wn * wn);
    } else {
        c1 = dt - wt * wt * dt / 6.0;
        c2 = dt * dt / 2.0;
        c3 = c2;
        c4 = dt * dt * dt / 6.0;
    }
    double phi[6][6] = {{0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            const double eye = i == j ? 1.0 : 0.0;
            phi[i][j] = eye - x[i][j] * c1 + xx[i][j] * c2;
            phi[i][j + 3] = (x[i][j] * c3 - eye * dt - xx[i][j] * c4) / REF_MEKF_TB;
            phi[i + 3][j + 3] = eye;
        }
    }
    double tmp[6][6], pn[6][6];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int k = 0; k < 6; k++) {
                a += phi[i][k] * f->p[k][j];
            }
            tmp[i][j] = a;
        }
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int k = 0; k < 6; k++) {
                a += tmp[i][k] * phi[j][k];
            }
            pn[i][j] = a;
        }
    }
    const double q11 = f->sv * f->sv * dt + f->su * f->su * dt * dt * dt / 3.0;
    const double q12 = -f->su * f->su * dt * dt / 2.0 * REF_MEKF_TB;
    const double q22 = f->su * f->su * dt * REF_MEKF_TB * REF_MEKF_TB;
    for (int i = 0; i < 3; i++) {
        pn[i][i] += q11;
        pn[i][i + 3] += q12;
        pn[i + 3][i] += q12;
        pn[i + 3][i + 3] += q22;
    }
    memcpy(f->p, pn, sizeof(pn));
}

static bool inv3(double r[3][3], const double a[3][3])
{
    const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    if (!(fabs(det) > 0.0)) {
        return false;
    }
    r[0][0] = c00 / det;
    r[1][0] = c01 / det;
    r[2][0] = c02 / det;
    r[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
    r[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
    r[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
    r[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
    r[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
    r[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    return true;
}

bool ref_mekf_update(ref_mekf_t *f, const double m_b[3], const double r_i[3], double sigma)
{
    double h[3], hx[3][3], hm[3][6] = {{0}};
    ref_rotate(h, f->q, r_i);
    cross_mat(hx, h);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            hm[i][j] = hx[i][j];
        }
    }
    double ph[6][3], s[3][3], si[3][3], k[6][3];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 3; j++) {
            double a = 0.0;
            for (int l = 0; l < 6; l++) {
                a += f->p[i][l] * hm[j][l];
            }
            ph[i][j] = a;
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            double a = i == j ? sigma * sigma : 0.0;
            for (int l = 0; l < 6; l++) {
                a += hm[i][l] * ph[l][j];
            }
            s[i][j] = a;
        }
    }
    if (!inv3(si, s)) {
        return false;
    }
    const double nu[3] = {m_b[0] - h[0], m_b[1] - h[1], m_b[2] - h[2]};
    double nis = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            nis += nu[i] * si[i][j] * nu[j];
        }
    }
    f->last_nis = nis;
    if (nis > f->gate) {
        f->gated++;
        return false;
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 3; j++) {
            k[i][j] = ph[i][0] * si[0][j] + ph[i][1] * si[1][j] + ph[i][2] * si[2][j];
        }
    }
    double dx[6];
    for (int i = 0; i < 6; i++) {
        dx[i] = k[i][0] * nu[0] + k[i][1] * nu[1] + k[i][2] * nu[2];
    }
    /* Joseph form */
    double ikh[6][6], t1[6][6], pn[6][6];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            ikh[i][j] = (i == j ? 1.0 : 0.0) - (k[i][0] * hm[0][j] + k[i][1] * hm[1][j] +
                                                k[i][2] * hm[2][j]);
        }
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int l = 0; l < 6; l++) {
                a += ikh[i][l] * f->p[l][j];
            }
            t1[i][j] = a;
        }
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double a = 0.0;
            for (int l = 0; l < 6; l++) {
                a += t1[i][l] * ikh[j][l];
            }
            a += sigma * sigma * (k[i][0] * k[j][0] + k[i][1] * k[j][1] + k[i][2] * k[j][2]);
            pn[i][j] = a;
        }
    }
    memcpy(f->p, pn, sizeof(pn));
    /* reset: A(q+) = A(dq) A(q): q+ = q (x) dq in the product of (3.12) */
    double dq[4] = {1.0, 0.5 * dx[0], 0.5 * dx[1], 0.5 * dx[2]};
    qnorm(dq);
    qmul(f->q, f->q, dq);
    qnorm(f->q);
    for (int i = 0; i < 3; i++) {
        f->b[i] += dx[3 + i] / REF_MEKF_TB;
    }
    f->applied++;
    return true;
}

double ref_nees6(const double p[6][6], const double x[6])
{
    double l[6][6] = {{0}};
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j <= i; j++) {
            double s = p[i][j];
            for (int k = 0; k < j; k++) {
                s -= l[i][k] * l[j][k];
            }
            if (i == j) {
                l[i][i] = s > 0.0 ? sqrt(s) : 1e-300;
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    double y[6], e = 0.0;
    for (int i = 0; i < 6; i++) {
        double s = x[i];
        for (int k = 0; k < i; k++) {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
        e += y[i] * y[i];
    }
    return e;
}

/* ---- synthetic truth ---- */

void ref_truth_init(ref_truth_t *s, uint64_t seed, double sv, double su, double bias0_sigma,
                    double rate_rad_s)
{
    memset(s, 0, sizeof(*s));
    s->rng = seed * 0x9E3779B97F4A7C15ull + 1u;
    const ref_quat_t q = ref_rand_quat(&s->rng);
    memcpy(s->q, q.q, sizeof(s->q));
    for (int i = 0; i < 3; i++) {
        s->b[i] = bias0_sigma * ref_gauss(&s->rng);
        s->w0[i] = rate_rad_s * ref_gauss(&s->rng);
        s->w1[i] = 0.5 * rate_rad_s * ref_gauss(&s->rng);
    }
    s->period_s = 700.0;
    s->orbit_s = 5700.0;
    s->sv = sv;
    s->su = su;
    s->sun_i[0] = 0.8;
    s->sun_i[1] = 0.5;
    s->sun_i[2] = -0.33;
    const double n = sqrt(0.64 + 0.25 + 0.1089);
    for (int i = 0; i < 3; i++) {
        s->sun_i[i] /= n;
    }
}

void ref_truth_step(ref_truth_t *s, double dt, double gyro[3])
{
    const double ph = sin(2.0 * REF_PI * (s->t + 0.5 * dt) / s->period_s);
    double wn = 0.0;
    for (int i = 0; i < 3; i++) {
        s->w[i] = s->w0[i] + s->w1[i] * ph;
        wn += s->w[i] * s->w[i];
        gyro[i] = s->w[i] + s->b[i] + s->sv / sqrt(dt) * ref_gauss(&s->rng);
    }
    wn = sqrt(wn);
    double e[4] = {1.0, 0.0, 0.0, 0.0};
    if (wn > 0.0) {
        const double h = 0.5 * wn * dt, sn = sin(h) / wn;
        e[0] = cos(h);
        e[1] = sn * s->w[0];
        e[2] = sn * s->w[1];
        e[3] = sn * s->w[2];
    }
    qmul(s->q, s->q, e);
    qnorm(s->q);
    for (int i = 0; i < 3; i++) {
        s->b[i] += s->su * sqrt(dt) * ref_gauss(&s->rng);
    }
    s->t += dt;
}

void ref_truth_mag_ref(const ref_truth_t *s, double r_i[3])
{
    /* dipole m = -z seen along a polar orbit in the plane of x and z, inclined by 0.3 rad about
     * x: B ~ 3 (m . r) r - m */
    const double u = 2.0 * REF_PI * s->t / s->orbit_s;
    const double ri[3] = {cos(u), sin(u) * sin(0.3), sin(u) * cos(0.3)};
    const double mr = -ri[2];
    double b[3] = {3.0 * mr * ri[0], 3.0 * mr * ri[1], 3.0 * mr * ri[2] + 1.0};
    const double n = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int i = 0; i < 3; i++) {
        r_i[i] = b[i] / n;
    }
}

bool ref_truth_sunlit(const ref_truth_t *s)
{
    /* eclipse over 35 % of each orbit */
    const double f = fmod(s->t / s->orbit_s, 1.0);
    return f < 0.65;
}

void ref_truth_measure(ref_truth_t *s, double m_b[3], const double r_i[3], double sigma)
{
    double b[3];
    ref_rotate(b, s->q, r_i);
    double n = 0.0;
    for (int i = 0; i < 3; i++) {
        m_b[i] = b[i] + sigma * ref_gauss(&s->rng);
        n += m_b[i] * m_b[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 3; i++) {
        m_b[i] /= n;
    }
}
