/* The plant against conserved quantities, closed forms and the textbook's linear stability
 * analysis (section 6.10.2). Each test states the figure it measures on stdout. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "sim/dyn.h"
#include "sim/plant.h"
#include "sim/quat.h"
#include "sim/vec3.h"

static void assert_near(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%.17g != %.17g (tol %g)", a, b, tol);
    }
}

static const double MU = SIM_MU_EARTH_M3_S2;
static const double A_CIRC = SIM_R_EARTH_M + 500e3;

static sim_plant_t plant;
static sim_truth_t tr;

/* Circular two-body orbit (no J2), only the torques asked for, coils at zero. */
static void scenario(sim_scenario_t *sc, const double inertia[3], bool gg, int64_t step_us)
{
    sim_scenario_defaults(sc);
    memcpy(sc->inertia_p_kgm2, inertia, sizeof sc->inertia_p_kgm2);
    sc->kepler.a_m = A_CIRC;
    sc->kepler.e = 0.0;
    sc->kepler.i_rad = 1.2;
    sc->kepler.raan_rad = 0.4;
    sc->j2 = false;
    for (int k = 0; k < SIM_TQ_COUNT; k++) sc->torque_on[k] = false;
    sc->torque_on[SIM_TQ_GG] = gg;
    sc->step_us = step_us;
}

static double orbit_period(void)
{
    return 2 * M_PI * sqrt(A_CIRC * A_CIRC * A_CIRC / MU);
}

static void truth(void)
{
    assert_int_equal(sim_plant_truth(&plant, &tr), ADCS_OK);
}

/* ---------------------------------------------------------------------------------------- */

/* The scenario's initial attitude and rate relative to LVLH come back out of the truth, and
 * w_pi = w_po - w_o j_o for the circular orbit (Wisniewski eq. 4.28 read as w_po = w_pi + w_o j_o). */
static void test_initial_state(void **s)
{
    (void)s;
    const double in[3] = {0.0415, 0.0425, 0.0068}, ax[3] = {0.0, 0.6, 0.8};
    sim_scenario_t sc;
    scenario(&sc, in, true, 100000);
    sim_quat_from_axis_angle(sc.q_po0, ax, 2.0);
    sim_v3_set(sc.w_po0_p_rad_s, 0.01, -0.02, 0.03);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    truth();
    double sg = tr.q_po[0] * sc.q_po0[0] >= 0 ? 1.0 : -1.0;
    for (int k = 0; k < 4; k++) assert_near(tr.q_po[k], sg * sc.q_po0[k], 1e-14);
    for (int k = 0; k < 3; k++) assert_near(tr.w_po_p_rad_s[k], sc.w_po0_p_rad_s[k], 1e-15);
    double a_po[3][3], n = sqrt(MU / (A_CIRC * A_CIRC * A_CIRC));
    sim_quat_to_dcm(a_po, sc.q_po0);
    for (int k = 0; k < 3; k++) {
        assert_near(tr.w_pi_p_rad_s[k], sc.w_po0_p_rad_s[k] - n * a_po[k][1], 1e-15);
    }
    assert_near(tr.w_o_rad_s, n, 1e-15);
    /* q_pi composes: A(q_pi) = A(q_po) A(q_oi), LVLH from the orbit state. */
    double a_oi[3][3], a_pi[3][3], e[3][3];
    assert_int_equal(sim_lvlh_from_eci(a_oi, tr.r_i_m, tr.v_i_m_s), ADCS_OK);
    sim_quat_to_dcm(a_pi, tr.q_pi);
    sim_m3_mul(e, a_po, a_oi);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) assert_near(a_pi[i][j], e[i][j], 1e-14);
}

