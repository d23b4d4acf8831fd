/* The plant: orbit + rigid body with wheels + torques; see sim/include/sim/plant.h. */
#include "sim/plant.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "sim/dyn.h"
#include "sim/quat.h"
#include "sim/vec3.h"

enum { X_R = 0, X_V = 3, X_Q = 6, X_W = 10, X_H = 13 };

/* Everything the derivative evaluates at one state, kept for the truth output. */
typedef struct {
    sim_torque_input_t in;
    double a_i[3];                  /* orbit acceleration */
    double n_p[SIM_TQ_COUNT][3];
    double n_tot_p[3];
} eval_t;

static int64_t stage_us(int64_t t0_us, double dt_s)
{
    return t0_us + (int64_t)llround(dt_s * 1e6);
}

/* The ECEF-from-ECI rotation and the decimal year at t_us, the last ones reused when asked
 * again at the same instant (a step's two midpoint stages; its end, the truth there and the
 * next step's start): pure functions of t_us for a plant, so the same values bit for bit. */
static void frame_at(sim_plant_t *p, int64_t t_us, double a_ei[3][3], double *year)
{
    if (!p->memo.at_valid || p->memo.at_us != t_us) {
        sim_frames_ecef_from_eci(&p->frames, t_us, p->memo.a_ei);
        p->memo.year = sim_time_decimal_year(&p->sc.epoch, t_us);
        p->memo.at_us = t_us;
        p->memo.at_valid = true;
    }
    memcpy(a_ei, p->memo.a_ei, sizeof p->memo.a_ei);
    *year = p->memo.year;
}

static adcs_status_t field_i(sim_plant_t *p, int64_t t_us, const double r_i[3], double b_i[3])
{
    /* the field is a pure function of (t_us, r_i) for a plant: the truth at t_k+1 and the
     * first stage of the next step ask for it at the same inputs, and get the value computed
     * once (the inputs compared bit for bit) */
    if (p->memo.b_valid && p->memo.b_us == t_us && memcmp(p->memo.r_i_m, r_i, sizeof p->memo.r_i_m) == 0) {
        sim_v3_copy(b_i, p->memo.b_i_T);
        p->field_reused++;
        return ADCS_OK;
    }
    double a_ei[3][3], r_e[3], b_e[3], year;
    frame_at(p, t_us, a_ei, &year);
    sim_m3_mul_v(r_e, a_ei, r_i);
    adcs_status_t st;
    if (p->field_fn != NULL) {
        st = p->field_fn(p->field_ctx, year, r_e, b_e);
    } else if (p->sc.field == SIM_FIELD_IGRF) {
        /* ctx is the scenario's degree inside this plant, read at the call: no pointer kept */
        unsigned n = p->sc.field_degree;
        st = sim_field_igrf(&n, year, r_e, b_e);
    } else {
        st = sim_field_tilted_dipole(NULL, year, r_e, b_e);
    }
    if (st != ADCS_OK) {
        return st;
    }
    sim_m3_tmul_v(b_i, a_ei, b_e);
    p->memo.b_us = t_us;
    sim_v3_copy(p->memo.r_i_m, r_i);
    sim_v3_copy(p->memo.b_i_T, b_i);
    p->memo.b_valid = true;
    return ADCS_OK;
}

/* Whether a torque evaluation reads the field: the coils, or any installed model (the
 * environment's models may read b_p_T). */
static bool field_needed(const sim_plant_t *p)
{
    if (p->sc.torque_on[SIM_TQ_COIL]) {
        return true;
    }
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        if (p->sc.torque_on[s] && p->src[s].fn != NULL) {
            return true;
        }
    }
    return false;
}

/* How deriv treats the per-step models (sim_plant_set_torque_per_step, ..._drag_per_step). */
typedef enum {
    EV_ALL,       /* evaluate every model (truth output) */
    EV_SKIP,      /* per-step models contribute nothing (first stage, before the midpoint) */
    EV_FILL,      /* evaluate the per-step models into the cache (midpoint predictor) */
    EV_CACHED,    /* per-step models contribute their cached midpoint value */
} ev_mode_t;

