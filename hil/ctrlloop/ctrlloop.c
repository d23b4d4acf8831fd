/*
 * Flight control laws closed around the plant in one process (see hil/ctrlloop.h: the
 * magnetometer and attitude board are STAND-INS until the SIL runner with emulated boards
 * exists).
 */
#include "hil/ctrlloop.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "adcs/mode.h"
#include "adcs/pointing.h"
#include "adcs/qformat.h"
#include "sim/plant.h"
#include "sim/scenario.h"

#define DEG (M_PI / 180.0)

static const double inertia_1u[3] = {0.00222, 0.00225, 0.00218};
static const double inertia_3u[3] = {0.0415, 0.0425, 0.0068};

static const double *preset_inertia(ctrlloop_preset_t p)
{
    return (p == CTRLLOOP_1U) ? inertia_1u : inertia_3u;
}

/* ---- deterministic noise: splitmix64 + Box-Muller ---------------------------------------- */

typedef struct {
    uint64_t s;
    bool have;
    double spare;
} rng_t;

static uint64_t splitmix(rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double urand(rng_t *r)
{
    return ((double)(splitmix(r) >> 11) + 0.5) / 9007199254740992.0; /* (0, 1) */
}

static double gauss(rng_t *r)
{
    if (r->have) {
        r->have = false;
        return r->spare;
    }
    double u1 = urand(r), u2 = urand(r);
    double m = sqrt(-2.0 * log(u1));
    r->spare = m * sin(2.0 * M_PI * u2);
    r->have = true;
    return m * cos(2.0 * M_PI * u2);
}

static int32_t qfx(double x, unsigned frac)
{
    double v = nearbyint(x * (double)((int64_t)1 << frac));
    if (v > 2147483647.0) {
        return INT32_MAX;
    }
    if (v < -2147483648.0) {
        return INT32_MIN;
    }
    return (int32_t)v;
}

static double dfx(int64_t v, unsigned frac)
{
    return (double)v / (double)((int64_t)1 << frac);
}

static vec3_fl_t fl3(const double v[3])
{
    return (vec3_fl_t){(float)v[0], (float)v[1], (float)v[2]};
}

static vec3_fx_t fx3(const double v[3], unsigned frac)
{
    return (vec3_fx_t){qfx(v[0], frac), qfx(v[1], frac), qfx(v[2], frac)};
}

static void from_fl3(double r[3], const vec3_fl_t *v, double scale)
{
    r[0] = v->x * scale;
    r[1] = v->y * scale;
    r[2] = v->z * scale;
}

static void from_fx3(double r[3], const vec3_fx_t *v, unsigned frac)
{
    r[0] = dfx(v->x, frac);
    r[1] = dfx(v->y, frac);
    r[2] = dfx(v->z, frac);
}

static quat_fl_t flq(const double q[4])
{
    return (quat_fl_t){(float)q[0], (float)q[1], (float)q[2], (float)q[3]};
}

static quat_fx_t fxq(const double q[4])
{
    return (quat_fx_t){qfx(q[0], FX_QUAT_FRAC), qfx(q[1], FX_QUAT_FRAC), qfx(q[2], FX_QUAT_FRAC),
                       qfx(q[3], FX_QUAT_FRAC)};
}

/* ---- plant set-up --------------------------------------------------------------------- */

static adcs_status_t plant_setup(sim_plant_t *pl, ctrlloop_preset_t preset, double duration_s,
                                 double dyn_step_s, bool circular_no_j2)
{
    sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    memcpy(sc.inertia_p_kgm2, preset_inertia(preset), sizeof sc.inertia_p_kgm2);
    sc.duration_us = (int64_t)(duration_s * 1e6) + 1000000;
    sc.step_us = (int64_t)(dyn_step_s * 1e6);
    sc.control_period_us = 1000000;
    /* 500 km sun-synchronous: the defaults' 97.4 deg at 500 km; J2 on for detumbling. */
    if (circular_no_j2) {
        sc.j2 = false;
        sc.kepler.e = 0.0;
    }
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        sc.torque_on[s] = (s == SIM_TQ_GG || s == SIM_TQ_COIL);
    }
    if (sim_scenario_validate(&sc, NULL, 0) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    return sim_plant_init(pl, &sc);
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Stand-in magnetometer: truth B in the body frame [nT] plus noise. */
static void mag_sample(const sim_truth_t *t, double noise_nT, rng_t *r, double b_nT[3])
{
    for (int i = 0; i < 3; i++) {
        b_nT[i] = t->b_b_T[i] * 1e9 + noise_nT * gauss(r);
    }
}

/* One control period from the current time t0 (a multiple of the period): sample, law via
 * the callback, actuation windows. */
typedef adcs_status_t (*law_fn_t)(void *ctx, const sim_truth_t *t, const double b_nT[3],
                                  int64_t t_us, double m_Am2[3]);

static adcs_status_t one_period(sim_plant_t *pl, const ctrl_sched_t *s, double noise_nT,
                                rng_t *r, law_fn_t law, void *ctx, adcs_status_t *law_st)
{
    static const double zero[3] = {0, 0, 0};
    int64_t t0 = sim_plant_time_us(pl);
    adcs_status_t st = sim_plant_set_coil_dipole(pl, zero);
    if (st != ADCS_OK) {
        return st;
    }
    int64_t t_sample = t0 + s->settle_us + s->sample_us / 2u;
    if ((st = sim_plant_step_to(pl, t_sample)) != ADCS_OK) {
        return st;
    }
    sim_truth_t tr;
    if ((st = sim_plant_truth(pl, &tr)) != ADCS_OK) {
        return st;
    }
    double b[3], m[3];
    mag_sample(&tr, noise_nT, r, b);
    *law_st = law(ctx, &tr, b, t_sample, m);
    if ((st = sim_plant_step_to(pl, t0 + s->act_start_us)) != ADCS_OK) {
        return st;
    }
    if ((st = sim_plant_set_coil_dipole(pl, m)) != ADCS_OK) {
        return st;
    }
    if ((st = sim_plant_step_to(pl, t0 + s->act_start_us + s->act_len_us)) != ADCS_OK) {
        return st;
    }
    if ((st = sim_plant_set_coil_dipole(pl, zero)) != ADCS_OK) {
        return st;
    }
    return sim_plant_step_to(pl, t0 + s->period_us);
}

/* ---- detumbling ----------------------------------------------------------------------- */

void ctrlloop_detumble_defaults(ctrlloop_detumble_cfg_t *c, ctrlloop_preset_t preset)
{
    memset(c, 0, sizeof *c);
    c->preset = preset;
    c->num = CTRLLOOP_FLOAT;
    c->law = BDOT_LAW_DERIV;
    c->sat = CTRL_SAT_SCALE;
    c->gain_scale = 1.0;
    c->tau_s = 0.0;
    c->sched = ctrl_sched_default;
    c->m_max_Am2 = 0.2;
    c->noise_nT = 20.0;
    c->seed = 1;
    c->axis = 0;
    c->w0_deg_s = 10.0;
    c->duration_s = 0.5 * 5677.0;
    c->dyn_step_s = 0.5;
    c->thresh_deg_s = (preset == CTRLLOOP_1U) ? 1.0 : 0.5;
}

typedef struct {
    const ctrlloop_detumble_cfg_t *c;
    bdot_float_params_t pf;
    bdot_fixed_params_t px;
    bdot_float_state_t sf;
    bdot_fixed_state_t sx;
    uint32_t saturated, errors;
} detumble_ctx_t;

static adcs_status_t detumble_law(void *vctx, const sim_truth_t *t, const double b_nT[3],
                                  int64_t t_us, double m_Am2[3])
{
    detumble_ctx_t *x = vctx;
    adcs_status_t st;
    if (x->c->num == CTRLLOOP_FLOAT) {
        vec3_fl_t b = fl3(b_nT), w = fl3(t->w_pi_p_rad_s), m;
        st = bdot_float_step(&x->sf, &x->pf, &b, t_us, &w, &m);
        from_fl3(m_Am2, &m, 1.0);
    } else {
        vec3_fx_t b = fx3(b_nT, FX_FIELD_FRAC), w = fx3(t->w_pi_p_rad_s, FX_RATE_FRAC), m;
        st = bdot_fixed_step(&x->sx, &x->px, &b, t_us, &w, &m);
        from_fx3(m_Am2, &m, FX_DIPOLE_FRAC);
    }
    if (st == ADCS_E_SATURATED) {
        x->saturated++;
    } else if (st != ADCS_OK && st != ADCS_E_STALE) {
        x->errors++;
    }
    return st;
}

adcs_status_t ctrlloop_detumble(const ctrlloop_detumble_cfg_t *c, ctrlloop_detumble_result_t *r)
{
    if (c == NULL || r == NULL) {
        return ADCS_E_NULL;
    }
    memset(r, 0, sizeof *r);
    if (ctrl_sched_validate(&c->sched) != ADCS_OK || c->axis < 0 || c->axis > 2) {
        return ADCS_E_PARAM;
    }
    static sim_plant_t pl; /* large; one loop at a time */
    adcs_status_t st = plant_setup(&pl, c->preset, c->duration_s, c->dyn_step_s, false);
    if (st != ADCS_OK) {
        return st;
    }
    sim_truth_t tr;
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }
    double w0[3] = {0, 0, 0};
    w0[c->axis] = c->w0_deg_s * DEG;
    if ((st = sim_plant_set_attitude(&pl, tr.q_pi, w0)) != ADCS_OK) {
        return st;
    }
    r->orbit_period_s = 2.0 * M_PI / tr.w_o_rad_s;

    /* Gain of Avanzini & Giulietti: n the orbit rate, xi_m taken as the orbit inclination
     * folded into [0, 90] deg (82.6 deg for 97.4): the geomagnetic inclination of a polar orbit
     * swings by +- the dipole tilt over a day around it, and sin is flat there (0.95..1). */
    const double *in = preset_inertia(c->preset);
    double jmin = fmin(in[0], fmin(in[1], in[2]));
    float kf;
    if ((st = bdot_float_gain_ag((float)tr.w_o_rad_s, (float)((180.0 - 97.4) * DEG), (float)jmin, &kf)) != ADCS_OK) {
        return st;
    }
    r->k_ag_Nms = kf;
    double k = c->gain_scale * (double)kf;

    detumble_ctx_t x;
    memset(&x, 0, sizeof x);
    x.c = c;
    x.pf = (bdot_float_params_t){
        .law = c->law, .sat = c->sat, .k_Nms = (float)k, .tau_s = (float)c->tau_s,
        .m_max_Am2 = {(float)c->m_max_Am2, (float)c->m_max_Am2, (float)c->m_max_Am2},
        .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f, .dt_max_us = 3u * c->sched.period_us,
    };
    x.px = (bdot_fixed_params_t){
        .law = c->law, .sat = c->sat, .k_nNms = (uint32_t)llround(k * 1e9),
        .tau_us = (uint32_t)llround(c->tau_s * 1e6), .b_min_nT = 1000, .deadband_nT_s = 0,
        .dt_max_us = 3u * c->sched.period_us,
    };
    int32_t lim = qfx(c->m_max_Am2, FX_DIPOLE_FRAC);
    x.px.m_max_Am2 = (vec3_fx_t){lim, lim, lim};
    if (bdot_float_params_validate(&x.pf) != ADCS_OK || bdot_fixed_params_validate(&x.px) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    bdot_float_init(&x.sf);
    bdot_fixed_init(&x.sx);

    rng_t rng = {.s = c->seed, .have = false, .spare = 0.0};
    uint32_t n = (uint32_t)(c->duration_s * 1e6 / c->sched.period_us);
    double t_below = 0.0;
    bool below = false;
    for (uint32_t k_step = 0; k_step < n; k_step++) {
        adcs_status_t law_st;
        if ((st = one_period(&pl, &c->sched, c->noise_nT, &rng, detumble_law, &x, &law_st)) != ADCS_OK) {
            return st;
        }
        if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
            return st;
        }
        double w = norm3(tr.w_pi_p_rad_s) / DEG;
        if (w < c->thresh_deg_s) {
            if (!below) {
                below = true;
                t_below = (double)tr.t_us * 1e-6;
            }
        } else {
            below = false;
        }
        r->w_end_deg_s = w;
    }
    r->t_below_s = below ? t_below : -1.0;
    r->steps = n;
    r->saturated_steps = x.saturated;
    r->law_errors = x.errors;
    return ADCS_OK;
}

/* ---- energy-based pointing -------------------------------------------------------------- */

void ctrlloop_pointing_defaults(ctrlloop_pointing_cfg_t *c, ctrlloop_preset_t preset)
{
    memset(c, 0, sizeof *c);
    c->preset = preset;
    c->num = CTRLLOOP_FLOAT;
    /* adcs-ctrl-sweep pointgain: 3U settles best near 5e-5 (higher gains lock the body to the
     * field and stall the descent of H); the 1U cube, scaled by its inertia. */
    c->k_Am2_per_radsnT = (preset == CTRLLOOP_1U) ? 3e-6 : 5e-5;
    c->m_max_Am2 = 0.2;
    c->sched = ctrl_sched_default;
    c->noise_nT = 0.0;
    c->seed = 1;
    c->w0_po_rad_s = 3e-3;
    c->duration_s = 2.0 * 5677.0;
    c->dyn_step_s = 1.0;
}

typedef struct {
    const ctrlloop_pointing_cfg_t *c;
    pointing_float_params_t pf;
    pointing_fixed_params_t px;
} pointing_ctx_t;

static adcs_status_t pointing_law(void *vctx, const sim_truth_t *t, const double b_nT[3],
                                  int64_t t_us, double m_Am2[3])
{
    (void)t_us;
    pointing_ctx_t *x = vctx;
    adcs_status_t st;
    if (x->c->num == CTRLLOOP_FLOAT) {
        vec3_fl_t w = fl3(t->w_pi_p_rad_s), b = fl3(b_nT), m;
        quat_fl_t q = flq(t->q_po);
        st = pointing_float_step(&x->pf, &w, &q, (float)t->w_o_rad_s, &b, &m);
        from_fl3(m_Am2, &m, 1.0);
    } else {
        vec3_fx_t w = fx3(t->w_pi_p_rad_s, FX_RATE_FRAC), b = fx3(b_nT, FX_FIELD_FRAC), m;
        quat_fx_t q = fxq(t->q_po);
        st = pointing_fixed_step(&x->px, &w, &q, qfx(t->w_o_rad_s, FX_RATE_FRAC), &b, &m);
        from_fx3(m_Am2, &m, FX_DIPOLE_FRAC);
    }
    if (x->c->coils_off) {
        m_Am2[0] = m_Am2[1] = m_Am2[2] = 0.0;
    }
    return st;
}

static double onboard_energy(const pointing_ctx_t *x, const sim_truth_t *t)
{
    if (x->c->num == CTRLLOOP_FLOAT) {
        vec3_fl_t w = fl3(t->w_pi_p_rad_s);
        quat_fl_t q = flq(t->q_po);
        float h = 0.0f;
        (void)pointing_float_energy(&x->pf, &w, &q, (float)t->w_o_rad_s, &h);
        return h;
    }
    vec3_fx_t w = fx3(t->w_pi_p_rad_s, FX_RATE_FRAC);
    quat_fx_t q = fxq(t->q_po);
    int64_t h = 0;
    (void)pointing_fixed_energy(&x->px, &w, &q, qfx(t->w_o_rad_s, FX_RATE_FRAC), &h);
    return dfx(h, FX_ENERGY_FRAC);
}

adcs_status_t ctrlloop_pointing(const ctrlloop_pointing_cfg_t *c, ctrlloop_pointing_result_t *r)
{
    if (c == NULL || r == NULL) {
        return ADCS_E_NULL;
    }
    memset(r, 0, sizeof *r);
    if (ctrl_sched_validate(&c->sched) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    static sim_plant_t pl;
    /* Disturbances off and a circular two-body orbit, so that H is a constant of the free
     * motion (seed section 6 assumes w_o constant). */
    adcs_status_t st = plant_setup(&pl, c->preset, c->duration_s, c->dyn_step_s, true);
    if (st != ADCS_OK) {
        return st;
    }
    sim_truth_t tr;
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }
    /* Random attitude relative to ECI and a random W_po of the given size. */
    rng_t rng = {.s = c->seed, .have = false, .spare = 0.0};
    double q[4], qn = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = gauss(&rng);
        qn += q[i] * q[i];
    }
    qn = sqrt(qn);
    for (int i = 0; i < 4; i++) {
        q[i] /= qn;
    }
    double u[3] = {gauss(&rng), gauss(&rng), gauss(&rng)}, un = norm3(u);
    double w_pi[3];
    /* W_pi = W_po - w_o j_o (4.28); j_o in p is only known after the attitude is set: set it
     * with W_pi = W_po first, read j_o back from the truth (W_po - W_pi = w_o j_o). */
    double w_po[3] = {c->w0_po_rad_s * u[0] / un, c->w0_po_rad_s * u[1] / un, c->w0_po_rad_s * u[2] / un};
    if ((st = sim_plant_set_attitude(&pl, q, w_po)) != ADCS_OK) {
        return st;
    }
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }
    for (int i = 0; i < 3; i++) {
        double wj = tr.w_po_p_rad_s[i] - tr.w_pi_p_rad_s[i];
        w_pi[i] = w_po[i] - wj;
    }
    if ((st = sim_plant_set_attitude(&pl, q, w_pi)) != ADCS_OK) {
        return st;
    }
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }

    pointing_ctx_t x;
    memset(&x, 0, sizeof x);
    x.c = c;
    const double *in = preset_inertia(c->preset);
    const double lim[3] = {c->m_max_Am2, c->m_max_Am2, c->m_max_Am2};
    x.pf.inertia_kgm2 = fl3(in);
    x.pf.m_max_Am2 = fl3(lim);
    x.px.inertia_kgm2 = fx3(in, FX_INERTIA_FRAC);
    x.px.m_max_Am2 = fx3(lim, FX_DIPOLE_FRAC);
    x.pf.k_Am2_per_radsnT = (float)c->k_Am2_per_radsnT;
    x.px.k_Am2_per_radsnT = qfx(c->k_Am2_per_radsnT, FX_PGAIN_FRAC);
    x.pf.sat = CTRL_SAT_SCALE;
    x.px.sat = CTRL_SAT_SCALE;
    if (pointing_float_params_validate(&x.pf) != ADCS_OK || pointing_fixed_params_validate(&x.px) != ADCS_OK) {
        return ADCS_E_PARAM;
    }

    double h_prev = tr.e_kin_J + tr.e_gg_J + tr.e_gyro_J;
    r->h0_J = h_prev;
    uint32_t n = (uint32_t)(c->duration_s * 1e6 / c->sched.period_us);
    for (uint32_t k = 0; k < n; k++) {
        adcs_status_t law_st;
        if ((st = one_period(&pl, &c->sched, c->noise_nT, &rng, pointing_law, &x, &law_st)) != ADCS_OK) {
            return st;
        }
        if (law_st != ADCS_OK && law_st != ADCS_E_SATURATED) {
            return law_st;
        }
        if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
            return st;
        }
        double h = tr.e_kin_J + tr.e_gg_J + tr.e_gyro_J;
        double rise = h - h_prev;
        if (rise > r->max_rise_J) {
            r->max_rise_J = rise;
        }
        if (rise > 0.0) {
            r->rises++;
        }
        double e = fabs(onboard_energy(&x, &tr) - h);
        if (e > r->h_onboard_max_err_J) {
            r->h_onboard_max_err_J = e;
        }
        h_prev = h;
    }
    r->h_end_J = h_prev;
    r->steps = n;
    /* k_o in p: third column of A(q_po) (3.32); the tilt is the angle to z_p. */
    const double *qp = tr.q_po;
    double kz = qp[0] * qp[0] - qp[1] * qp[1] - qp[2] * qp[2] + qp[3] * qp[3];
    r->tilt_end_deg = acos(fmax(-1.0, fmin(1.0, kz))) / DEG;
    return ADCS_OK;
}

