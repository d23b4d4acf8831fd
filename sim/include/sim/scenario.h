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
 *
 * Limits that keep every run bounded (sim/scenarios/README.md "Limits"); each error names the
 * key. Numbers follow the strict grammar of sim/cli.h (decimal, finite, nothing after them),
 * durations and periods are whole microseconds exactly, decided on their decimal text.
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
    SIM_TQ_GG = 0,    /* gravity gradient, Wisniewski eq. (5.11) */
    SIM_TQ_COIL,      /* magnetorquer dipole m x B, Wisniewski eq. (5.6) */
    SIM_TQ_RESIDUAL,  /* residual dipole m_res x B, Wisniewski section 5.6.2 (model from sim/env) */
    SIM_TQ_AERO,      /* aerodynamic plates, Wisniewski eqs. (5.13)-(5.16) (model from sim/env) */
    SIM_TQ_SRP,       /* solar radiation pressure (model from sim/env) */
    SIM_TQ_JET,       /* gas jets r x F, Wisniewski eq. (5.10) (actuator model from sim/env) */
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
#define SIM_SCENARIO_MAX_PLATES 32

/* Longest line of a scenario file, newline excluded [characters]. */
#define SIM_SCENARIO_LINE_MAX 511
/* duration_s: at most 10 Julian years [us]. */
#define SIM_SCENARIO_DURATION_MAX_US 315576000000000LL
/* step_s: 1 ms .. 60 s [us]. */
#define SIM_SCENARIO_STEP_MIN_US 1000LL
#define SIM_SCENARIO_STEP_MAX_US 60000000LL
/* output_period_s and control_period_s: 1 ms .. 1 day [us]. */
#define SIM_SCENARIO_PERIOD_MIN_US 1000LL
#define SIM_SCENARIO_PERIOD_MAX_US 86400000000LL
/* Dynamics steps of one run, duration / min(step, control period) (the plant also ends a step
 * at every control period): at most 10^9 (at the plant's 1.4-35 us per step, 0.4-10 h). */
#define SIM_SCENARIO_STEPS_MAX 1000000000LL
/* Telemetry estimate: (duration / output period + 1) rows of at most SIM_SCENARIO_ROW_BYTES
 * (the widest row a runner writes: adcs-sim's, held by tests/py/test_adcs_sim.py), at most
 * SIM_SCENARIO_OUTPUT_MAX_BYTES. */
#define SIM_SCENARIO_ROW_BYTES 1024LL
#define SIM_SCENARIO_OUTPUT_MAX_BYTES 2000000000LL
/* Initial rates the RK4 integrator is given: |att_w_po_p_rad_s| and the wheel momentum's rate
 * scale |wheel_h_b_Nms| / I_min at most 10 rad/s, and turning at most 0.25 rad per step
 * (RK4's local error on a rotation of angle x is about x^5 / 120: 8e-6 rad). */
#define SIM_SCENARIO_RATE_MAX_RAD_S 10.0
#define SIM_SCENARIO_TURN_PER_STEP_MAX_RAD 0.25
/* coil_dipole_b_Am2 and residual_dipole_b_Am2: |m| at most 1000 A m^2 (the largest flight
 * torquers are a few hundred). */
#define SIM_SCENARIO_DIPOLE_MAX_AM2 1000.0
/* inertia_p_kgm2: each moment in (0, 1e9] kg m^2; mass_kg (0, 1e6]; areas [0, 1e4] m^2;
 * lever arms |cp| <= 1e3 m; orbit radii (a, |r|) at most 1e9 m. */
#define SIM_SCENARIO_INERTIA_MAX_KGM2 1e9
#define SIM_SCENARIO_MASS_MAX_KG 1e6
#define SIM_SCENARIO_AREA_MAX_M2 1e4
#define SIM_SCENARIO_ARM_MAX_M 1e3
#define SIM_SCENARIO_RADIUS_MAX_M 1e9
/* Perigee altitude above the equatorial radius: at least 100 km. */
#define SIM_SCENARIO_PERIGEE_MIN_ALT_M 100e3

