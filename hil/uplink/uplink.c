/*
 * The ground's uplink from a scenario (hil/uplink.h).
 */
#include <math.h>
#include <string.h>

#include "adcs/consts.h"
#include "adcs/igrf.h"
#include "adcs/qformat.h"
#include "hil/uplink.h"
#include "sim/frames.h"
#include "sim/orbit.h"
#include "sim/time.h"

static double wrap_pi(double a)
{
    return atan2(sin(a), cos(a));
}

static int32_t q28(double v)
{
    return (int32_t)llround(v * (double)FX_ONE(FX_ANGLE_FRAC));
}

/*
 * The ground segment's orbit determination, standing in for a TLE: from the scenario's initial
 * state (what the launch provider or tracking delivers), the ground's own J2 propagator
 * (sim/orbit, 10 s RK4) over one orbit gives osculating elements; their means over the orbit
 * are the mean elements: a, e vector, i, RAAN, and the mean argument of latitude
 * lambda = argp + M, fitted against the onboard model's own J2 rates so that the onboard
 * propagation starts on the mean track.
 */
adcs_status_t hil_uplink_elements(hil_elements_t *el, const sim_scenario_t *sc)
{
    if (el == 0 || sc == 0) {
        return ADCS_E_NULL;
    }
    sim_orbit_model_t m;
    sim_orbit_model_default(&m);
    if (!sc->j2) {
        m.j2 = 0.0;
    }
    double r[3], v[3];
    if (sc->orbit_form == SIM_ORBIT_KEPLER) {
        if (sim_kepler_to_state(&sc->kepler, m.mu_m3_s2, r, v) != ADCS_OK) {
            return ADCS_E_RANGE;
        }
    } else {
        memcpy(r, sc->r0_i_m, sizeof(r));
        memcpy(v, sc->v0_i_m_s, sizeof(v));
    }
    sim_kepler_t k0;
    (void)sim_kepler_from_state(&k0, m.mu_m3_s2, r, v);
    const double period = sim_orbit_period_s(1.0, k0.a_m, m.mu_m3_s2);
    const int n = (int)ceil(period / 10.0);
    const double h = period / n;
    double sa = 0, sex = 0, sey = 0, si = 0, scr = 0, ssr = 0;
    static double us[4096], ts[4096], es[4096]; /* one ground call at a time */
    if (n > 4096) {
        return ADCS_E_RANGE;
    }
    for (int k = 0; k < n; k++) {
        sim_kepler_t e;
        (void)sim_kepler_from_state(&e, m.mu_m3_s2, r, v);
        sa += e.a_m;
        sex += e.e * cos(e.argp_rad);
        sey += e.e * sin(e.argp_rad);
        si += e.i_rad;
        scr += cos(e.raan_rad);
        ssr += sin(e.raan_rad);
        us[k] = e.argp_rad + e.nu_rad;
        ts[k] = k * h;
        es[k] = e.raan_rad;
        (void)sim_orbit_rk4_step(&m, k * h, h, r, v);
    }
    const double a = sa / n, ex = sex / n, ey = sey / n, inc = si / n;
    const double e = sqrt(ex * ex + ey * ey), argp = e > 1e-6 ? atan2(ey, ex) : 0.0;
    double raan0 = atan2(ssr, scr);
    /* the onboard rates for these mean elements (adcs/orb.h), in double */
    const double nn = sqrt(m.mu_m3_s2 / (a * a * a)), p = a * (1 - e * e);
    const double K = 1.5 * (m.j2) * pow(ADCS_R_EARTH_M / p, 2) * nn, c = cos(inc);
    const double raan_dot = -K * c, argp_dot = 0.5 * K * (5 * c * c - 1);
    const double m_dot = nn + 0.5 * K * sqrt(1 - e * e) * (3 * c * c - 1);
    /* mean lambda at t = 0: the osculating u less the equation of centre, less the drift */
    double sl_c = 0, sl_s = 0, sr_c = 0, sr_s = 0;
    for (int k = 0; k < n; k++) {
        const double w_t = argp + argp_dot * ts[k];
        const double lam = us[k] - 2.0 * e * sin(us[k] - w_t) - (argp_dot + m_dot) * ts[k];
        sl_c += cos(lam);
        sl_s += sin(lam);
        const double rr = es[k] - raan_dot * ts[k];
        sr_c += cos(rr);
        sr_s += sin(rr);
    }
    raan0 = atan2(sr_s, sr_c);
    const double lam0 = atan2(sl_s, sl_c);
    sim_frames_t fr;
    if (sim_frames_init(&fr, &sc->epoch) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    memset(el, 0, sizeof(*el));
    el->a_m = a;
    el->n_rad_s = nn;
    el->e = e;
    el->i_rad = inc;
    el->raan_rad = wrap_pi(raan0);
    el->argp_rad = wrap_pi(argp);
    el->m_rad = wrap_pi(lam0 - argp);
    el->t_epoch_s = 0.0;
    el->j2 = sc->j2;
    el->era0_rad = wrap_pi(sim_frames_era(&fr, 0));
    el->year0 = sim_time_decimal_year(&sc->epoch, 0);
    return ADCS_OK;
}

adcs_status_t hil_uplink_to_flight(orb_uplink_t *u, const hil_elements_t *el)
{
    if (u == 0 || el == 0) {
        return ADCS_E_NULL;
    }
    memset(u, 0, sizeof(*u));
    u->a_m = (int32_t)llround(el->a_m);
    u->n_rev_day_q32 = (uint64_t)llround(el->n_rad_s * 86400.0 / (2 * M_PI) * 4294967296.0);
    u->e_q30 = (int32_t)llround(el->e * (double)FX_ONE(FX_UNIT_FRAC));
    u->i_q28 = q28(el->i_rad);
    u->raan_q28 = q28(el->raan_rad);
    u->argp_q28 = q28(el->argp_rad);
    u->m_q28 = q28(el->m_rad);
    u->t_epoch_us = (int64_t)llround(el->t_epoch_s * 1e6);
    u->j2 = el->j2 ? 1u : 0u;
    u->era0_q28 = q28(el->era0_rad);
    u->year0_q20 = (int32_t)llround(el->year0 * (double)FX_ONE(IGRF_YEAR_FRAC));
    return orb_uplink_validate(u);
}

adcs_status_t hil_uplink_from_scenario(orb_uplink_t *u, const sim_scenario_t *sc)
{
    hil_elements_t el;
    const adcs_status_t st = hil_uplink_elements(&el, sc);
    return st != ADCS_OK ? st : hil_uplink_to_flight(u, &el);
}
