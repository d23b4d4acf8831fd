/*
 * Attitude estimation in the application (adcs/adcs_est.h), one source for both number systems
 * (adcs/num.h): the cycle's control flow; each system's arithmetic and the names of its twin
 * units are in the private pair est_fixed.h / est_float.h, the integer tables and bookkeeping in
 * est.c.
 */
#include <string.h>

#include "adcs/adcs_est.h"
#include "adcs/counter.h"
#include "adcs/num.h"
#ifdef ADCS_NUM_FIXED
#include "est_fixed.h"
#include "know_fixed.h"
typedef adcs_est_fixed_t est_t;                       /* adcs/adcs_est.h */
#define adcs_est_num_init adcs_est_fixed_init
#define adcs_est_num_rdip_reset adcs_est_fixed_rdip_reset
#define adcs_est_num_know adcs_est_fixed_know
#define adcs_est_num_valid adcs_est_fixed_valid
#define adcs_est_num_rdip adcs_est_fixed_rdip
#define adcs_est_num_m_res adcs_est_fixed_m_res
#define adcs_est_num_tlm adcs_est_fixed_tlm
#else
#include "est_float.h"
#include "know_float.h"
typedef adcs_est_float_t est_t;
#define adcs_est_num_init adcs_est_float_init
#define adcs_est_num_rdip_reset adcs_est_float_rdip_reset
#define adcs_est_num_know adcs_est_float_know
#define adcs_est_num_valid adcs_est_float_valid
#define adcs_est_num_rdip adcs_est_float_rdip
#define adcs_est_num_m_res adcs_est_float_m_res
#define adcs_est_num_tlm adcs_est_float_tlm
#endif

/* The filter from an attitude, bias 0. */
static adcs_status_t est_mekf_start(est_mekf_t *k, const mekf_params_t *p, const num_quat_t *q_bi)
{
    const num_vec3_t zero = {0, 0, 0};
    return est_k_mekf_init_attitude(k, p, q_bi, &zero);
}

/* The nadir in the body frame, A(q_bi) (-r_hat_i) (eq. 3.32), unit [Q1.30 in fixed]. */
static adcs_status_t est_nadir(num_vec3_t *n_b, const num_quat_t *q_bi, const num_orb_state_t *os)
{
    const num_vec3_t n_i = {-os->r_hat_i.x, -os->r_hat_i.y, -os->r_hat_i.z};
    return num_quat_rotate(n_b, q_bi, &n_i);
}

/* The Sun in ECI, unit [Q1.30 in fixed]. */
static adcs_status_t est_sun(num_vec3_t *s_i, const sun_params_t *p, uint64_t t_us)
{
    num_t dist_au;
    return est_k_sun_eci(s_i, &dist_au, p, t_us);
}

/* Sunlit: the visible fraction of the disc at the onboard position above lit_min. */
static adcs_status_t est_lit(bool *lit, const num_orb_state_t *os, const num_vec3_t *s_i,
                             int32_t lit_min_q30)
{
    num_t frac = 0;
    const adcs_status_t st = est_k_sun_visible(&frac, os->r_i_m, s_i);
    *lit = st == ADCS_OK && frac >= est_k_lit_min(lit_min_q30);
    return st;
}

/* A gyro sample [urad/s] as a rate [rad/s; Q3.28 in fixed]. */
static num_vec3_t est_gyro(const drv_gyro_sample_t *g)
{
    return (num_vec3_t){num_rate_from_urad_s(g->w_bi_g_urad_s[0]),
                        num_rate_from_urad_s(g->w_bi_g_urad_s[1]),
                        num_rate_from_urad_s(g->w_bi_g_urad_s[2])};
}

void adcs_est_num_init(est_t *e)
{
    memset(e, 0, sizeof(*e));
    est_k_mekf_init(&e->k);
    est_k_rdip_init(&e->rd);
    const int32_t one[4] = {FX_ONE(FX_QUAT_FRAC), 0, 0, 0};
    e->q_bi = num_quat_from_q30(one);
}

void adcs_est_num_rdip_reset(est_t *e)
{
    est_k_rdip_init(&e->rd);
    e->c.rdip_intervals = 0u;
    e->c.rdip_have = false;
    e->c.rdip_valid = false;
}

