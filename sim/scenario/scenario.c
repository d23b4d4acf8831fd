/* Scenario files: parse, validate; see sim/include/sim/scenario.h and sim/scenarios/README.md. */
#include "sim/scenario.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "adcs/consts.h"
#include "sim/cli.h"
#include "sim/igrf.h"
#include "sim/vec3.h"

static const char *const torque_names[SIM_TQ_COUNT] = {
    "gg", "coil", "residual", "aero", "srp", "jet",
};

const char *sim_torque_name(sim_torque_src_t src)
{
    if ((int)src < 0 || src >= SIM_TQ_COUNT) {
        return NULL;
    }
    return torque_names[src];
}

static const char *const board_key_names[SIM_BK_COUNT] = {
    [SIM_BK_MAG_BIAS] = "mag_bias_nT",
    [SIM_BK_MAG_MISALIGN] = "mag_misalign_deg",
    [SIM_BK_MAG_NOISE] = "mag_noise_nT",
    [SIM_BK_GYRO_BIAS] = "gyro_bias_rad_s",
    [SIM_BK_GYRO_ARW] = "gyro_arw_rad_sqrt_s",
    [SIM_BK_GYRO_MISALIGN] = "gyro_misalign_deg",
    [SIM_BK_MTQ_SCALE] = "mtq_scale",
    [SIM_BK_MTQ_MISALIGN] = "mtq_misalign_deg",
    [SIM_BK_CSS_SCALE] = "css_scale",
    [SIM_BK_CSS_MISALIGN] = "css_misalign_deg",
};

const char *sim_board_key_name(sim_board_key_t k)
{
    if ((int)k < 0 || k >= SIM_BK_COUNT) {
        return NULL;
    }
    return board_key_names[k];
}

