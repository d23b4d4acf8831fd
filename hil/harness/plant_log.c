/*
 * plant.csv (hil/plant_log.h).
 */
#include <inttypes.h>

#include "adcs/adcs_icd.h"
#include "adcs/adcs_icd_scale.h"
#include "hil/plant_log.h"

void hil_plant_log_row(const hil_harness_t *h, const double m_b[3])
{
    FILE *o = h->cfg.csv;
    if (o == 0 || h->k % h->cfg.out_every != 0u) {
        return;
    }
    struct adcs_icd_mag_meas_t mm;
    int32_t b_meas[3] = {0, 0, 0};
    if (h->last_mag.dlc == ADCS_ICD_MAG_MEAS_LENGTH &&
        adcs_icd_mag_meas_unpack(&mm, h->last_mag.data, h->last_mag.dlc) == 0) {
        /* the DBC's nT per LSB, a whole number: the product exact */
        b_meas[0] = (int32_t)(ADCS_ICD_MAG_MEAS_MAG_MEAS_X_SCALE * mm.mag_meas_x);
        b_meas[1] = (int32_t)(ADCS_ICD_MAG_MEAS_MAG_MEAS_Y_SCALE * mm.mag_meas_y);
        b_meas[2] = (int32_t)(ADCS_ICD_MAG_MEAS_MAG_MEAS_Z_SCALE * mm.mag_meas_z);
    }
    const sim_truth_t *t = &h->truth;
    const hil_figures_t *g = &h->fig;
    fprintf(o, "%.6f,%" PRIu32 ",%.3f,%.3f,%.3f,%" PRId32 ",%" PRId32 ",%" PRId32
               ",%.6e,%.6e,%.6e,%.9e,%.9e,%.9e,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,"
               "%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.1f,%u,%u,%.5f,%.4f,%.5f,%.6e,%.4f,%.5f,%.5f,%.5f,%u,"
               "%u",
            (double)h->t_k_us * 1e-6, h->k, h->mag.last_true_s_nT[0], h->mag.last_true_s_nT[1],
            h->mag.last_true_s_nT[2], b_meas[0], b_meas[1], b_meas[2], m_b[0], m_b[1], m_b[2],
            h->w_bi_b[0], h->w_bi_b[1], h->w_bi_b[2], t->q_bi[0], t->q_bi[1], t->q_bi[2], t->q_bi[3],
            t->q_po[0], t->q_po[1], t->q_po[2], t->q_po[3], t->w_po_p_rad_s[0], t->w_po_p_rad_s[1],
            t->w_po_p_rad_s[2], t->e_kin_J, t->e_gg_J, t->e_gyro_J, t->alt_m, (unsigned)g->mode,
            (unsigned)g->know, g->know_err_now_deg, g->tilt_deg, g->w_deg_s, g->h_J, g->sun_frac,
            g->m_res_est_Am2[0], g->m_res_est_Am2[1], g->m_res_est_Am2[2], (unsigned)g->est_filter,
            (unsigned)g->est_rdip);
    /* the torque of each source in {p} (the truth's: the torque budget of a run) */
    static const int src[5] = {SIM_TQ_GG, SIM_TQ_COIL, SIM_TQ_RESIDUAL, SIM_TQ_AERO, SIM_TQ_SRP};
    for (int k = 0; k < 5; k++) {
        fprintf(o, ",%.3e,%.3e,%.3e", t->n_p_Nm[src[k]][0], t->n_p_Nm[src[k]][1], t->n_p_Nm[src[k]][2]);
    }
    fputc('\n', o);
}

void hil_plant_log_header(FILE *o)
{
    fprintf(o, "t_s,k,b_true_s_x_nT,b_true_s_y_nT,b_true_s_z_nT,b_meas_x_nT,b_meas_y_nT,"
               "b_meas_z_nT,m_mean_x_Am2,m_mean_y_Am2,m_mean_z_Am2,w_bi_b_x_rad_s,w_bi_b_y_rad_s,"
               "w_bi_b_z_rad_s,q_bi_0,q_bi_1,q_bi_2,q_bi_3,q_po_0,q_po_1,q_po_2,q_po_3,"
               "w_po_p_x_rad_s,w_po_p_y_rad_s,w_po_p_z_rad_s,e_kin_J,e_gg_J,e_gyro_J,alt_m,mode,"
               "know,know_err_deg,tilt_deg,w_deg_s,h_J,sun_frac,m_res_est_x_Am2,m_res_est_y_Am2,"
               "m_res_est_z_Am2,est_filter,est_rdip");
    static const char *const src[5] = {"gg", "coil", "res", "aero", "srp"};
    for (int k = 0; k < 5; k++) {
        fprintf(o, ",n_%s_p_x_Nm,n_%s_p_y_Nm,n_%s_p_z_Nm", src[k], src[k], src[k]);
    }
    fputc('\n', o);
}
