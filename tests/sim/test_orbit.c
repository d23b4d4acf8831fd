/* Orbit: two-body against Kepler's equation and its integrals; J2 against the gradient of its
 * potential and the analytic secular rates of node and perigee. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "sim/orbit.h"
#include "sim/vec3.h"

static void assert_near(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%.17g != %.17g (tol %g)", a, b, tol);
    }
}

static const double MU = SIM_MU_EARTH_M3_S2;

static void test_kepler_roundtrip(void **s)
{
    (void)s;
    sim_kepler_t k = {7100e3, 0.05, 1.1, 2.0, 0.7, 4.0}, k2;
    double r[3], v[3];
    assert_int_equal(sim_kepler_to_state(&k, MU, r, v), ADCS_OK);
    assert_int_equal(sim_kepler_from_state(&k2, MU, r, v), ADCS_OK);
    assert_near(k2.a_m, k.a_m, 1e-6);
    assert_near(k2.e, k.e, 1e-12);
    assert_near(k2.i_rad, k.i_rad, 1e-12);
    assert_near(k2.raan_rad, k.raan_rad, 1e-12);
    assert_near(k2.argp_rad, k.argp_rad, 1e-11);
    assert_near(k2.nu_rad, k.nu_rad, 1e-11);
    /* vis-viva */
    assert_near(sim_v3_dot(v, v), MU * (2.0 / sim_v3_norm(r) - 1.0 / k.a_m), 1e-6);
    sim_kepler_t bad = k;
    bad.e = 1.0;
    assert_int_equal(sim_kepler_to_state(&bad, MU, r, v), ADCS_E_RANGE);
}

/* Two-body: RK4 against the closed-form solution of Kepler's equation over 10 orbits, and the
 * energy and angular momentum integrals. */
static void test_two_body(void **s)
{
    (void)s;
    sim_orbit_model_t m;
    sim_orbit_model_default(&m);
    m.j2 = 0.0;
    sim_kepler_t k = {7000e3, 0.1, 0.8, 0.3, 1.0, 0.0};
    double r[3], v[3], h0[3], h1[3];
    assert_int_equal(sim_kepler_to_state(&k, MU, r, v), ADCS_OK);
    double e0 = sim_orbit_energy(MU, r, v);
    sim_v3_cross(h0, r, v);
    double n = sqrt(MU / (k.a_m * k.a_m * k.a_m)), period = 2 * M_PI / n;
    double h = 5.0, t = 0.0, tend = 10.0 * period;
    double worst_e = 0.0;
    while (t < tend) {
        double step = fmin(h, tend - t);
        assert_int_equal(sim_orbit_rk4_step(&m, t, step, r, v), ADCS_OK);
        t += step;
        worst_e = fmax(worst_e, fabs(sim_orbit_energy(MU, r, v) - e0) / fabs(e0));
    }
    /* Closed form at t: M = n t, E - e sin E = M, nu from E. */
    double mean = fmod(n * t, 2 * M_PI), ea = mean;
    for (int it = 0; it < 50; it++) {
        ea -= (ea - k.e * sin(ea) - mean) / (1 - k.e * cos(ea));
    }
    sim_kepler_t kt = k;
    kt.nu_rad = 2 * atan2(sqrt(1 + k.e) * sin(ea / 2), sqrt(1 - k.e) * cos(ea / 2));
    double rt[3], vt[3], d[3];
    assert_int_equal(sim_kepler_to_state(&kt, MU, rt, vt), ADCS_OK);
    sim_v3_sub(d, r, rt);
    sim_v3_cross(h1, r, v);
    sim_v3_sub(h1, h1, h0);
    printf("two-body, RK4 h = 5 s, 10 orbits: position error %.3g m, worst relative energy "
           "drift %.3g (%.3g per orbit), relative angular momentum drift %.3g\n",
           sim_v3_norm(d), worst_e, worst_e / 10.0, sim_v3_norm(h1) / sim_v3_norm(h0));
    /* measured 0.013 m, 1.66e-11 (README: 1.7e-12 per orbit), 4.89e-12; each held to 10x */
    assert_true(sim_v3_norm(d) < 0.13);
    assert_true(worst_e < 1.7e-10);
    assert_true(sim_v3_norm(h1) / sim_v3_norm(h0) < 4.9e-11);
}

