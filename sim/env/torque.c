/*
 * Aerodynamic, solar radiation and residual dipole torques on a plate model. See
 * sim/include/sim/env_torque.h.
 */
#include "sim/env_torque.h"

#include <math.h>

#include "env_vec.h"

adcs_status_t env_plates_validate(const env_plate_t *plates, size_t n)
{
    if (plates == NULL) {
        return ADCS_E_NULL;
    }
    if (n < 1 || n > ENV_MAX_PLATES) {
        return ADCS_E_PARAM;
    }
    for (size_t i = 0; i < n; i++) {
        const env_plate_t *p = &plates[i];
        if (!isfinite(p->area_m2) || !ev_finite(p->n_b) || !ev_finite(p->cp_b_m) ||
            !isfinite(p->cd) || !isfinite(p->refl_spec) || !isfinite(p->refl_diff)) {
            return ADCS_E_PARAM;
        }
        if (p->area_m2 < 0.0 || fabs(ev_norm(p->n_b) - 1.0) > 1e-6 || p->cd < 0.0 ||
            p->cd > 4.0 || p->refl_spec < 0.0 || p->refl_spec > 1.0 || p->refl_diff < 0.0 ||
            p->refl_diff > 1.0 || p->refl_spec + p->refl_diff > 1.0) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

void env_aero_v_rel_i(double v_rel_i_m_s[3], const double r_i_m[3], const double v_i_m_s[3])
{
    /* w_E k x r = w_E (-y, x, 0) */
    v_rel_i_m_s[0] = v_i_m_s[0] + ENV_OMEGA_EARTH_RAD_S * r_i_m[1];
    v_rel_i_m_s[1] = v_i_m_s[1] - ENV_OMEGA_EARTH_RAD_S * r_i_m[0];
    v_rel_i_m_s[2] = v_i_m_s[2];
}

/* Adds r x F to n and F to f (f may be NULL). */
static void add_load(double n[3], double f[3], const double r[3], const double force[3])
{
    double t[3];
    ev_cross(t, r, force);
    for (int k = 0; k < 3; k++) {
        n[k] += t[k];
        if (f != NULL) {
            f[k] += force[k];
        }
    }
}

static void zero3(double n[3], double f[3])
{
    for (int k = 0; k < 3; k++) {
        n[k] = 0.0;
        if (f != NULL) {
            f[k] = 0.0;
        }
    }
}

adcs_status_t env_aero_torque(double n_b_Nm[3], double f_b_N[3], const env_plate_t *plates,
                              size_t n, const double v_rel_b_m_s[3], double rho_kg_m3)
{
    if (n_b_Nm == NULL || plates == NULL || v_rel_b_m_s == NULL) {
        return ADCS_E_NULL;
    }
    zero3(n_b_Nm, f_b_N);
    if (!ev_finite(v_rel_b_m_s) || !isfinite(rho_kg_m3)) {
        return ADCS_E_NAN;
    }
    if (rho_kg_m3 < 0.0 || n > ENV_MAX_PLATES) {
        return ADCS_E_RANGE;
    }
    const double v = ev_norm(v_rel_b_m_s);
    if (v == 0.0) {
        return ADCS_OK;
    }
    const double vhat[3] = {v_rel_b_m_s[0] / v, v_rel_b_m_s[1] / v, v_rel_b_m_s[2] / v};
    for (size_t i = 0; i < n; i++) {
        const env_plate_t *p = &plates[i];
        const double c = ev_dot(p->n_b, vhat);
        if (c <= 0.0) {
            continue; /* not facing the flow */
        }
        /* eq. (5.13) integrated over the plate */
        const double k = -0.5 * p->cd * rho_kg_m3 * v * v * p->area_m2 * c;
        const double force[3] = {k * vhat[0], k * vhat[1], k * vhat[2]};
        add_load(n_b_Nm, f_b_N, p->cp_b_m, force); /* eq. (5.14) */
    }
    return ADCS_OK;
}

adcs_status_t env_srp_torque(double n_b_Nm[3], double f_b_N[3], const env_plate_t *plates,
                             size_t n, const double sun_b[3], double p_N_m2)
{
    if (n_b_Nm == NULL || plates == NULL || sun_b == NULL) {
        return ADCS_E_NULL;
    }
    zero3(n_b_Nm, f_b_N);
    if (!ev_finite(sun_b) || !isfinite(p_N_m2)) {
        return ADCS_E_NAN;
    }
    if (p_N_m2 < 0.0 || n > ENV_MAX_PLATES) {
        return ADCS_E_RANGE;
    }
    const double d = ev_norm(sun_b);
    if (d < 1e-12) {
        return ADCS_E_ZERO_NORM;
    }
    const double s[3] = {sun_b[0] / d, sun_b[1] / d, sun_b[2] / d};
    for (size_t i = 0; i < n; i++) {
        const env_plate_t *p = &plates[i];
        const double c = ev_dot(p->n_b, s);
        if (c <= 0.0) {
            continue; /* not lit */
        }
        const double ks = -p_N_m2 * p->area_m2 * c * (1.0 - p->refl_spec);
        const double kn = -p_N_m2 * p->area_m2 * c * 2.0 * (p->refl_spec * c + p->refl_diff / 3.0);
        double force[3];
        for (int k = 0; k < 3; k++) {
            force[k] = ks * s[k] + kn * p->n_b[k];
        }
        add_load(n_b_Nm, f_b_N, p->cp_b_m, force);
    }
    return ADCS_OK;
}

void env_dipole_torque(double n_b_Nm[3], const double m_b_Am2[3], const double b_b_T[3])
{
    ev_cross(n_b_Nm, m_b_Am2, b_b_T); /* eq. (5.6) */
}
