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

typedef ADCS_NUM_NAME(adcs_app, _t) app_t;
typedef ADCS_NUM_NAME(adcs_app, _params_t) app_params_t;

adcs_status_t ADCS_NUM_NAME(adcs_app, _init)(app_t *a, const app_params_t *p)
{
    if (a == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    memset(a, 0, sizeof(*a));
    if (num_pointing_params_validate(&p->point) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = adcs_app_common_init(&a->c, &p->c);
    if (st == ADCS_OK) {
        st = num_orb_init(&a->orb, &p->c.uplink);
    }
    if (st == ADCS_OK) {
        st = ADCS_NUM_NAME(ctrl_law, _init)(&a->bdot, &p->bdot);
    }
    if (st != ADCS_OK) {
        return st;
    }
    a->p = *p;
    ADCS_NUM_NAME(know, _init)(&a->know);
    return ADCS_OK;
}

/* Step 3: |B_exp| [nT] of the truncated IGRF at the onboard position and date; 0 (and
 * counted) when the model has no answer. */
static int32_t expected_field_nT(app_t *a, const num_orb_state_t *os)
{
    num_igrf_field_t bf;
    if (num_igrf_flight(&bf, os) != ADCS_OK) {
        adcs_count(&a->c.cnt.igrf_errors);
        return 0;
    }
    const num_vec3_t be = num_igrf_ecef(&bf);
    num_t n;
    if (num_vec3_norm(&n, &be) != ADCS_OK) {
        adcs_count(&a->c.cnt.igrf_errors);
        return 0;
    }
    return num_field_norm_to_nT(n);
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

/* Step 6 in POINTING: the energy law on this cycle's sample (mag_ok) with valid knowledge. */
static void pointing(app_t *a, const fsw_law_in_t *in, const num_quat_t *q_po,
                     const num_orb_state_t *os, fsw_law_out_t *out)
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
        num_pointing_step(&a->p.point, &a->know.w_lp_rad_s, q_po, num_orb_w_o(os), &b, &m);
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
    adcs_count(&a->c.cnt.pointing_steps);
}

adcs_status_t ADCS_NUM_NAME(adcs_app, )(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    app_t *a = ctx;
    if (a == 0 || in == 0 || out == 0) {
        return ADCS_E_NULL;
    }
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u;
    out->enable = false;
    /* 1. orbit */
    num_orb_state_t os;
    if (num_orb_at(&a->orb, in->t_us, &os) != ADCS_OK) {
        adcs_count(&a->c.cnt.orb_errors);
    }
    /* 2. knowledge */
    if (ADCS_NUM_NAME(know, _update)(&a->know, &a->p.c.know, in->t_us, in->gyro, in->quat) !=
        ADCS_OK) {
        adcs_count(&a->c.cnt.know_errors);
    }
    /* 3. expected field magnitude */
    const int32_t b_exp_nT = expected_field_nT(a, &os);
    /* 4-5. mode */
    bool att_valid = know_valid(a->know.c.flag);
    const adcs_mode_t mode = adcs_app_common_mode(&a->c, &a->p.c, in, b_exp_nT, att_valid);
    const bool mag_ok = a->c.tlm.mag_ok;
    num_quat_t q_po = a->know.q_bi;
    const adcs_status_t sq = attitude_lvlh(&q_po, &a->know.q_bi, &os.q_oi);
    if (sq != ADCS_OK) {
        adcs_count(&a->c.cnt.att_errors);
        if (sq != ADCS_E_SATURATED) {
            att_valid = false; /* no q_po this cycle: no pointing on it */
        }
    }
    a->c.tlm.q_po = num_quat_to_q30(&q_po);
    a->c.tlm.w_o_q28 = num_rate_to_q28(num_orb_w_o(&os));
    a->c.tlm.know = a->know.c.flag;
    a->c.tlm.unc_urad = a->know.c.unc_urad;
    /* 6. the law of the mode */
    if (mode == ADCS_MODE_DETUMBLE) {
        fsw_law_in_t li = *in;
        li.mode = (uint8_t)FSW_MODE_DETUMBLE;
        li.mag = mag_ok ? in->mag : 0;
        if (ADCS_NUM_NAME(ctrl_law, )(&a->bdot, &li, out) != ADCS_OK) {
            adcs_count(&a->c.cnt.bdot_errors); /* the law left the coils off */
        }
    } else if (mode == ADCS_MODE_POINTING && mag_ok && att_valid) {
        pointing(a, in, &q_po, &os, out);
    }
    out->set_mode = true;
    out->mode = (uint8_t)mode;
    return ADCS_OK;
}
