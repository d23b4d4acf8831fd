/*
 * The ADCS application, single precision (adcs/adcs_app.h). The onboard orbit and the mode
 * logic are the integer units both builds share; their Q1.30/Q3.28 outputs are read as floats.
 */
#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/igrf_float.h"
#include "adcs/qformat.h"

adcs_status_t adcs_app_float_init(adcs_app_float_t *a, const adcs_app_float_params_t *p)
{
    if (a == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    memset(a, 0, sizeof(*a));
    if (pointing_float_params_validate(&p->point) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = adcs_app_common_init(&a->c, &p->c);
    if (st == ADCS_OK) {
        st = orb_float_init(&a->orb, &p->c.uplink);
    }
    if (st == ADCS_OK) {
        st = ctrl_law_float_init(&a->bdot, &p->bdot);
    }
    if (st != ADCS_OK) {
        return st;
    }
    a->p = *p;
    know_float_init(&a->know);
    return ADCS_OK;
}

static int32_t to_uAm2(float m)
{
    const float u = m * 1e6f;
    return (int32_t)(u >= 0.0f ? u + 0.5f : u - 0.5f);
}

static int32_t to_q30(float v)
{
    const float u = v * 1073741824.0f;
    return (int32_t)(u >= 0.0f ? u + 0.5f : u - 0.5f);
}

adcs_status_t adcs_app_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    adcs_app_float_t *a = ctx;
    if (a == 0 || in == 0 || out == 0) {
        return ADCS_E_NULL;
    }
    out->m_uAm2[0] = out->m_uAm2[1] = out->m_uAm2[2] = 0;
    out->duration_ms = 0u;
    out->enable = false;
    orb_float_state_t os;
    if (orb_float_at(&a->orb, in->t_us, &os) != ADCS_OK) {
        a->c.cnt.orb_errors++;
    }
    (void)know_float_update(&a->know, &a->p.c.know, in->t_us, in->gyro, in->quat);
    int32_t b_exp_nT = 0;
    igrf_field_float_t bf;
    const igrf_tab_float_t *tab = &IGRF_TAB_FLOAT_FLIGHT;
    if (igrf_ecef_float(&bf, tab, tab->nmax, os.year, os.r_e_m) == ADCS_OK) {
        const vec3_fl_t be = {bf.e_nT[0], bf.e_nT[1], bf.e_nT[2]};
        float n;
        if (fl_vec3_norm(&n, &be) == ADCS_OK) {
            b_exp_nT = (int32_t)(n + 0.5f);
        }
    } else {
        a->c.cnt.igrf_errors++;
    }
    const bool att_valid = know_valid(a->know.c.flag);
    const adcs_mode_t mode = adcs_app_common_mode(&a->c, &a->p.c, in, b_exp_nT, att_valid);
    const bool mag_ok = a->c.tlm.mag_ok;
    const quat_fl_t q_io = {os.q_oi.q0, -os.q_oi.q1, -os.q_oi.q2, -os.q_oi.q3};
    quat_fl_t q_po;
    (void)fl_quat_comp(&q_po, &a->know.q_bi, &q_io);
    const float w_o = os.w_o_rad_s;
    a->c.tlm.q_po = (quat_fx_t){to_q30(q_po.q0), to_q30(q_po.q1), to_q30(q_po.q2), to_q30(q_po.q3)};
    a->c.tlm.w_o_q28 = (int32_t)(w_o * (float)(1 << FX_RATE_FRAC));
    a->c.tlm.know = a->know.c.flag;
    a->c.tlm.unc_urad = a->know.c.unc_urad;
    if (mode == ADCS_MODE_DETUMBLE) {
        fsw_law_in_t li = *in;
        li.mode = (uint8_t)FSW_MODE_DETUMBLE;
        li.mag = mag_ok ? in->mag : 0;
        (void)ctrl_law_float(&a->bdot, &li, out);
    } else if (mode == ADCS_MODE_POINTING && mag_ok && att_valid) {
        const vec3_fl_t b = {(float)in->mag->b_s_nT[0], (float)in->mag->b_s_nT[1],
                             (float)in->mag->b_s_nT[2]};
        vec3_fl_t m;
        const adcs_status_t st =
            pointing_float_step(&a->p.point, &a->know.w_lp_rad_s, &q_po, w_o, &b, &m);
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
