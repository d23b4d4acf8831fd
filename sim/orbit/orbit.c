/* Two-body + J2 orbit; see sim/include/sim/orbit.h. */
#include "sim/orbit.h"

#include <math.h>
#include <stddef.h>

#include "sim/vec3.h"

void sim_orbit_model_default(sim_orbit_model_t *m)
{
    m->mu_m3_s2 = SIM_MU_EARTH_M3_S2;
    m->j2 = SIM_J2_EARTH;
    m->r_eq_m = SIM_R_EARTH_M;
    sim_v3_set(m->pole_i, 0.0, 0.0, 1.0);
    m->drag = NULL;
    m->drag_ctx = NULL;
}

adcs_status_t sim_orbit_accel(const sim_orbit_model_t *m, double t_s, const double r_i_m[3],
                              const double v_i_m_s[3], double a_i_m_s2[3])
{
    if (m == NULL || r_i_m == NULL || v_i_m_s == NULL || a_i_m_s2 == NULL) {
        return ADCS_E_NULL;
    }
    double r2 = sim_v3_dot(r_i_m, r_i_m);
    if (!(r2 > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    double r = sqrt(r2);
    double r3 = r2 * r;
    sim_v3_scale(a_i_m_s2, r_i_m, -m->mu_m3_s2 / r3);
    if (m->j2 != 0.0) {
        double s = sim_v3_dot(r_i_m, m->pole_i) / r;
        double c = -1.5 * m->mu_m3_s2 * m->j2 * m->r_eq_m * m->r_eq_m / (r3 * r2);
        for (int k = 0; k < 3; k++) {
            a_i_m_s2[k] += c * ((1.0 - 5.0 * s * s) * r_i_m[k] + 2.0 * s * r * m->pole_i[k]);
        }
    }
    if (m->drag != NULL) {
        double ad[3];
        adcs_status_t st = m->drag(m->drag_ctx, t_s, r_i_m, v_i_m_s, ad);
        if (st != ADCS_OK) {
            return st;
        }
        sim_v3_add(a_i_m_s2, a_i_m_s2, ad);
    }
    return ADCS_OK;
}

adcs_status_t sim_orbit_rk4_step(const sim_orbit_model_t *m, double t_s, double h_s,
                                 double r_i_m[3], double v_i_m_s[3])
{
    double kr[4][3], kv[4][3], r[3], v[3];
    const double cs[4] = {0.0, 0.5, 0.5, 1.0};
    adcs_status_t st;
    for (int s = 0; s < 4; s++) {
        if (s == 0) {
            sim_v3_copy(r, r_i_m);
            sim_v3_copy(v, v_i_m_s);
        } else {
            sim_v3_axpy(r, r_i_m, cs[s] * h_s, kr[s - 1]);
            sim_v3_axpy(v, v_i_m_s, cs[s] * h_s, kv[s - 1]);
        }
        sim_v3_copy(kr[s], v);
        st = sim_orbit_accel(m, t_s + cs[s] * h_s, r, v, kv[s]);
        if (st != ADCS_OK) {
            return st;
        }
    }
    for (int k = 0; k < 3; k++) {
        r_i_m[k] += h_s / 6.0 * (kr[0][k] + 2.0 * kr[1][k] + 2.0 * kr[2][k] + kr[3][k]);
        v_i_m_s[k] += h_s / 6.0 * (kv[0][k] + 2.0 * kv[1][k] + 2.0 * kv[2][k] + kv[3][k]);
    }
    return ADCS_OK;
}

adcs_status_t sim_kepler_to_state(const sim_kepler_t *k, double mu_m3_s2, double r_i_m[3],
                                  double v_i_m_s[3])
{
    if (k == NULL || r_i_m == NULL || v_i_m_s == NULL) {
        return ADCS_E_NULL;
    }
    if (!(k->a_m > 0.0) || !(k->e >= 0.0) || !(k->e < 1.0) || !(mu_m3_s2 > 0.0)) {
        return ADCS_E_RANGE;
    }
    double p = k->a_m * (1.0 - k->e * k->e);
    double cn = cos(k->nu_rad), sn = sin(k->nu_rad);
    double rr = p / (1.0 + k->e * cn);
    double sq = sqrt(mu_m3_s2 / p);
    /* Perifocal position and velocity. */
    double rp[3] = {rr * cn, rr * sn, 0.0};
    double vp[3] = {-sq * sn, sq * (k->e + cn), 0.0};
    /* Perifocal -> ECI: R3(-raan) R1(-i) R3(-argp). */
    double cO = cos(k->raan_rad), sO = sin(k->raan_rad);
    double ci = cos(k->i_rad), si = sin(k->i_rad);
    double cw = cos(k->argp_rad), sw = sin(k->argp_rad);
    double q[3][3] = {
        {cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si},
        {sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si},
        {sw * si, cw * si, ci},
    };
    sim_m3_mul_v(r_i_m, q, rp);
    sim_m3_mul_v(v_i_m_s, q, vp);
    return ADCS_OK;
}

adcs_status_t sim_kepler_from_state(sim_kepler_t *k, double mu_m3_s2, const double r_i_m[3],
                                    const double v_i_m_s[3])
{
    if (k == NULL || r_i_m == NULL || v_i_m_s == NULL) {
        return ADCS_E_NULL;
    }
    double h[3], nvec[3], ev[3], vxh[3];
    sim_v3_cross(h, r_i_m, v_i_m_s);
    double r = sim_v3_norm(r_i_m), hn = sim_v3_norm(h);
    double en = sim_orbit_energy(mu_m3_s2, r_i_m, v_i_m_s);
    if (!(r > 0.0) || !(hn > 0.0) || !(en < 0.0)) {
        return ADCS_E_RANGE;
    }
    sim_v3_cross(vxh, v_i_m_s, h);
    for (int j = 0; j < 3; j++) {
        ev[j] = vxh[j] / mu_m3_s2 - r_i_m[j] / r;
    }
    sim_v3_set(nvec, -h[1], h[0], 0.0); /* z x h */
    double nn = sim_v3_norm(nvec), e = sim_v3_norm(ev);
    k->a_m = -mu_m3_s2 / (2.0 * en);
    k->e = e;
    k->i_rad = acos(fmax(-1.0, fmin(1.0, h[2] / hn)));
    const double eps = 1e-12;
    k->raan_rad = (nn > eps * hn) ? atan2(nvec[1], nvec[0]) : 0.0;
    if (k->raan_rad < 0.0) {
        k->raan_rad += 2.0 * M_PI;
    }
    /* In-plane basis: n_hat (or x for an equatorial orbit) and h_hat x n_hat. */
    double p1[3], p2[3], hh[3];
    sim_v3_scale(hh, h, 1.0 / hn);
    if (nn > eps * hn) {
        sim_v3_scale(p1, nvec, 1.0 / nn);
    } else {
        sim_v3_set(p1, 1.0, 0.0, 0.0);
    }
    sim_v3_cross(p2, hh, p1);
    double u = atan2(sim_v3_dot(r_i_m, p2), sim_v3_dot(r_i_m, p1)); /* argument of latitude */
    if (e > 1e-10) {
        double w = atan2(sim_v3_dot(ev, p2), sim_v3_dot(ev, p1));
        k->argp_rad = w < 0.0 ? w + 2.0 * M_PI : w;
        double nu = u - w;
        k->nu_rad = atan2(sin(nu), cos(nu));
        if (k->nu_rad < 0.0) {
            k->nu_rad += 2.0 * M_PI;
        }
    } else {
        k->argp_rad = 0.0;
        k->nu_rad = u < 0.0 ? u + 2.0 * M_PI : u;
    }
    return ADCS_OK;
}

double sim_orbit_energy(double mu_m3_s2, const double r_i_m[3], const double v_i_m_s[3])
{
    return 0.5 * sim_v3_dot(v_i_m_s, v_i_m_s) - mu_m3_s2 / sim_v3_norm(r_i_m);
}

double sim_orbit_period_s(double orbits, double a_m, double mu_m3_s2)
{
    return orbits * 2.0 * M_PI * sqrt(a_m * a_m * a_m / mu_m3_s2);
}