static bool gyro_fresh(const adcs_est_common_t *c, const know_params_t *kp, uint64_t t_us)
{
    return c->have_gyro && t_us >= c->gyro_t_us && t_us - c->gyro_t_us <= kp->gyro_max_age_us;
}

/* The filter back to NONE (it restarts from a TRIAD), counted. */
static void drop(est_t *e)
{
    if (e->k.c.flag != MEKF_NONE) {
        adcs_count(&e->c.cnt.dropped);
    }
    const mekf_counters_t keep = e->k.c.cnt;
    est_k_mekf_init(&e->k);
    e->k.c.cnt = keep;
}

/* Step 1: the filter from its time to t_us with the last gyro rate; returns whether the
 * propagation folded the process noise (the cycle then takes no vector). */
static bool propagate(est_t *e, const adcs_est_params_t *p, uint64_t t_us)
{
    adcs_est_common_t *c = &e->c;
    if (e->k.c.flag == MEKF_NONE || t_us <= c->t_us) {
        return false;
    }
    const uint64_t dt = t_us - c->t_us;
    if (dt > (uint64_t)MEKF_PROP_MAX_STEPS * MEKF_DT_MAX_US) {
        drop(e);
        return false;
    }
    const uint32_t folds = e->k.c.cnt.q_folds;
    if (est_k_mekf_prop(&e->k, &p->mekf, &e->gyro_rad_s, (uint32_t)dt) != ADCS_OK) {
        adcs_count(&c->cnt.prop_errors);
    }
    c->t_us = t_us;
    return e->k.c.cnt.q_folds != folds;
}

/* Step 2: the Sun and the shadow test, once every EST_SUN_PERIOD_CYCLES. */
static void sun_reference(est_t *e, const adcs_est_params_t *p, uint64_t t_us,
                          const num_orb_state_t *os)
{
    adcs_est_common_t *c = &e->c;
    if (c->have_sun && c->sun_cycles + 1u < EST_SUN_PERIOD_CYCLES) {
        c->sun_cycles++;
        return;
    }
    c->sun_cycles = 0u;
    num_vec3_t s;
    bool lit = false;
    if (est_sun(&s, &p->sun, t_us) != ADCS_OK || est_lit(&lit, os, &s, p->lit_min_q30) != ADCS_OK) {
        adcs_count(&c->cnt.sun_errors);
        c->have_sun = false;
        c->lit = false;
        return;
    }
    e->sun_i = s;
    e->cos_earth = est_k_cos_earth(os);
    c->have_sun = true;
    c->lit = lit;
}

/* The Earth's albedo on each photodiode, predicted for a uniform Lambertian Earth of Bond
 * albedo a (alb_q30) from the onboard orbit, the Sun and the prior attitude's nadir, and
 * subtracted from its current (one integer path for both number systems, Q15): E_k = a max(0, s_i . r_hat_i) F(x_k), x_k = n_k . nadir_b, with F the view
 * factor of the Earth to a plate: sin^2(rho) x while the whole disc is in front of the plate
 * (x >= sin rho; Howell, "A Catalog of Radiation Heat Transfer Configuration Factors", sphere
 * to a tilted plate), 0 once it is all behind (x <= -sin rho), and between them the quadratic
 * sin^2(rho) (x + sin rho)^2 / (4 sin rho) that joins both with a continuous slope (rho the
 * Earth's angular radius). The sub-satellite Sun cosine stands for the lit cap's illumination:
 * the plant's integral over the cap (sim/boards/css_board.c) and its map are richer. */