/* One flat plate of the aerodynamic / solar pressure model (Wisniewski eqs. 5.13-5.16), body frame. */
typedef struct {
    double area_m2;
    double n_b[3];          /* outward unit normal */
    double cp_b_m[3];       /* centre of pressure from the centre of mass [m] */
    double cd;              /* drag coefficient, 0..4 */
    double refl_spec;       /* specular reflectivity, 0..1 */
    double refl_diff;       /* diffuse reflectivity, 0..1, refl_spec + refl_diff <= 1 */
} sim_plate_t;

typedef enum {
    SIM_SHADOW_NONE = 0,
    SIM_SHADOW_CYLINDRICAL = 1,
    SIM_SHADOW_CONICAL = 2,
} sim_shadow_t;

/* Parameters of the environment models (sim/env); present in a file exactly when one of
 * torque_residual, torque_aero, torque_srp or orbit_drag is on (a scenario built in code may
 * leave them out and install its own models on the plant). */
typedef struct {
    bool present;
    double f107_sfu, f107a_sfu, kp;    /* space weather held over the run */
    sim_shadow_t shadow;
    double m_res_b_Am2[3];             /* residual dipole, body frame */
    double drag_cd, drag_area_m2, mass_kg; /* orbit drag (cannonball) */
    sim_plate_t plates[SIM_SCENARIO_MAX_PLATES];
    unsigned n_plates;
} sim_env_params_t;

/* The sun sensors' albedo model (key css_albedo, sim/boards/css_board.c): none, a uniform
 * Lambertian Earth of Bond albedo 0.30, or the CERES reflectivity map (sim/env_albedo.h). */
typedef enum {
    SIM_CSS_ALBEDO_OFF = 0,
    SIM_CSS_ALBEDO_UNIFORM = 1,
    SIM_CSS_ALBEDO_CERES = 2,
} sim_css_albedo_t;

/* Board keys (sim/scenarios/README.md "Board keys"): the errors of the emulated boards
 * (sim/boards.h) a Monte Carlo campaign disperses. Unlike every other key each is optional: an
 * absent key leaves the board's default, so a file without them runs the boards as before.
 * sim_scenario_apply_boards (sim/board_keys.h) puts them into the board parameter structs. */
typedef enum {
    SIM_BK_MAG_BIAS = 0,    /* mag_bias_nT: constant bias, sensor frame [nT] */
    SIM_BK_MAG_MISALIGN,    /* mag_misalign_deg: rotation vector body -> sensor axes [deg] */
    SIM_BK_MAG_NOISE,       /* mag_noise_nT: white noise, 1 sigma per sample [nT] */
    SIM_BK_GYRO_BIAS,       /* gyro_bias_rad_s: turn-on bias, gyro frame [rad/s] */
    SIM_BK_GYRO_ARW,        /* gyro_arw_rad_sqrt_s: angle random walk [rad/sqrt(s)] */
    SIM_BK_GYRO_MISALIGN,   /* gyro_misalign_deg: rotation vector body -> gyro axes [deg] */
    SIM_BK_MTQ_SCALE,       /* mtq_scale: coil strength error against the board's calibration
                               (0.01 = +1 %) */
    SIM_BK_MTQ_MISALIGN,    /* mtq_misalign_deg: rotation vector body -> coil axes [deg] */
    SIM_BK_CSS_SCALE,       /* css_scale: each photodiode's gain error against the board's
                               (0.01 = +1 %), six numbers */
    SIM_BK_CSS_MISALIGN,    /* css_misalign_deg: each photodiode's boresight turned from the
                               board's, six rotation vectors [deg] (18 numbers) */
    SIM_BK_COUNT
} sim_board_key_t;