/* Torque-free: inertial angular momentum and kinetic energy conserved. */
static void test_torque_free_integrals(void **s)
{
    (void)s;
    const double in[3] = {0.0415, 0.0425, 0.0068};
    sim_scenario_t sc;
    scenario(&sc, in, false, 100000);
    sc.w_po0_p_rad_s[0] = 0.05;
    sc.w_po0_p_rad_s[1] = -0.03;
    sc.w_po0_p_rad_s[2] = 0.2;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    truth();
    double l0[3], e0 = 0;
    sim_v3_copy(l0, tr.l_i_Nms);
    for (int k = 0; k < 3; k++) e0 += 0.5 * in[k] * tr.w_pi_p_rad_s[k] * tr.w_pi_p_rad_s[k];
    int64_t torb = (int64_t)(orbit_period() * 1e6);
    double worst_l = 0, worst_e = 0;
    for (int o = 1; o <= 3; o++) {
        assert_int_equal(sim_plant_step_to(&plant, o * torb), ADCS_OK);
        truth();
        double d[3], e = 0;
        sim_v3_sub(d, tr.l_i_Nms, l0);
        for (int k = 0; k < 3; k++) e += 0.5 * in[k] * tr.w_pi_p_rad_s[k] * tr.w_pi_p_rad_s[k];
        worst_l = fmax(worst_l, sim_v3_norm(d) / sim_v3_norm(l0) / o);
        worst_e = fmax(worst_e, fabs(e - e0) / e0 / o);
    }
    printf("torque-free, 3U inertia, |w| = 0.21 rad/s, RK4 h = 0.1 s: relative drift per orbit "
           "of L_i %.2e, of E_kin %.2e\n", worst_l, worst_e);
    assert_true(worst_l < 1e-8);
    assert_true(worst_e < 1e-8);
}

/* Axisymmetric body (It, It, Ia): body rates w1 + i w2 = w_t exp(i lambda t) with
 * lambda = (Ia - It) w3 / It, and the symmetry axis coning about L at |L| / It. */
static void test_axisymmetric_precession(void **s)
{
    (void)s;
    const double it = 2.0, ia = 1.2, in[3] = {it, it, ia};
    sim_scenario_t sc;
    scenario(&sc, in, false, 50000);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    const double q0[4] = {1, 0, 0, 0}, w0[3] = {0.04, 0.0, 0.3};
    assert_int_equal(sim_plant_set_attitude(&plant, q0, w0), ADCS_OK);
    truth();
    double l_i[3], z0_i[3] = {0, 0, 1};
    sim_v3_copy(l_i, tr.l_i_Nms);
    double ln = sim_v3_norm(l_i), lhat[3];
    sim_v3_scale(lhat, l_i, 1.0 / ln);
    double lam = (ia - it) * w0[2] / it, wp = ln / it;
    double worst_w = 0, worst_z = 0;
    for (int64_t t = 0; t <= 600LL * SIM_US_PER_S; t += 20LL * SIM_US_PER_S) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
        truth();
        double ts = sim_time_s(t);
        worst_w = fmax(worst_w, fabs(tr.w_pi_p_rad_s[0] - w0[0] * cos(lam * ts)));
        worst_w = fmax(worst_w, fabs(tr.w_pi_p_rad_s[1] - w0[0] * sin(lam * ts)));
        worst_w = fmax(worst_w, fabs(tr.w_pi_p_rad_s[2] - w0[2]));
        /* z_p in ECI: third row of A_pi. Expected: z0 turned about L by wp t (Rodrigues). */
        double a[3][3];
        sim_quat_to_dcm(a, tr.q_pi);
        double c = cos(wp * ts), sn = sin(wp * ts), kxz[3], ez[3];
        sim_v3_cross(kxz, lhat, z0_i);
        double kz = sim_v3_dot(lhat, z0_i);
        for (int k = 0; k < 3; k++) {
            ez[k] = z0_i[k] * c + kxz[k] * sn + lhat[k] * kz * (1 - c);
        }
        double d[3];
        sim_v3_sub(d, a[2], ez);
        worst_z = fmax(worst_z, sim_v3_norm(d));
    }
    printf("axisymmetric precession over 600 s (%.1f body nutation periods, %.1f inertial "
           "coning turns): worst body-rate error %.2e rad/s, worst symmetry-axis direction "
           "error %.2e rad\n", 600 * fabs(lam) / (2 * M_PI), 600 * wp / (2 * M_PI), worst_w,
           worst_z);
    assert_true(worst_w < 3e-10); /* README: 3e-11 rad/s; held to 10x */
    assert_true(worst_z < 1e-8);
}

/* Gyrostat: wheel torques are internal, so the total inertial momentum (body + wheels, eq. 5.8
 * / textbook 6.169) stays put while the wheels spin up. */