static void albedo_correct(drv_css_sample_t *s, const est_t *e, const adcs_est_params_t *p,
                           const num_orb_state_t *os)
{
    /* Q15 in int32 from here (the currents to 0.01 uA): unit quantities from Q1.30 >> 15 */
    /* the gate's cosine from the Q1.30 components by the same integer products in both
     * number systems (as the boresights' below), not by each system's own dot product */
    const int64_t su[3] = {est_k_q30(e->sun_i.x), est_k_q30(e->sun_i.y), est_k_q30(e->sun_i.z)};
    const int32_t c = (int32_t)((su[0] * est_k_q30(os->r_hat_i.x) + su[1] * est_k_q30(os->r_hat_i.y) +
                                 su[2] * est_k_q30(os->r_hat_i.z)) >> 45);
    if (p->alb_q30 == 0 || !e->have_nadir) {
        return;
    }
    if (c <= 0) {
        /* the Earth under the spacecraft is dark: a uniform Earth lit as its sub-point gives no
         * albedo (a max(0, s_i . r_hat_i)), and the photodiodes stay in the least squares (from
         * the shadow's exit, the spacecraft is lit some 20 deg of orbit before its sub-point) */
        return;
    }
    const bool gate = c < (p->alb_gate_q30 >> 15);
    const int32_t sr = est_k_sin_earth_q30(os) >> 15, s2 = (sr * sr) >> 15;
    const int32_t ac = ((p->alb_q30 >> 15) * c) >> 15;
    const int64_t nb[3] = {est_k_q30(e->nadir_b.x), est_k_q30(e->nadir_b.y), est_k_q30(e->nadir_b.z)};
    for (uint32_t k = 0u; k < p->css.n_sensors; k++) {
        const int32_t *n = p->css.normal_b_q30[k];
        const int32_t x = (int32_t)((n[0] * nb[0] + n[1] * nb[1] + n[2] * nb[2]) >> 45);
        if (x <= -sr) {
            continue;
        }
        /* near the terminator a photodiode that sees the Earth is not used */
        int32_t i = 0;
        if (!gate) {
            const int32_t u = x + sr; /* < 2^16 */
            const int32_t f = x >= sr ? (s2 * x) >> 15 : (int32_t)(((uint32_t)s2 * (uint32_t)u >> 15) * (uint32_t)u / (uint32_t)(4 * sr));
            const int32_t i_alb = (((ac * f) >> 15) * p->css.gain_uA[k]) >> 15;
            i = s->i_uA[k] > i_alb ? s->i_uA[k] - i_alb : 0;
        }
        s->i_uA[k] = i;
    }
}

/* The sun vector of this cycle's sample, if the spacecraft is lit and the board sees it. */
static bool sun_vector(est_t *e, const adcs_est_params_t *p, const fsw_law_in_t *in,
                       const num_orb_state_t *os, num_vec3_t *s_b)
{
    adcs_est_common_t *c = &e->c;
    if (in->css == 0 || !c->have_sun || !c->lit) {
        return false;
    }
    est_css_t cs;
    drv_css_sample_t smp = *in->css;
    albedo_correct(&smp, e, p, os);
    if (est_k_css(&cs, &smp, &p->css) != ADCS_OK || !cs.valid) {
        adcs_count(cs.dark ? &c->cnt.css_dark : &c->cnt.css_invalid);
        return false;
    }
    /* with the filter running: not inside the Earth's disc (a sunlit spacecraft cannot see
     * the Sun there; albedo-dominated least squares point there) */
    if (e->have_nadir && est_k_dot(&cs.s_b, &e->nadir_b) > e->cos_earth) {
        adcs_count(&c->cnt.sun_rejected);
        return false;
    }
    *s_b = cs.s_b;
    return true;
}

/* The magnetometer's unit vector and its reference (the field in ECI, unit) of this cycle. */
static bool mag_vector(est_t *e, const fsw_law_in_t *in, const num_orb_state_t *os,
                       const num_vec3_t *b_e_nT, num_vec3_t *m_b, num_vec3_t *b_i)
{
    if (b_e_nT == 0 || est_k_field_eci(b_i, b_e_nT, os) != ADCS_OK) {
        adcs_count(&e->c.cnt.ref_errors);
        return false;
    }
    return est_k_mag_unit(m_b, in->mag->b_s_nT) == ADCS_OK;
}

/* Steps 4-5: a vector into the filter, counted by its outcome. */
static void update(est_t *e, const adcs_est_params_t *p, mekf_meas_t kind, const num_vec3_t *m_b,
                   const num_vec3_t *r_i)
{
    adcs_est_common_t *c = &e->c;
    const uint32_t sig = kind == MEKF_MEAS_SUN ? p->sig_sun_urad : p->sig_mag_urad;
    const adcs_status_t st = est_k_mekf_update(&e->k, &p->mekf, kind, m_b, r_i, sig);
    if (st == ADCS_OK) {
        adcs_count(kind == MEKF_MEAS_SUN ? &c->cnt.sun_updates : &c->cnt.mag_updates);
        c->vec = (uint8_t)(kind == MEKF_MEAS_SUN ? EST_VEC_SUN : EST_VEC_MAG);
    } else if (st == ADCS_E_FLAG) {
        adcs_count(&c->cnt.gated);
    } else {
        adcs_count(&c->cnt.update_errors);
    }
}