/* ---- mission: mode manager + both laws ------------------------------------------------ */

void ctrlloop_mission_defaults(ctrlloop_mission_cfg_t *c, ctrlloop_preset_t preset)
{
    memset(c, 0, sizeof *c);
    c->preset = preset;
    c->num = CTRLLOOP_FLOAT;
    c->seed = 1;
    c->w0_max_deg_s = 10.0;
    c->gain_scale = (preset == CTRLLOOP_1U) ? 1.0 : 5.0;
    c->k_point_Am2_per_radsnT = (preset == CTRLLOOP_1U) ? 3e-6 : 5e-5;
    c->noise_nT = 20.0;
    c->duration_s = 3.0 * 5677.0;
    c->dyn_step_s = 0.5;
}

typedef struct {
    ctrlloop_num_t num;
    detumble_ctx_t d;
    pointing_ctx_t p;
    mode_state_t ms;
    double t_first[ADCS_MODE_COUNT];
} mission_ctx_t;

static adcs_status_t mission_law(void *vctx, const sim_truth_t *t, const double b_nT[3],
                                 int64_t t_us, double m_Am2[3])
{
    mission_ctx_t *x = vctx;
    double m_b[3] = {0, 0, 0};
    /* The B-dot filter sees every sample (coils are off while it is taken in every mode). */
    adcs_status_t st_b = detumble_law(&x->d, t, b_nT, t_us, m_b);
    uint32_t dbdt = (x->num == CTRLLOOP_FLOAT) ? bdot_float_dbdt_norm_nT_s(&x->d.sf)
                                               : bdot_fixed_dbdt_norm_nT_s(&x->d.sx);
    mode_input_t in = {
        .mag_fresh = true,
        .att_fresh = true,
        .rate_urad_s = (uint32_t)(norm3(t->w_pi_p_rad_s) * 1e6 + 0.5),
        .dbdt_nT_s = dbdt,
        .cmd = MODE_CMD_NONE,
    };
    adcs_status_t st = mode_step(&x->ms, &mode_params_default, &in);
    if (st != ADCS_OK) {
        return st;
    }
    if (x->t_first[x->ms.mode] < 0.0) {
        x->t_first[x->ms.mode] = (double)t_us * 1e-6;
    }
    m_Am2[0] = m_Am2[1] = m_Am2[2] = 0.0;
    if (x->ms.mode == ADCS_MODE_DETUMBLE) {
        memcpy(m_Am2, m_b, sizeof m_b);
        return st_b;
    }
    if (x->ms.mode == ADCS_MODE_POINTING) {
        return pointing_law(&x->p, t, b_nT, t_us, m_Am2);
    }
    return ADCS_OK;
}