static void test_wheels_internal(void **s)
{
    (void)s;
    const double in[3] = {10.0, 12.0, 6.0};
    sim_scenario_t sc;
    scenario(&sc, in, false, 100000);
    sc.h_w0_b_Nms[1] = -0.5; /* pitch bias momentum H0 along the negative pitch axis */
    sc.w_po0_p_rad_s[0] = 0.01;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    truth();
    double l0[3];
    sim_v3_copy(l0, tr.l_i_Nms);
    const double hd[3] = {2e-3, -1e-3, 3e-3};
    assert_int_equal(sim_plant_set_wheel_torque(&plant, hd), ADCS_OK);
    assert_int_equal(sim_plant_step_to(&plant, 300LL * SIM_US_PER_S), ADCS_OK);
    truth();
    double d[3];
    sim_v3_sub(d, tr.l_i_Nms, l0);
    assert_true(sim_v3_norm(d) < 1e-10 * sim_v3_norm(l0));
    for (int k = 0; k < 3; k++) {
        assert_near(tr.h_w_b_Nms[k], sc.h_w0_b_Nms[k] + hd[k] * 300.0, 1e-9);
    }
    assert_true(fabs(tr.w_pi_p_rad_s[2]) > 1e-3); /* and the body did react */
}

/* The coil torque is m x B in the body (5.6), and it changes the inertial momentum by it. */
static void test_coil_torque(void **s)
{
    (void)s;
    const double in[3] = {0.0415, 0.0425, 0.0068};
    sim_scenario_t sc;
    scenario(&sc, in, false, 100000);
    sc.torque_on[SIM_TQ_COIL] = true;
    const double ax[3] = {0.6, 0.0, 0.8};
    sim_quat_from_axis_angle(sc.q_bp, ax, 0.5);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    const double m_b[3] = {0.1, -0.2, 0.05};
    assert_int_equal(sim_plant_set_coil_dipole(&plant, m_b), ADCS_OK);
    truth();
    double a_bp[3][3], m_p[3], n_p[3], n_b[3], mxb_b[3];
    sim_quat_to_dcm(a_bp, sc.q_bp);
    sim_m3_tmul_v(m_p, a_bp, m_b);
    sim_v3_cross(n_p, m_p, tr.b_p_T);
    sim_m3_mul_v(n_b, a_bp, tr.n_p_Nm[SIM_TQ_COIL]);
    sim_v3_cross(mxb_b, m_b, tr.b_b_T);
    for (int k = 0; k < 3; k++) {
        assert_near(tr.n_p_Nm[SIM_TQ_COIL][k], n_p[k], 1e-18);
        assert_near(n_b[k], mxb_b[k], 1e-18);
    }
    assert_true(sim_v3_norm(n_p) > 1e-7);
    /* IGRF magnitude at 500 km: 18-60 uT. */
    assert_true(sim_v3_norm(tr.b_b_T) > 18e-6 && sim_v3_norm(tr.b_b_T) < 60e-6);
}

/* ---------------------------------------------------------------------------------------- */
/* Circular orbit, gravity gradient only. */

/* The Jacobi integral E_kin + E_gg + E_gyro (Wiśniewski 6.1 + 6.2 + 6.4) over 10 orbits. */
static void test_jacobi_integral(void **s)
{
    (void)s;
    const double in[3] = {181.2, 181.8, 1.9};
    sim_scenario_t sc;
    scenario(&sc, in, true, 500000);
    const double ax[3] = {0.48, 0.6, 0.64};
    sim_quat_from_axis_angle(sc.q_po0, ax, 0.5);
    sc.w_po0_p_rad_s[0] = 3e-4;
    sc.w_po0_p_rad_s[2] = -2e-4;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    truth();
    double h0 = tr.e_kin_J + tr.e_gg_J + tr.e_gyro_J, worst = 0, span_kin = 0, span_gg = 0;
    double kmin = tr.e_kin_J, kmax = tr.e_kin_J, gmin = tr.e_gg_J, gmax = tr.e_gg_J;
    int64_t tend = (int64_t)(10 * orbit_period() * 1e6);
    for (int64_t t = 0; t <= tend; t += 10LL * SIM_US_PER_S) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
        truth();
        double h = tr.e_kin_J + tr.e_gg_J + tr.e_gyro_J;
        worst = fmax(worst, fabs(h - h0));
        kmin = fmin(kmin, tr.e_kin_J); kmax = fmax(kmax, tr.e_kin_J);
        gmin = fmin(gmin, tr.e_gg_J); gmax = fmax(gmax, tr.e_gg_J);
    }
    span_kin = kmax - kmin;
    span_gg = gmax - gmin;
    printf("Jacobi integral, Orsted-like inertia, 29 deg libration, RK4 h = 0.5 s, 10 orbits: "
           "H = %.6e J, worst |H - H0| = %.2e J = %.2e of H (E_kin swings %.2e J, E_gg %.2e J)\n",
           h0, worst, worst / fabs(h0), span_kin, span_gg);
    assert_true(span_kin > 0.1 * fabs(h0)); /* energy really moves between the terms */
    assert_true(worst / fabs(h0) < 3.6e-12); /* README: 3.6e-13; held to 10x */
}