/* Limits of the board keys, each error naming its key. */
#define SIM_SCENARIO_MAG_BIAS_MAX_NT 20000.0    /* each component; the board reads +-65,000 nT */
#define SIM_SCENARIO_MAG_NOISE_MAX_NT 1000.0
#define SIM_SCENARIO_GYRO_BIAS_MAX_RAD_S 0.05   /* each component (2.9 deg/s) */
#define SIM_SCENARIO_GYRO_ARW_MAX 0.01          /* rad/sqrt(s): 34 deg/sqrt(h) */
#define SIM_SCENARIO_MISALIGN_MAX_DEG 10.0      /* |rotation vector| */
#define SIM_SCENARIO_MTQ_SCALE_MAX 0.5          /* each |scale error| below */
#define SIM_SCENARIO_CSS_N 6                    /* photodiodes of css_scale, css_misalign_deg */
#define SIM_SCENARIO_CSS_SCALE_MAX 0.2          /* each |gain error| below */

typedef struct {
    bool have[SIM_BK_COUNT];    /* the key was given */
    double mag_bias_nT[3];
    double mag_misalign_deg[3];
    double mag_noise_nT;
    double gyro_bias_rad_s[3];
    double gyro_arw_rad_sqrt_s;
    double gyro_misalign_deg[3];
    double mtq_scale[3];
    double mtq_misalign_deg[3];
    double css_scale[SIM_SCENARIO_CSS_N];
    double css_misalign_deg[SIM_SCENARIO_CSS_N][3];
} sim_board_keys_t;

/* Scenario key of each board key ("mag_bias_nT", ...), NULL out of range. */
const char *sim_board_key_name(sim_board_key_t k);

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
    sim_env_params_t env;
    /* errors of the emulated boards (optional keys) */
    sim_board_keys_t boards;
    /* the Earth's albedo on the sun sensor board's photodiodes (optional key css_albedo:
     * off, uniform, ceres; absent: off) */
    sim_css_albedo_t css_albedo;
} sim_scenario_t;

/* Whether the scenario switches on a term that needs sim_env_params_t. */
bool sim_scenario_needs_env(const sim_scenario_t *sc);

/* A valid scenario: 3U CubeSat-like inertia, 500 km circular 97.4 deg orbit at
 * 2026-03-20T12:00:00Z, LVLH-aligned at rest in LVLH, IGRF degree 13, gravity gradient and
 * coils on, the rest off, step 0.1 s, 10 Hz control, one orbit, output "sim.csv". */
void sim_scenario_defaults(sim_scenario_t *sc);

/* Checks every field; on failure writes "key: reason" into err. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t sim_scenario_validate(const sim_scenario_t *sc, char *err, size_t err_len);

/* Parses scenario text (the whole file's contents). On failure returns ADCS_E_PARAM with
 * "line N: key: reason" in err and leaves *sc untouched. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. Not re-entrant (static scratch). */
adcs_status_t sim_scenario_parse(sim_scenario_t *sc, const char *text, char *err, size_t err_len);

/* As sim_scenario_parse, on len bytes that need not end in NUL: a NUL byte inside is an error
 * naming its line, a UTF-8 byte-order mark at the start is skipped, a line longer than
 * SIM_SCENARIO_LINE_MAX is named. The entry point of the fuzz target (tests/fuzz). */
adcs_status_t sim_scenario_parse_buf(sim_scenario_t *sc, const char *buf, size_t len, char *err,
                                     size_t err_len);

/* Reads and parses a file (at most 64 KiB; a directory is named as one). Returns as
 * sim_scenario_parse, or ADCS_E_IO. */
adcs_status_t sim_scenario_load(sim_scenario_t *sc, const char *path, char *err, size_t err_len);

/* Initial ECI state of the scenario's orbit. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE. */
adcs_status_t sim_scenario_initial_state(const sim_scenario_t *sc, double r_i_m[3],
                                         double v_i_m_s[3]);

#endif /* SIM_SCENARIO_H */
