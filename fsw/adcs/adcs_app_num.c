/*
 * The ADCS application (adcs/adcs_app.h), one source for both number systems (adcs/num.h):
 * compiled with ADCS_NUM_FIXED it is adcs_app_fixed_init / adcs_app_fixed, with ADCS_NUM_FLOAT
 * adcs_app_float_init / adcs_app_float. The integer steps both share (plausibility, stuck
 * watch, mode manager) are adcs_app.c; the onboard orbit, knowledge, IGRF and the laws are
 * reached through the number system's names.
 */
#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/counter.h"
#include "adcs/num.h"

#ifdef ADCS_NUM_FIXED
typedef adcs_app_fixed_t app_t;                       /* adcs/adcs_app.h */
typedef adcs_app_fixed_params_t app_params_t;
#define adcs_app_num_init adcs_app_fixed_init
#define adcs_app_num_set_params adcs_app_fixed_set_params
#define adcs_app_num adcs_app_fixed
/* the twin units it calls */
typedef ctrl_law_fixed_t app_ctrl_law_t;              /* adcs/ctrl_law.h */
typedef rdip_fixed_t app_rdip_t;                      /* adcs/rdip.h */
#define app_ctrl_law_init ctrl_law_fixed_init
#define app_ctrl_law ctrl_law_fixed
#define app_know_init know_fixed_init                 /* adcs/know.h */
#define app_know_update know_fixed_update
#define app_est_init adcs_est_fixed_init              /* adcs/adcs_est.h */
#define app_est_rdip_reset adcs_est_fixed_rdip_reset
#define app_est_know adcs_est_fixed_know
#define app_est_valid adcs_est_fixed_valid
#define app_est_m_res adcs_est_fixed_m_res
#define app_est_rdip adcs_est_fixed_rdip
#define app_est_tlm adcs_est_fixed_tlm
#else
typedef adcs_app_float_t app_t;
typedef adcs_app_float_params_t app_params_t;
#define adcs_app_num_init adcs_app_float_init
#define adcs_app_num_set_params adcs_app_float_set_params
#define adcs_app_num adcs_app_float
typedef ctrl_law_float_t app_ctrl_law_t;
typedef rdip_float_t app_rdip_t;
#define app_ctrl_law_init ctrl_law_float_init
#define app_ctrl_law ctrl_law_float
#define app_know_init know_float_init
#define app_know_update know_float_update
#define app_est_init adcs_est_float_init
#define app_est_rdip_reset adcs_est_float_rdip_reset
#define app_est_know adcs_est_float_know
#define app_est_valid adcs_est_float_valid
#define app_est_m_res adcs_est_float_m_res
#define app_est_rdip adcs_est_float_rdip
#define app_est_tlm adcs_est_float_tlm
#endif

