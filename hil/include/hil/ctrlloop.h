/*
 * Closed loop of the flight control laws (fsw/ctrl, float or fixed build) around the plant
 * (sim/plant), linked in one process, for the closed-loop tests (tests/hil/test_ctrlloop.c) and
 * the gain and duty-cycle sweeps (adcs-ctrl-sweep).
 *
 * STAND-IN: until helper icd's software-in-the-loop runner (emulated boards on the in-process
 * bus, adcs-sil) exists, the magnetometer here is the plant's truth field in the body frame plus
 * white Gaussian noise, rounded to the flight format, and the attitude board (pointing runs) is
 * the plant's truth q_po and W_pi. The coils are ideal: the commanded dipole, held over the
 * schedule's actuation window, nothing else (no PWM, no coil time constant, no leakage into the
 * magnetometer). The field is the plant's default model (full IGRF-14, sim/igrf).
 *
 * One control period k (ctrl_sched_t): coils off at t_k; the plant advances to the middle of the
 * magnetometer window, the sample is taken, the law runs, the plant advances to act_start with
 * the coils off, then to act_start + act_len with the command, then to t_k + period with the
 * coils off again.
 */
#ifndef HIL_CTRLLOOP_H
#define HIL_CTRLLOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/ctrl.h"
#include "adcs/status.h"

typedef enum {
    CTRLLOOP_1U = 0, /* 1.33 kg 10 cm cube: I = (0.00222, 0.00225, 0.00218) kg m^2 */
    CTRLLOOP_3U = 1, /* sim/scenarios/cubesat-3u.scn: I = (0.0415, 0.0425, 0.0068) kg m^2 */
} ctrlloop_preset_t;

typedef enum {
    CTRLLOOP_FLOAT = 0,
    CTRLLOOP_FIXED = 1,
} ctrlloop_num_t;

typedef struct {
    ctrlloop_preset_t preset;
    ctrlloop_num_t num;
    bdot_law_t law;          /* DERIV (default), BANG, or BCROSS (with the truth rate as gyro) */
    ctrl_sat_t sat;
    double gain_scale;       /* k = gain_scale x the Avanzini-Giulietti gain */
    double tau_s;            /* derivative filter time constant [s] */
    ctrl_sched_t sched;
    double m_max_Am2;        /* per axis */
    double noise_nT;         /* stand-in magnetometer noise, 1 sigma per axis */
    uint64_t seed;
    int axis;                /* initial rate W_pi = w0 e_axis, axis 0..2 (principal) */
    double w0_deg_s;
    double duration_s;
    double dyn_step_s;       /* plant RK4 step */
    double thresh_deg_s;     /* detumbled when |W_pi| stays below this */
} ctrlloop_detumble_cfg_t;

typedef struct {
    double k_ag_Nms;         /* the Avanzini-Giulietti gain of the preset */
    double orbit_period_s;
    double t_below_s;        /* time from which |W_pi| < thresh until the end; -1 if not */
    double w_end_deg_s;
    uint32_t steps, saturated_steps, law_errors;
} ctrlloop_detumble_result_t;

/* A configuration with the brief's defaults: 500 km SSO, 10 deg/s about axis 0, 0.2 A m^2,
 * default schedule, 1x gain, 20 nT noise, 1 deg/s, half an orbit. */
void ctrlloop_detumble_defaults(ctrlloop_detumble_cfg_t *c, ctrlloop_preset_t preset);

/* Runs one detumble. Returns ADCS_OK, ADCS_E_PARAM, or a plant/law status that stopped it. */
adcs_status_t ctrlloop_detumble(const ctrlloop_detumble_cfg_t *c, ctrlloop_detumble_result_t *r);

typedef struct {
    ctrlloop_preset_t preset;
    ctrlloop_num_t num;
    double k_Am2_per_radsnT;
    double m_max_Am2;
    ctrl_sched_t sched;
    double noise_nT;
    uint64_t seed;           /* initial attitude and rate */
    double w0_po_rad_s;      /* initial |W_po| (random direction) */
    double duration_s;
    double dyn_step_s;
    bool coils_off;          /* control run: the law runs, the coils stay off (H must hold) */
} ctrlloop_pointing_cfg_t;

typedef struct {
    double h0_J, h_end_J;    /* plant truth H = E_kin + E_gg + E_gyro */
    double max_rise_J;       /* largest H(t_{k+1}) - H(t_k) over control steps */
    double h_onboard_max_err_J; /* |H onboard (flight function, truth inputs) - H plant| max */
    double tilt_end_deg;     /* angle between the minimum axis z_p and the LVLH z axis */
    uint32_t steps, rises;   /* control steps, steps with H rising at all */
} ctrlloop_pointing_result_t;

void ctrlloop_pointing_defaults(ctrlloop_pointing_cfg_t *c, ctrlloop_preset_t preset);
adcs_status_t ctrlloop_pointing(const ctrlloop_pointing_cfg_t *c, ctrlloop_pointing_result_t *r);

/*
 * A mission: the mode manager (fsw/mode, default table, gyro indicator from the stand-in
 * attitude board) picks SAFE (coils off), DETUMBLE (B-dot, A-G gain x gain_scale) or POINTING
 * (energy-based law) every period, from a random tumble (uniform direction, magnitude uniform
 * in [0, w0_max]) and a random attitude. The B-dot filter runs on every sample, so DETUMBLE
 * starts with a live derivative.
 */
typedef struct {
    ctrlloop_preset_t preset;
    ctrlloop_num_t num;
    uint64_t seed;
    double w0_max_deg_s;
    double gain_scale;
    double k_point_Am2_per_radsnT;
    double noise_nT;
    double duration_s;
    double dyn_step_s;
} ctrlloop_mission_cfg_t;

typedef struct {
    double w0_deg_s;             /* initial |W_pi| drawn */
    double t_detumble_s;         /* first entry into DETUMBLE, -1 if never */
    double t_pointing_s;         /* first entry into POINTING, -1 if never */
    int mode_end;                /* adcs_mode_t at the end */
    uint32_t transitions;        /* all mode transitions */
    double tilt_end_deg;         /* angle z_p to the LVLH z axis at the end */
    double orbit_period_s;
} ctrlloop_mission_result_t;

void ctrlloop_mission_defaults(ctrlloop_mission_cfg_t *c, ctrlloop_preset_t preset);
adcs_status_t ctrlloop_mission(const ctrlloop_mission_cfg_t *c, ctrlloop_mission_result_t *r);

#endif /* HIL_CTRLLOOP_H */