/* Gyrostat (textbook 6.169, pitch bias momentum H0 along the negative pitch axis) in the
 * gravity gradient: with constant wheel momentum the Jacobi integral gains the term
 * w_o <h_w, j_o> (from T1 of the Lagrangian with L = I w + h_w, eq. 5.8):
 *   H = E_kin + E_gg + E_gyro + w_o <h_w, j_o>. */
static void test_gyrostat_jacobi(void **s)
{
    (void)s;
    const double in[3] = {10.0, 12.0, 6.0};
    sim_scenario_t sc;
    scenario(&sc, in, true, 500000);
    sc.h_w0_b_Nms[1] = -0.02; /* -H0 */
    sc.h_w0_b_Nms[0] = 0.004;
    const double ax[3] = {0.8, 0.0, 0.6};
    sim_quat_from_axis_angle(sc.q_po0, ax, 0.4);
    sc.w_po0_p_rad_s[1] = 5e-4;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    double h0 = 0, worst = 0, wheel_span = 0, wmin = 1e9, wmax = -1e9;
    int64_t tend = (int64_t)(5 * orbit_period() * 1e6);
    for (int64_t t = 0; t <= tend; t += 20LL * SIM_US_PER_S) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
        truth();
        double a_po[3][3];
        sim_quat_to_dcm(a_po, tr.q_po);
        double j_o_p[3] = {a_po[0][1], a_po[1][1], a_po[2][1]};
        double wterm = tr.w_o_rad_s * sim_v3_dot(tr.h_w_b_Nms, j_o_p);
        double h = tr.e_kin_J + tr.e_gg_J + tr.e_gyro_J + wterm;
        if (t == 0) h0 = h;
        worst = fmax(worst, fabs(h - h0));
        wmin = fmin(wmin, wterm);
        wmax = fmax(wmax, wterm);
    }
    wheel_span = wmax - wmin;
    printf("gyrostat Jacobi integral, H0 = 0.02 N m s, 5 orbits: worst |H - H0| = %.2e J = %.2e "
           "of H (the wheel term swings %.2e J)\n", worst, worst / fabs(h0), wheel_span);
    assert_true(wheel_span > 100 * worst);
    assert_true(worst / fabs(h0) < 1e-12); /* measured 9.2e-14 */
}

/* Small-angle roll, pitch, yaw: theta = 2 q_vec of q_po (textbook 6.159 vs Wiśniewski 3.32). */
static void angles(double th[3])
{
    double sg = tr.q_po[0] >= 0 ? 2.0 : -2.0;
    for (int k = 0; k < 3; k++) th[k] = sg * tr.q_po[k + 1];
}

/* Mean period of the upward zero crossings of angle k [s], linear interpolation between
 * samples every dt_us, over tend_us. */
static double period_of(int k, int64_t dt_us, int64_t tend_us, int *ncross)
{
    double prev = 0, tprev = 0, first = -1, last = -1;
    int n = 0;
    for (int64_t t = 0; t <= tend_us; t += dt_us) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
        truth();
        double th[3];
        angles(th);
        double ts = sim_time_s(t);
        if (t > 0 && prev < 0 && th[k] >= 0) {
            double tc = tprev + (ts - tprev) * (-prev) / (th[k] - prev);
            if (first < 0) first = tc;
            last = tc;
            n++;
        }
        prev = th[k];
        tprev = ts;
    }
    *ncross = n;
    return n >= 2 ? (last - first) / (n - 1) : 0.0;
}

