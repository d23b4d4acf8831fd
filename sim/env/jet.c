/*
 * Gas jet with valve delays and thrust ramps, integrated exactly between events. See
 * sim/include/sim/env_jet.h.
 */
#include "sim/env_jet.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "env_vec.h"

/* Events per step: every pending edge plus a ramp end after each, plus the step's end. */
#define JET_MAX_SEGMENTS (2 * ENV_JET_MAX_PENDING + 2)

adcs_status_t env_jet_validate(const env_jet_param_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (!ev_finite(p->r_b_m) || !ev_finite(p->dir_b) || !isfinite(p->thrust_N) ||
        !isfinite(p->open_delay_s) || !isfinite(p->close_delay_s) || !isfinite(p->rise_s) ||
        !isfinite(p->fall_s)) {
        return ADCS_E_PARAM;
    }
    if (fabs(ev_norm(p->dir_b) - 1.0) > 1e-6 || !(p->thrust_N > 0.0) || p->open_delay_s < 0.0 ||
        p->close_delay_s < 0.0 || p->rise_s < 0.0 || p->fall_s < 0.0) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void env_jet_init(env_jet_t *j)
{
    memset(j, 0, sizeof(*j));
}

static void pop_front(env_jet_t *j)
{
    for (uint32_t k = 1; k < j->n_pend; k++) {
        j->pend_t_s[k - 1] = j->pend_t_s[k];
        j->pend_open[k - 1] = j->pend_open[k];
    }
    j->n_pend--;
}

/* Evolves the thrust fraction for time t with the valve as it is; returns the integral of the
 * fraction over t. Ramps are linear and stop at 0 and 1. */
static double ramp(env_jet_t *j, const env_jet_param_t *p, double t)
{
    const double target = j->valve ? 1.0 : 0.0;
    const double ramp_s = j->valve ? p->rise_s : p->fall_s;
    double f = j->frac;
    if (f == target) {
        return f * t;
    }
    if (ramp_s <= 0.0) {
        j->frac = target; /* instantaneous */
        return target * t;
    }
    const double rate = (target - f) / fabs(target - f) / ramp_s; /* +-1/ramp_s */
    const double t_end = fabs(target - f) * ramp_s;
    if (t >= t_end) {
        j->frac = target;
        return 0.5 * (f + target) * t_end + target * (t - t_end);
    }
    const double f1 = f + rate * t;
    j->frac = f1;
    return 0.5 * (f + f1) * t;
}

adcs_status_t env_jet_step(env_jet_t *j, const env_jet_param_t *p, bool cmd_on, double dt_s)
{
    if (j == NULL || p == NULL) {
        return ADCS_E_NULL;
    }
    if (!isfinite(dt_s)) {
        return ADCS_E_NAN;
    }
    if (!(dt_s > 0.0)) {
        return ADCS_E_RANGE;
    }
    adcs_status_t st = ADCS_OK;
    if (cmd_on != j->cmd) {
        const double t_edge = cmd_on ? p->open_delay_s : p->close_delay_s;
        if (j->n_pend > 0 && j->pend_open[j->n_pend - 1] != cmd_on &&
            j->pend_t_s[j->n_pend - 1] >= t_edge) {
            j->n_pend--; /* the opposite edge has not happened yet: both cancel */
        } else if (j->n_pend < ENV_JET_MAX_PENDING) {
            j->pend_t_s[j->n_pend] = t_edge;
            j->pend_open[j->n_pend] = cmd_on;
            j->n_pend++;
        } else {
            j->dropped++;
            st = ADCS_E_FULL;
        }
        j->cmd = cmd_on;
    }
    double now = 0.0;
    double integral = 0.0;
    for (int seg = 0; seg < JET_MAX_SEGMENTS && now < dt_s; seg++) {
        if (j->n_pend > 0 && j->pend_t_s[0] <= dt_s) {
            const double t_ev = j->pend_t_s[0];
            if (t_ev > now) {
                integral += ramp(j, p, t_ev - now);
                now = t_ev;
            }
            j->valve = j->pend_open[0];
            pop_front(j);
        } else {
            integral += ramp(j, p, dt_s - now);
            now = dt_s;
        }
    }
    /* Pending edges are timed from the start of the next step. */
    for (uint32_t k = 0; k < j->n_pend; k++) {
        j->pend_t_s[k] -= dt_s;
    }
    j->force_mean_N = p->thrust_N * integral / dt_s;
    j->impulse_Ns += p->thrust_N * integral;
    return st;
}

void env_jet_load_b(double f_b_N[3], double n_b_Nm[3], const env_jet_t *j,
                    const env_jet_param_t *p)
{
    double f[3];
    for (int k = 0; k < 3; k++) {
        f[k] = j->force_mean_N * p->dir_b[k];
    }
    if (f_b_N != NULL) {
        for (int k = 0; k < 3; k++) {
            f_b_N[k] = f[k];
        }
    }
    if (n_b_Nm != NULL) {
        ev_cross(n_b_Nm, p->r_b_m, f); /* eq. (5.10) */
    }
}