adcs_status_t adcs_est_num_know(est_t *e, const adcs_est_params_t *p,
                                const know_params_t *kp, const fsw_law_in_t *in,
                                bool mag_ok, const num_orb_state_t *os,
                                const num_vec3_t *b_e_nT)
{
    if (e == 0 || p == 0 || kp == 0 || in == 0 || os == 0) {
        return ADCS_E_NULL;
    }
    adcs_est_common_t *c = &e->c;
    adcs_count(&c->cnt.cycles);
    c->vec = (uint8_t)EST_VEC_NONE;
    const uint64_t t = in->t_us;
    /* 1. propagate with the last rate, then take this cycle's */
    const bool folded = propagate(e, p, t);
    if (in->gyro != 0) {
        e->gyro_rad_s = est_gyro(in->gyro);
        c->have_gyro = true;
        c->gyro_t_us = t;
    }
    if (!gyro_fresh(c, kp, t)) {
        drop(e);
    }
    /* 2. references: the Sun here; the field below, only in a cycle that takes it; the
     * nadir of the prior attitude (the sun check, the residual dipole's gravity gradient) */
    sun_reference(e, p, t, os);
    e->have_nadir = (e->k.c.flag == MEKF_CONVERGING || e->k.c.flag == MEKF_CONVERGED) &&
                    est_nadir(&e->nadir_b, &e->k.q_bi, os) == ADCS_OK;
    /* 3-5. start, or at most one vector */
    const mekf_flag_t flag = e->k.c.flag;
    const bool mag_usable = mag_ok && in->mag != 0;
    num_vec3_t s_b, b_i, m_b;
    if (flag == MEKF_NONE || flag == MEKF_DIVERGED) {
        if (mag_usable && gyro_fresh(c, kp, t) && sun_vector(e, p, in, os, &s_b) &&
            mag_vector(e, in, os, b_e_nT, &m_b, &b_i)) {
            num_quat_t q;
            if (!est_k_dot_close(est_k_dot(&m_b, &s_b), est_k_dot(&b_i, &e->sun_i))) {
                adcs_count(&c->cnt.sun_rejected); /* the pair's angle is not the references' */
            } else if (est_k_triad(&q, &m_b, &s_b, &b_i, &e->sun_i) != ADCS_OK) {
                adcs_count(&c->cnt.triad_failed);
            } else if (est_mekf_start(&e->k, &p->mekf, &q) == ADCS_OK) {
                adcs_count(&c->cnt.triad);
                c->t_us = t;
                c->vec = (uint8_t)EST_VEC_TRIAD;
            }
        }
    } else if (!folded) {
        const bool odd = ((t / p->cycle_us) & 1u) != 0u;
        if (odd && sun_vector(e, p, in, os, &s_b)) {
            update(e, p, MEKF_MEAS_SUN, &s_b, &e->sun_i);
        } else if (mag_usable && mag_vector(e, in, os, b_e_nT, &m_b, &b_i)) {
            update(e, p, MEKF_MEAS_MAG, &m_b, &b_i);
        }
    }
    /* 6. the estimate at t */
    e->q_bi = e->k.q_bi;
    e->w_bi_b_rad_s = know_k_sub(&e->gyro_rad_s, &e->k.bias_rad_s);
    if (in->gyro != 0) {
        if (!c->have_lp) {
            e->w_lp_rad_s = e->w_bi_b_rad_s;
            c->have_lp = true;
        }
        know_k_lowpass(&e->w_lp_rad_s, &e->w_bi_b_rad_s, kp->rate_shift);
    }
    return ADCS_OK;
}

bool adcs_est_num_valid(const est_t *e, const know_params_t *kp, uint64_t t_us)
{
    return mekf_valid(e->k.c.flag) && gyro_fresh(&e->c, kp, t_us);
}