/* Pitch: s^2 + 3 n^2 (J1 - J3) / J2 = 0, eq. (6.162). */
static void test_pitch_libration(void **s)
{
    (void)s;
    const double in[3] = {10.0, 12.0, 4.0};
    sim_scenario_t sc;
    scenario(&sc, in, true, 500000);
    const double ey[3] = {0, 1, 0};
    sim_quat_from_axis_angle(sc.q_po0, ey, 0.01);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    double n = sqrt(MU / (A_CIRC * A_CIRC * A_CIRC));
    double wp = n * sqrt(3 * (in[0] - in[2]) / in[1]);
    int nc;
    double p = period_of(1, 2LL * SIM_US_PER_S, (int64_t)(8 * orbit_period() * 1e6), &nc);
    double err = (2 * M_PI / p) / wp - 1;
    printf("pitch libration, J = (10, 12, 4): %.6f n measured over %d periods, eq. (6.162) "
           "%.6f n, %+.4f%%\n", 2 * M_PI / p / n, nc - 1, wp / n, 100 * err);
    assert_true(nc > 5);
    /* README: -0.0025 %; held to 10x */
    assert_true(fabs(err) < 2.5e-4);
}

/* Roll/yaw: s^4 + (1 + 3 k1 + k1 k3) n^2 s^2 + 4 k1 k3 n^4 = 0, eq. (6.167). Each mode is
 * started alone from its eigenvector of (6.164): theta1 = A cos(w t), theta3 = B sin(w t) with
 * B = A (w^2 - 4 n^2 k1) / ((k1 - 1) n w); roll's upward zero crossings give the period. */
static void roll_yaw_mode(const double in[3], int which, double *err_out)
{
    double k1 = (in[1] - in[2]) / in[0], k3 = (in[1] - in[0]) / in[2];
    double n = sqrt(MU / (A_CIRC * A_CIRC * A_CIRC));
    double b = 1 + 3 * k1 + k1 * k3, disc = sqrt(b * b - 16 * k1 * k3);
    double w = n * sqrt(0.5 * (b + (which == 0 ? disc : -disc)));
    /* Largest of the two amplitudes 0.01 rad, so that the O(theta^2) terms stay < 1e-4. */
    double ratio = (w * w - 4 * n * n * k1) / ((k1 - 1) * n * w);
    double amp = 0.01 / fmax(1.0, fabs(ratio)), bb = amp * ratio;
    sim_scenario_t sc;
    scenario(&sc, in, true, 500000);
    const double ex[3] = {1, 0, 0};
    sim_quat_from_axis_angle(sc.q_po0, ex, amp); /* theta1 = A */
    /* w_po from theta' = (0, 0, B w) through eq. (6.150) at theta1 = A, theta2 = theta3 = 0 */
    sim_v3_set(sc.w_po0_p_rad_s, 0.0, sin(amp) * bb * w, cos(amp) * bb * w);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    int nc;
    double tend = fmin(12 * orbit_period(), 14 * 2 * M_PI / w);
    double p = period_of(0, 2LL * SIM_US_PER_S, (int64_t)(tend * 1e6), &nc);
    double err = (2 * M_PI / p) / w - 1;
    printf("roll/yaw libration, J = (%g, %g, %g), k1 = %.3f, k3 = %.3f, %s mode: %.6f n over %d "
           "periods, eq. (6.167) %.6f n, %+.4f%%\n", in[0], in[1], in[2], k1, k3,
           which == 0 ? "fast" : "slow", 2 * M_PI / p / n, nc - 1, w / n, 100 * err);
    assert_true(nc > 5);
    *err_out = err;
}

static void test_roll_yaw_libration(void **s)
{
    (void)s;
    const double in[3] = {8.0, 10.0, 4.0};
    double e;
    /* README: -0.0017 % (fast) and -0.0005 % (slow); each held to 10x */
    roll_yaw_mode(in, 0, &e);
    assert_true(fabs(e) < 1.7e-4);
    roll_yaw_mode(in, 1, &e);
    assert_true(fabs(e) < 5e-5);
}

