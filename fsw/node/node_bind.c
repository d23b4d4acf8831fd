/*
 * The parts of the parameter-to-law binding both number systems share: the integer tables
 * (mode manager, knowledge, uplink) as the units take them (adcs/fsw_node.h). Integer only.
 */
#include "node_bind.h"

void node_bind_tilt(const fsw_params_t *p, pointing_tilt_params_t *t)
{
    *t = (pointing_tilt_params_t){p->tilt_on, p->tilt_kp, p->tilt_kd, p->tilt_ki, p->tilt_n_i_max,
                                 p->tilt_kdz};
}

void node_bind_common(const fsw_params_t *p, adcs_app_common_params_t *c)
{
    c->mode = (mode_params_t){
        .rate_src = (mode_rate_src_t)p->mode_rate_src,
        .filter_shift = p->mode_filter_shift,
        .rate_enter = p->mode_rate_enter,
        .rate_exit = p->mode_rate_exit,
        .enter_dwell_cycles = p->mode_enter_dwell,
        .exit_dwell_cycles = p->mode_exit_dwell,
        .safe_min_cycles = p->mode_safe_min,
        .mag_ok_cycles = p->mode_mag_ok,
        .mag_loss_cycles = p->mode_mag_loss,
        .att_ok_cycles = p->mode_att_ok,
        .att_loss_cycles = p->mode_att_loss,
    };
    /* OD_BIND_<UNIT>: a record's members from the fields the dictionary gives them
     * (adcs_od.toml c_init, c_member; adcs/od_gen.h) */
    c->know = (know_params_t){OD_BIND_KNOW(p)};
    c->uplink = (orb_uplink_t){
        .a_m = p->up_a_m,
        .n_rev_day_q32 = p->up_n_rev_day_q32,
        .e_q30 = p->up_e_q30,
        .i_q28 = p->up_i_q28,
        .raan_q28 = p->up_raan_q28,
        .argp_q28 = p->up_argp_q28,
        .m_q28 = p->up_m_q28,
        .t_epoch_us = p->up_t_epoch_us,
        .era0_q28 = p->up_era0_q28,
        .j2 = p->up_j2,
        .year0_q20 = p->up_year0_q20,
    };
    c->mag_tol_pct = p->mag_tol_pct;
    c->fdir = (fdir_params_t){OD_BIND_FDIR(p)};
    adcs_est_params_t *e = &c->est;
    *e = (adcs_est_params_t){OD_BIND_EST(p)};
    e->mekf = (mekf_params_t){OD_BIND_MEKF(p)};
    e->css = (css_params_t){OD_BIND_CSS(p)};
    /* the estimator's inertia is the pointing law's (body = principal axes, both Q11.20) */
    e->rdip = (rdip_params_t){OD_BIND_RDIP(p),
                              .j_b_q20 = {{p->point_inertia_x, 0, 0},
                                          {0, p->point_inertia_y, 0},
                                          {0, 0, p->point_inertia_z}}};
    /* the pulse the core realises: the configured one, cut to end quiet_us before the next
     * SYNC from the command phase on (adcs/fsw_core.h) */
    const uint64_t room = p->cycle_us > (uint64_t)p->quiet_us + p->deadline_us
                              ? (uint64_t)p->cycle_us - p->quiet_us - p->deadline_us
                              : 0u;
    const uint64_t pulse = (uint64_t)p->duration_ms * 1000u;
    e->cycle_us = p->cycle_us;
    e->pulse_us = (uint32_t)((pulse < room ? pulse : room) / 1000u * 1000u);
}

adcs_status_t node_bind_check_common(const adcs_app_common_params_t *c, uint32_t *refusal)
{
    if (mode_params_validate(&c->mode) != ADCS_OK) {
        *refusal = 0x230000u;
        return ADCS_E_PARAM;
    }
    if (know_params_validate(&c->know) != ADCS_OK) {
        *refusal = 0x240000u;
        return ADCS_E_PARAM;
    }
    if (orb_uplink_validate(&c->uplink) != ADCS_OK) {
        *refusal = 0x260000u;
        return ADCS_E_PARAM;
    }
    if (fdir_params_validate(&c->fdir) != ADCS_OK) {
        *refusal = 0x290000u;
        return ADCS_E_PARAM;
    }
    const adcs_est_params_t *e = &c->est;
    if (mekf_params_validate(&e->mekf) != ADCS_OK) {
        *refusal = 0x281000u;
        return ADCS_E_PARAM;
    }
    if (rdip_params_validate(&e->rdip) != ADCS_OK) {
        *refusal = 0x282000u;
        return ADCS_E_PARAM;
    }
    if (css_params_validate(&e->css) != ADCS_OK) {
        *refusal = 0x283000u;
        return ADCS_E_PARAM;
    }
    if (adcs_est_params_validate(e) != ADCS_OK) {
        *refusal = 0x280000u;
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void node_bind_att(const adcs_app_common_t *c, fsw_node_att_t *out)
{
    out->q_po = c->tlm.q_po;
    out->know = (uint8_t)c->tlm.know;
    out->unc_urad = c->tlm.unc_urad;
}
