/*
 * The ADCS application, fixed point (adcs/adcs_app.h).
 */
#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/igrf.h"
#include "adcs/qformat.h"

adcs_status_t adcs_app_fixed_init(adcs_app_fixed_t *a, const adcs_app_fixed_params_t *p)
{
    if (a == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    memset(a, 0, sizeof(*a));
    if (pointing_fixed_params_validate(&p->point) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = adcs_app_common_init(&a->c, &p->c);
    if (st == ADCS_OK) {
        st = orb_fixed_init(&a->orb, &p->c.uplink);
    }
    if (st == ADCS_OK) {
        st = ctrl_law_fixed_init(&a->bdot, &p->bdot);
    }
    if (st != ADCS_OK) {
        return st;
    }
    a->p = *p;
    know_fixed_init(&a->know);
    return ADCS_OK;
}

/* [A m^2, Q7.24] -> [uA m^2], rounded. */
static int32_t to_uAm2(int32_t m)
{
    return (int32_t)fx_rshift_round((int64_t)m * 1000000, FX_DIPOLE_FRAC);
}

adcs_status_t adcs_app_fixed(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    adcs_app_fixed_t *a = ctx;
    if (a == 0 || in == 0 || out == 0) {
        return ADCS_E_NULL;
    }
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u;
    out->enable = false;
    /* 1. orbit */
    orb_fixed_state_t os;
    if (orb_fixed_at(&a->orb, in->t_us, &os) != ADCS_OK) {
        a->c.cnt.orb_errors++;
    }
    /* 2. knowledge */
    (void)know_fixed_update(&a->know, &a->p.c.know, in->t_us, in->gyro, in->quat);
    /* 3. expected field magnitude */
    int32_t b_exp_nT = 0;
    igrf_field_fixed_t bf;
    const igrf_tab_fixed_t *tab = &IGRF_TAB_FIXED_FLIGHT;
    if (igrf_ecef_fixed(&bf, tab, tab->nmax, os.year_q20, os.r_e_m) == ADCS_OK) {
        const vec3_fx_t be = {bf.e_nT[0], bf.e_nT[1], bf.e_nT[2]};
        int32_t n_q12;
        if (fx_vec3_norm(&n_q12, &be) == ADCS_OK) {
            b_exp_nT = n_q12 >> FX_FIELD_FRAC;
        }
    } else {
        a->c.cnt.igrf_errors++;
    }
    /* 4-5. mode */
    const bool att_valid = know_valid(a->know.c.flag);
    const adcs_mode_t mode = adcs_app_common_mode(&a->c, &a->p.c, in, b_exp_nT, att_valid);
    const bool mag_ok = a->c.tlm.mag_ok;
    /* onboard q_po = q_pi q_io (eq. 3.33 through quat_comp), body = principal */
    quat_fx_t q_io, q_po;
    (void)fx_quat_conj(&q_io, &os.q_oi);
    (void)fx_quat_comp(&q_po, &a->know.q_bi, &q_io);
    a->c.tlm.q_po = q_po;
    a->c.tlm.w_o_q28 = os.w_o_q28;
    a->c.tlm.know = a->know.c.flag;
    a->c.tlm.unc_urad = a->know.c.unc_urad;
    /* 6. the law of the mode */
    if (mode == ADCS_MODE_DETUMBLE) {
        fsw_law_in_t li = *in;
        li.mode = (uint8_t)FSW_MODE_DETUMBLE;
        li.mag = mag_ok ? in->mag : 0;
        (void)ctrl_law_fixed(&a->bdot, &li, out);
    } else if (mode == ADCS_MODE_POINTING && mag_ok && att_valid) {
        bool sat = false;
        const vec3_fx_t b = {fx_convert(in->mag->b_s_nT[0], 0u, FX_FIELD_FRAC, &sat),
                             fx_convert(in->mag->b_s_nT[1], 0u, FX_FIELD_FRAC, &sat),
                             fx_convert(in->mag->b_s_nT[2], 0u, FX_FIELD_FRAC, &sat)};
        vec3_fx_t m;
        const adcs_status_t st =
            pointing_fixed_step(&a->p.point, &a->know.w_lp_rad_s, &q_po, os.w_o_q28, &b, &m);
        if (st == ADCS_OK || st == ADCS_E_SATURATED) {
            out->m_uAm2[0] = to_uAm2(m.x);
            out->m_uAm2[1] = to_uAm2(m.y);
            out->m_uAm2[2] = to_uAm2(m.z);
            out->enable = true;
            a->c.cnt.pointing_steps++;
        } else {
            a->c.cnt.pointing_errors++;
        }
    }
    out->set_mode = true;
    out->mode = (uint8_t)mode;
    return ADCS_OK;
}