adcs_status_t adcs_app_num_init(app_t *a, const app_params_t *p)
{
    if (a == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    memset(a, 0, sizeof(*a));
    if (num_pointing_params_validate(&p->point) != ADCS_OK ||
        num_pointing_tilt_validate(&p->tilt) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = adcs_app_common_init(&a->c, &p->c);
    if (st == ADCS_OK) {
        st = num_orb_init(&a->orb, &p->c.uplink);
    }
    if (st == ADCS_OK) {
        st = app_ctrl_law_init(&a->bdot, &p->bdot);
    }
    if (st != ADCS_OK) {
        return st;
    }
    a->p = *p;
    app_know_init(&a->know);
    app_est_init(&a->est);
    return ADCS_OK;
}

adcs_status_t adcs_app_num_set_params(app_t *a, const app_params_t *p)
{
    if (a == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    /* every table first: a refused set changes nothing */
    num_orb_t orb;
    app_ctrl_law_t bdot;
    if (num_pointing_params_validate(&p->point) != ADCS_OK ||
        num_pointing_tilt_validate(&p->tilt) != ADCS_OK ||
        adcs_app_common_params_validate(&p->c) != ADCS_OK || num_orb_init(&orb, &p->c.uplink) != ADCS_OK ||
        app_ctrl_law_init(&bdot, &p->bdot) != ADCS_OK) {
        adcs_count(&a->c.cnt.param_refused);
        return ADCS_E_PARAM;
    }
    const app_params_t old = a->p;
    if (memcmp(&old.c.uplink, &p->c.uplink, sizeof(old.c.uplink)) != 0) {
        a->orb = orb;
    }
    if (memcmp(&old.bdot, &p->bdot, sizeof(old.bdot)) != 0) {
        bdot.cnt = a->bdot.cnt;
        a->bdot = bdot;
    }
    const adcs_est_params_t *eo = &old.c.est, *en = &p->c.est;
    if (eo->src != en->src) {
        /* the new source starts from nothing; the residual dipole (either source) is kept */
        app_know_init(&a->know);
        const app_rdip_t rd = a->est.rd;
        const adcs_est_common_t keep = a->est.c;
        const num_vec3_t m = a->est.m_res_Am2;
        app_est_init(&a->est);
        a->est.rd = rd;
        a->est.m_res_Am2 = m;
        a->est.c.rdip_intervals = keep.rdip_intervals;
        a->est.c.rdip_have = keep.rdip_have;
        a->est.c.rdip_valid = keep.rdip_valid;
        a->est.c.cnt = keep.cnt;
    }
    if (memcmp(&eo->rdip, &en->rdip, sizeof(eo->rdip)) != 0 || eo->cycle_us != en->cycle_us ||
        eo->pulse_us != en->pulse_us) {
        app_est_rdip_reset(&a->est);
    }
    /* the mode table, the knowledge's, the pointing law's and the calibrations take effect as
     * they are: their state is kept */
    a->p = *p;
    adcs_count(&a->c.cnt.param_sets);
    return ADCS_OK;
}

/* Step 2: the truncated IGRF at the onboard position and date, Earth frame; false (and
 * counted) when the model has no answer. *b_exp_nT: its magnitude [nT], 0 without one. */
static bool expected_field(app_t *a, const num_orb_state_t *os, num_vec3_t *b_e, int32_t *b_exp_nT)
{
    num_igrf_field_t bf;
    num_t n;
    *b_exp_nT = 0;
    if (num_igrf_flight(&bf, os) != ADCS_OK) {
        adcs_count(&a->c.cnt.igrf_errors);
        return false;
    }
    *b_e = num_igrf_ecef(&bf);
    if (num_vec3_norm(&n, b_e) != ADCS_OK) {
        adcs_count(&a->c.cnt.igrf_errors);
        return false;
    }
    *b_exp_nT = num_field_norm_to_nT(n);
    return true;
}

/* q_po = q_pi q_io (eq. 3.33 through quat_comp), body = principal. ADCS_OK, ADCS_E_SATURATED
 * (written, clipped), or the kernel's error (q_po not written). */
static adcs_status_t attitude_lvlh(num_quat_t *q_po, const num_quat_t *q_pi,
                                   const num_quat_t *q_oi)
{
    num_quat_t q_io;
    const adcs_status_t st = num_quat_conj(&q_io, q_oi);
    if (st != ADCS_OK && st != ADCS_E_SATURATED) {
        return st;
    }
    const adcs_status_t sc = num_quat_comp(q_po, q_pi, &q_io);
    return sc != ADCS_OK ? sc : st;
}

/* What the cycle's knowledge gives the laws and the residual-dipole estimator. */
typedef struct {
    num_quat_t q_bi;
    const num_vec3_t *w_b;      /* gyro less bias */
    const num_vec3_t *w_lp;     /* ... low-passed, for control */
    bool valid;
} knowledge_t;

/* Step 4: the knowledge of the parameters' source. */
static knowledge_t knowledge(app_t *a, const fsw_law_in_t *in, bool mag_ok,
                             const num_orb_state_t *os, const num_vec3_t *b_e)
{
    const adcs_app_common_params_t *cp = &a->p.c;
    knowledge_t k;
    if (cp->est.src == (uint8_t)ADCS_KNOW_SRC_MEKF) {
        if (app_est_know(&a->est, &cp->est, &cp->know, in, mag_ok, os, b_e) != ADCS_OK) {
            adcs_count(&a->c.cnt.know_errors);
        }
        k = (knowledge_t){a->est.q_bi, &a->est.w_bi_b_rad_s, &a->est.w_lp_rad_s,
                          app_est_valid(&a->est, &cp->know, in->t_us)};
        a->c.tlm.know = adcs_est_know_flag(a->est.k.c.flag, a->est.c.vec);
        a->c.tlm.unc_urad = a->est.k.c.att_sigma_max_urad;
        return k;
    }
    if (app_know_update(&a->know, &cp->know, in->t_us, in->gyro, in->quat) != ADCS_OK) {
        adcs_count(&a->c.cnt.know_errors);
    }
    k = (knowledge_t){a->know.q_bi, &a->know.w_bi_b_rad_s, &a->know.w_lp_rad_s,
                      know_valid(a->know.c.flag)};
    a->c.tlm.know = a->know.c.flag;
    a->c.tlm.unc_urad = a->know.c.unc_urad;
    return k;
}

/* Step 6: the residual-dipole estimate subtracted from the pointing command, each axis
 * clipped to the law's limit (counted as a saturated command). */
static void subtract_residual(app_t *a, fsw_law_out_t *out)
{
    int32_t m_res[3];
    if (!app_est_m_res(&a->est, &a->p.c.est, m_res)) {
        return;
    }
    const num_t lim[3] = {a->p.point.m_max_Am2.x, a->p.point.m_max_Am2.y, a->p.point.m_max_Am2.z};
    bool clipped = false;
    for (int i = 0; i < 3; i++) {
        const int64_t l = num_dipole_to_uAm2(lim[i]);
        int64_t m = (int64_t)out->m_uAm2[i] - m_res[i];
        if (m > l || m < -l) {
            m = m > l ? l : -l;
            clipped = true;
        }
        out->m_uAm2[i] = (int32_t)m;
    }
    if (clipped) {
        adcs_count(&a->c.cnt.pointing_saturated);
    }
    adcs_count(&a->est.c.cnt.rdip_subtracted);
}

/* Step 6 in POINTING: the energy law (or the tilt hold) on this cycle's sample (mag_ok) with valid knowledge. */
static void pointing(app_t *a, const fsw_law_in_t *in, const num_quat_t *q_po,
                     const num_vec3_t *w_lp, const num_orb_state_t *os, fsw_law_out_t *out)
{
    bool sat = false;
    const num_vec3_t b = {num_field_from_nT(in->mag->b_s_nT[0], &sat),
                          num_field_from_nT(in->mag->b_s_nT[1], &sat),
                          num_field_from_nT(in->mag->b_s_nT[2], &sat)};
    if (sat) {
        adcs_count(&a->c.cnt.field_clipped);
    }
    num_vec3_t m;
    const adcs_status_t st =
        a->p.tilt.on != 0u
            ? num_pointing_tilt_step(&a->tilt, &a->p.tilt, &a->p.point, w_lp, q_po, num_orb_w_o(os),
                                     &b, in->t_us, &m)
            : num_pointing_step(&a->p.point, w_lp, q_po, num_orb_w_o(os), &b, &m);
    if (st != ADCS_OK && st != ADCS_E_SATURATED) {
        adcs_count(&a->c.cnt.pointing_errors);
        return;
    }
    if (st == ADCS_E_SATURATED) {
        adcs_count(&a->c.cnt.pointing_saturated);
    }
    out->m_uAm2[0] = num_dipole_to_uAm2(m.x);
    out->m_uAm2[1] = num_dipole_to_uAm2(m.y);
    out->m_uAm2[2] = num_dipole_to_uAm2(m.z);
    out->enable = true;
    subtract_residual(a, out);
    adcs_count(&a->c.cnt.pointing_steps);
}

adcs_status_t adcs_app_num(void *ctx, const fsw_law_in_t *in_raw, fsw_law_out_t *out)
{
    app_t *a = ctx;
    if (a == 0 || in_raw == 0 || out == 0) {
        return ADCS_E_NULL;
    }
    /* 0. without the units fault management excluded */
    const fsw_law_in_t fin = adcs_app_fdir_mask(&a->c, in_raw);
    const fsw_law_in_t *in = &fin;
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u;
    out->enable = false;
    out->fdir = (fsw_fdir_tlm_t){0};
    /* 1. orbit */
    num_orb_state_t os;
    if (num_orb_at(&a->orb, in->t_us, &os) != ADCS_OK) {
        adcs_count(&a->c.cnt.orb_errors);
    }
    /* 2. the field */
    num_vec3_t b_e;
    int32_t b_exp_nT;
    const bool have_b = expected_field(a, &os, &b_e, &b_exp_nT);
    /* 3. the sample */
    const bool mag_ok = adcs_app_common_mag(&a->c, &a->p.c, in, b_exp_nT);
    /* 4. knowledge, then fault management on what it saw */
    const mekf_counters_t mc = a->est.k.c.cnt;
    const uint32_t kn = a->know.c.innovations;
    a->know.c.fix_monitor = fdir_excluded(&a->c.fdir, FDIR_U_STAR);
    /* innovations are judged once the filter has converged since its start (a fault drops
     * it to CONVERGING: still judged), not while it first converges */
    if (a->est.k.c.flag == MEKF_CONVERGED) {
        a->c.fdir_conv = true;
    } else if (a->est.k.c.flag != MEKF_CONVERGING) {
        a->c.fdir_conv = false;
    }
    const bool conv = a->c.fdir_conv;
    const knowledge_t k = knowledge(a, in, mag_ok, &os, have_b ? &b_e : 0);
    {
        const mekf_counters_t *m = &a->est.k.c.cnt;
        const bool mekf = a->p.c.est.src == (uint8_t)ADCS_KNOW_SRC_MEKF;
        fdir_input_t fi = {0};
        fi.star_used = !mekf;
        fi.star_innov = a->know.c.innovations != kn;
        fi.star_innov_urad = a->know.c.innov_urad;
        fi.nis_ready = mekf && conv;
        for (uint8_t v = 0u; mekf && conv && v < (uint8_t)MEKF_MEAS_N; v++) {
            if (m->applied[v] + m->gated[v] != mc.applied[v] + mc.gated[v]) {
                fi.nis_kind = (uint8_t)(v + 1u);
                fi.nis_q16 = a->est.k.c.last_nis_q16;
            }
        }
        adcs_app_common_fdir(&a->c, &a->p.c, in_raw, have_b ? b_exp_nT : 0, &fi);
    }
    bool att_valid = k.valid;
    /* 5. mode */
    const adcs_mode_t mode = adcs_app_common_step(&a->c, &a->p.c, in, att_valid);
    num_quat_t q_po = k.q_bi;
    const adcs_status_t sq = attitude_lvlh(&q_po, &k.q_bi, &os.q_oi);
    if (sq != ADCS_OK) {
        adcs_count(&a->c.cnt.att_errors);
        if (sq != ADCS_E_SATURATED) {
            att_valid = false; /* no q_po this cycle: no pointing on it */
        }
    }
    a->c.tlm.q_po = num_quat_to_q30(&q_po);
    a->c.tlm.w_o_q28 = num_rate_to_q28(num_orb_w_o(&os));
    /* 6. the law of the mode */
    if (mode == ADCS_MODE_DETUMBLE) {
        fsw_law_in_t li = *in;
        li.mode = (uint8_t)FSW_MODE_DETUMBLE;
        li.mag = mag_ok ? in->mag : 0;
        if (app_ctrl_law(&a->bdot, &li, out) != ADCS_OK) {
            adcs_count(&a->c.cnt.bdot_errors); /* the law left the coils off */
        }
    } else if (mode == ADCS_MODE_POINTING && mag_ok && att_valid) {
        pointing(a, in, &q_po, k.w_lp, &os, out);
    }
    /* 7. the residual dipole on this cycle (the coils' command as sent: SAFE forces them off;
     * the coils fault management excluded commanded 0) */
    const bool coils = out->enable && mode != ADCS_MODE_SAFE;
    adcs_app_common_fdir_out(&a->c, out, coils);
    if (app_est_rdip(&a->est, &a->p.c.est, in, att_valid && mode != ADCS_MODE_DETUMBLE,
                     mag_ok, &k.q_bi, k.w_b, &os, out->m_uAm2, coils) != ADCS_OK) {
        adcs_count(&a->c.cnt.know_errors);
    }
    app_est_tlm(&a->est, &a->p.c.est, &a->c.tlm.est);
    a->c.est_cnt = a->est.c.cnt;
    out->est = a->c.tlm.est;
    out->set_mode = true;
    out->mode = (uint8_t)mode;
    return ADCS_OK;
}
