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
    c->know = (know_params_t){
        .st_sigma_urad = p->know_st_sigma_urad,
        .gyro_bias_urad_s = p->know_gyro_bias_urad_s,
        .unc_max_urad = p->know_unc_max_urad,
        .gyro_max_age_us = p->know_gyro_max_age_us,
        .bias_shift = p->know_bias_shift,
        .gate_urad = p->know_gate_urad,
        .rate_shift = p->know_rate_shift,
    };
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
    c->fdir = (fdir_params_t){
        .silent_n = p->fdir_silent_n,
        .stuck_n = p->fdir_stuck_n,
        .mag_norm_pct = p->fdir_mag_norm_pct,
        .mag_norm_n = p->fdir_mag_norm_n,
        .nis_q16 = p->fdir_nis_q16,
        .nis_n = p->fdir_nis_n,
        .star_urad = p->fdir_star_urad,
        .star_n = p->fdir_star_n,
        .coil_na_cm2 = p->fdir_coil_na_cm2,
        .coil_tol_uA = p->fdir_coil_tol_uA,
        .coil_pct = p->fdir_coil_pct,
        .coil_n = p->fdir_coil_n,
        .recover_cycles = p->fdir_recover_cycles,
    };
    adcs_est_params_t *e = &c->est;
    e->src = p->est_src;
    e->rdip_on = p->est_rdip_on != 0u;
    e->sig_mag_urad = p->est_sig_mag_urad;
    e->sig_sun_urad = p->est_sig_sun_urad;
    e->lit_min_q30 = p->est_lit_min_q30;
    e->alb_q30 = p->est_alb_q30;
    e->alb_gate_q30 = p->est_alb_gate_q30;
    e->sun.tt_j2000_us_at_t0 = p->est_tt0_us;
    e->mekf = (mekf_params_t){
        .arw_nrad_sqrt_s = p->mekf_arw_nrad_sqrt_s,
        .rrw_prad_s_sqrt_s = p->mekf_rrw_prad_s_sqrt_s,
        .att0_sigma_urad = p->mekf_att0_sigma_urad,
        .bias0_sigma_nrad_s = p->mekf_bias0_sigma_nrad_s,
        .q_period_us = p->mekf_q_period_us,
        .gate_nis_q16 = p->mekf_gate_nis_q16,
        .nis_shift = p->mekf_nis_shift,
        .nis_max_q16 = p->mekf_nis_max_q16,
        .nis_div_q16 = p->mekf_nis_div_q16,
        .conv_sigma_urad = p->mekf_conv_sigma_urad,
        .conv_updates = p->mekf_conv_updates,
        .div_sigma_urad = p->mekf_div_sigma_urad,
        .gated_max = p->mekf_gated_max,
    };
    const int32_t n[DRV_CSS_MAX][3] = {
        {p->css_n0_x, p->css_n0_y, p->css_n0_z}, {p->css_n1_x, p->css_n1_y, p->css_n1_z},
        {p->css_n2_x, p->css_n2_y, p->css_n2_z}, {p->css_n3_x, p->css_n3_y, p->css_n3_z},
        {p->css_n4_x, p->css_n4_y, p->css_n4_z}, {p->css_n5_x, p->css_n5_y, p->css_n5_z}};
    const int32_t g[DRV_CSS_MAX] = {p->css_gain0_uA, p->css_gain1_uA, p->css_gain2_uA,
                                    p->css_gain3_uA, p->css_gain4_uA, p->css_gain5_uA};
    e->css.n_sensors = p->css_n;
    for (uint32_t k = 0u; k < DRV_CSS_MAX; k++) {
        for (uint32_t i = 0u; i < 3u; i++) {
            e->css.normal_b_q30[k][i] = n[k][i];
        }
        e->css.gain_uA[k] = g[k];
    }
    e->css.dark_uA = p->css_dark_uA;
    e->css.lit_min_uA = p->css_lit_min_uA;
    e->css.det_min_q30 = p->css_det_min_q30;
    /* the estimator's inertia is the pointing law's (body = principal axes, both Q11.20) */
    e->rdip = (rdip_params_t){
        .j_b_q20 = {{p->point_inertia_x, 0, 0}, {0, p->point_inertia_y, 0}, {0, 0, p->point_inertia_z}},
        .window_steps = p->rdip_window_steps,
        .min_intervals = p->rdip_min_intervals,
        .sigma_y_fnms = p->rdip_sigma_y_fnms,
        .sigma_valid_uAm2 = p->rdip_sigma_valid_uAm2,
        .w_max_urad_s = p->rdip_w_max_urad_s,
    };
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
