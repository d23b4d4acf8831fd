/*
 * sim/env through the plant (sim/plant.h): the torques the plant reports for the residual
 * dipole, aero and solar sources equal the env functions evaluated independently on the
 * plant's truth (attitude matrix built here from q_bi with A(q) of Wisniewski eq. 3.32, times from the
 * epoch's Julian date); the drag hook's orbital decay equals the energy equation
 * dE/dt = a_drag . v integrated along the truth.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/consts.h"
#include "sim/env_plant.h"

/* A(q) of Wisniewski eq. (3.32): (q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q), S(v) w = w x v. */
static void a_of_q(double a[3][3], const double q[4])
{
    const double q0 = q[0], x = q[1], y = q[2], z = q[3];
    const double s = q0 * q0 - (x * x + y * y + z * z);
    const double v[3] = {x, y, z};
    /* S(v) = [[0, z, -y], [-z, 0, x], [y, -x, 0]] */
    const double sv[3][3] = {{0, z, -y}, {-z, 0, x}, {y, -x, 0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = (i == j ? s : 0.0) + 2.0 * v[i] * v[j] + 2.0 * q0 * sv[i][j];
        }
    }
}

static void mul(double r[3], const double a[3][3], const double v[3])
{
    for (int i = 0; i < 3; i++) {
        r[i] = a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2];
    }
}

static void setup_ctx(env_plant_ctx_t *c, const sim_scenario_t *sc)
{
    memset(c, 0, sizeof(*c));
    c->epoch = sc->epoch;
    /* 3U box 0.1 x 0.1 x 0.34 m, centre of pressure 2 cm off the centre of mass in x */
    const double a_side = 0.034, a_end = 0.01;
    const double n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const double cp[6][3] = {{0.07, 0, 0}, {-0.03, 0, 0}, {0.02, 0.05, 0}, {0.02, -0.05, 0},
                             {0.02, 0, 0.17}, {0.02, 0, -0.17}};
    for (int i = 0; i < 6; i++) {
        env_plate_t *p = &c->plates[i];
        p->area_m2 = i < 4 ? a_side : a_end;
        memcpy(p->n_b, n[i], sizeof(p->n_b));
        memcpy(p->cp_b_m, cp[i], sizeof(p->cp_b_m));
        p->cd = 2.2;
        p->refl_spec = 0.1;
        p->refl_diff = 0.2;
    }
    c->n_plates = 6;
    c->sw = (env_space_weather_t){150.0, 150.0, 3.0};
    c->shadow = ENV_SHADOW_CONICAL;
    c->m_res_b_Am2[0] = 0.002;
    c->m_res_b_Am2[2] = -0.001;
    c->drag_cd = 2.2;
    c->drag_area_m2 = 0.034;
    c->mass_kg = 4.0;
}