/* The J2 acceleration equals minus the gradient of U2 (central differences). */
static void test_j2_gradient(void **s)
{
    (void)s;
    sim_orbit_model_t m;
    sim_orbit_model_default(&m);
    sim_v3_set(m.pole_i, 0.0, 0.0, 1.0);
    const double r0[3] = {4000e3, -3000e3, 4500e3}, v0[3] = {0, 0, 0};
    double a[3], a2b[3];
    assert_int_equal(sim_orbit_accel(&m, 0, r0, v0, a), ADCS_OK);
    sim_v3_scale(a2b, r0, -MU / pow(sim_v3_norm(r0), 3));
    sim_v3_sub(a, a, a2b);
    for (int k = 0; k < 3; k++) {
        double rp[3], rm[3], hstep = 10.0;
        sim_v3_copy(rp, r0);
        sim_v3_copy(rm, r0);
        rp[k] += hstep;
        rm[k] -= hstep;
        double u[2];
        const double *rr[2] = {rp, rm};
        for (int j = 0; j < 2; j++) {
            double rn = sim_v3_norm(rr[j]), sphi = rr[j][2] / rn;
            u[j] = -MU * SIM_J2_EARTH * SIM_R_EARTH_M * SIM_R_EARTH_M / (2 * pow(rn, 3)) *
                   (3 * sphi * sphi - 1);
        }
        /* u is the J2 part of the gravitational potential mu/r (1 - J2 (R/r)^2 P2(sin phi)),
         * whose gradient is the acceleration. */
        double grad = (u[0] - u[1]) / (2 * hstep);
        assert_near(a[k], grad, 1e-9 * sim_v3_norm(a) + 1e-12);
    }
}

/* Secular J2 rates (Vallado, Fundamentals of Astrodynamics, eq. 9-41):
 *   dRAAN/dt = -3/2 n J2 (R/p)^2 cos i,  dargp/dt = 3/4 n J2 (R/p)^2 (5 cos^2 i - 1),
 * against the slopes of least-squares lines through the orbit-averaged osculating angles (the
 * time average over each orbit removes the short-period terms; the mean a, e, i of the formula
 * are the averages of the osculating ones over the day). */
