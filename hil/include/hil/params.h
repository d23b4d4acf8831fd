/*
 * The ground's flight parameters: one table in SI units, one builder (from a scenario and a
 * few choices), one validator, one derivation of the flight formats (the object dictionary's
 * fsw_params_t, adcs/od_gen.h). SIL, HIL and the flight images get their parameters only this
 * way: the session's ground node uploads the derived set over SDO (hil/harness.h).
 *
 * Every field has a name ("bdot.k_Nms") by which a command line (--set NAME=VALUE) or a tool
 * changes it; `adcs-sil --print-params` lists them with their units and values.
 */
#ifndef HIL_PARAMS_H
#define HIL_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/fsw_node.h"
#include "hil/uplink.h"
#include "sim/scenario.h"

typedef struct {
    /* the node */
    double law;                 /* fsw_node_law_id_t: 0 none, 1 B-dot, 2 ADCS application */
    double initial_mode;        /* fsw_mode_t (B-dot alone: DETUMBLE) */
    double heartbeat_s;
    double manual_m_Am2[3];     /* law 3's dipole */
    /* the control cycle */
    double cycle_s, cmd_phase_s, pulse_s, quiet_s, board_timeout_s;
    double need_gyro;           /* 0 | 1 */
    /* B-dot (adcs/bdot.h) */
    double bdot_variant, bdot_sat;
    double bdot_k_Nms, bdot_tau_s;
    double bdot_m_max_Am2[3];
    double bdot_b_min_nT, bdot_deadband_nT_s, bdot_dt_max_s;
    /* energy-based pointing (adcs/pointing.h) */
    double inertia_kgm2[3];
    double point_k;             /* [A m^2 / (rad/s nT)] */
    double point_sat;
    double point_m_max_Am2[3];
    /* tilt hold (adcs/pointing.h, 0x2210; gains by tools/ctrl/tilt_gains.py) */
    double tilt_on;
    double tilt_kp_Nm_rad, tilt_kd_Nms_rad, tilt_ki_Nm_rad_s, tilt_n_i_max_Nm, tilt_kdz_Nms_rad;
    /* mode manager (adcs/mode.h) */
    double mode_rate_src, mode_filter_shift;
    double rate_enter_deg_s, rate_exit_deg_s;
    double enter_dwell_s, exit_dwell_s, safe_min_s, mag_ok_s, mag_loss_s, att_ok_s, att_loss_s;
    double mag_tol_pct;
    /* attitude knowledge (adcs/know.h) */
    double st_sigma_rad, unc_growth_rad_s, unc_max_rad, gyro_max_age_s;
    double bias_shift, gate_rad, rate_shift;
    /* attitude estimation (adcs/adcs_est.h; dictionary 0x2800-0x2830) */
    double est_src;             /* adcs_know_src_t: 0 star tracker, 1 MEKF */
    double est_rdip_on;         /* 0 | 1: subtract the residual-dipole estimate */
    double est_sig_mag_rad, est_sig_sun_rad;
    double est_tt0_s;           /* TT of flight clock 0 [s since J2000.0] (the Sun model) */
    double est_lit_min;         /* sun vectors above this visible fraction */
    double est_alb;             /* the onboard albedo prediction's uniform Bond albedo (0: off) */
    double est_alb_gate;        /* Sun zenith cosine under the spacecraft below which the
                                   photodiodes that see the Earth are left out */
    double mekf_arw_rad_sqrt_s, mekf_rrw_rad_s_sqrt_s, mekf_att0_sigma_rad, mekf_bias0_sigma_rad_s;
    double mekf_q_period_s, mekf_gate_nis, mekf_nis_shift, mekf_nis_max, mekf_nis_div;
    double mekf_conv_sigma_rad, mekf_conv_updates, mekf_div_sigma_rad, mekf_gated_max;
    double fdir_silent_n, fdir_stuck_n, fdir_mag_norm_pct, fdir_mag_norm_n, fdir_nis, fdir_nis_n;
    double fdir_star_rad, fdir_star_n, fdir_coil_na_cm2, fdir_coil_tol_uA, fdir_coil_pct, fdir_coil_n;
    double fdir_recover_cycles, fdir_xchk_rad_s, fdir_xchk_n, fdir_xchk_q0_pm; /* fault management (fsw/fdir/README.md) */
    double rdip_window_s, rdip_min_intervals, rdip_sigma_y_Nms, rdip_sigma_valid_Am2, rdip_w_max_rad_s;
    double css_n;               /* photodiodes fitted */
    double css_normal_b[6][3];  /* calibrated boresights, body frame, unit */
    double css_gain_uA[6], css_dark_uA, css_lit_min_uA, css_det_min;
    /* the orbit uplink */
    hil_elements_t uplink;
    /* calibrations */
    double magcal_c[9];         /* b_b = C (b_s - bias), row by row */
    double magcal_bias_nT[3];
    double mtqcal_scale[3];     /* commanded = scale x wanted, per axis */
} hil_params_t;

