/*
 * The ADCS application: the integer steps shared by both builds (adcs/adcs_app.h); the cycle
 * itself is adcs_app_num.c.
 */
#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/counter.h"

const mode_params_t adcs_app_mode_params_10hz = {
    .rate_src = MODE_RATE_SRC_GYRO,
    .filter_shift = 3u,          /* 0.8 s time constant at 10 Hz */
    .rate_enter = 8727u,         /* 0.5 deg/s [urad/s] */
    .rate_exit = 26180u,         /* 1.5 deg/s */
    .enter_dwell_cycles = 600u,  /* 60 s */
    .exit_dwell_cycles = 300u,   /* 30 s */
    .safe_min_cycles = 20u,      /* 2 s */
    .mag_ok_cycles = 10u,        /* 1 s */
    .mag_loss_cycles = 10u,      /* 1 s */
    .att_ok_cycles = 10u,        /* 1 s */
    .att_loss_cycles = 100u,     /* 10 s */
};

adcs_status_t adcs_app_common_params_validate(const adcs_app_common_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (mode_params_validate(&p->mode) != ADCS_OK || know_params_validate(&p->know) != ADCS_OK ||
        p->mag_tol_pct < 1u || p->mag_tol_pct > 100u || adcs_est_params_validate(&p->est) != ADCS_OK ||
        (p->fdir.coil_na_cm2 != 0u && fdir_params_validate(&p->fdir) != ADCS_OK)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t adcs_app_common_init(adcs_app_common_t *c, const adcs_app_common_params_t *p)
{
    if (c == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (adcs_app_common_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    memset(c, 0, sizeof(*c));
    mode_init(&c->mode);
    fdir_init(&c->fdir);
    return ADCS_OK;
}

mode_cmd_t adcs_app_mode_cmd(uint8_t fsw_cmd)
{
    switch (fsw_cmd) {
    case FSW_MODE_SAFE:
        return MODE_CMD_SAFE;
    case FSW_MODE_DETUMBLE:
        return MODE_CMD_DETUMBLE;
    case FSW_MODE_POINTING:
        return MODE_CMD_POINTING;
    case FSW_MODE_SCRIPTED:
        return MODE_CMD_AUTO; /* the 4th value of OBC_MODE_CMD_MODE releases the hold */
    default:
        return MODE_CMD_NONE;
    }
}

static uint32_t norm_nT(const int32_t b[3])
{
    uint64_t s = 0u;
    for (int i = 0; i < 3; i++) {
        s += (uint64_t)((int64_t)b[i] * b[i]);
    }
    return drv_isqrt64(s);
}

bool adcs_app_common_mag(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                         const fsw_law_in_t *in, int32_t b_exp_nT)
{
    const drv_mag_sample_t *m = in->mag;
    bool mag_ok = false;
    adcs_count(&c->cnt.cycles);
    c->tlm.b_meas_nT = 0;
    if (m == 0) {
        adcs_count(&c->cnt.mag_missing);
    } else if (ctrl_law_stuck_update(&c->stuck, m->b_s_nT)) {
        adcs_count(&c->cnt.mag_stuck);
    } else if (m->coils_active || m->saturated) {
        adcs_count(&c->cnt.mag_flagged);
    } else {
        const uint32_t bm = norm_nT(m->b_s_nT);
        c->tlm.b_meas_nT = (int32_t)bm;
        const int64_t diff = (int64_t)bm - (int64_t)b_exp_nT;
        const int64_t ad = diff < 0 ? -diff : diff;
        if (b_exp_nT > 0 && ad * 100 > (int64_t)p->mag_tol_pct * b_exp_nT) {
            adcs_count(&c->cnt.mag_implausible);
        } else {
            mag_ok = true;
            adcs_count(&c->cnt.mag_used);
        }
    }
    c->tlm.mag_ok = mag_ok;
    c->tlm.b_exp_nT = b_exp_nT;
    return mag_ok;
}

adcs_mode_t adcs_app_common_step(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                                 const fsw_law_in_t *in, bool att_valid)
{
    const bool att_fresh = in->gyro != 0 && att_valid;
    if (att_fresh) {
        adcs_count(&c->cnt.att_used);
    }
    const mode_input_t mi = {
        .mag_fresh = c->tlm.mag_ok,
        .att_fresh = att_fresh,
        .rate_urad_s = know_gyro_norm_urad_s(in->gyro),
        .dbdt_nT_s = 0u,
        .cmd = adcs_app_mode_cmd(in->mode_cmd),
    };
    const adcs_status_t st = mode_step(&c->mode, &p->mode, &mi);
    if (st == ADCS_E_STATE) {
        adcs_count(&c->cnt.cmd_rejected);
    } else if (st != ADCS_OK) {
        adcs_count(&c->cnt.mode_errors);
    }
    c->tlm.mode = (uint8_t)c->mode.mode;
    return c->mode.mode;
}

adcs_mode_t adcs_app_common_mode(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                                 const fsw_law_in_t *in, int32_t b_exp_nT, bool att_valid)
{
    (void)adcs_app_common_mag(c, p, in, b_exp_nT);
    return adcs_app_common_step(c, p, in, att_valid);
}

fsw_law_in_t adcs_app_fdir_mask(const adcs_app_common_t *c, const fsw_law_in_t *in)
{
    fsw_law_in_t m = *in;
    const fdir_state_t *s = &c->fdir;
    if (fdir_excluded(s, FDIR_U_MAG)) {
        m.mag = 0;
    }
    if (fdir_excluded(s, FDIR_U_ASB) || fdir_excluded(s, FDIR_U_GYRO)) {
        m.gyro = 0;
        m.quat = 0;
    }
    if (fdir_excluded(s, FDIR_U_CSS)) {
        m.css = 0;
    }
    return m;
}

void adcs_app_common_fdir(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                          const fsw_law_in_t *in, int32_t b_exp_nT, fdir_input_t *f)
{
    const drv_mag_sample_t *m = in->mag;
    f->b_s_nT = m != 0 ? m->b_s_nT : 0;
    f->mag_judged = m != 0 && !m->coils_active && !m->saturated;
    f->b_meas_nT = 0;
    if (f->mag_judged) {
        /* the plausibility check's norm when it formed one this cycle (the same sample) */
        f->b_meas_nT = c->tlm.b_meas_nT != 0 ? c->tlm.b_meas_nT : (int32_t)norm_nT(m->b_s_nT);
    }
    f->b_exp_nT = b_exp_nT;
    f->w_urad_s = in->gyro != 0 ? in->gyro->w_bi_g_urad_s : 0;
    f->q_q30 = in->quat != 0 ? in->quat->q_si : 0;
    f->t_us = in->t_us;
    f->i_uA = 0;
    f->i_limited = false;
    if (in->mtq != 0 && in->mtq->t_us != c->fdir_mtq_t_us) {
        c->fdir_mtq_t_us = in->mtq->t_us;
        f->i_uA = in->mtq->i_uA;
        f->i_limited = in->mtq->limited;
    }
    fdir_step(&c->fdir, &p->fdir, f);
}

void adcs_app_common_fdir_out(adcs_app_common_t *c, fsw_law_out_t *out, bool coils_on)
{
    for (int i = 0; i < 3; i++) {
        if (fdir_excluded(&c->fdir, (fdir_unit_t)(FDIR_U_COIL_X + i))) {
            out->m_uAm2[i] = 0;
        }
    }
    fdir_command(&c->fdir, out->m_uAm2, coils_on);
    fdir_event_t e;
    if (fdir_pop(&c->fdir, &e)) {
        out->fdir = (fsw_fdir_tlm_t){e.kind, e.unit, e.test, e.axis, (uint8_t)c->fdir.excluded,
                                     c->fdir.cnt.detections, c->fdir.cnt.isolations,
                                     c->fdir.cnt.recoveries};
    }
}