/* Inertia sets inside and outside the stable regions of (6.163) and (6.168): the largest
 * rotation angle of q_po over 10 orbits from a 0.01 rad start. */
static double max_angle(const double in[3], double *first_exceed_orbits)
{
    sim_scenario_t sc;
    scenario(&sc, in, true, 500000);
    const double ax[3] = {0.6, 0.48, 0.64};
    sim_quat_from_axis_angle(sc.q_po0, ax, 0.01);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    double worst = 0;
    *first_exceed_orbits = -1;
    int64_t tend = (int64_t)(10 * orbit_period() * 1e6);
    for (int64_t t = 0; t <= tend; t += 20LL * SIM_US_PER_S) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
        truth();
        double a = sim_quat_angle(tr.q_po);
        if (a > 0.3 && *first_exceed_orbits < 0) {
            *first_exceed_orbits = sim_time_s(t) / orbit_period();
        }
        worst = fmax(worst, a);
    }
    return worst;
}

static void stability_case(const char *name, const double in[3], bool stable)
{
    double k1 = (in[1] - in[2]) / in[0], k3 = (in[1] - in[0]) / in[2];
    double b = 1 + 3 * k1 + k1 * k3;
    bool pitch = in[0] > in[2];
    bool ry = k1 * k3 > 0 && b > 0 && b * b - 16 * k1 * k3 > 0;
    assert_int_equal(pitch && ry, stable); /* the case is where the table says it is */
    double t_exceed, a = max_angle(in, &t_exceed);
    printf("stability %-28s J = (%.4g, %.4g, %.4g) k1 = %+.3f k3 = %+.3f: (6.163) %s, (6.168) "
           "%s; max angle over 10 orbits %.3f rad", name, in[0], in[1], in[2], k1, k3,
           pitch ? "holds" : "fails", ry ? "holds" : "fails", a);
    if (t_exceed >= 0) printf(" (0.3 rad after %.2f orbits)", t_exceed);
    printf("\n");
    if (stable) {
        assert_true(a < 0.1);
    } else {
        assert_true(a > 0.3);
    }
}

static void test_stability_regions(void **s)
{
    (void)s;
    stability_case("Lagrange (k1 > k3 > 0)", (const double[3]){8.0, 10.0, 4.0}, true);
    stability_case("DeBra-Delp (k1, k3 < 0)", (const double[3]){1.8095, 0.9095, 1.0}, true);
    stability_case("pitch unstable (J1 < J3)", (const double[3]){4.0, 10.0, 8.0}, false);
    stability_case("roll/yaw k1 k3 < 0", (const double[3]){10.0, 8.0, 4.0}, false);
    stability_case("roll/yaw (6.168b/c) fail", (const double[3]){1.8, 1.0, 1.2}, false);
}

/* The dynamics step does not depend on how often the plant is called: one call to t, or calls
 * every 0.1 s, end within the integrator's truncation error. */
static void test_call_pattern(void **s)
{
    (void)s;
    const double in[3] = {0.0415, 0.0425, 0.0068};
    sim_scenario_t sc;
    scenario(&sc, in, true, 250000);
    sc.w_po0_p_rad_s[0] = 0.02;
    sc.w_po0_p_rad_s[2] = 0.05;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    assert_int_equal(sim_plant_step_to(&plant, 600LL * SIM_US_PER_S), ADCS_OK);
    assert_int_equal(plant.steps, 2400);
    truth();
    double q1[4];
    memcpy(q1, tr.q_pi, sizeof q1);
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    for (int64_t t = 100000; t <= 600LL * SIM_US_PER_S; t += 100000) {
        assert_int_equal(sim_plant_step_to(&plant, t), ADCS_OK);
    }
    truth();
    double dq[4], qc[4];
    sim_quat_conj(qc, q1);
    sim_quat_mul(dq, qc, tr.q_pi);
    printf("call pattern: 600 s in 0.25 s steps vs calls every 0.1 s: attitude difference "
           "%.2e rad\n", sim_quat_angle(dq));
    assert_true(sim_quat_angle(dq) < 1e-8);
    assert_int_equal(sim_plant_step_to(&plant, 0), ADCS_E_RANGE); /* never backwards */
}

