/*
 * A plant with its environment, built from a scenario: the plant (sim/plant.h) and the context
 * of the environment models (sim/env, env_plant.h) the scenario switches on (residual dipole,
 * aerodynamic plates, solar pressure, orbit drag). Runners (adcs-sim, the SIL runner) start here:
 *
 *   static sim_run_t run;                      // large; the plant keeps a pointer to run.env,
 *   sim_run_init(&run, &scenario);             // so a sim_run_t is never copied or moved
 *   ... sim_plant_step_to(&run.plant, t_us) ...
 *
 * Jets (torque_jet) enter as the plant's held torque (sim_plant_set_held_torque), set by a
 * runner that drives the jet actuator models; the bare adcs-sim fires none.
 */
#ifndef SIM_RUN_H
#define SIM_RUN_H

#include "adcs/status.h"
#include "sim/env_plant.h"
#include "sim/plant.h"
#include "sim/scenario.h"

typedef struct {
    sim_plant_t plant;
    env_plant_ctx_t env;
} sim_run_t;

/* Fills the environment context from the scenario's parameters. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM (no parameters, or more plates than the models take). */
adcs_status_t sim_run_env_from_scenario(env_plant_ctx_t *env, const sim_scenario_t *sc);

/* sim_plant_init, then the environment models when the scenario needs them. Returns ADCS_OK,
 * ADCS_E_NULL, ADCS_E_PARAM, or the plant's / the models' status. */
adcs_status_t sim_run_init(sim_run_t *r, const sim_scenario_t *sc);

/* "A run that fails at t = 0 is rejected at validation": initialises a plant with its
 * environment from the scenario (static scratch, not re-entrant) and takes the first control
 * period of the run (or the whole run if shorter). Runners call it after their command-line
 * overrides (duration, seed) and before they open an output file. Returns ADCS_OK, ADCS_E_NULL,
 * or ADCS_E_PARAM with "key: reason" in err (the keys that drive the first step when the step
 * itself fails). */
adcs_status_t sim_run_check(const sim_scenario_t *sc, char *err, size_t err_len);

#endif /* SIM_RUN_H */
