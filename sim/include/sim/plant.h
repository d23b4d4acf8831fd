/*
 * The plant: orbit + rigid body with wheels + torques, advanced on its own fixed step.
 * This is the library API the runners (adcs-sim, the software-in-the-loop runner, the HIL plant
 * node) drive; it is kept stable.
 *
 *   sim_plant_t plant;
 *   sim_plant_init(&plant, &scenario);            // state at t = 0 (the scenario's epoch)
 *   sim_plant_set_coil_dipole(&plant, m_b_Am2);   // held until changed (zero-order hold)
 *   sim_plant_set_wheel_torque(&plant, hdot_b);
 *   sim_plant_step_to(&plant, t_us);              // integrate to t_us (>= current time)
 *   sim_plant_truth(&plant, &truth);              // position, q, rates, B, torques, energies
 *
 * State (integrated together by one classical RK4 step, the quaternion renormalised after each
 * step so it stays on S3 to rounding):
 *   r_i, v_i [m, m/s]   orbit in ECI (sim/orbit.h: two-body + J2 + optional drag hook)
 *   q_pi                attitude of the principal axes {p} relative to ECI, q' = 1/2 q W_pi
 *   w_pi_p [rad/s]      rate of {p} relative to ECI, resolved in {p}; Euler eq. (5.9)
 *   h_w_p [N m s]       wheel momentum, h_w' = the commanded wheel torque
 * The dynamics step (scenario step_s) is independent of how often step_to is called: step_to
 * takes whole steps from the current time and shortens only the last one to land on t_us, so a
 * call pattern changes the result only by the integrator's truncation error.
 *
 * Torques (all resolved in {p}, summed; each source switchable): gravity gradient (5.11) and
 * coil m x B (5.6) are built in; the environment's sources (residual dipole, aerodynamic, solar
 * pressure, jets: sim/env) plug in with sim_plant_set_torque_model, or are given as a held
 * torque with sim_plant_set_held_torque. The field model is the scenario's (IGRF-14 to
 * field_degree, or the tilted dipole); sim_plant_set_field_model replaces it.
 */
#ifndef SIM_PLANT_H
#define SIM_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/status.h"
#include "sim/field.h"
#include "sim/frames.h"
#include "sim/orbit.h"
#include "sim/scenario.h"

/* What a torque model sees at one evaluation (one RK4 stage; t_s is not always on a tick). */
typedef struct {
    const sim_epoch_t *epoch;
    double t_s;               /* seconds since the epoch */
    double r_i_m[3], v_i_m_s[3];
    double q_pi[4];           /* unit */
    double a_pi[3][3];        /* A(q_pi): v_p = A_pi v_i */
    double a_bp[3][3];        /* A(q_bp): v_b = A_bp v_p */
    double w_pi_p_rad_s[3];
    double b_i_T[3];          /* geomagnetic field in ECI */
    double b_p_T[3];          /* ... and in {p} */
} sim_torque_input_t;

/* A torque model: writes its torque n_p_Nm (in {p}) for the input state. */
typedef adcs_status_t (*sim_torque_fn_t)(void *ctx, const sim_torque_input_t *in,
                                         double n_p_Nm[3]);

/* Truth at the current time. */
typedef struct {
    int64_t t_us;
    double r_i_m[3], v_i_m_s[3];
    double r_e_m[3];                 /* ECEF */
    double lat_rad, lon_rad, alt_m;  /* geodetic WGS84 */
    double q_pi[4], q_po[4], q_bi[4];
    double w_pi_p_rad_s[3];
    double w_po_p_rad_s[3];          /* eq. (4.28) with the exact LVLH rate */
    double w_oi_o_rad_s[3];          /* rate of LVLH in ECI, resolved in LVLH */
    double h_w_b_Nms[3];
    double b_i_T[3], b_b_T[3], b_p_T[3];
    double n_p_Nm[SIM_TQ_COUNT][3];  /* each source (zero if switched off) */
    double n_total_p_Nm[3];
    double w_o_rad_s;                /* orbital rate |r x v| / r^2 */
    double e_kin_J, e_gg_J, e_gyro_J; /* Wisniewski eqs. (6.1), (6.2), (6.4); w_o of 6.2 is
                                          sqrt(mu/R^3), of 6.4 the orbital rate */
    double l_i_Nms[3];               /* total angular momentum (body + wheels) in ECI */
} sim_truth_t;

#define SIM_PLANT_NX 16