/* What the builder takes besides the scenario. */
typedef struct {
    fsw_node_law_id_t law;
    double bdot_gain;       /* x the Avanzini-Giulietti B-dot gain, (0, 100] */
    double point_k;         /* pointing gain, <= 0: scaled from the 3U's 5e-5 by I_y / 0.0425 */
    double m_max_Am2;       /* per-axis dipole limit of the laws (the torquer board's) */
    double pulse_s;         /* pulse per cycle, <= 0: the dictionary's default */
    double know_src;        /* adcs_know_src_t (0 star tracker, 1 MEKF) */
    double tilt_on;         /* 1: the tilt hold instead of the energy law (--law adcs-tilt) */
} hil_params_opts_t;

/* The builder's defaults: the ADCS application, A-G gain x 1, scaled pointing gain, 0.192 A m^2
 * (the board's 0.2 A m^2 less 4 % margin for its PWM resolution). */
void hil_params_opts_default(hil_params_opts_t *o);

/* The one builder: every parameter from the scenario (inertia, orbit) and o. Returns ADCS_OK,
 * or an error with a message in err ("name: reason"). */
adcs_status_t hil_params_build(hil_params_t *p, const sim_scenario_t *sc, const hil_params_opts_t *o,
                               char *err, size_t cap);

/* The one validator: every field in its SI range, then the derived flight set through the
 * flight node's own check (adcs/fsw_node.h) with the binding b (NULL: fixed). ADCS_OK or
 * ADCS_E_PARAM with "name: reason" in err; a refusal of the flight's check names the refused
 * object and says the rule broken and what to change (hil_params_refusal_rule). */
adcs_status_t hil_params_validate(const hil_params_t *p, const fsw_node_binding_t *b, char *err,
                                  size_t cap);

/* The rule a refusal code (0x2F00:3, index << 8 | sub) of a record's consistency check stands
 * for, in words, and in *fix what to change (fsw/od/adcs_od.toml [[refusal]]); NULL (and *fix
 * NULL) for a code without one (a parameter outside its range). */
const char *hil_params_refusal_rule(uint32_t code, const char **fix);

/* The one derivation of the flight formats (rounded to nearest). ADCS_OK, or ADCS_E_RANGE with
 * the field named in err when a value does not fit its format. */
adcs_status_t hil_params_to_flight(const hil_params_t *p, fsw_params_t *raw, char *err, size_t cap);

/* Sets the field called name from the decimal text value (whole string, finite). ADCS_OK,
 * ADCS_E_PARAM (no such field, or a bad number) with a message in err. */
adcs_status_t hil_params_set(hil_params_t *p, const char *name, const char *value, char *err,
                             size_t cap);

/* One line per field: "name value unit", in a stable order. Returns the number of lines. */
int hil_params_print(const hil_params_t *p, FILE *out);

#endif /* HIL_PARAMS_H */