static void test_plant_torques_equal_env_on_truth(void **state)
{
    (void)state;
    sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    sc.q_bp[0] = cos(0.2);
    sc.q_bp[3] = sin(0.2); /* body 23 deg about z from principal */
    sc.w_po0_p_rad_s[0] = 0.01;
    sc.w_po0_p_rad_s[1] = -0.02;
    sc.torque_on[SIM_TQ_RESIDUAL] = true;
    sc.torque_on[SIM_TQ_AERO] = true;
    sc.torque_on[SIM_TQ_SRP] = true;
    sim_plant_t plant;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    env_plant_ctx_t c;
    setup_ctx(&c, &sc);
    assert_int_equal(env_plant_install(&plant, &c), ADCS_OK);
    double a_bp[3][3];
    a_of_q(a_bp, sc.q_bp);
    int lit = 0, dark = 0;
    for (int k = 1; k <= 12; k++) {
        assert_int_equal(sim_plant_step_to(&plant, (int64_t)k * 480 * 1000000), ADCS_OK);
        sim_truth_t tr;
        assert_int_equal(sim_plant_truth(&plant, &tr), ADCS_OK);
        const double t_s = tr.t_us * 1e-6;
        double a_bi[3][3];
        a_of_q(a_bi, tr.q_bi);
        /* times: the epoch's JD (2026-03-20 12:00 UTC = MJD 61119.5), TAI-UTC = 37 s */
        const double mjd = sc.epoch.jd_utc1 + sc.epoch.jd_utc2 - 2400000.5 + t_s / 86400.0;
        assert_true(fabs(mjd - (61119.5 + t_s / 86400.0)) < 1e-9);
        const double days_tt = mjd - 51544.5 + (37.0 + 32.184) / 86400.0;
        double sun_i[3];
        assert_int_equal(env_sun_pos_i(sun_i, days_tt), ADCS_OK);
        /* aero */
        double rho, vr_i[3], vr_b[3], n_b[3], got_b[3];
        assert_int_equal(env_atmos_density_eci(&rho, tr.r_i_m, sun_i, mjd, &c.sw), ADCS_OK);
        env_aero_v_rel_i(vr_i, tr.r_i_m, tr.v_i_m_s);
        mul(vr_b, a_bi, vr_i);
        assert_int_equal(env_aero_torque(n_b, NULL, c.plates, 6, vr_b, rho), ADCS_OK);
        mul(got_b, a_bp, tr.n_p_Nm[SIM_TQ_AERO]);
        const double na = sqrt(n_b[0] * n_b[0] + n_b[1] * n_b[1] + n_b[2] * n_b[2]);
        assert_true(na > 1e-9 && na < 1e-6); /* 3U at 500 km: ~1e-8 N m */
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(got_b[i] - n_b[i]) < 1e-9 * na);
        }
        /* solar */
        double s_i[3] = {sun_i[0] - tr.r_i_m[0], sun_i[1] - tr.r_i_m[1], sun_i[2] - tr.r_i_m[2]};
        double s_b[3], nu;
        assert_int_equal(env_shadow_fraction(&nu, tr.r_i_m, sun_i, ENV_SHADOW_CONICAL), ADCS_OK);
        mul(s_b, a_bi, s_i);
        const double d = sqrt(s_i[0] * s_i[0] + s_i[1] * s_i[1] + s_i[2] * s_i[2]);
        assert_int_equal(env_srp_torque(n_b, NULL, c.plates, 6, s_b, nu * env_srp_pressure_N_m2(d)),
                         ADCS_OK);
        mul(got_b, a_bp, tr.n_p_Nm[SIM_TQ_SRP]);
        const double ns = sqrt(n_b[0] * n_b[0] + n_b[1] * n_b[1] + n_b[2] * n_b[2]);
        if (nu == 0.0) {
            dark++;
            assert_true(ns == 0.0);
        } else {
            lit++;
        }
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(got_b[i] - n_b[i]) <= 1e-9 * ns);
        }
        /* residual dipole, eq. (5.6) on the truth's body-frame field */
        double m_x_b[3] = {c.m_res_b_Am2[1] * tr.b_b_T[2] - c.m_res_b_Am2[2] * tr.b_b_T[1],
                           c.m_res_b_Am2[2] * tr.b_b_T[0] - c.m_res_b_Am2[0] * tr.b_b_T[2],
                           c.m_res_b_Am2[0] * tr.b_b_T[1] - c.m_res_b_Am2[1] * tr.b_b_T[0]};
        mul(got_b, a_bp, tr.n_p_Nm[SIM_TQ_RESIDUAL]);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(got_b[i] - m_x_b[i]) < 1e-15);
        }
    }
    /* the 97.4 deg orbit at the equinox passes through the shadow */
    assert_true(lit > 0 && dark > 0);
}