static void fit_j2(double e0, double i0, double *raan_err, double *argp_err)
{
    sim_orbit_model_t m;
    sim_orbit_model_default(&m);
    sim_v3_set(m.pole_i, 0.0, 0.0, 1.0);
    sim_kepler_t k = {7200e3, e0, i0, 0.5, 0.3, 0.0};
    double r[3], v[3];
    assert_int_equal(sim_kepler_to_state(&k, MU, r, v), ADCS_OK);
    const double h = 5.0, tend = 86400.0;
    const int per_orbit = (int)lround(2 * M_PI * sqrt(k.a_m * k.a_m * k.a_m / MU) / h);
    double st = 0, sr = 0, sw = 0, stt = 0, str = 0, stw = 0, sa = 0, se = 0, si = 0;
    double prev_r = k.raan_rad, prev_w = k.argp_rad, off_r = 0, off_w = 0;
    double bin_t = 0, bin_r = 0, bin_w = 0;
    int nbin = 0, nsamp = 0, in_bin = 0;
    for (int step = 0; (step + 1) * h <= tend; step++) {
        double t = step * h;
        sim_kepler_t o;
        assert_int_equal(sim_kepler_from_state(&o, MU, r, v), ADCS_OK);
        if (o.raan_rad + off_r - prev_r > M_PI) off_r -= 2 * M_PI;
        if (o.raan_rad + off_r - prev_r < -M_PI) off_r += 2 * M_PI;
        if (o.argp_rad + off_w - prev_w > M_PI) off_w -= 2 * M_PI;
        if (o.argp_rad + off_w - prev_w < -M_PI) off_w += 2 * M_PI;
        prev_r = o.raan_rad + off_r;
        prev_w = o.argp_rad + off_w;
        bin_t += t; bin_r += prev_r; bin_w += prev_w; in_bin++;
        sa += o.a_m; se += o.e; si += o.i_rad; nsamp++;
        if (in_bin == per_orbit) {
            double bt = bin_t / in_bin, br = bin_r / in_bin, bw = bin_w / in_bin;
            st += bt; sr += br; sw += bw; stt += bt * bt; str += bt * br; stw += bt * bw;
            nbin++;
            bin_t = bin_r = bin_w = 0;
            in_bin = 0;
        }
        assert_int_equal(sim_orbit_rk4_step(&m, t, h, r, v), ADCS_OK);
    }
    double nn = nbin, den = nn * stt - st * st;
    double rate_r = (nn * str - st * sr) / den, rate_w = (nn * stw - st * sw) / den;
    double a = sa / nsamp, e = se / nsamp, inc = si / nsamp;
    double n = sqrt(MU / (a * a * a)), p = a * (1 - e * e);
    double f = SIM_J2_EARTH * (SIM_R_EARTH_M / p) * (SIM_R_EARTH_M / p);
    double ar = -1.5 * n * f * cos(inc), aw = 0.75 * n * f * (5 * cos(inc) * cos(inc) - 1);
    *raan_err = rate_r / ar - 1.0;
    *argp_err = rate_w / aw - 1.0;
    printf("J2, e = %.2f, i = %.1f deg, one day (%d orbit averages): RAAN rate %.6f deg/day "
           "(analytic %.6f, %+.3f%%), argp rate %.6f deg/day (analytic %.6f, %+.3f%%)\n",
           e0, i0 * 180 / M_PI, nbin, rate_r * 86400 * 180 / M_PI, ar * 86400 * 180 / M_PI,
           100 * *raan_err, rate_w * 86400 * 180 / M_PI, aw * 86400 * 180 / M_PI,
           100 * *argp_err);
}

static void test_j2_secular(void **s)
{
    (void)s;
    double er, ew;
    fit_j2(0.1, 50.0 * M_PI / 180.0, &er, &ew);
    assert_true(fabs(er) < 0.01);
    assert_true(fabs(ew) < 0.01);
    fit_j2(0.05, 98.0 * M_PI / 180.0, &er, &ew); /* sun-synchronous-like: RAAN ~ +1 deg/day */
    assert_true(fabs(er) < 0.01);
    assert_true(fabs(ew) < 0.01);
}
/* Kepler's third law: a 500 km circular orbit's period is 94.6 min (5676.978 s: 2 pi
 * sqrt(6878137^3 / 3.986004418e14) in Python's double arithmetic), orbits multiply it in their
 * order, and Earth's GM and radius are the generated constants' (adcs/consts.h). */
static void test_orbit_period(void **s)
{
    (void)s;
    assert_near(sim_orbit_period_s(1.0, 6878137.0, MU), 5676.978, 1e-3);
    const double a = 6878137.0;
    assert_true(sim_orbit_period_s(1.0, a, MU) == 2.0 * M_PI * sqrt(a * a * a / MU));
    assert_true(sim_orbit_period_s(3.7, 7e6, MU) == 3.7 * 2.0 * M_PI * sqrt(7e6 * 7e6 * 7e6 / MU));
    assert_true(SIM_MU_EARTH_M3_S2 == 3.986004418e14 && SIM_R_EARTH_M == 6378137.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kepler_roundtrip),
        cmocka_unit_test(test_two_body),
        cmocka_unit_test(test_j2_gradient),
        cmocka_unit_test(test_j2_secular),
        cmocka_unit_test(test_orbit_period),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