static void errf(char *err, size_t len, const char *fmt, ...)
{
    if (err == NULL || len == 0) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

void sim_scenario_defaults(sim_scenario_t *sc)
{
    memset(sc, 0, sizeof *sc);
    (void)sim_epoch_set(&sc->epoch, 2026, 3, 20, 12, 0, 0.0);
    sc->duration_us = 5677LL * SIM_US_PER_S;
    sc->step_us = 100000;
    sc->output_period_us = 10LL * SIM_US_PER_S;
    sc->control_period_us = ADCS_CYCLE_US;
    sc->seed = 1;
    (void)snprintf(sc->output_path, sizeof sc->output_path, "sim.csv");
    sim_v3_set(sc->inertia_p_kgm2, 0.0330, 0.0340, 0.0070);
    sc->q_bp[0] = 1.0;
    sc->orbit_form = SIM_ORBIT_KEPLER;
    sc->kepler.a_m = SIM_R_EARTH_M + 500e3;
    sc->kepler.e = 0.0;
    sc->kepler.i_rad = 97.4 * M_PI / 180.0;
    sc->j2 = true;
    sc->q_po0[0] = 1.0;
    sc->field = SIM_FIELD_IGRF;
    sc->field_degree = 13;
    sc->torque_on[SIM_TQ_GG] = true;
    sc->torque_on[SIM_TQ_COIL] = true;
}

/* |v| without overflow for huge components (1e300 is named as 1e300, not inf). */
static double norm3(const double v[3])
{
    return hypot(hypot(v[0], v[1]), v[2]);
}

static bool finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static adcs_status_t check_orbit(double a, double e, char *err, size_t len, const char *key_a,
                                 const char *key_e)
{
    if (!(e >= 0.0) || !(e < 1.0)) {
        errf(err, len, "%s: eccentricity %g is not in [0, 1) (not a closed orbit)", key_e, e);
        return ADCS_E_PARAM;
    }
    if (!(a > 0.0) || !isfinite(a)) {
        errf(err, len, "%s: semi-major axis must be positive", key_a);
        return ADCS_E_PARAM;
    }
    double rp = a * (1.0 - e);
    if (rp <= SIM_R_EARTH_M) {
        errf(err, len, "%s: perigee radius %.0f m is below the Earth's surface (%.0f m)", key_a,
             rp, SIM_R_EARTH_M);
        return ADCS_E_PARAM;
    }
    /* Below 100 km an orbit re-enters within a revolution, and the atmosphere model (J71, from
     * 90 km) has no density there: found by tests/fuzz/fuzz_scenario.c as a run that failed at
     * t = 0 (aerodynamic torque at 80 km). */
    if (rp < SIM_R_EARTH_M + SIM_SCENARIO_PERIGEE_MIN_ALT_M) {
        errf(err, len, "%s: perigee altitude %.0f m is below %.0f m (the orbit re-enters)", key_a,
             rp - SIM_R_EARTH_M, SIM_SCENARIO_PERIGEE_MIN_ALT_M);
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t sim_scenario_initial_state(const sim_scenario_t *sc, double r_i_m[3],
                                         double v_i_m_s[3])
{
    if (sc == NULL || r_i_m == NULL || v_i_m_s == NULL) {
        return ADCS_E_NULL;
    }
    if (sc->orbit_form == SIM_ORBIT_KEPLER) {
        return sim_kepler_to_state(&sc->kepler, SIM_MU_EARTH_M3_S2, r_i_m, v_i_m_s);
    }
    sim_v3_copy(r_i_m, sc->r0_i_m);
    sim_v3_copy(v_i_m_s, sc->v0_i_m_s);
    return ADCS_OK;
}

bool sim_scenario_needs_env(const sim_scenario_t *sc)
{
    return sc->drag || sc->torque_on[SIM_TQ_RESIDUAL] || sc->torque_on[SIM_TQ_AERO] ||
           sc->torque_on[SIM_TQ_SRP];
}

static adcs_status_t validate_env(const sim_env_params_t *e, char *err, size_t len)
{
    if (!(e->f107_sfu >= 0.0 && e->f107_sfu < 1000.0)) {
        errf(err, len, "env_f107_sfu: must be in [0, 1000)");
        return ADCS_E_PARAM;
    }
    if (!(e->f107a_sfu >= 0.0 && e->f107a_sfu < 1000.0)) {
        errf(err, len, "env_f107a_sfu: must be in [0, 1000)");
        return ADCS_E_PARAM;
    }
    if (!(e->kp >= 0.0 && e->kp <= 9.0)) {
        errf(err, len, "env_kp: must be in [0, 9]");
        return ADCS_E_PARAM;
    }
    if (e->shadow != SIM_SHADOW_NONE && e->shadow != SIM_SHADOW_CYLINDRICAL &&
        e->shadow != SIM_SHADOW_CONICAL) {
        errf(err, len, "shadow: unknown model");
        return ADCS_E_PARAM;
    }
    if (!finite3(e->m_res_b_Am2) || !(norm3(e->m_res_b_Am2) <= SIM_SCENARIO_DIPOLE_MAX_AM2)) {
        errf(err, len, "residual_dipole_b_Am2: |m| must be at most %g A m^2",
             SIM_SCENARIO_DIPOLE_MAX_AM2);
        return ADCS_E_PARAM;
    }
    if (!(e->drag_cd >= 0.0 && e->drag_cd <= 4.0)) {
        errf(err, len, "drag_cd: must be in [0, 4]");
        return ADCS_E_PARAM;
    }
    if (!(e->drag_area_m2 >= 0.0 && e->drag_area_m2 <= SIM_SCENARIO_AREA_MAX_M2)) {
        errf(err, len, "drag_area_m2: must be in [0, %g] m^2", SIM_SCENARIO_AREA_MAX_M2);
        return ADCS_E_PARAM;
    }
    if (!(e->mass_kg > 0.0 && e->mass_kg <= SIM_SCENARIO_MASS_MAX_KG)) {
        errf(err, len, "mass_kg: must be in (0, %g] kg", SIM_SCENARIO_MASS_MAX_KG);
        return ADCS_E_PARAM;
    }
    if (e->n_plates < 1 || e->n_plates > SIM_SCENARIO_MAX_PLATES) {
        errf(err, len, "plate: between 1 and %d plates", SIM_SCENARIO_MAX_PLATES);
        return ADCS_E_PARAM;
    }
    for (unsigned i = 0; i < e->n_plates; i++) {
        const sim_plate_t *p = &e->plates[i];
        if (!(p->area_m2 >= 0.0 && p->area_m2 <= SIM_SCENARIO_AREA_MAX_M2) ||
            !finite3(p->n_b) || !finite3(p->cp_b_m) || fabs(sim_v3_norm(p->n_b) - 1.0) > 1e-6 ||
            !(norm3(p->cp_b_m) <= SIM_SCENARIO_ARM_MAX_M)) {
            errf(err, len, "plate: plate %u: area in [0, %g] m^2, a unit normal, |cp| <= %g m",
                 i + 1, SIM_SCENARIO_AREA_MAX_M2, SIM_SCENARIO_ARM_MAX_M);
            return ADCS_E_PARAM;
        }
        if (!(p->cd >= 0.0 && p->cd <= 4.0) || !(p->refl_spec >= 0.0) ||
            !(p->refl_diff >= 0.0) || !(p->refl_spec + p->refl_diff <= 1.0)) {
            errf(err, len, "plate: plate %u: cd in [0, 4], reflectivities >= 0 summing to <= 1",
                 i + 1);
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

/* Every component of v within [-lim, lim] (and finite). */
static bool within3(const double v[3], double lim)
{
    return finite3(v) && fabs(v[0]) <= lim && fabs(v[1]) <= lim && fabs(v[2]) <= lim;
}

static adcs_status_t validate_boards(const sim_board_keys_t *b, char *err, size_t len)
{
    const char *bad = NULL;
    const char *why = "";
    char buf[96];
    if (b->have[SIM_BK_MAG_BIAS] && !within3(b->mag_bias_nT, SIM_SCENARIO_MAG_BIAS_MAX_NT)) {
        bad = board_key_names[SIM_BK_MAG_BIAS];
        (void)snprintf(buf, sizeof buf, "each component within +-%g nT", SIM_SCENARIO_MAG_BIAS_MAX_NT);
        why = buf;
    } else if (b->have[SIM_BK_MAG_NOISE] &&
               !(b->mag_noise_nT >= 0.0 && b->mag_noise_nT <= SIM_SCENARIO_MAG_NOISE_MAX_NT)) {
        bad = board_key_names[SIM_BK_MAG_NOISE];
        (void)snprintf(buf, sizeof buf, "must be in [0, %g] nT", SIM_SCENARIO_MAG_NOISE_MAX_NT);
        why = buf;
    } else if (b->have[SIM_BK_GYRO_BIAS] &&
               !within3(b->gyro_bias_rad_s, SIM_SCENARIO_GYRO_BIAS_MAX_RAD_S)) {
        bad = board_key_names[SIM_BK_GYRO_BIAS];
        (void)snprintf(buf, sizeof buf, "each component within +-%g rad/s",
                       SIM_SCENARIO_GYRO_BIAS_MAX_RAD_S);
        why = buf;
    } else if (b->have[SIM_BK_GYRO_ARW] &&
               !(b->gyro_arw_rad_sqrt_s >= 0.0 && b->gyro_arw_rad_sqrt_s <= SIM_SCENARIO_GYRO_ARW_MAX)) {
        bad = board_key_names[SIM_BK_GYRO_ARW];
        (void)snprintf(buf, sizeof buf, "must be in [0, %g] rad/sqrt(s)", SIM_SCENARIO_GYRO_ARW_MAX);
        why = buf;
    } else if (b->have[SIM_BK_MTQ_SCALE] &&
               !(within3(b->mtq_scale, SIM_SCENARIO_MTQ_SCALE_MAX) &&
                 fabs(b->mtq_scale[0]) < SIM_SCENARIO_MTQ_SCALE_MAX &&
                 fabs(b->mtq_scale[1]) < SIM_SCENARIO_MTQ_SCALE_MAX &&
                 fabs(b->mtq_scale[2]) < SIM_SCENARIO_MTQ_SCALE_MAX)) {
        bad = board_key_names[SIM_BK_MTQ_SCALE];
        (void)snprintf(buf, sizeof buf, "each component in (-%g, %g)", SIM_SCENARIO_MTQ_SCALE_MAX,
                       SIM_SCENARIO_MTQ_SCALE_MAX);
        why = buf;
    }
    for (int k = 0; k < SIM_SCENARIO_CSS_N && bad == NULL; k++) {
        if (b->have[SIM_BK_CSS_SCALE] && !(isfinite(b->css_scale[k]) &&
                                           fabs(b->css_scale[k]) < SIM_SCENARIO_CSS_SCALE_MAX)) {
            bad = board_key_names[SIM_BK_CSS_SCALE];
            (void)snprintf(buf, sizeof buf, "each photodiode's in (-%g, %g)",
                           SIM_SCENARIO_CSS_SCALE_MAX, SIM_SCENARIO_CSS_SCALE_MAX);
            why = buf;
        } else if (b->have[SIM_BK_CSS_MISALIGN] &&
                   !(finite3(b->css_misalign_deg[k]) &&
                     norm3(b->css_misalign_deg[k]) <= SIM_SCENARIO_MISALIGN_MAX_DEG)) {
            bad = board_key_names[SIM_BK_CSS_MISALIGN];
            (void)snprintf(buf, sizeof buf, "each photodiode's rotation vector of at most %g deg",
                           SIM_SCENARIO_MISALIGN_MAX_DEG);
            why = buf;
        }
    }
    const sim_board_key_t rot[3] = {SIM_BK_MAG_MISALIGN, SIM_BK_GYRO_MISALIGN, SIM_BK_MTQ_MISALIGN};
    const double *const rv[3] = {b->mag_misalign_deg, b->gyro_misalign_deg, b->mtq_misalign_deg};
    for (int j = 0; j < 3 && bad == NULL; j++) {
        if (b->have[rot[j]] && !(finite3(rv[j]) && norm3(rv[j]) <= SIM_SCENARIO_MISALIGN_MAX_DEG)) {
            bad = board_key_names[rot[j]];
            (void)snprintf(buf, sizeof buf, "rotation vector of at most %g deg",
                           SIM_SCENARIO_MISALIGN_MAX_DEG);
            why = buf;
        }
    }
    if (bad != NULL) {
        errf(err, len, "%s: %s", bad, why);
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

static bool unit_q(const double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return isfinite(n) && fabs(n - 1.0) <= 1e-6;
}

adcs_status_t sim_scenario_validate(const sim_scenario_t *sc, char *err, size_t len)
{
    if (sc == NULL) {
        return ADCS_E_NULL;
    }
    if (sc->duration_us < 1 || sc->duration_us > SIM_SCENARIO_DURATION_MAX_US) {
        errf(err, len, "duration_s: %.6f s is outside [0.000001, %lld] s",
             (double)sc->duration_us * 1e-6, SIM_SCENARIO_DURATION_MAX_US / SIM_US_PER_S);
        return ADCS_E_PARAM;
    }
    if (sc->step_us < SIM_SCENARIO_STEP_MIN_US || sc->step_us > SIM_SCENARIO_STEP_MAX_US) {
        errf(err, len, "step_s: %.6f s is outside [%.3f, %lld] s", (double)sc->step_us * 1e-6,
             (double)SIM_SCENARIO_STEP_MIN_US * 1e-6, SIM_SCENARIO_STEP_MAX_US / SIM_US_PER_S);
        return ADCS_E_PARAM;
    }
    if (sc->output_period_us < SIM_SCENARIO_PERIOD_MIN_US ||
        sc->output_period_us > SIM_SCENARIO_PERIOD_MAX_US) {
        errf(err, len, "output_period_s: %.6f s is outside [%.3f, %lld] s",
             (double)sc->output_period_us * 1e-6, (double)SIM_SCENARIO_PERIOD_MIN_US * 1e-6,
             SIM_SCENARIO_PERIOD_MAX_US / SIM_US_PER_S);
        return ADCS_E_PARAM;
    }
    if (sc->control_period_us < SIM_SCENARIO_PERIOD_MIN_US ||
        sc->control_period_us > SIM_SCENARIO_PERIOD_MAX_US) {
        errf(err, len, "control_period_s: %.6f s is outside [%.3f, %lld] s",
             (double)sc->control_period_us * 1e-6, (double)SIM_SCENARIO_PERIOD_MIN_US * 1e-6,
             SIM_SCENARIO_PERIOD_MAX_US / SIM_US_PER_S);
        return ADCS_E_PARAM;
    }
    {
        /* The plant ends a step at every control period too. */
        const int64_t h_us =
            sc->step_us < sc->control_period_us ? sc->step_us : sc->control_period_us;
        const int64_t steps = sc->duration_us / h_us;
        if (steps > SIM_SCENARIO_STEPS_MAX) {
            errf(err, len, "%s: %lld dynamics steps (duration_s / %s) is more than the limit "
                 "of %lld", sc->step_us <= sc->control_period_us ? "step_s" : "control_period_s",
                 (long long)steps,
                 sc->step_us <= sc->control_period_us ? "step_s" : "control_period_s",
                 SIM_SCENARIO_STEPS_MAX);
            return ADCS_E_PARAM;
        }
        const int64_t rows = sc->duration_us / sc->output_period_us + 1;
        if (rows > SIM_SCENARIO_OUTPUT_MAX_BYTES / SIM_SCENARIO_ROW_BYTES) {
            errf(err, len, "output_period_s: %lld telemetry rows of up to %lld bytes (duration_s "
                 "/ output_period_s + 1) is more than the limit of %lld bytes", (long long)rows,
                 SIM_SCENARIO_ROW_BYTES, SIM_SCENARIO_OUTPUT_MAX_BYTES);
            return ADCS_E_PARAM;
        }
    }
    if (sc->output_path[0] == '\0') {
        errf(err, len, "output: empty path");
        return ADCS_E_PARAM;
    }
    const double *in = sc->inertia_p_kgm2;
    if (!finite3(in) || !(in[0] > 0.0) || !(in[1] > 0.0) || !(in[2] > 0.0)) {
        errf(err, len, "inertia_p_kgm2: principal moments must be positive");
        return ADCS_E_PARAM;
    }
    if (in[0] > SIM_SCENARIO_INERTIA_MAX_KGM2 || in[1] > SIM_SCENARIO_INERTIA_MAX_KGM2 ||
        in[2] > SIM_SCENARIO_INERTIA_MAX_KGM2) {
        errf(err, len, "inertia_p_kgm2: principal moments must be at most %g kg m^2",
             SIM_SCENARIO_INERTIA_MAX_KGM2);
        return ADCS_E_PARAM;
    }
    for (int k = 0; k < 3; k++) {
        /* A real mass distribution has I_k <= I_(k+1) + I_(k+2) (equality: a flat body). */
        double other = in[(k + 1) % 3] + in[(k + 2) % 3];
        if (in[k] > other * (1.0 + 1e-12)) {
            errf(err, len,
                 "inertia_p_kgm2: violates the triangle inequality (I%c = %g > %g = sum of the "
                 "other two)", "xyz"[k], in[k], other);
            return ADCS_E_PARAM;
        }
    }
    if (!unit_q(sc->q_bp)) {
        errf(err, len, "q_bp: not a unit quaternion");
        return ADCS_E_PARAM;
    }
    if (sc->orbit_form == SIM_ORBIT_KEPLER) {
        const sim_kepler_t *k = &sc->kepler;
        if (!isfinite(k->i_rad) || !isfinite(k->raan_rad) || !isfinite(k->argp_rad) ||
            !isfinite(k->nu_rad)) {
            errf(err, len, "orbit_i_deg: angles must be finite");
            return ADCS_E_PARAM;
        }
        if (k->i_rad < 0.0 || k->i_rad > M_PI) {
            errf(err, len, "orbit_i_deg: inclination must be in [0, 180] deg");
            return ADCS_E_PARAM;
        }
        const double angles[3] = {k->raan_rad, k->argp_rad, k->nu_rad};
        const char *const angle_keys[3] = {"orbit_raan_deg", "orbit_argp_deg", "orbit_nu_deg"};
        for (int j = 0; j < 3; j++) {
            if (fabs(angles[j]) > 2.0 * M_PI * (1.0 + 1e-12)) {
                errf(err, len, "%s: must be in [-360, 360] deg", angle_keys[j]);
                return ADCS_E_PARAM;
            }
        }
        if (!(k->a_m <= SIM_SCENARIO_RADIUS_MAX_M)) {
            errf(err, len, "orbit_a_m: must be at most %g m", SIM_SCENARIO_RADIUS_MAX_M);
            return ADCS_E_PARAM;
        }
        adcs_status_t st = check_orbit(k->a_m, k->e, err, len, "orbit_a_m", "orbit_e");
        if (st != ADCS_OK) {
            return st;
        }
    } else if (sc->orbit_form == SIM_ORBIT_STATE) {
        if (!finite3(sc->r0_i_m) || !finite3(sc->v0_i_m_s)) {
            errf(err, len, "orbit_r_i_m: state must be finite");
            return ADCS_E_PARAM;
        }
        if (!(norm3(sc->r0_i_m) <= SIM_SCENARIO_RADIUS_MAX_M)) {
            errf(err, len, "orbit_r_i_m: |r| must be at most %g m", SIM_SCENARIO_RADIUS_MAX_M);
            return ADCS_E_PARAM;
        }
        sim_kepler_t k;
        if (sim_kepler_from_state(&k, SIM_MU_EARTH_M3_S2, sc->r0_i_m, sc->v0_i_m_s) !=
            ADCS_OK) {
            errf(err, len, "orbit_v_i_m_s: the state is not a closed orbit (e >= 1)");
            return ADCS_E_PARAM;
        }
        adcs_status_t st = check_orbit(k.a_m, k.e, err, len, "orbit_r_i_m", "orbit_v_i_m_s");
        if (st != ADCS_OK) {
            return st;
        }
    } else {
        errf(err, len, "orbit: unknown form");
        return ADCS_E_PARAM;
    }
    if (!unit_q(sc->q_po0)) {
        errf(err, len, "att_q_po: not a unit quaternion");
        return ADCS_E_PARAM;
    }
    if (!finite3(sc->w_po0_p_rad_s)) {
        errf(err, len, "att_w_po_p_rad_s: must be finite");
        return ADCS_E_PARAM;
    }
    const double h_s = (double)sc->step_us * 1e-6;
    {
        const double w = norm3(sc->w_po0_p_rad_s);
        if (!(w <= SIM_SCENARIO_RATE_MAX_RAD_S) || !(w * h_s <= SIM_SCENARIO_TURN_PER_STEP_MAX_RAD)) {
            errf(err, len, "att_w_po_p_rad_s: |w| = %g rad/s is more than the integrator takes "
                 "(at most %g rad/s and %g rad per step: %g rad/s at step_s = %g)", w,
                 SIM_SCENARIO_RATE_MAX_RAD_S, SIM_SCENARIO_TURN_PER_STEP_MAX_RAD,
                 fmin(SIM_SCENARIO_RATE_MAX_RAD_S, SIM_SCENARIO_TURN_PER_STEP_MAX_RAD / h_s), h_s);
            return ADCS_E_PARAM;
        }
    }
    if (!finite3(sc->h_w0_b_Nms)) {
        errf(err, len, "wheel_h_b_Nms: must be finite");
        return ADCS_E_PARAM;
    }
    {
        /* The wheels' momentum turns the body at about |h| / I_min (the gyroscopic term of
         * textbook 6.169). */
        const double i_min = fmin(in[0], fmin(in[1], in[2]));
        const double w = norm3(sc->h_w0_b_Nms) / i_min;
        if (!(w <= SIM_SCENARIO_RATE_MAX_RAD_S) || !(w * h_s <= SIM_SCENARIO_TURN_PER_STEP_MAX_RAD)) {
            errf(err, len, "wheel_h_b_Nms: |h| / I_min = %g rad/s is more than the integrator "
                 "takes (at most %g rad/s and %g rad per step)", w, SIM_SCENARIO_RATE_MAX_RAD_S,
                 SIM_SCENARIO_TURN_PER_STEP_MAX_RAD);
            return ADCS_E_PARAM;
        }
    }
    if (!finite3(sc->coil_dipole_b_Am2) ||
        !(norm3(sc->coil_dipole_b_Am2) <= SIM_SCENARIO_DIPOLE_MAX_AM2)) {
        errf(err, len, "coil_dipole_b_Am2: |m| must be at most %g A m^2",
             SIM_SCENARIO_DIPOLE_MAX_AM2);
        return ADCS_E_PARAM;
    }
    /* A file must carry the parameters when it switches an environment term on (the parser
     * checks that); a scenario built in code may install its own models instead. */
    if (sc->env.present) {
        adcs_status_t st = validate_env(&sc->env, err, len);
        if (st != ADCS_OK) {
            return st;
        }
    }
    {
        adcs_status_t st = validate_boards(&sc->boards, err, len);
        if (st != ADCS_OK) {
            return st;
        }
    }
    if (sc->field == SIM_FIELD_IGRF) {
        if (sc->field_degree < 1 || sc->field_degree > SIM_IGRF_NMAX) {
            errf(err, len, "field_degree: must be 1..%u", SIM_IGRF_NMAX);
            return ADCS_E_PARAM;
        }
        double y0 = sim_time_decimal_year(&sc->epoch, 0);
        double y1 = sim_time_decimal_year(&sc->epoch, sc->duration_us);
        if (y0 < sim_igrf_year_min() || y1 > sim_igrf_year_max()) {
            errf(err, len, "epoch_utc: the run (%.3f-%.3f) leaves IGRF-14's %.1f-%.1f", y0, y1,
                 sim_igrf_year_min(), sim_igrf_year_max());
            return ADCS_E_PARAM;
        }
    } else if (sc->field != SIM_FIELD_DIPOLE) {
        errf(err, len, "field: unknown model");
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Parser. */

typedef enum { K_NUM, K_VEC3, K_VEC4, K_SWITCH, K_TEXT, K_DURATION, K_UINT, K_PLATE, K_VEC6, K_VEC18 } kind_t;

/* When a key belongs in a file: always, with one orbit form, with the IGRF, or when an
 * environment term is on (K_PLATE keys may then repeat, one line per plate); F_OPTIONAL keys
 * (the board keys) may appear once or not at all. */
typedef enum { F_ALWAYS, F_KEPLER, F_STATE, F_IGRF, F_ENV, F_OPTIONAL } when_t;

typedef struct {
    const char *key;
    kind_t kind;
    when_t when;
} key_t_;

/* Order of this table is the order of sim/scenarios/README.md. */
enum {
    KEY_EPOCH, KEY_DURATION, KEY_STEP, KEY_OUT_PERIOD, KEY_CTRL_PERIOD, KEY_SEED, KEY_OUTPUT,
    KEY_INERTIA, KEY_Q_BP,
    KEY_ORBIT, KEY_A, KEY_E, KEY_I, KEY_RAAN, KEY_ARGP, KEY_NU, KEY_R, KEY_V, KEY_J2, KEY_DRAG,
    KEY_Q_PO, KEY_W_PO, KEY_H_W, KEY_COIL, KEY_FIELD, KEY_FIELD_DEGREE,
    KEY_TQ0,
    KEY_F107 = KEY_TQ0 + SIM_TQ_COUNT, KEY_F107A, KEY_KP, KEY_SHADOW, KEY_MRES, KEY_DRAG_CD,
    KEY_DRAG_AREA, KEY_MASS, KEY_PLATE, KEY_CSS_ALBEDO,
    KEY_BK0,
    KEY_COUNT = KEY_BK0 + SIM_BK_COUNT
};

static const key_t_ keys[KEY_COUNT] = {
    [KEY_EPOCH] = {"epoch_utc", K_TEXT, F_ALWAYS},
    [KEY_DURATION] = {"duration_s", K_DURATION, F_ALWAYS},
    [KEY_STEP] = {"step_s", K_DURATION, F_ALWAYS},
    [KEY_OUT_PERIOD] = {"output_period_s", K_DURATION, F_ALWAYS},
    [KEY_CTRL_PERIOD] = {"control_period_s", K_DURATION, F_ALWAYS},
    [KEY_SEED] = {"seed", K_UINT, F_ALWAYS},
    [KEY_OUTPUT] = {"output", K_TEXT, F_ALWAYS},
    [KEY_INERTIA] = {"inertia_p_kgm2", K_VEC3, F_ALWAYS},
    [KEY_Q_BP] = {"q_bp", K_VEC4, F_ALWAYS},
    [KEY_ORBIT] = {"orbit", K_TEXT, F_ALWAYS},
    [KEY_A] = {"orbit_a_m", K_NUM, F_KEPLER},
    [KEY_E] = {"orbit_e", K_NUM, F_KEPLER},
    [KEY_I] = {"orbit_i_deg", K_NUM, F_KEPLER},
    [KEY_RAAN] = {"orbit_raan_deg", K_NUM, F_KEPLER},
    [KEY_ARGP] = {"orbit_argp_deg", K_NUM, F_KEPLER},
    [KEY_NU] = {"orbit_nu_deg", K_NUM, F_KEPLER},
    [KEY_R] = {"orbit_r_i_m", K_VEC3, F_STATE},
    [KEY_V] = {"orbit_v_i_m_s", K_VEC3, F_STATE},
    [KEY_J2] = {"orbit_j2", K_SWITCH, F_ALWAYS},
    [KEY_DRAG] = {"orbit_drag", K_SWITCH, F_ALWAYS},
    [KEY_Q_PO] = {"att_q_po", K_VEC4, F_ALWAYS},
    [KEY_W_PO] = {"att_w_po_p_rad_s", K_VEC3, F_ALWAYS},
    [KEY_H_W] = {"wheel_h_b_Nms", K_VEC3, F_ALWAYS},
    [KEY_COIL] = {"coil_dipole_b_Am2", K_VEC3, F_ALWAYS},
    [KEY_FIELD] = {"field", K_TEXT, F_ALWAYS},
    [KEY_FIELD_DEGREE] = {"field_degree", K_UINT, F_IGRF},
    [KEY_TQ0 + SIM_TQ_GG] = {"torque_gg", K_SWITCH, F_ALWAYS},
    [KEY_TQ0 + SIM_TQ_COIL] = {"torque_coil", K_SWITCH, F_ALWAYS},
    [KEY_TQ0 + SIM_TQ_RESIDUAL] = {"torque_residual", K_SWITCH, F_ALWAYS},
    [KEY_TQ0 + SIM_TQ_AERO] = {"torque_aero", K_SWITCH, F_ALWAYS},
    [KEY_TQ0 + SIM_TQ_SRP] = {"torque_srp", K_SWITCH, F_ALWAYS},
    [KEY_TQ0 + SIM_TQ_JET] = {"torque_jet", K_SWITCH, F_ALWAYS},
    [KEY_F107] = {"env_f107_sfu", K_NUM, F_ENV},
    [KEY_F107A] = {"env_f107a_sfu", K_NUM, F_ENV},
    [KEY_KP] = {"env_kp", K_NUM, F_ENV},
    [KEY_SHADOW] = {"shadow", K_TEXT, F_ENV},
    [KEY_MRES] = {"residual_dipole_b_Am2", K_VEC3, F_ENV},
    [KEY_DRAG_CD] = {"drag_cd", K_NUM, F_ENV},
    [KEY_DRAG_AREA] = {"drag_area_m2", K_NUM, F_ENV},
    [KEY_MASS] = {"mass_kg", K_NUM, F_ENV},
    [KEY_PLATE] = {"plate", K_PLATE, F_ENV},
    [KEY_CSS_ALBEDO] = {"css_albedo", K_TEXT, F_OPTIONAL},
    /* Board keys: optional, each absent one leaves the board's default (sim/board_keys.h). */
    [KEY_BK0 + SIM_BK_MAG_BIAS] = {"mag_bias_nT", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_MAG_MISALIGN] = {"mag_misalign_deg", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_MAG_NOISE] = {"mag_noise_nT", K_NUM, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_GYRO_BIAS] = {"gyro_bias_rad_s", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_GYRO_ARW] = {"gyro_arw_rad_sqrt_s", K_NUM, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_GYRO_MISALIGN] = {"gyro_misalign_deg", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_MTQ_SCALE] = {"mtq_scale", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_MTQ_MISALIGN] = {"mtq_misalign_deg", K_VEC3, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_CSS_SCALE] = {"css_scale", K_VEC6, F_OPTIONAL},
    [KEY_BK0 + SIM_BK_CSS_MISALIGN] = {"css_misalign_deg", K_VEC18, F_OPTIONAL},
};
_Static_assert(sizeof board_key_names / sizeof board_key_names[0] == SIM_BK_COUNT,
               "one name per board key");

/* plate = area nx ny nz cx cy cz cd refl_spec refl_diff */
#define PLATE_NUMS 10

#define VALUE_MAX_ SIM_SCENARIO_PATH_MAX

typedef struct {
    bool seen;
    int line;
    char text[VALUE_MAX_];
    double num[3 * SIM_SCENARIO_CSS_N]; /* K_VEC18 the longest */
    int64_t us;     /* K_DURATION */
    uint64_t u;     /* K_UINT */
} val_t;

static char *trim(char *s)
{
    while (*s != '\0' && isspace((unsigned char)*s)) {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) {
        s[--n] = '\0';
    }
    return s;
}

/* Exactly n numbers of the strict grammar (sim/cli.h) separated by blanks; on failure the
 * message names the key and quotes the first bad number (why is empty when the count is
 * wrong). */
static bool parse_nums(const char *key, const char *s, double *out, int n, char *why,
                       size_t why_len)
{
    const char *c = s;
    int k = 0;
    while (*c != '\0') {
        while (*c == ' ' || *c == '\t') {
            c++;
        }
        if (*c == '\0') {
            break;
        }
        const char *tok = c;
        while (*c != '\0' && *c != ' ' && *c != '\t') {
            c++;
        }
        if (k == n) {
            why[0] = '\0';
            return false;
        }
        char t[VALUE_MAX_];
        const size_t tl = (size_t)(c - tok);
        memcpy(t, tok, tl); /* tl < VALUE_MAX_: the value is shorter */
        t[tl] = '\0';
        if (sim_cli_double(&out[k], key, t, -DBL_MAX, DBL_MAX, why, why_len) != ADCS_OK) {
            return false;
        }
        k++;
    }
    if (k != n) {
        why[0] = '\0';
        return false;
    }
    return true;
}

adcs_status_t sim_scenario_parse(sim_scenario_t *out, const char *text, char *err, size_t len)
{
    if (out == NULL || text == NULL) {
        return ADCS_E_NULL;
    }
    return sim_scenario_parse_buf(out, text, strlen(text), err, len);
}

adcs_status_t sim_scenario_parse_buf(sim_scenario_t *out, const char *text, size_t text_len,
                                     char *err, size_t len)
{
    if (out == NULL || text == NULL) {
        return ADCS_E_NULL;
    }
    static val_t v[KEY_COUNT]; /* large; the parser is not re-entrant */
    static double plate_num[SIM_SCENARIO_MAX_PLATES][PLATE_NUMS];
    unsigned n_plates = 0;
    memset(v, 0, sizeof v);
    char line[SIM_SCENARIO_LINE_MAX + 1];
    const char *p = text;
    const char *const text_end = text + text_len;
    /* A UTF-8 byte-order mark (editors on some systems write one) is not part of the text. */
    if (text_len >= 3u && memcmp(p, "\xEF\xBB\xBF", 3u) == 0) {
        p += 3;
    }
    int lineno = 0;
    while (p < text_end) {
        lineno++;
        const char *nl = memchr(p, '\n', (size_t)(text_end - p));
        const size_t n = nl ? (size_t)(nl - p) : (size_t)(text_end - p);
        if (memchr(p, '\0', n) != NULL) {
            errf(err, len, "line %d: contains a NUL byte", lineno);
            return ADCS_E_PARAM;
        }
        if (n > SIM_SCENARIO_LINE_MAX) {
            errf(err, len, "line %d: longer than %d characters", lineno, SIM_SCENARIO_LINE_MAX);
            return ADCS_E_PARAM;
        }
        memcpy(line, p, n);
        line[n] = '\0';
        p += n + (nl ? 1 : 0);
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *s = trim(line);
        if (*s == '\0') {
            continue;
        }
        char *eq = strchr(s, '=');
        if (eq == NULL) {
            errf(err, len, "line %d: expected `key = value`", lineno);
            return ADCS_E_PARAM;
        }
        *eq = '\0';
        char *key = trim(s), *val = trim(eq + 1);
        int k;
        for (k = 0; k < KEY_COUNT; k++) {
            if (strcmp(key, keys[k].key) == 0) {
                break;
            }
        }
        if (k == KEY_COUNT) {
            errf(err, len, "line %d: %s: unknown key", lineno, key);
            return ADCS_E_PARAM;
        }
        if (v[k].seen && keys[k].kind != K_PLATE) {
            errf(err, len, "line %d: %s: repeated (first on line %d)", lineno, key, v[k].line);
            return ADCS_E_PARAM;
        }
        if (*val == '\0') {
            errf(err, len, "line %d: %s: empty value", lineno, key);
            return ADCS_E_PARAM;
        }
        if (strlen(val) >= VALUE_MAX_) {
            errf(err, len, "line %d: %s: value too long", lineno, key);
            return ADCS_E_PARAM;
        }
        v[k].seen = true;
        v[k].line = lineno;
        (void)snprintf(v[k].text, sizeof v[k].text, "%s", val);
        bool ok = true;
        char why[192] = "";
        switch (keys[k].kind) {
        case K_NUM:
            ok = parse_nums(key, val, v[k].num, 1, why, sizeof why);
            break;
        case K_DURATION: {
            /* The limits of sim/scenario.h, on the text (a huge value is named as such). */
            const int64_t lo = k == KEY_DURATION ? 1
                             : k == KEY_STEP     ? SIM_SCENARIO_STEP_MIN_US
                                                 : SIM_SCENARIO_PERIOD_MIN_US;
            const int64_t hi = k == KEY_DURATION ? SIM_SCENARIO_DURATION_MAX_US
                             : k == KEY_STEP     ? SIM_SCENARIO_STEP_MAX_US
                                                 : SIM_SCENARIO_PERIOD_MAX_US;
            ok = sim_cli_duration_us(&v[k].us, key, val, lo, hi, why, sizeof why) == ADCS_OK;
            break;
        }
        case K_VEC3:
            ok = parse_nums(key, val, v[k].num, 3, why, sizeof why);
            break;
        case K_VEC4:
            ok = parse_nums(key, val, v[k].num, 4, why, sizeof why);
            break;
        case K_VEC6:
            ok = parse_nums(key, val, v[k].num, SIM_SCENARIO_CSS_N, why, sizeof why);
            break;
        case K_VEC18:
            ok = parse_nums(key, val, v[k].num, 3 * SIM_SCENARIO_CSS_N, why, sizeof why);
            break;
        case K_UINT:
            ok = sim_cli_u64(&v[k].u, key, val, 0, UINT64_MAX, why, sizeof why) == ADCS_OK;
            break;
        case K_SWITCH:
            ok = strcmp(val, "on") == 0 || strcmp(val, "off") == 0;
            break;
        case K_TEXT:
            break;
        case K_PLATE:
            if (n_plates >= SIM_SCENARIO_MAX_PLATES) {
                errf(err, len, "line %d: %s: more than %d plates", lineno, key,
                     SIM_SCENARIO_MAX_PLATES);
                return ADCS_E_PARAM;
            }
            ok = parse_nums(key, val, plate_num[n_plates], PLATE_NUMS, why, sizeof why);
            n_plates += ok ? 1u : 0u;
            break;
        }
        if (!ok && why[0] != '\0') {
            errf(err, len, "line %d: %s", lineno, why);
            return ADCS_E_PARAM;
        }
        if (!ok) {
            static const char *const want[] = {
                [K_NUM] = "one number", [K_VEC3] = "three numbers", [K_VEC4] = "four numbers",
                [K_SWITCH] = "on or off", [K_TEXT] = "text", [K_DURATION] = "seconds",
                [K_UINT] = "a non-negative integer",
                [K_PLATE] = "ten numbers: area nx ny nz cx cy cz cd refl_spec refl_diff",
                [K_VEC6] = "six numbers, one per photodiode",
                [K_VEC18] = "18 numbers, a rotation vector per photodiode"};
            errf(err, len, "line %d: %s: expected %s, got `%s`", lineno, key, want[keys[k].kind],
                 val);
            return ADCS_E_PARAM;
        }
    }

    /* The orbit form decides which orbit keys belong. */
    when_t form;
    if (!v[KEY_ORBIT].seen) {
        errf(err, len, "orbit: missing key");
        return ADCS_E_PARAM;
    }
    if (strcmp(v[KEY_ORBIT].text, "kepler") == 0) {
        form = F_KEPLER;
    } else if (strcmp(v[KEY_ORBIT].text, "state") == 0) {
        form = F_STATE;
    } else {
        errf(err, len, "line %d: orbit: expected kepler or state, got `%s`", v[KEY_ORBIT].line,
             v[KEY_ORBIT].text);
        return ADCS_E_PARAM;
    }
    bool igrf = v[KEY_FIELD].seen && strcmp(v[KEY_FIELD].text, "igrf") == 0;
    /* The environment block belongs exactly when one of its terms is switched on. */
    bool env = false;
    const int env_switches[4] = {KEY_DRAG, KEY_TQ0 + SIM_TQ_RESIDUAL, KEY_TQ0 + SIM_TQ_AERO,
                                 KEY_TQ0 + SIM_TQ_SRP};
    for (int j = 0; j < 4; j++) {
        env = env || (v[env_switches[j]].seen && strcmp(v[env_switches[j]].text, "on") == 0);
    }
    for (int k = 0; k < KEY_COUNT; k++) {
        if (keys[k].when == F_OPTIONAL) {
            continue;
        }
        bool wanted = keys[k].when == F_ALWAYS || keys[k].when == form ||
                      (keys[k].when == F_IGRF && igrf) || (keys[k].when == F_ENV && env);
        if (wanted && !v[k].seen) {
            errf(err, len, "%s: missing key", keys[k].key);
            return ADCS_E_PARAM;
        }
        if (!wanted && v[k].seen) {
            if (keys[k].when == F_ENV) {
                errf(err, len, "line %d: %s: environment parameter, but orbit_drag, "
                     "torque_residual, torque_aero and torque_srp are all off", v[k].line,
                     keys[k].key);
            } else {
                errf(err, len, "line %d: %s: not allowed with orbit = %s, field = %s",
                     v[k].line, keys[k].key, v[KEY_ORBIT].text,
                     v[KEY_FIELD].seen ? v[KEY_FIELD].text : "?");
            }
            return ADCS_E_PARAM;
        }
    }

    sim_scenario_t sc;
    memset(&sc, 0, sizeof sc);
    if (sim_epoch_parse(&sc.epoch, v[KEY_EPOCH].text) != ADCS_OK) {
        errf(err, len, "line %d: epoch_utc: expected YYYY-MM-DDTHH:MM:SS[.s][Z] UTC, got `%s`",
             v[KEY_EPOCH].line, v[KEY_EPOCH].text);
        return ADCS_E_PARAM;
    }
    const int dur_keys[4] = {KEY_DURATION, KEY_STEP, KEY_OUT_PERIOD, KEY_CTRL_PERIOD};
    int64_t *dur_out[4] = {&sc.duration_us, &sc.step_us, &sc.output_period_us,
                           &sc.control_period_us};
    for (int j = 0; j < 4; j++) {
        *dur_out[j] = v[dur_keys[j]].us;
    }
    sc.seed = v[KEY_SEED].u;
    (void)snprintf(sc.output_path, sizeof sc.output_path, "%s", v[KEY_OUTPUT].text);
    memcpy(sc.inertia_p_kgm2, v[KEY_INERTIA].num, sizeof sc.inertia_p_kgm2);
    memcpy(sc.q_bp, v[KEY_Q_BP].num, sizeof sc.q_bp);
    const double d2r = M_PI / 180.0;
    if (form == F_KEPLER) {
        sc.orbit_form = SIM_ORBIT_KEPLER;
        sc.kepler.a_m = v[KEY_A].num[0];
        sc.kepler.e = v[KEY_E].num[0];
        sc.kepler.i_rad = v[KEY_I].num[0] * d2r;
        sc.kepler.raan_rad = v[KEY_RAAN].num[0] * d2r;
        sc.kepler.argp_rad = v[KEY_ARGP].num[0] * d2r;
        sc.kepler.nu_rad = v[KEY_NU].num[0] * d2r;
    } else {
        sc.orbit_form = SIM_ORBIT_STATE;
        memcpy(sc.r0_i_m, v[KEY_R].num, sizeof sc.r0_i_m);
        memcpy(sc.v0_i_m_s, v[KEY_V].num, sizeof sc.v0_i_m_s);
    }
    sc.j2 = strcmp(v[KEY_J2].text, "on") == 0;
    sc.drag = strcmp(v[KEY_DRAG].text, "on") == 0;
    memcpy(sc.q_po0, v[KEY_Q_PO].num, sizeof sc.q_po0);
    memcpy(sc.w_po0_p_rad_s, v[KEY_W_PO].num, sizeof sc.w_po0_p_rad_s);
    memcpy(sc.h_w0_b_Nms, v[KEY_H_W].num, sizeof sc.h_w0_b_Nms);
    memcpy(sc.coil_dipole_b_Am2, v[KEY_COIL].num, sizeof sc.coil_dipole_b_Am2);
    if (strcmp(v[KEY_FIELD].text, "dipole") == 0) {
        sc.field = SIM_FIELD_DIPOLE;
    } else if (igrf) {
        sc.field = SIM_FIELD_IGRF;
        sc.field_degree = v[KEY_FIELD_DEGREE].u > 1000u ? 1000u : (unsigned)v[KEY_FIELD_DEGREE].u;
    } else {
        errf(err, len, "line %d: field: expected igrf or dipole, got `%s`", v[KEY_FIELD].line,
             v[KEY_FIELD].text);
        return ADCS_E_PARAM;
    }
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        sc.torque_on[s] = strcmp(v[KEY_TQ0 + s].text, "on") == 0;
    }
    if (env) {
        sim_env_params_t *e = &sc.env;
        e->present = true;
        e->f107_sfu = v[KEY_F107].num[0];
        e->f107a_sfu = v[KEY_F107A].num[0];
        e->kp = v[KEY_KP].num[0];
        const char *sh = v[KEY_SHADOW].text;
        if (strcmp(sh, "none") == 0) {
            e->shadow = SIM_SHADOW_NONE;
        } else if (strcmp(sh, "cylindrical") == 0) {
            e->shadow = SIM_SHADOW_CYLINDRICAL;
        } else if (strcmp(sh, "conical") == 0) {
            e->shadow = SIM_SHADOW_CONICAL;
        } else {
            errf(err, len, "line %d: shadow: expected none, cylindrical or conical, got `%s`",
                 v[KEY_SHADOW].line, sh);
            return ADCS_E_PARAM;
        }
        memcpy(e->m_res_b_Am2, v[KEY_MRES].num, sizeof e->m_res_b_Am2);
        e->drag_cd = v[KEY_DRAG_CD].num[0];
        e->drag_area_m2 = v[KEY_DRAG_AREA].num[0];
        e->mass_kg = v[KEY_MASS].num[0];
        e->n_plates = n_plates;
        for (unsigned i = 0; i < n_plates; i++) {
            const double *q = plate_num[i];
            sim_plate_t *pl = &e->plates[i];
            pl->area_m2 = q[0];
            sim_v3_set(pl->n_b, q[1], q[2], q[3]);
            sim_v3_set(pl->cp_b_m, q[4], q[5], q[6]);
            pl->cd = q[7];
            pl->refl_spec = q[8];
            pl->refl_diff = q[9];
        }
    }

    if (v[KEY_CSS_ALBEDO].seen) {
        const char *a = v[KEY_CSS_ALBEDO].text;
        if (strcmp(a, "off") == 0) {
            sc.css_albedo = SIM_CSS_ALBEDO_OFF;
        } else if (strcmp(a, "uniform") == 0) {
            sc.css_albedo = SIM_CSS_ALBEDO_UNIFORM;
        } else if (strcmp(a, "ceres") == 0) {
            sc.css_albedo = SIM_CSS_ALBEDO_CERES;
        } else {
            errf(err, len, "line %d: css_albedo: expected off, uniform or ceres, got `%s`",
                 v[KEY_CSS_ALBEDO].line, a);
            return ADCS_E_PARAM;
        }
    }

    {
        sim_board_keys_t *b = &sc.boards;
        double *const vec3_out[SIM_BK_COUNT] = {
            [SIM_BK_MAG_BIAS] = b->mag_bias_nT, [SIM_BK_MAG_MISALIGN] = b->mag_misalign_deg,
            [SIM_BK_GYRO_BIAS] = b->gyro_bias_rad_s, [SIM_BK_GYRO_MISALIGN] = b->gyro_misalign_deg,
            [SIM_BK_MTQ_SCALE] = b->mtq_scale, [SIM_BK_MTQ_MISALIGN] = b->mtq_misalign_deg,
        };
        for (int j = 0; j < SIM_BK_COUNT; j++) {
            const val_t *bv = &v[KEY_BK0 + j];
            b->have[j] = bv->seen;
            if (bv->seen && vec3_out[j] != NULL) {
                memcpy(vec3_out[j], bv->num, 3 * sizeof(double));
            }
        }
        memcpy(b->css_scale, v[KEY_BK0 + SIM_BK_CSS_SCALE].num, sizeof b->css_scale);
        memcpy(b->css_misalign_deg, v[KEY_BK0 + SIM_BK_CSS_MISALIGN].num, sizeof b->css_misalign_deg);
        b->mag_noise_nT = v[KEY_BK0 + SIM_BK_MAG_NOISE].num[0];
        b->gyro_arw_rad_sqrt_s = v[KEY_BK0 + SIM_BK_GYRO_ARW].num[0];
    }

    char verr[192];
    if (sim_scenario_validate(&sc, verr, sizeof verr) != ADCS_OK) {
        /* Name the line of the key the message starts with. */
        int kline = 0;
        for (int k = 0; k < KEY_COUNT; k++) {
            size_t kl = strlen(keys[k].key);
            if (strncmp(verr, keys[k].key, kl) == 0 && verr[kl] == ':') {
                kline = v[k].line;
            }
        }
        errf(err, len, "line %d: %s", kline, verr);
        return ADCS_E_PARAM;
    }
    *out = sc;
    return ADCS_OK;
}

adcs_status_t sim_scenario_load(sim_scenario_t *sc, const char *path, char *err, size_t len)
{
    if (sc == NULL || path == NULL) {
        return ADCS_E_NULL;
    }
    static char buf[65536];
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        errf(err, len, "%s: cannot open: %s", path, strerror(errno));
        return ADCS_E_IO;
    }
    struct stat stt;
    if (fstat(fileno(f), &stt) == 0 && S_ISDIR(stt.st_mode)) {
        (void)fclose(f);
        errf(err, len, "%s: is a directory, not a scenario file", path);
        return ADCS_E_IO;
    }
    errno = 0;
    const size_t n = fread(buf, 1, sizeof buf, f);
    const int read_errno = errno;
    const bool bad = ferror(f) != 0;
    (void)fclose(f);
    if (bad) {
        errf(err, len, "%s: read error: %s", path,
             read_errno != 0 ? strerror(read_errno) : "unknown");
        return ADCS_E_IO;
    }
    if (n == sizeof buf) {
        errf(err, len, "%s: larger than %zu bytes", path, sizeof buf - 1);
        return ADCS_E_PARAM;
    }
    return sim_scenario_parse_buf(sc, buf, n, err, len);
}