/* A torque model standing in for the environment's: a body-fixed lever in an inertially fixed
 * "flow" plus a time-varying part, so the torque turns with the tumbling body. */
static adcs_status_t synthetic_torque(void *ctx, const sim_torque_input_t *in, double n_p[3])
{
    (void)ctx;
    const double flow_i[3] = {0.6, 0.0, 0.8}, lever_p[3] = {0.0, 0.01, 0.05};
    double f_p[3];
    sim_m3_mul_v(f_p, in->a_pi, flow_i);
    sim_v3_scale(f_p, f_p, 1e-6 * (1.0 + 0.5 * sin(2e-3 * in->t_s)));
    sim_v3_cross(n_p, lever_p, f_p);
    return ADCS_OK;
}

static double multirate_diff(int64_t step_us)
{
    const double in[3] = {0.0415, 0.0425, 0.0068};
    sim_scenario_t sc;
    scenario(&sc, in, true, step_us);
    sc.torque_on[SIM_TQ_AERO] = true;
    sc.w_po0_p_rad_s[0] = 0.05;
    sc.w_po0_p_rad_s[2] = 0.1;
    double q[2][4];
    for (int per_step = 0; per_step < 2; per_step++) {
        assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
        assert_int_equal(sim_plant_set_torque_model(&plant, SIM_TQ_AERO, synthetic_torque, NULL),
                         ADCS_OK);
        assert_int_equal(sim_plant_set_torque_per_step(&plant, SIM_TQ_AERO, per_step), ADCS_OK);
        assert_int_equal(sim_plant_step_to(&plant, 1200LL * SIM_US_PER_S), ADCS_OK);
        truth();
        memcpy(q[per_step], tr.q_pi, sizeof q[0]);
    }
    double qc[4], dq[4];
    sim_quat_conj(qc, q[0]);
    sim_quat_mul(dq, qc, q[1]);
    return sim_quat_angle(dq);
}

/* The multi-rate (per-step, midpoint) evaluation of a model against evaluation at every stage:
 * small, and second order in the step. */
static void test_multirate(void **s)
{
    (void)s;
    /* A switched-on environment term with nothing behind it is refused, not silently zero. */
    const double in[3] = {0.0415, 0.0425, 0.0068};
    sim_scenario_t sc;
    scenario(&sc, in, true, 100000);
    sc.torque_on[SIM_TQ_SRP] = true;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    assert_int_equal(sim_plant_step_to(&plant, 1000000), ADCS_E_STATE);
    assert_int_equal(sim_plant_truth(&plant, &tr), ADCS_E_STATE);
    const double n0[3] = {0, 0, 0};
    assert_int_equal(sim_plant_set_held_torque(&plant, SIM_TQ_SRP, n0), ADCS_OK);
    assert_int_equal(sim_plant_step_to(&plant, 1000000), ADCS_OK);

    double d1 = multirate_diff(200000), d2 = multirate_diff(100000);
    printf("multi-rate torque model vs every stage, 1200 s of a tumbling 3U: h = 0.2 s %.2e rad, "
           "h = 0.1 s %.2e rad (ratio %.1f; 4 is second order)\n", d1, d2, d1 / d2);
    assert_true(d2 < 1e-6);
    assert_true(d1 / d2 > 3.0);
}

/* The field memo (plant.c field_i): the truth at t_k+1 and the next step's first stage ask for
 * the field at the same instant and position, and get it computed once. A plant with the memo
 * against the same plant with it cleared before every call: the same trajectory and truth bit
 * for bit, one call fewer a step; a moved position is evaluated again; a corrupted memo shows
 * in the trajectory (the comparison's negative control). */
typedef struct {
    unsigned degree;
    unsigned calls;
} counting_field_t;

static adcs_status_t counting_igrf(void *ctx, double year, const double r_e_m[3], double b_e_T[3])
{
    counting_field_t *c = ctx;
    c->calls++;
    return sim_field_igrf(&c->degree, year, r_e_m, b_e_T);
}

static sim_plant_t memo_plant[2];

