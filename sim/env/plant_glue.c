/*
 * sim/env models in the plant's torque-model and drag-hook forms. See sim/include/sim/env_plant.h.
 */
#include "sim/env_plant.h"

#include "adcs/consts.h"

#include <math.h>

#include "env_vec.h"
#include "sim/vec3.h"

double env_plant_mjd_utc(const sim_epoch_t *ep, double t_s)
{
    return (ep->jd_utc1 - 2400000.5) + ep->jd_utc2 + t_s / 86400.0;
}

double env_plant_days_tt(const sim_epoch_t *ep, double t_s)
{
    return (ep->jd_utc1 - 2451545.0) + ep->jd_utc2 + (t_s + ep->tai_utc_s + 32.184) / 86400.0;
}

adcs_status_t env_plant_ctx_validate(const env_plant_ctx_t *c)
{
    if (c == NULL) {
        return ADCS_E_NULL;
    }
    if (env_plates_validate(c->plates, c->n_plates) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    const env_space_weather_t *sw = &c->sw;
    if (!(sw->f107_sfu >= 0.0 && sw->f107_sfu < 1000.0) ||
        !(sw->f107a_sfu >= 0.0 && sw->f107a_sfu < 1000.0) || !(sw->kp >= 0.0 && sw->kp <= 9.0)) {
        return ADCS_E_PARAM;
    }
    if (c->shadow != ENV_SHADOW_NONE && c->shadow != ENV_SHADOW_CYLINDRICAL &&
        c->shadow != ENV_SHADOW_CONICAL) {
        return ADCS_E_PARAM;
    }
    if (!ev_finite(c->m_res_b_Am2) || !(c->drag_cd >= 0.0 && c->drag_cd <= 4.0) ||
        !(c->drag_area_m2 >= 0.0 && isfinite(c->drag_area_m2)) ||
        !(c->mass_kg > 0.0 && isfinite(c->mass_kg))) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

/* v_p = A_bp^T v_b */
static void p_from_b(double v_p[3], const sim_torque_input_t *in, const double v_b[3])
{
    sim_m3_tmul_v(v_p, in->a_bp, v_b);
}

/* v_b = A_bp A_pi v_i */
static void b_from_i(double v_b[3], const sim_torque_input_t *in, const double v_i[3])
{
    double v_p[3];
    sim_m3_mul_v(v_p, in->a_pi, v_i);
    sim_m3_mul_v(v_b, in->a_bp, v_p);
}

adcs_status_t env_plant_residual(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3])
{
    const env_plant_ctx_t *c = ctx;
    if (c == NULL || in == NULL || n_p_Nm == NULL) {
        return ADCS_E_NULL;
    }
    double m_p[3];
    p_from_b(m_p, in, c->m_res_b_Am2);
    env_dipole_torque(n_p_Nm, m_p, in->b_p_T); /* eq. (5.6), both in {p} */
    return ADCS_OK;
}

adcs_status_t env_plant_aero(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3])
{
    const env_plant_ctx_t *c = ctx;
    if (c == NULL || in == NULL || n_p_Nm == NULL) {
        return ADCS_E_NULL;
    }
    double sun_i[3];
    adcs_status_t st = env_sun_pos_i(sun_i, env_plant_days_tt(&c->epoch, in->t_s));
    if (st != ADCS_OK) {
        return st;
    }
    double rho;
    st = env_atmos_density_eci(&rho, in->r_i_m, sun_i, env_plant_mjd_utc(&c->epoch, in->t_s),
                               &c->sw);
    if (st == ADCS_E_RANGE && ev_norm(in->r_i_m) > ADCS_R_EARTH_M + 2000e3) {
        rho = 0.0; /* above the model's 2500 km: no air worth a torque */
    } else if (st != ADCS_OK) {
        return st;
    }
    double v_rel_i[3], v_rel_b[3], n_b[3];
    env_aero_v_rel_i(v_rel_i, in->r_i_m, in->v_i_m_s);
    b_from_i(v_rel_b, in, v_rel_i);
    st = env_aero_torque(n_b, NULL, c->plates, c->n_plates, v_rel_b, rho);
    if (st != ADCS_OK) {
        return st;
    }
    p_from_b(n_p_Nm, in, n_b);
    return ADCS_OK;
}

