/*
 * sim/env plugged into the plant (sim/plant.h): torque models for the residual dipole, the
 * aerodynamic plates and solar radiation pressure in the form sim_torque_fn_t, the orbit's drag
 * acceleration hook (sim_accel_fn_t), and the actuator hand-over for wheels and jets.
 *
 *   env_plant_ctx_t env;                       // filled by the caller, then validated
 *   env_plant_ctx_validate(&env);
 *   env_plant_install(&plant, &env);           // residual, aero, srp models (+ drag if asked)
 *   per control period:
 *     env_wheel_step(...) for each wheel; env_wheels_hdot_b(hdot_b, ...);
 *     sim_plant_set_wheel_torque(&plant, hdot_b);
 *     env_jet_step(...) for each jet;  env_jets_torque_b(n_b, ...);
 *     sim_plant_set_held_torque(&plant, SIM_TQ_JET, n_b);
 *
 * Time: UTC of an evaluation = the epoch's two-part JD + t_s; TT = UTC + (TAI - UTC) + 32.184 s
 * (the epoch's TAI - UTC, constant over a run). The density model's Sun and the solar pressure's
 * Sun are both env_sun_pos_i().
 * The context is only read by the models (one context may serve every RK4 stage).
 */
#ifndef SIM_ENV_PLANT_H
#define SIM_ENV_PLANT_H

#include <stddef.h>

#include "adcs/status.h"
#include "sim/env_atmos.h"
#include "sim/env_jet.h"
#include "sim/env_sun.h"
#include "sim/env_torque.h"
#include "sim/env_wheel.h"
#include "sim/plant.h"

typedef struct {
    sim_epoch_t epoch;                  /* the run's epoch (copied from the scenario) */
    env_plate_t plates[ENV_MAX_PLATES]; /* body frame, centre of pressure from the CoM */
    size_t n_plates;
    env_space_weather_t sw;             /* held constant over the run */
    env_shadow_model_t shadow;
    double m_res_b_Am2[3];              /* residual dipole, body frame */
    /* orbit drag (cannonball): a = -1/2 rho (C_D A / m) |v_rel| v_rel */
    double drag_cd;
    double drag_area_m2;
    double mass_kg;
} env_plant_ctx_t;

/* Plates (env_plates_validate), space weather ranges, shadow model, finite dipole, drag
 * parameters (cd >= 0, area >= 0, mass > 0). ADCS_OK, ADCS_E_NULL or ADCS_E_PARAM. */
adcs_status_t env_plant_ctx_validate(const env_plant_ctx_t *c);

/* Installs residual, aero and srp models on the plant, and the drag hook when the scenario
 * asks for drag. Returns ADCS_E_NULL, ADCS_E_PARAM (context invalid), or the plant's status. */
adcs_status_t env_plant_install(sim_plant_t *p, env_plant_ctx_t *c);

/* The models (ctx is an env_plant_ctx_t). Torques resolved in {p}, as the plant sums them. */
adcs_status_t env_plant_residual(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3]);
adcs_status_t env_plant_aero(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3]);
adcs_status_t env_plant_srp(void *ctx, const sim_torque_input_t *in, double n_p_Nm[3]);
adcs_status_t env_plant_drag_accel(void *ctx, double t_s, const double r_i_m[3],
                                   const double v_i_m_s[3], double a_i_m_s2[3]);

/* Modified Julian date (UTC) and days since J2000 (TT) of t_s seconds after the epoch. */
double env_plant_mjd_utc(const sim_epoch_t *ep, double t_s);
double env_plant_days_tt(const sim_epoch_t *ep, double t_s);

/* Sum over wheels of the last step's dh_w/dt, body frame [N m] (for sim_plant_set_wheel_torque)
 * and sum over jets of the last step's r x F, body frame [N m] (for the held SIM_TQ_JET). */
void env_wheels_hdot_b(double hdot_b_Nm[3], const env_wheel_t *w, const env_wheel_param_t *p,
                       size_t n);
void env_jets_torque_b(double n_b_Nm[3], const env_jet_t *j, const env_jet_param_t *p, size_t n);

#endif /* SIM_ENV_PLANT_H */
