/*
 * The parts of the parameter-to-law binding both number systems share: the integer tables
 * (mode manager, knowledge, uplink) as the units take them (adcs/fsw_node.h). Integer only.
 */
#include "node_bind.h"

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
    return ADCS_OK;
}

void node_bind_att(const adcs_app_common_t *c, fsw_node_att_t *out)
{
    out->q_po = c->tlm.q_po;
    out->know = (uint8_t)c->tlm.know;
    out->unc_urad = c->tlm.unc_urad;
}