adcs_status_t env_plant_srp(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3])
{
    const env_plant_ctx_t *c = ctx;
    if (c == NULL || in == NULL || n_p_Nm == NULL) {
        return ADCS_E_NULL;
    }
    double sun_i[3];
    adcs_status_t st = env_sun_pos_i(sun_i, env_plant_days_tt(&c->epoch, in->t_s));
    if (st != ADCS_OK) {
        return st;
    }
    double nu;
    st = env_shadow_fraction(&nu, in->r_i_m, sun_i, c->shadow);
    if (st != ADCS_OK) {
        return st;
    }
    double s_i[3] = {sun_i[0] - in->r_i_m[0], sun_i[1] - in->r_i_m[1], sun_i[2] - in->r_i_m[2]};
    double s_b[3], n_b[3];
    b_from_i(s_b, in, s_i);
    st = env_srp_torque(n_b, NULL, c->plates, c->n_plates, s_b,
                        nu * env_srp_pressure_N_m2(ev_norm(s_i)));
    if (st != ADCS_OK) {
        return st;
    }
    p_from_b(n_p_Nm, in, n_b);
    return ADCS_OK;
}

adcs_status_t env_plant_drag_accel(void *ctx, double t_s, const double r_i_m[3],
                                   const double v_i_m_s[3], double a_i_m_s2[3])
{
    const env_plant_ctx_t *c = ctx;
    if (c == NULL || r_i_m == NULL || v_i_m_s == NULL || a_i_m_s2 == NULL) {
        return ADCS_E_NULL;
    }
    sim_v3_set(a_i_m_s2, 0.0, 0.0, 0.0);
    double sun_i[3];
    adcs_status_t st = env_sun_pos_i(sun_i, env_plant_days_tt(&c->epoch, t_s));
    if (st != ADCS_OK) {
        return st;
    }
    double rho;
    st = env_atmos_density_eci(&rho, r_i_m, sun_i, env_plant_mjd_utc(&c->epoch, t_s), &c->sw);
    if (st == ADCS_E_RANGE && ev_norm(r_i_m) > ADCS_R_EARTH_M + 2000e3) {
        return ADCS_OK;
    }
    if (st != ADCS_OK) {
        return st;
    }
    double v_rel[3];
    env_aero_v_rel_i(v_rel, r_i_m, v_i_m_s);
    const double k = -0.5 * rho * c->drag_cd * c->drag_area_m2 / c->mass_kg * ev_norm(v_rel);
    sim_v3_scale(a_i_m_s2, v_rel, k);
    return ADCS_OK;
}

adcs_status_t env_plant_install(sim_plant_t *p, env_plant_ctx_t *c)
{
    if (p == NULL || c == NULL) {
        return ADCS_E_NULL;
    }
    if (env_plant_ctx_validate(c) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = sim_plant_set_torque_model(p, SIM_TQ_RESIDUAL, env_plant_residual, c);
    if (st == ADCS_OK) {
        st = sim_plant_set_torque_model(p, SIM_TQ_AERO, env_plant_aero, c);
    }
    if (st == ADCS_OK) {
        st = sim_plant_set_torque_model(p, SIM_TQ_SRP, env_plant_srp, c);
    }
    if (st == ADCS_OK && p->sc.drag) {
        st = sim_plant_set_drag(p, env_plant_drag_accel, c);
    }
    return st;
}

void env_wheels_hdot_b(double hdot_b_Nm[3], const env_wheel_t *w, const env_wheel_param_t *p,
                       size_t n)
{
    sim_v3_set(hdot_b_Nm, 0.0, 0.0, 0.0);
    for (size_t i = 0; i < n; i++) {
        sim_v3_axpy(hdot_b_Nm, hdot_b_Nm, w[i].hdot_Nm, p[i].axis_b);
    }
}

void env_jets_torque_b(double n_b_Nm[3], const env_jet_t *j, const env_jet_param_t *p, size_t n)
{
    sim_v3_set(n_b_Nm, 0.0, 0.0, 0.0);
    for (size_t i = 0; i < n; i++) {
        double t[3];
        env_jet_load_b(NULL, t, &j[i], &p[i]);
        sim_v3_add(n_b_Nm, n_b_Nm, t);
    }
}
