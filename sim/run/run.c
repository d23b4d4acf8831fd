/* A plant with its environment from a scenario; see sim/include/sim/run.h. */
#include "sim/run.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

adcs_status_t sim_run_env_from_scenario(env_plant_ctx_t *env, const sim_scenario_t *sc)
{
    if (env == NULL || sc == NULL) {
        return ADCS_E_NULL;
    }
    const sim_env_params_t *e = &sc->env;
    if (!e->present || e->n_plates > ENV_MAX_PLATES) {
        return ADCS_E_PARAM;
    }
    memset(env, 0, sizeof *env);
    env->epoch = sc->epoch;
    for (unsigned i = 0; i < e->n_plates; i++) {
        const sim_plate_t *s = &e->plates[i];
        env_plate_t *d = &env->plates[i];
        d->area_m2 = s->area_m2;
        memcpy(d->n_b, s->n_b, sizeof d->n_b);
        memcpy(d->cp_b_m, s->cp_b_m, sizeof d->cp_b_m);
        d->cd = s->cd;
        d->refl_spec = s->refl_spec;
        d->refl_diff = s->refl_diff;
    }
    env->n_plates = e->n_plates;
    env->sw.f107_sfu = e->f107_sfu;
    env->sw.f107a_sfu = e->f107a_sfu;
    env->sw.kp = e->kp;
    switch (e->shadow) {
    case SIM_SHADOW_NONE: env->shadow = ENV_SHADOW_NONE; break;
    case SIM_SHADOW_CYLINDRICAL: env->shadow = ENV_SHADOW_CYLINDRICAL; break;
    case SIM_SHADOW_CONICAL: env->shadow = ENV_SHADOW_CONICAL; break;
    default: return ADCS_E_PARAM;
    }
    memcpy(env->m_res_b_Am2, e->m_res_b_Am2, sizeof env->m_res_b_Am2);
    env->drag_cd = e->drag_cd;
    env->drag_area_m2 = e->drag_area_m2;
    env->mass_kg = e->mass_kg;
    return env_plant_ctx_validate(env);
}

adcs_status_t sim_run_init(sim_run_t *r, const sim_scenario_t *sc)
{
    if (r == NULL || sc == NULL) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = sim_plant_init(&r->plant, sc);
    if (st != ADCS_OK) {
        return st;
    }
    if (!sim_scenario_needs_env(sc)) {
        memset(&r->env, 0, sizeof r->env);
        return ADCS_OK;
    }
    st = sim_run_env_from_scenario(&r->env, sc);
    if (st != ADCS_OK) {
        return st;
    }
    return env_plant_install(&r->plant, &r->env);
}

adcs_status_t sim_run_check(const sim_scenario_t *sc, char *err, size_t err_len)
{
    if (sc == NULL) {
        return ADCS_E_NULL;
    }
    char verr[192];
    if (sim_scenario_validate(sc, verr, sizeof verr) != ADCS_OK) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s", verr);
        }
        return ADCS_E_PARAM;
    }
    static sim_run_t r; /* large; a plant keeps a pointer to its environment */
    adcs_status_t st = sim_run_init(&r, sc);
    if (st != ADCS_OK) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s: the environment models refuse the scenario "
                           "(status %d)", sc->env.present ? "plate" : "torque_residual", (int)st);
        }
        return ADCS_E_PARAM;
    }
    const int64_t t1_us =
        sc->control_period_us < sc->duration_us ? sc->control_period_us : sc->duration_us;
    st = sim_plant_step_to(&r.plant, t1_us);
    sim_truth_t tr;
    if (st == ADCS_OK) {
        st = sim_plant_truth(&r.plant, &tr);
    }
    if (st != ADCS_OK) {
        /* The keys that drive the first step: the orbit (a model's range: altitude, date), the
         * rates and the step. */
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "orbit_a_m, att_w_po_p_rad_s, wheel_h_b_Nms, step_s: "
                           "the first control period (to t = %.6f s) fails (status %d%s)",
                           (double)t1_us * 1e-6, (int)st,
                           st == ADCS_E_RANGE ? ": outside a model's range" :
                           st == ADCS_E_NAN   ? ": not finite" : "");
        }
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}
