/*
 * Scenario: everything one plant run needs, read from a text file of `key = value` lines.
 *
 * Format (sim/scenarios/README.md has the full key table):
 *   - one `key = value` per line; `#` starts a comment; blank lines are ignored;
 *   - vectors are whitespace-separated numbers (`inertia_p_kgm2 = 0.03 0.032 0.008`);
 *   - switches are `on` or `off`;
 *   - every key of the table must appear exactly once (keys of the orbit form not chosen by
 *     `orbit` must not appear); unknown, repeated and missing keys are errors;
 *   - the whole file is parsed and validated before anything is returned: on any error the
 *     output struct is left untouched and the message names the key (and the line).
 * Programs that build a scenario in code start from sim_scenario_defaults() and call
 * sim_scenario_validate().
 */
#ifndef SIM_SCENARIO_H
#define SIM_SCENARIO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/status.h"
#include "sim/orbit.h"
#include "sim/time.h"

/* Torque sources, summed in the body equation; each has a scenario switch torque_<name>. */
typedef enum {
    SIM_TQ_GG = 0,    /* gravity gradient, seed eq. (5.11) */
    SIM_TQ_COIL,      /* magnetorquer dipole m x B, seed eq. (5.6) */
    SIM_TQ_RESIDUAL,  /* residual dipole m_res x B, seed section 5.6.2 (model from sim/env) */
    SIM_TQ_AERO,      /* aerodynamic plates, seed eqs. (5.13)-(5.16) (model from sim/env) */
    SIM_TQ_SRP,       /* solar radiation pressure (model from sim/env) */
    SIM_TQ_JET,       /* gas jets r x F, seed eq. (5.10) (actuator model from sim/env) */
    SIM_TQ_COUNT
} sim_torque_src_t;

/* Scenario key suffix of each source ("gg", "coil", ...), NULL out of range. */
const char *sim_torque_name(sim_torque_src_t src);

typedef enum {
    SIM_ORBIT_KEPLER = 0, /* orbit_a_m, orbit_e, orbit_i_deg, orbit_raan_deg, orbit_argp_deg,
                             orbit_nu_deg */
    SIM_ORBIT_STATE = 1,  /* orbit_r_i_m, orbit_v_i_m_s (ECI, e.g. from tools/tle2state.py) */
} sim_orbit_form_t;

typedef enum {
    SIM_FIELD_DIPOLE = 0, /* tilted dipole (sim/field.h): a simple reference, not the Earth's */
    SIM_FIELD_IGRF = 1,   /* full IGRF-14 to field_degree (sim/igrf.h), 1900.0-2030.0 */
} sim_field_model_t;

#define SIM_SCENARIO_PATH_MAX 256

typedef struct {
    /* run */
    sim_epoch_t epoch;
    int64_t duration_us;
    int64_t step_us;            /* dynamics (RK4) step */
    int64_t output_period_us;   /* telemetry row period */
    int64_t control_period_us;  /* how often a runner calls sim_plant_step_to */
    uint64_t seed;
    char output_path[SIM_SCENARIO_PATH_MAX];
    /* mass properties */
    double inertia_p_kgm2[3];   /* principal moments Ix, Iy, Iz */
    double q_bp[4];             /* structure body from principal: v_b = A(q_bp) v_p */
    /* orbit */
    sim_orbit_form_t orbit_form;
    sim_kepler_t kepler;        /* orbit_form == SIM_ORBIT_KEPLER */
    double r0_i_m[3], v0_i_m_s[3]; /* orbit_form == SIM_ORBIT_STATE */
    bool j2;
    bool drag;                  /* needs a drag hook (sim/env); ignored by the bare plant */
    /* initial attitude and wheels */
    double q_po0[4];            /* LVLH -> principal */
    double w_po0_p_rad_s[3];    /* rate of {p} relative to LVLH, in {p} */
    double h_w0_b_Nms[3];       /* wheel angular momentum, body frame */
    /* open-loop actuators of the bare runner */
    double coil_dipole_b_Am2[3];
    /* environment */
    sim_field_model_t field;
    unsigned field_degree;      /* IGRF degree 1..13 (field == SIM_FIELD_IGRF) */
    bool torque_on[SIM_TQ_COUNT];
} sim_scenario_t;

/* A valid scenario: 3U CubeSat-like inertia, 500 km circular 97.4 deg orbit at
 * 2026-03-20T12:00:00Z, LVLH-aligned at rest in LVLH, IGRF degree 13, gravity gradient and
 * coils on, the rest off, step 0.1 s, 10 Hz control, one orbit, output "sim.csv". */
void sim_scenario_defaults(sim_scenario_t *sc);

/* Checks every field; on failure writes "key: reason" into err. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t sim_scenario_validate(const sim_scenario_t *sc, char *err, size_t err_len);

/* Parses scenario text (the whole file's contents). On failure returns ADCS_E_PARAM with
 * "line N: key: reason" in err and leaves *sc untouched. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t sim_scenario_parse(sim_scenario_t *sc, const char *text, char *err, size_t err_len);

/* Reads and parses a file (at most 64 KiB). Returns as sim_scenario_parse, or ADCS_E_IO. */
adcs_status_t sim_scenario_load(sim_scenario_t *sc, const char *path, char *err, size_t err_len);

/* Initial ECI state of the scenario's orbit. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE. */
adcs_status_t sim_scenario_initial_state(const sim_scenario_t *sc, double r_i_m[3],
                                         double v_i_m_s[3]);

#endif /* SIM_SCENARIO_H */