static void memo_pair(counting_field_t cnt[2])
{
    const double inertia[3] = {0.03, 0.035, 0.01};
    sim_scenario_t sc;
    scenario(&sc, inertia, true, 100000);
    sc.torque_on[SIM_TQ_COIL] = true;
    sc.field = SIM_FIELD_IGRF;
    sc.field_degree = 13u;
    const double m[3] = {0.02, -0.01, 0.015};
    for (int k = 0; k < 2; k++) {
        cnt[k] = (counting_field_t){13u, 0u};
        assert_int_equal(sim_plant_init(&memo_plant[k], &sc), ADCS_OK);
        assert_int_equal(sim_plant_set_field_model(&memo_plant[k], counting_igrf, &cnt[k]), ADCS_OK);
        assert_int_equal(sim_plant_set_coil_dipole(&memo_plant[k], m), ADCS_OK);
    }
}

/* 20 steps of each, the truth after each; returns whether the states and truths agreed. */
static bool memo_run(bool corrupt)
{
    bool same = true;
    sim_truth_t t[2];
    for (int k = 0; k < 2; k++) {
        assert_int_equal(sim_plant_truth(&memo_plant[k], &t[k]), ADCS_OK);
    }
    for (int i = 1; i <= 20; i++) {
        if (corrupt && i == 10) {
            memo_plant[0].memo.b_i_T[0] *= 1.0 + 1e-9;
        }
        for (int k = 0; k < 2; k++) {
            if (k == 1) {
                memo_plant[1].memo.b_valid = false;
                memo_plant[1].memo.at_valid = false;
            }
            assert_int_equal(sim_plant_step_to(&memo_plant[k], (int64_t)i * 100000), ADCS_OK);
            if (k == 1) {
                memo_plant[1].memo.b_valid = false;
                memo_plant[1].memo.at_valid = false;
            }
            assert_int_equal(sim_plant_truth(&memo_plant[k], &t[k]), ADCS_OK);
        }
        same = same && memcmp(memo_plant[0].x, memo_plant[1].x, sizeof memo_plant[0].x) == 0 &&
               memcmp(t[0].b_i_T, t[1].b_i_T, sizeof t[0].b_i_T) == 0 &&
               memcmp(t[0].r_e_m, t[1].r_e_m, sizeof t[0].r_e_m) == 0;
    }
    return same;
}

static void test_field_memo(void **s)
{
    (void)s;
    counting_field_t cnt[2];
    memo_pair(cnt);
    assert_true(memo_run(false));
    printf("field memo: %u field evaluations with it, %u without, over 20 steps and 21 truths; "
           "%llu reused\n", cnt[0].calls, cnt[1].calls, (unsigned long long)memo_plant[0].field_reused);
    assert_int_equal(cnt[1].calls, 1u + 20u * 5u);
    assert_int_equal(cnt[0].calls, 1u + 20u * 4u);
    assert_int_equal(memo_plant[0].field_reused, 20u);
    /* the key is the position too: moved by a metre, the field is evaluated again */
    sim_truth_t a, b;
    assert_int_equal(sim_plant_truth(&memo_plant[0], &a), ADCS_OK);
    const unsigned before = cnt[0].calls;
    memo_plant[0].x[0] += 1.0;
    assert_int_equal(sim_plant_truth(&memo_plant[0], &b), ADCS_OK);
    assert_int_equal(cnt[0].calls, before + 1u);
    assert_true(memcmp(a.b_i_T, b.b_i_T, sizeof a.b_i_T) != 0);
    /* negative control: a memo that gave a wrong value would show in the comparison */
    memo_pair(cnt);
    assert_false(memo_run(true));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_initial_state),
        cmocka_unit_test(test_torque_free_integrals),
        cmocka_unit_test(test_axisymmetric_precession),
        cmocka_unit_test(test_wheels_internal),
        cmocka_unit_test(test_coil_torque),
        cmocka_unit_test(test_jacobi_integral),
        cmocka_unit_test(test_gyrostat_jacobi),
        cmocka_unit_test(test_pitch_libration),
        cmocka_unit_test(test_roll_yaw_libration),
        cmocka_unit_test(test_stability_regions),
        cmocka_unit_test(test_call_pattern),
        cmocka_unit_test(test_multirate),
        cmocka_unit_test(test_field_memo),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