adcs_status_t adcs_est_num_rdip(est_t *e, const adcs_est_params_t *p,
                                const fsw_law_in_t *in, bool use, bool mag_ok,
                                const num_quat_t *q_bi, const num_vec3_t *w_b,
                                const num_orb_state_t *os, const int32_t m_uAm2[3],
                                bool on)
{
    if (e == 0 || p == 0 || in == 0 || q_bi == 0 || w_b == 0 || os == 0 || m_uAm2 == 0) {
        return ADCS_E_NULL;
    }
    adcs_est_common_t *c = &e->c;
    const bool valid = use && mag_ok && in->mag != 0 && in->gyro != 0;
    num_vec3_t n_b = {0, 0, 0};
    bool ok = valid;
    if (ok && p->src == (uint8_t)ADCS_KNOW_SRC_MEKF && e->have_nadir) {
        n_b = e->nadir_b;
    } else if (ok) {
        ok = est_nadir(&n_b, q_bi, os) == ADCS_OK;
    }
    const int32_t zero[3] = {0, 0, 0};
    const int32_t *b_nT = in->mag != 0 ? in->mag->b_s_nT : zero;
    const num_vec3_t m = est_k_dipole_mean(on ? m_uAm2 : zero, p->pulse_us, p->cycle_us);
    if (est_k_rdip_step(&e->rd, &p->rdip, w_b, b_nT, &m, &n_b, num_orb_w_o(os), p->cycle_us, ok) !=
        ADCS_OK) {
        adcs_count(&c->cnt.rdip_errors);
        ok = false;
    }
    if (ok) {
        adcs_count(&c->cnt.rdip_steps);
    }
    /* a new interval closed with this window: solve */
    const uint32_t n = e->rd.cnt.intervals;
    if (n != c->rdip_intervals && n >= 3u) {
        c->rdip_intervals = n;
        est_rdip_out_t o;
        if (est_k_rdip_solve(&o, &e->rd, &p->rdip) == ADCS_OK) {
            e->m_res_Am2 = o.m_res_Am2;
            c->rdip_have = true;
            c->rdip_valid = o.valid;
            adcs_count(&c->cnt.rdip_solves);
        } else {
            adcs_count(&c->cnt.rdip_errors);
        }
    }
    return ADCS_OK;
}

bool adcs_est_num_m_res(const est_t *e, const adcs_est_params_t *p, int32_t m_uAm2[3])
{
    if (!p->rdip_on || !e->c.rdip_valid || p->pulse_us == 0u) {
        return false;
    }
    /* the residual acts the whole cycle, the coils only for the pulse: the pulse carries
     * m_res cycle / pulse, so that the cycle's mean cancels it (|m_res| < 128 A m^2 in uA m^2
     * times a cycle of at most 10^7 us stays below 2^61) */
    const int32_t m[3] = {num_dipole_to_uAm2(e->m_res_Am2.x), num_dipole_to_uAm2(e->m_res_Am2.y),
                          num_dipole_to_uAm2(e->m_res_Am2.z)};
    for (int i = 0; i < 3; i++) {
        const int64_t v = (int64_t)m[i] * (int64_t)p->cycle_us;
        const int64_t d = (int64_t)p->pulse_us;
        const int64_t r = v >= 0 ? (v + d / 2) / d : -((-v + d / 2) / d);
        m_uAm2[i] = (int32_t)(r > INT32_MAX ? INT32_MAX : (r < -INT32_MAX ? -INT32_MAX : r));
    }
    return true;
}

void adcs_est_num_tlm(const est_t *e, const adcs_est_params_t *p, fsw_est_tlm_t *t)
{
    const adcs_est_common_t *c = &e->c;
    memset(t, 0, sizeof(*t));
    if (c->rdip_have) {
        t->m_res_uAm2[0] = num_dipole_to_uAm2(e->m_res_Am2.x);
        t->m_res_uAm2[1] = num_dipole_to_uAm2(e->m_res_Am2.y);
        t->m_res_uAm2[2] = num_dipole_to_uAm2(e->m_res_Am2.z);
        t->rdip = (uint8_t)(!c->rdip_valid ? 1u : (p->rdip_on ? 3u : 2u));
    }
    t->src = p->src;
    if (p->src == (uint8_t)ADCS_KNOW_SRC_MEKF) {
        t->filter = (uint8_t)e->k.c.flag;
        t->lit = c->lit;
        t->vec = c->vec;
        t->nis_q16 = e->k.c.nis_ewma_q16;
    }
}