typedef struct {
    sim_scenario_t sc;
    sim_frames_t frames;
    sim_orbit_model_t orbit;
    double a_bp[3][3];
    int64_t t_us;
    double x[SIM_PLANT_NX];          /* r(3) v(3) q_pi(4) w_pi_p(3) h_w_p(3) */
    double m_coil_p_Am2[3];
    double h_w_dot_p_Nm[3];
    struct {
        sim_torque_fn_t fn;
        void *ctx;
        double held_p_Nm[3];
        bool held_set;               /* sim_plant_set_held_torque was called */
        bool per_step;               /* model evaluated once per step, held over its stages */
        double step_p_Nm[3];         /* ... its value at the step's start */
    } src[SIM_TQ_COUNT];
    bool drag_per_step;
    double drag_step_i_m_s2[3];
    sim_accel_fn_t drag_fn;          /* NULL: no drag */
    void *drag_ctx;
    sim_field_fn_t field_fn;         /* NULL: the scenario's model */
    void *field_ctx;
    uint64_t steps;                  /* RK4 steps taken */
    uint64_t field_evals;
    uint64_t field_reused;           /* field evaluations answered from memo (same t, same r) */
    struct {                         /* the last evaluations, reused at the same inputs (plant.c) */
        bool at_valid;
        int64_t at_us;
        double a_ei[3][3];           /* ECEF from ECI at at_us */
        double year;                 /* decimal year at at_us */
        bool b_valid;
        int64_t b_us;
        double r_i_m[3];             /* the position the field was evaluated at */
        double b_i_T[3];             /* ... and the field there, in ECI */
    } memo;
} sim_plant_t;

/* Validates the scenario and sets the state at t = 0. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM (scenario invalid), ADCS_E_RANGE. */
adcs_status_t sim_plant_init(sim_plant_t *p, const sim_scenario_t *sc);

/* Integrates to t_us. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (t_us before the current
 * time), ADCS_E_NAN (the state became non-finite), ADCS_E_STATE (the scenario switches on
 * torque_residual, torque_aero, torque_srp or orbit_drag but nothing supplies it: no model
 * installed and no held torque set; sim_run_init installs sim/env's), or a model's status. */
adcs_status_t sim_plant_step_to(sim_plant_t *p, int64_t t_us);

/* Current time [us since the epoch]. */
int64_t sim_plant_time_us(const sim_plant_t *p);

/* Truth at the current time (evaluates the field and the torques once; the field and the
 * frame rotation it computes are kept for the next step's first stage, at the same instant
 * and position, hence the plant is not const). Returns ADCS_OK, ADCS_E_NULL, ADCS_E_STATE
 * (as sim_plant_step_to), or a model's status. */
adcs_status_t sim_plant_truth(sim_plant_t *p, sim_truth_t *out);

/* Actuators, held until changed. The coil dipole in the structure body frame [A m^2]; the wheel
 * torque command h_w' in the body frame [N m] (the body feels -h_w'). */
adcs_status_t sim_plant_set_coil_dipole(sim_plant_t *p, const double m_b_Am2[3]);
adcs_status_t sim_plant_set_wheel_torque(sim_plant_t *p, const double h_w_dot_b_Nm[3]);

/* Switches a source on or off (the scenario's torque_<name> sets the initial value). */
adcs_status_t sim_plant_enable_torque(sim_plant_t *p, sim_torque_src_t src, bool on);

/* Installs a torque model for a source (fn NULL: the held torque is used). GG and COIL are
 * built in and return ADCS_E_RANGE here. */
adcs_status_t sim_plant_set_torque_model(sim_plant_t *p, sim_torque_src_t src,
                                         sim_torque_fn_t fn, void *ctx);

/* A torque in the body frame held over the coming steps for a source without a model (e.g. the
 * jets' actuator model updated by the caller once per control period). */
adcs_status_t sim_plant_set_held_torque(sim_plant_t *p, sim_torque_src_t src,
                                        const double n_b_Nm[3]);

/* Replaces the field model (e.g. by the full IGRF). */
adcs_status_t sim_plant_set_field_model(sim_plant_t *p, sim_field_fn_t fn, void *ctx);

/* Installs the orbit's drag acceleration hook (sim/env). */
adcs_status_t sim_plant_set_drag(sim_plant_t *p, sim_accel_fn_t fn, void *ctx);

/* Multi-rate evaluation: a torque model (or the drag hook) marked per-step is evaluated once per
 * step, at the step's midpoint as predicted without it (x + h/2 f), and that value is used at
 * all four RK4 stages: its impulse over the step is the midpoint rule's (second order). The
 * default is per-step for the aerodynamic and solar-pressure torques and for drag (the
 * atmosphere and Sun models cost ~10 us a call), per-stage for everything else; bench 45-plant
 * states the attitude difference against per-stage evaluation (adcs-sim --per-stage). */
adcs_status_t sim_plant_set_torque_per_step(sim_plant_t *p, sim_torque_src_t src, bool per_step);
adcs_status_t sim_plant_set_drag_per_step(sim_plant_t *p, bool per_step);

/* Overrides the attitude state (q_pi unit, w_pi in {p}); for tests and restarts. */
adcs_status_t sim_plant_set_attitude(sim_plant_t *p, const double q_pi[4],
                                     const double w_pi_p_rad_s[3]);

#endif /* SIM_PLANT_H */