static void test_drag_decay_matches_energy_equation(void **state)
{
    (void)state;
    sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    sc.j2 = false; /* the osculating a is then constant without drag */
    sc.drag = true;
    sc.kepler.a_m = ADCS_R_EARTH_M + 350e3;
    sim_plant_t plant;
    assert_int_equal(sim_plant_init(&plant, &sc), ADCS_OK);
    env_plant_ctx_t c;
    setup_ctx(&c, &sc);
    c.sw.f107_sfu = c.sw.f107a_sfu = 200.0;
    assert_int_equal(env_plant_install(&plant, &c), ADCS_OK);
    const double mu = ADCS_MU_EARTH_M3_S2;
    sim_truth_t tr;
    assert_int_equal(sim_plant_truth(&plant, &tr), ADCS_OK);
    const double r0 = sqrt(tr.r_i_m[0] * tr.r_i_m[0] + tr.r_i_m[1] * tr.r_i_m[1] + tr.r_i_m[2] * tr.r_i_m[2]);
    const double v0 = sqrt(tr.v_i_m_s[0] * tr.v_i_m_s[0] + tr.v_i_m_s[1] * tr.v_i_m_s[1] + tr.v_i_m_s[2] * tr.v_i_m_s[2]);
    const double e0 = 0.5 * v0 * v0 - mu / r0;
    /* dE/dt = a_drag . v, trapezoid on 10 s samples (the plant steps 0.1 s): measured 2e-8 */
    double de_pred = 0.0, p_prev = 0.0;
    for (int k = 0; k <= 550; k++) {
        if (k > 0) {
            assert_int_equal(sim_plant_step_to(&plant, (int64_t)k * 10 * 1000000), ADCS_OK);
            assert_int_equal(sim_plant_truth(&plant, &tr), ADCS_OK);
        }
        double a[3];
        assert_int_equal(env_plant_drag_accel(&c, tr.t_us * 1e-6, tr.r_i_m, tr.v_i_m_s, a),
                         ADCS_OK);
        const double p = a[0] * tr.v_i_m_s[0] + a[1] * tr.v_i_m_s[1] + a[2] * tr.v_i_m_s[2];
        if (k > 0) {
            de_pred += 0.5 * (p + p_prev) * 10.0;
        }
        p_prev = p;
    }
    const double r1 = sqrt(tr.r_i_m[0] * tr.r_i_m[0] + tr.r_i_m[1] * tr.r_i_m[1] + tr.r_i_m[2] * tr.r_i_m[2]);
    const double v1 = sqrt(tr.v_i_m_s[0] * tr.v_i_m_s[0] + tr.v_i_m_s[1] * tr.v_i_m_s[1] + tr.v_i_m_s[2] * tr.v_i_m_s[2]);
    const double de = (0.5 * v1 * v1 - mu / r1) - e0;
    const double da = mu / (2.0 * e0 * e0) * de; /* a = -mu / (2E) */
    print_message("drag, 350 km, F10.7 200, B = C_D A/m = %.4f m^2/kg: da over 5500 s = %.3f m "
                  "(energy equation %.3f m, relative difference %.1e)\n", 2.2 * 0.034 / 4.0, da,
                  mu / (2.0 * e0 * e0) * de_pred, de / de_pred - 1.0);
    assert_true(da < -1.0);
    assert_true(fabs(de / de_pred - 1.0) < 1e-5);
}

static void test_ctx_validation(void **state)
{
    (void)state;
    sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    env_plant_ctx_t c;
    setup_ctx(&c, &sc);
    assert_int_equal(env_plant_ctx_validate(&c), ADCS_OK);
    c.mass_kg = 0.0;
    assert_int_equal(env_plant_ctx_validate(&c), ADCS_E_PARAM);
    setup_ctx(&c, &sc);
    c.sw.kp = 10.0;
    assert_int_equal(env_plant_ctx_validate(&c), ADCS_E_PARAM);
    setup_ctx(&c, &sc);
    c.n_plates = 0;
    assert_int_equal(env_plant_ctx_validate(&c), ADCS_E_PARAM);
    assert_int_equal(env_plant_ctx_validate(NULL), ADCS_E_NULL);
    /* wheel and jet hand-over sums */
    env_wheel_param_t wp[2] = {{.axis_b = {1, 0, 0}, .j_kg_m2 = 1e-5, .torque_max_Nm = 1e-3,
                                .speed_max_rad_s = 600},
                               {.axis_b = {0, 1, 0}, .j_kg_m2 = 1e-5, .torque_max_Nm = 1e-3,
                                .speed_max_rad_s = 600}};
    env_wheel_t w[2];
    env_wheel_init(&w[0], &wp[0], 0.0);
    env_wheel_init(&w[1], &wp[1], 0.0);
    assert_int_equal(env_wheel_step(&w[0], &wp[0], 1e-4, 0.1), ADCS_OK);
    assert_int_equal(env_wheel_step(&w[1], &wp[1], -2e-4, 0.1), ADCS_OK);
    double hd[3];
    env_wheels_hdot_b(hd, w, wp, 2);
    assert_true(fabs(hd[0] - 1e-4) < 1e-15 && fabs(hd[1] + 2e-4) < 1e-15 && hd[2] == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plant_torques_equal_env_on_truth),
        cmocka_unit_test(test_drag_decay_matches_energy_equation),
        cmocka_unit_test(test_ctx_validation),
    };
    return cmocka_run_group_tests_name("env_plant", tests, NULL, NULL);
}