typedef struct {
    double n_p[SIM_TQ_COUNT][3];
    double drag_i[3];
} step_cache_t;

/* x' = f(t, x); t = t0_us + dt_s. Fills ev; the field only when a torque needs it or always_b
 * (B is then zero in ev). */
static adcs_status_t deriv(sim_plant_t *p, int64_t t0_us, double dt_s, const double x[],
                           double xd[], eval_t *ev, bool always_b, ev_mode_t mode,
                           step_cache_t *cache)
{
    sim_torque_input_t *in = &ev->in;
    double t_s = sim_time_s(t0_us) + dt_s;
    in->epoch = &p->sc.epoch;
    in->t_s = t_s;
    sim_v3_copy(in->r_i_m, &x[X_R]);
    sim_v3_copy(in->v_i_m_s, &x[X_V]);
    for (int k = 0; k < 4; k++) {
        in->q_pi[k] = x[X_Q + k];
    }
    if (!(sim_quat_normalize(in->q_pi) > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    sim_quat_to_dcm(in->a_pi, in->q_pi);
    memcpy(in->a_bp, p->a_bp, sizeof in->a_bp);
    sim_v3_copy(in->w_pi_p_rad_s, &x[X_W]);

    adcs_status_t st = sim_orbit_accel(&p->orbit, t_s, in->r_i_m, in->v_i_m_s, ev->a_i);
    if (st != ADCS_OK) {
        return st;
    }
    if (p->drag_fn != NULL) {
        double ad[3] = {0.0, 0.0, 0.0};
        if (!p->drag_per_step || mode == EV_ALL || mode == EV_FILL) {
            st = p->drag_fn(p->drag_ctx, t_s, in->r_i_m, in->v_i_m_s, ad);
            if (st != ADCS_OK) {
                return st;
            }
            if (mode == EV_FILL) {
                sim_v3_copy(cache->drag_i, ad);
            }
        } else if (mode == EV_CACHED) {
            sim_v3_copy(ad, cache->drag_i);
        }
        sim_v3_add(ev->a_i, ev->a_i, ad);
    }
    if (always_b || field_needed(p)) {
        st = field_i(p, stage_us(t0_us, dt_s), in->r_i_m, in->b_i_T);
        if (st != ADCS_OK) {
            return st;
        }
    } else {
        sim_v3_set(in->b_i_T, 0.0, 0.0, 0.0);
    }
    sim_m3_mul_v(in->b_p_T, in->a_pi, in->b_i_T);

    sim_v3_set(ev->n_tot_p, 0.0, 0.0, 0.0);
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        double *n = ev->n_p[s];
        sim_v3_set(n, 0.0, 0.0, 0.0);
        if (!p->sc.torque_on[s]) {
            continue;
        }
        if (s == SIM_TQ_GG) {
            double r_p[3];
            sim_m3_mul_v(r_p, in->a_pi, in->r_i_m);
            sim_gg_torque(n, p->sc.inertia_p_kgm2, r_p, p->orbit.mu_m3_s2);
        } else if (s == SIM_TQ_COIL) {
            sim_v3_cross(n, p->m_coil_p_Am2, in->b_p_T); /* eq. (5.6) */
        } else if (p->src[s].fn != NULL) {
            if (!p->src[s].per_step || mode == EV_ALL || mode == EV_FILL) {
                st = p->src[s].fn(p->src[s].ctx, in, n);
                if (st != ADCS_OK) {
                    return st;
                }
                if (mode == EV_FILL && p->src[s].per_step) {
                    sim_v3_copy(cache->n_p[s], n);
                }
            } else if (mode == EV_CACHED) {
                sim_v3_copy(n, cache->n_p[s]);
            }
        } else {
            sim_v3_copy(n, p->src[s].held_p_Nm);
        }
        sim_v3_add(ev->n_tot_p, ev->n_tot_p, n);
    }
    if (xd != NULL) {
        sim_v3_copy(&xd[X_R], in->v_i_m_s);
        sim_v3_copy(&xd[X_V], ev->a_i);
        sim_quat_deriv(&xd[X_Q], &x[X_Q], in->w_pi_p_rad_s);
        sim_euler_wdot(&xd[X_W], p->sc.inertia_p_kgm2, &x[X_W], &x[X_H], p->h_w_dot_p_Nm,
                       ev->n_tot_p);
        sim_v3_copy(&xd[X_H], p->h_w_dot_p_Nm);
    }
    return ADCS_OK;
}

static adcs_status_t rk4(sim_plant_t *p, int64_t h_us)
{
    double k[4][SIM_PLANT_NX], xs[SIM_PLANT_NX];
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    double h = sim_time_s(h_us);
    eval_t ev;
    step_cache_t cache;
    memset(&cache, 0, sizeof cache);
    bool multi = p->drag_per_step && p->drag_fn != NULL;
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        multi = multi || (p->src[s].per_step && p->src[s].fn != NULL && p->sc.torque_on[s]);
    }
    for (int s = 0; s < 4; s++) {
        for (int j = 0; j < SIM_PLANT_NX; j++) {
            xs[j] = (s == 0) ? p->x[j] : p->x[j] + c[s] * h * k[s - 1][j];
        }
        ev_mode_t mode = !multi ? EV_ALL : (s == 0 ? EV_SKIP : EV_CACHED);
        adcs_status_t st = deriv(p, p->t_us, c[s] * h, xs, k[s], &ev, false, mode, &cache);
        if (st != ADCS_OK) {
            return st;
        }
        if (s == 0 && multi) {
            /* Multi-rate: the per-step models are evaluated once, at the midpoint predicted
             * without them (x + h/2 f), and held over all four stages, so their impulse over
             * the step is the midpoint rule's (second order; a value held from the step's
             * start would lag by h/2 and bias a spinning body). Their part of k1, left out
             * above, is added: f is linear in a torque and in an acceleration. */
            for (int j = 0; j < SIM_PLANT_NX; j++) {
                xs[j] = p->x[j] + 0.5 * h * k[0][j];
            }
            eval_t evm;
            st = deriv(p, p->t_us, 0.5 * h, xs, NULL, &evm, false, EV_FILL, &cache);
            if (st != ADCS_OK) {
                return st;
            }
            for (int q = 0; q < SIM_TQ_COUNT; q++) {
                if (p->src[q].per_step && p->src[q].fn != NULL && p->sc.torque_on[q]) {
                    for (int j = 0; j < 3; j++) {
                        k[0][X_W + j] += cache.n_p[q][j] / p->sc.inertia_p_kgm2[j];
                    }
                }
            }
            if (p->drag_per_step && p->drag_fn != NULL) {
                sim_v3_add(&k[0][X_V], &k[0][X_V], cache.drag_i);
            }
        }
    }
    for (int j = 0; j < SIM_PLANT_NX; j++) {
        p->x[j] += h / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
        if (!isfinite(p->x[j])) {
            return ADCS_E_NAN;
        }
    }
    /* Project q back onto S3 (RK4 keeps |q| only to its truncation error). */
    if (!(sim_quat_normalize(&p->x[X_Q]) > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    p->t_us += h_us;
    p->steps++;
    p->field_evals += field_needed(p) ? 4 : 0;
    return ADCS_OK;
}

/* LVLH rate in ECI resolved in LVLH: w_oi = (0, -|h|/r^2, -r <a, h_hat>/|h|). The y part is the
 * orbital rate about the negative orbit normal (Wisniewski eq. 4.28); the z part turns the orbit plane
 * when a perturbing acceleration has a component along the orbit normal (J2, drag). */
static void lvlh_rate(double w_oi_o[3], const double r_i[3], const double v_i[3],
                      const double a_i[3])
{
    double h[3];
    sim_v3_cross(h, r_i, v_i);
    double hn = sim_v3_norm(h), r = sim_v3_norm(r_i);
    double ah = sim_v3_dot(a_i, h) / hn;
    sim_v3_set(w_oi_o, 0.0, -hn / (r * r), -r * ah / hn);
}

adcs_status_t sim_plant_init(sim_plant_t *p, const sim_scenario_t *sc)
{
    if (p == NULL || sc == NULL) {
        return ADCS_E_NULL;
    }
    char err[128];
    if (sim_scenario_validate(sc, err, sizeof err) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    memset(p, 0, sizeof *p);
    p->sc = *sc;
    adcs_status_t st = sim_frames_init(&p->frames, &sc->epoch);
    if (st != ADCS_OK) {
        return st;
    }
    sim_orbit_model_default(&p->orbit);
    if (!sc->j2) {
        p->orbit.j2 = 0.0;
    }
    /* J2's axis is the Celestial Intermediate Pole: the third row of GCRS->CIRS in ECI. */
    sim_v3_copy(p->orbit.pole_i, p->frames.c2i[2]);
    sim_quat_to_dcm(p->a_bp, sc->q_bp);
    p->src[SIM_TQ_AERO].per_step = true;
    p->src[SIM_TQ_SRP].per_step = true;
    p->drag_per_step = true;
    p->field_fn = NULL;
    p->field_ctx = NULL;

    double r[3], v[3];
    st = sim_scenario_initial_state(sc, r, v);
    if (st != ADCS_OK) {
        return st;
    }
    sim_v3_copy(&p->x[X_R], r);
    sim_v3_copy(&p->x[X_V], v);

    /* q_pi = q_po (x) q_oi in the sense of eq. (3.33); w_pi = w_po + A_po w_oi_o (4.28). */
    double a_oi[3][3], q_oi[4], q_pi[4], a_po[3][3], a_i[3], w_oi_o[3], w[3];
    st = sim_lvlh_from_eci(a_oi, r, v);
    if (st != ADCS_OK) {
        return st;
    }
    st = sim_orbit_accel(&p->orbit, 0.0, r, v, a_i);
    if (st != ADCS_OK) {
        return st;
    }
    sim_quat_from_dcm(q_oi, a_oi);
    sim_quat_comp(q_pi, sc->q_po0, q_oi);
    (void)sim_quat_normalize(q_pi);
    sim_quat_to_dcm(a_po, sc->q_po0);
    lvlh_rate(w_oi_o, r, v, a_i);
    sim_m3_mul_v(w, a_po, w_oi_o);
    sim_v3_add(w, w, sc->w_po0_p_rad_s);
    for (int k = 0; k < 4; k++) {
        p->x[X_Q + k] = q_pi[k];
    }
    sim_v3_copy(&p->x[X_W], w);
    sim_m3_tmul_v(&p->x[X_H], p->a_bp, sc->h_w0_b_Nms);
    return sim_plant_set_coil_dipole(p, sc->coil_dipole_b_Am2);
}

/* A switched-on environment term with nothing behind it would silently be zero. (The jets are
 * exempt: no command is no thrust.) */
static bool supplied(const sim_plant_t *p)
{
    const sim_torque_src_t env_src[3] = {SIM_TQ_RESIDUAL, SIM_TQ_AERO, SIM_TQ_SRP};
    for (int i = 0; i < 3; i++) {
        sim_torque_src_t s = env_src[i];
        if (p->sc.torque_on[s] && p->src[s].fn == NULL && !p->src[s].held_set) {
            return false;
        }
    }
    return !(p->sc.drag && p->drag_fn == NULL);
}

adcs_status_t sim_plant_step_to(sim_plant_t *p, int64_t t_us)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (!supplied(p)) {
        return ADCS_E_STATE;
    }
    if (t_us < p->t_us) {
        return ADCS_E_RANGE;
    }
    /* Bounded: (t_us - t) / step whole steps and at most one short one. */
    while (p->t_us < t_us) {
        int64_t h = t_us - p->t_us;
        if (h > p->sc.step_us) {
            h = p->sc.step_us;
        }
        adcs_status_t st = rk4(p, h);
        if (st != ADCS_OK) {
            return st;
        }
    }
    return ADCS_OK;
}

int64_t sim_plant_time_us(const sim_plant_t *p)
{
    return p->t_us;
}

adcs_status_t sim_plant_truth(sim_plant_t *p, sim_truth_t *o)
{
    if (p == NULL || o == NULL) {
        return ADCS_E_NULL;
    }
    if (!supplied(p)) {
        return ADCS_E_STATE;
    }
    eval_t ev;
    adcs_status_t st = deriv(p, p->t_us, 0.0, p->x, NULL, &ev, true, EV_ALL, NULL);
    if (st != ADCS_OK) {
        return st;
    }
    memset(o, 0, sizeof *o);
    o->t_us = p->t_us;
    sim_v3_copy(o->r_i_m, &p->x[X_R]);
    sim_v3_copy(o->v_i_m_s, &p->x[X_V]);
    double a_ei[3][3], year;
    frame_at(p, p->t_us, a_ei, &year);
    sim_m3_mul_v(o->r_e_m, a_ei, o->r_i_m);
    st = sim_geodetic_from_ecef(o->r_e_m, &o->lat_rad, &o->lon_rad, &o->alt_m);
    if (st != ADCS_OK) {
        return st;
    }
    memcpy(o->q_pi, ev.in.q_pi, sizeof o->q_pi);
    sim_quat_comp(o->q_bi, p->sc.q_bp, o->q_pi);
    sim_v3_copy(o->w_pi_p_rad_s, &p->x[X_W]);

    double a_oi[3][3], q_oi[4], q_io[4], a_po[3][3];
    st = sim_lvlh_from_eci(a_oi, o->r_i_m, o->v_i_m_s);
    if (st != ADCS_OK) {
        return st;
    }
    sim_quat_from_dcm(q_oi, a_oi);
    sim_quat_conj(q_io, q_oi);
    sim_quat_comp(o->q_po, o->q_pi, q_io);
    (void)sim_quat_normalize(o->q_po);
    sim_m3_mul_t(a_po, ev.in.a_pi, a_oi);
    lvlh_rate(o->w_oi_o_rad_s, o->r_i_m, o->v_i_m_s, ev.a_i);
    double w_oi_p[3];
    sim_m3_mul_v(w_oi_p, a_po, o->w_oi_o_rad_s);
    sim_v3_sub(o->w_po_p_rad_s, o->w_pi_p_rad_s, w_oi_p);

    sim_m3_mul_v(o->h_w_b_Nms, p->a_bp, &p->x[X_H]);
    sim_v3_copy(o->b_i_T, ev.in.b_i_T);
    sim_v3_copy(o->b_p_T, ev.in.b_p_T);
    sim_m3_mul_v(o->b_b_T, p->a_bp, ev.in.b_p_T);
    memcpy(o->n_p_Nm, ev.n_p, sizeof o->n_p_Nm);
    sim_v3_copy(o->n_total_p_Nm, ev.n_tot_p);

    const double *in_p = p->sc.inertia_p_kgm2;
    double r = sim_v3_norm(o->r_i_m);
    o->w_o_rad_s = -o->w_oi_o_rad_s[1];
    double j_o_p[3] = {a_po[0][1], a_po[1][1], a_po[2][1]};
    double k_o_p[3] = {a_po[0][2], a_po[1][2], a_po[2][2]};
    o->e_kin_J = sim_energy_kin(in_p, o->w_po_p_rad_s);
    o->e_gg_J = sim_energy_gg(in_p, k_o_p, sqrt(p->orbit.mu_m3_s2 / (r * r * r)));
    o->e_gyro_J = sim_energy_gyro(in_p, j_o_p, o->w_o_rad_s);

    double l_p[3];
    for (int k = 0; k < 3; k++) {
        l_p[k] = in_p[k] * p->x[X_W + k] + p->x[X_H + k];
    }
    sim_m3_tmul_v(o->l_i_Nms, ev.in.a_pi, l_p);
    return ADCS_OK;
}

adcs_status_t sim_plant_set_coil_dipole(sim_plant_t *p, const double m_b_Am2[3])
{
    if (p == NULL || m_b_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    if (!isfinite(m_b_Am2[0]) || !isfinite(m_b_Am2[1]) || !isfinite(m_b_Am2[2])) {
        return ADCS_E_NAN;
    }
    sim_m3_tmul_v(p->m_coil_p_Am2, p->a_bp, m_b_Am2);
    return ADCS_OK;
}

adcs_status_t sim_plant_set_wheel_torque(sim_plant_t *p, const double h_w_dot_b_Nm[3])
{
    if (p == NULL || h_w_dot_b_Nm == NULL) {
        return ADCS_E_NULL;
    }
    if (!isfinite(h_w_dot_b_Nm[0]) || !isfinite(h_w_dot_b_Nm[1]) ||
        !isfinite(h_w_dot_b_Nm[2])) {
        return ADCS_E_NAN;
    }
    sim_m3_tmul_v(p->h_w_dot_p_Nm, p->a_bp, h_w_dot_b_Nm);
    return ADCS_OK;
}

adcs_status_t sim_plant_enable_torque(sim_plant_t *p, sim_torque_src_t src, bool on)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if ((int)src < 0 || src >= SIM_TQ_COUNT) {
        return ADCS_E_RANGE;
    }
    p->sc.torque_on[src] = on;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_torque_model(sim_plant_t *p, sim_torque_src_t src,
                                         sim_torque_fn_t fn, void *ctx)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if ((int)src < 0 || src >= SIM_TQ_COUNT || src == SIM_TQ_GG || src == SIM_TQ_COIL) {
        return ADCS_E_RANGE;
    }
    p->src[src].fn = fn;
    p->src[src].ctx = ctx;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_held_torque(sim_plant_t *p, sim_torque_src_t src,
                                        const double n_b_Nm[3])
{
    if (p == NULL || n_b_Nm == NULL) {
        return ADCS_E_NULL;
    }
    if ((int)src < 0 || src >= SIM_TQ_COUNT || src == SIM_TQ_GG || src == SIM_TQ_COIL) {
        return ADCS_E_RANGE;
    }
    if (!isfinite(n_b_Nm[0]) || !isfinite(n_b_Nm[1]) || !isfinite(n_b_Nm[2])) {
        return ADCS_E_NAN;
    }
    sim_m3_tmul_v(p->src[src].held_p_Nm, p->a_bp, n_b_Nm);
    p->src[src].held_set = true;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_field_model(sim_plant_t *p, sim_field_fn_t fn, void *ctx)
{
    if (p == NULL || fn == NULL) {
        return ADCS_E_NULL;
    }
    p->field_fn = fn;
    p->field_ctx = ctx;
    p->memo.b_valid = false; /* another model: nothing computed by the last one reused */
    return ADCS_OK;
}

adcs_status_t sim_plant_set_drag(sim_plant_t *p, sim_accel_fn_t fn, void *ctx)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    p->drag_fn = fn;
    p->drag_ctx = ctx;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_torque_per_step(sim_plant_t *p, sim_torque_src_t src, bool per_step)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if ((int)src < 0 || src >= SIM_TQ_COUNT) {
        return ADCS_E_RANGE;
    }
    p->src[src].per_step = per_step;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_drag_per_step(sim_plant_t *p, bool per_step)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    p->drag_per_step = per_step;
    return ADCS_OK;
}

adcs_status_t sim_plant_set_attitude(sim_plant_t *p, const double q_pi[4],
                                     const double w_pi_p_rad_s[3])
{
    if (p == NULL || q_pi == NULL || w_pi_p_rad_s == NULL) {
        return ADCS_E_NULL;
    }
    double q[4] = {q_pi[0], q_pi[1], q_pi[2], q_pi[3]};
    if (!(sim_quat_normalize(q) > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    for (int k = 0; k < 4; k++) {
        p->x[X_Q + k] = q[k];
    }
    sim_v3_copy(&p->x[X_W], w_pi_p_rad_s);
    return ADCS_OK;
}
