/*
 * The board keys of a scenario (sim/scenario.h, sim_board_keys_t) put into the emulated boards'
 * parameter structs (sim/boards.h). A runner calls it once, after the boards' defaults and
 * before anything of its own (hil/harness/runopts.c); a key the scenario does not give leaves
 * the field as it was.
 */
#ifndef SIM_BOARD_KEYS_H
#define SIM_BOARD_KEYS_H

#include <stddef.h>

#include "adcs/status.h"
#include "sim/boards.h"
#include "sim/scenario.h"

/* mag_bias_nT -> mag->bias_nT; mag_misalign_deg turns mag->c_sb (C_sb = A(q) C_sb, q the
 * rotation vector's quaternion, Wisniewski eqs. 3.26, 3.32); mag_noise_nT -> mag->noise_density_nT
 * = sigma sqrt(2 T) at the board's integration time T; gyro_bias_rad_s, gyro_arw_rad_sqrt_s,
 * gyro_misalign_deg -> asb->bias_rad_s, arw_rad_sqrt_s, misalign_rad; mtq_scale -> mtq->scale
 * (the coils' strength against the board's calibration); mtq_misalign_deg -> mtq->misalign_rad. Every struct is
 * then checked by its board's own check. Returns ADCS_OK, ADCS_E_NULL, or ADCS_E_PARAM with
 * "key: reason" in err (the structs may then be partly set). */
adcs_status_t sim_scenario_apply_boards(const sim_scenario_t *sc, sim_mag_params_t *mag,
                                        sim_mtq_params_t *mtq, sim_asb_params_t *asb, char *err,
                                        size_t len);

/** The sun sensor board's keys into its parameters: css_scale multiplies gain k by (1 + s_k);
 * css_misalign_deg turns boresight k, n_b <- A(q_k)^T n_b (the photodiode's axes turned by the
 * rotation vector r_k from the board's, A(q) of Wisniewski eq. 3.32, q_k of eq. 3.26), then the
 * struct is checked by sim_css_params_check. A runner calls it after the ground's calibration
 * of the board is taken (hil/harness/runopts.c): the flight flies the board's calibration, the
 * plant the dispersed photodiodes.
 * @param sc the scenario (its board keys; absent keys leave the field as it was)
 * @param css the board's parameters, body frame boresights (unit), gains [uA]
 * @param err "key: reason" on ADCS_E_PARAM
 * @param len the capacity of err [bytes]
 * @return ADCS_OK, ADCS_E_NULL, or ADCS_E_PARAM (css may then be partly set) */
adcs_status_t sim_scenario_apply_css(const sim_scenario_t *sc, sim_css_params_t *css, char *err,
                                     size_t len);

#endif /* SIM_BOARD_KEYS_H */