adcs_status_t ctrlloop_mission(const ctrlloop_mission_cfg_t *c, ctrlloop_mission_result_t *r)
{
    if (c == NULL || r == NULL) {
        return ADCS_E_NULL;
    }
    memset(r, 0, sizeof *r);
    static sim_plant_t pl;
    adcs_status_t st = plant_setup(&pl, c->preset, c->duration_s, c->dyn_step_s, false);
    if (st != ADCS_OK) {
        return st;
    }
    sim_truth_t tr;
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }
    r->orbit_period_s = 2.0 * M_PI / tr.w_o_rad_s;
    rng_t rng = {.s = c->seed * 7919u + 17u, .have = false, .spare = 0.0};
    double q[4], qn = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = gauss(&rng);
        qn += q[i] * q[i];
    }
    qn = sqrt(qn);
    for (int i = 0; i < 4; i++) {
        q[i] /= qn;
    }
    double u[3] = {gauss(&rng), gauss(&rng), gauss(&rng)}, un = norm3(u);
    r->w0_deg_s = c->w0_max_deg_s * urand(&rng);
    double w[3];
    for (int i = 0; i < 3; i++) {
        w[i] = r->w0_deg_s * DEG * u[i] / un;
    }
    if ((st = sim_plant_set_attitude(&pl, q, w)) != ADCS_OK) {
        return st;
    }

    static mission_ctx_t x;
    memset(&x, 0, sizeof x);
    x.num = c->num;
    for (int i = 0; i < ADCS_MODE_COUNT; i++) {
        x.t_first[i] = -1.0;
    }
    mode_init(&x.ms);

    /* B-dot, as in ctrlloop_detumble. */
    static ctrlloop_detumble_cfg_t dc;
    ctrlloop_detumble_defaults(&dc, c->preset);
    dc.num = c->num;
    x.d.c = &dc;
    const double *in = preset_inertia(c->preset);
    double jmin = fmin(in[0], fmin(in[1], in[2]));
    float kf;
    if ((st = bdot_float_gain_ag((float)tr.w_o_rad_s, (float)((180.0 - 97.4) * DEG), (float)jmin, &kf)) != ADCS_OK) {
        return st;
    }
    double k = c->gain_scale * (double)kf;
    x.d.pf = (bdot_float_params_t){
        .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)k, .tau_s = 0.0f,
        .m_max_Am2 = {0.2f, 0.2f, 0.2f}, .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f,
        .dt_max_us = 3000000u,
    };
    int32_t lim = qfx(0.2, FX_DIPOLE_FRAC);
    x.d.px = (bdot_fixed_params_t){
        .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = (uint32_t)llround(k * 1e9),
        .tau_us = 0u, .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000, .deadband_nT_s = 0,
        .dt_max_us = 3000000u,
    };
    bdot_float_init(&x.d.sf);
    bdot_fixed_init(&x.d.sx);

    /* Pointing, as in ctrlloop_pointing. */
    static ctrlloop_pointing_cfg_t pc;
    ctrlloop_pointing_defaults(&pc, c->preset);
    pc.num = c->num;
    pc.k_Am2_per_radsnT = c->k_point_Am2_per_radsnT;
    x.p.c = &pc;
    const double lims[3] = {0.2, 0.2, 0.2};
    x.p.pf.inertia_kgm2 = fl3(in);
    x.p.pf.m_max_Am2 = fl3(lims);
    x.p.pf.k_Am2_per_radsnT = (float)pc.k_Am2_per_radsnT;
    x.p.pf.sat = CTRL_SAT_SCALE;
    x.p.px.inertia_kgm2 = fx3(in, FX_INERTIA_FRAC);
    x.p.px.m_max_Am2 = fx3(lims, FX_DIPOLE_FRAC);
    x.p.px.k_Am2_per_radsnT = qfx(pc.k_Am2_per_radsnT, FX_PGAIN_FRAC);
    x.p.px.sat = CTRL_SAT_SCALE;
    if (bdot_float_params_validate(&x.d.pf) != ADCS_OK || bdot_fixed_params_validate(&x.d.px) != ADCS_OK ||
        pointing_float_params_validate(&x.p.pf) != ADCS_OK ||
        pointing_fixed_params_validate(&x.p.px) != ADCS_OK) {
        return ADCS_E_PARAM;
    }

    uint32_t n = (uint32_t)(c->duration_s * 1e6 / ctrl_sched_default.period_us);
    for (uint32_t kk = 0; kk < n; kk++) {
        adcs_status_t law_st;
        if ((st = one_period(&pl, &ctrl_sched_default, c->noise_nT, &rng, mission_law, &x, &law_st)) != ADCS_OK) {
            return st;
        }
    }
    if ((st = sim_plant_truth(&pl, &tr)) != ADCS_OK) {
        return st;
    }
    r->t_detumble_s = x.t_first[ADCS_MODE_DETUMBLE];
    r->t_pointing_s = x.t_first[ADCS_MODE_POINTING];
    r->mode_end = (int)x.ms.mode;
    for (int a = 0; a < ADCS_MODE_COUNT; a++) {
        for (int b = 0; b < ADCS_MODE_COUNT; b++) {
            r->transitions += x.ms.transitions[a][b];
        }
    }
    const double *qp = tr.q_po;
    double kz = qp[0] * qp[0] - qp[1] * qp[1] - qp[2] * qp[2] + qp[3] * qp[3];
    r->tilt_end_deg = acos(fmax(-1.0, fmin(1.0, kz))) / DEG;
    return ADCS_OK;
}
