/*
 * The figures of a run (hil/score.h).
 */
#include <inttypes.h>
#include <math.h>

#include "adcs/adcs_icd.h"
#include "adcs/adcs_icd_scale.h"
#include "adcs/fsw_core.h"
#include "adcs/know.h"
#include "hil/score.h"
#include "sim/quat.h"

void hil_score_init(hil_harness_t *h)
{
    for (int i = 0; i < 3; i++) {
        h->fig.t_mode_first_s[i] = -1.0;
    }
    h->fig.t_below1_s = h->fig.t_below05_s = h->fig.t_settle10_s = -1.0;
    h->fig.know_err_now_deg = -1.0;
    h->fig.mode = 0xFFu;
    for (int i = 0; i < 3; i++) {
        h->fig.m_res_true_Am2[i] = h->cfg.mtq.residual_Am2[i] +
                                   (h->cfg.sc.torque_on[SIM_TQ_RESIDUAL] ? h->cfg.sc.env.m_res_b_Am2[i] : 0.0);
    }
}

void hil_score_telemetry(hil_harness_t *h, const adcs_can_frame_t *f)
{
    if (f->id == ADCS_ICD_OBC_TLM_FRAME_ID) {
        struct adcs_icd_obc_tlm_t t;
        if (adcs_icd_obc_tlm_unpack(&t, f->data, f->dlc) == 0) {
            if (h->started && t.obc_tlm_mode != h->fig.mode) {
                h->fig.mode_changes++;
            }
            h->fig.mode = t.obc_tlm_mode;
            h->fig.tlm_frames++;
        }
    } else if (f->id == ADCS_ICD_OBC_ATT_FRAME_ID) {
        h->fig.att_frames++;
        struct adcs_icd_obc_att_t a;
        if (adcs_icd_obc_att_unpack(&a, f->data, f->dlc) == 0) {
            h->att_q15[0] = a.obc_att_a;
            h->att_q15[1] = a.obc_att_b;
            h->att_q15[2] = a.obc_att_c;
            h->att_dropped = a.obc_att_dropped;
            h->fig.know = a.obc_att_know;
        }
    } else if (f->id == ADCS_ICD_OBC_EST_FRAME_ID) {
        struct adcs_icd_obc_est_t e;
        if (adcs_icd_obc_est_unpack(&e, f->data, f->dlc) == 0) {
            h->fig.est_frames++;
            h->fig.m_res_est_Am2[0] = e.obc_est_mx * ADCS_ICD_OBC_EST_OBC_EST_MX_SCALE;
            h->fig.m_res_est_Am2[1] = e.obc_est_my * ADCS_ICD_OBC_EST_OBC_EST_MY_SCALE;
            h->fig.m_res_est_Am2[2] = e.obc_est_mz * ADCS_ICD_OBC_EST_OBC_EST_MZ_SCALE;
            h->fig.est_filter = e.obc_est_filter;
            h->fig.est_rdip = e.obc_est_rdip;
            h->fig.est_src = e.obc_est_src;
        }
    }
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Gyro resolution as a rate vector: one ICD LSB on each axis [rad/s]. Near the
 * equilibrium W_po is the small difference W_pi + w_o j_o, of the order of this LSB, so the law
 * computes m = k (W_po x B) from a W_po that is wrong by up to this much. */
#define GYRO_DW_RAD_S (1.7320508 * ADCS_ICD_ASB_GYRO_ASB_GYRO_X_SCALE)

void hil_score_cycle(hil_harness_t *h, const double m_b[3])
{
    hil_figures_t *g = &h->fig;
    const double t = (double)h->t_k_us * 1e-6;
    if (g->mode < 3u && g->t_mode_first_s[g->mode] < 0.0) {
        g->t_mode_first_s[g->mode] = t;
    }
    const double wd = norm3(h->truth.w_pi_p_rad_s) * 180.0 / M_PI;
    g->w_deg_s = wd;
    g->t_below1_s = wd >= 1.0 ? -1.0 : (g->t_below1_s < 0.0 ? t : g->t_below1_s);
    g->t_below05_s = wd >= 0.5 ? -1.0 : (g->t_below05_s < 0.0 ? t : g->t_below05_s);
    /* tilt of the minimum axis z_p from the LVLH z axis: A(q_po)[2][2] (eq. 3.32) */
    const double *q = h->truth.q_po;
    const double c33 = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    g->tilt_deg = acos(fmax(-1.0, fmin(1.0, fabs(c33)))) * 180.0 / M_PI;
    g->t_settle10_s = g->tilt_deg >= 10.0 ? -1.0 : (g->t_settle10_s < 0.0 ? t : g->t_settle10_s);
    g->know_err_now_deg = -1.0;
    if (g->know != (uint8_t)KNOW_NONE) {
        /* the truth of what the flight telemeters: the flight takes the body axes for the
         * principal ones (its q_po is of the body frame), so the estimate is judged against
         * q_bo, A(q_bo) = A(q_bp) A(q_po) (eq. 3.33), not against the plant's principal frame:
         * with products of inertia dispersed the two differ by the principal axes' turn (tens
         * of degrees about z for the 3U, whose x and y moments are within 2 %), which is the
         * inertia's knowledge, not the attitude's; the tilt above stays on q_po */
        double q_bo[4];
        sim_quat_comp(q_bo, h->plant.sc.q_bp, h->truth.q_po);
        q = q_bo;
        /* q_err = q_true* q_onboard (products of eq. 3.12), the telemetered estimate (smallest
         * three) completed with its left-out component sqrt(1 - a^2 - b^2 - c^2); the angle
         * 2 atan2(|vec|, |scalar|) keeps its resolution near zero */
        double p[4], s3 = 0.0;
        for (int i = 0, j = 0; i < 4; i++) {
            if (i != h->att_dropped) {
                p[i] = h->att_q15[j++] * ADCS_ICD_OBC_ATT_OBC_ATT_A_SCALE; /* 2^-15 */
                s3 += p[i] * p[i];
            }
        }
        p[h->att_dropped] = sqrt(fmax(0.0, 1.0 - s3));
        double nq = 0.0, np = 0.0;
        for (int i = 0; i < 4; i++) {
            nq += q[i] * q[i];
            np += p[i] * p[i];
        }
        nq = sqrt(nq);
        np = sqrt(np);
        const double a0 = q[0] / nq, a1 = -q[1] / nq, a2 = -q[2] / nq, a3 = -q[3] / nq;
        const double b0 = p[0] / np, b1 = p[1] / np, b2 = p[2] / np, b3 = p[3] / np;
        const double e0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3;
        const double e1 = a0 * b1 + b0 * a1 + a2 * b3 - a3 * b2;
        const double e2 = a0 * b2 + b0 * a2 + a3 * b1 - a1 * b3;
        const double e3 = a0 * b3 + b0 * a3 + a1 * b2 - a2 * b1;
        const double err = 2.0 * atan2(sqrt(e1 * e1 + e2 * e2 + e3 * e3), fabs(e0)) * 180.0 / M_PI;
        /* plant.csv shows every estimate (an uncertain one too); the summary the valid ones */
        g->know_err_now_deg = err;
        if (g->know == (uint8_t)KNOW_FIX || g->know == (uint8_t)KNOW_PROPAGATED) {
            g->know_valid_cycles++;
            g->know_err_end_deg = err;
            g->know_err_max_deg = fmax(g->know_err_max_deg, err);
        }
    }
    /* H = E_kin + E_gg + E_gyro of the truth (Wiśniewski eqs. 6.1, 6.2, 6.4), step to step in POINTING */
    const double hj = h->truth.e_kin_J + h->truth.e_gg_J + h->truth.e_gyro_J;
    const bool pt = g->mode == (uint8_t)FSW_MODE_POINTING;
    if (pt && g->h_prev_pointing) {
        const double rise = hj - g->h_J;
        g->h_steps++;
        g->h_rises += rise > 0.0 ? 1u : 0u;
        g->h_over_tol += rise > g->h_tol_prev_J ? 1u : 0u;
        if (g->h_tol_prev_J > 0.0 && rise / g->h_tol_prev_J > g->h_max_rise_over_tol) {
            g->h_max_rise_over_tol = rise / g->h_tol_prev_J;
        }
        if (rise > g->h_max_rise_J) {
            g->h_max_rise_J = rise;
            g->h_max_rise_rel = g->h_J > 0.0 ? rise / g->h_J : 0.0;
        }
    }
    g->h_J = hj;
    g->h_prev_pointing = pt;
    /* Tolerance of the step [t_k, t_k+1]: dH = integral of W_po . (m x B) dt (adcs/pointing.h);
     * the law makes it <= 0 for the W_po and m it computes, so the true step can rise by at
     * most dt |B| (|m| dW + |W_po| dm): dW the gyro's resolution above, dm the dipole the ICD
     * and the board can realise, sqrt(3) x (half the MTQ_CMD LSB + half an 8-bit
     * PWM step of the board's full scale), plus 1e-15 J for the plant's integration. */
    const double half_lsb_Am2 = 0.5 * (ADCS_ICD_MTQ_CMD_MTQ_CMD_X_SCALE * 1e-3); /* mA m^2 -> A m^2 */
    const double dm = 1.7320508 * (half_lsb_Am2 + 0.5 * h->cfg.mtq.m_max_Am2 / 255.0);
    g->h_tol_prev_J = (double)h->cycle_us * 1e-6 * norm3(h->truth.b_p_T) *
                          (norm3(m_b) * GYRO_DW_RAD_S + norm3(h->truth.w_po_p_rad_s) * dm) + 1e-15;
}

void hil_harness_print(const hil_harness_t *h, FILE *o)
{
    const hil_harness_counters_t *c = &h->cnt;
    const hil_figures_t *g = &h->fig;
    static const char *const name[4] = {"safe", "detumble", "pointing", "scripted"};
    const uint64_t k = c->cycles_run;
    fprintf(o, "cycles %" PRIu64 "\n", k);
    fprintf(o, "frames %" PRIu64 "\n", h->bus.delivered);
    fprintf(o, "bus_load %.4f\n", k > 0u ? (double)h->bus.busy_us / ((double)k * (double)h->cycle_us) : 0.0);
    if (!h->clock.paced) {
        fprintf(o, "lockstep_misses %" PRIu64 "\n", c->misses);
    }
    fprintf(o, "link_timeouts %" PRIu64 "\n", c->link_timeouts);
    fprintf(o, "link_errors %" PRIu64 "\n", c->link_errors);
    fprintf(o, "exchanges %" PRIu64 "\n", c->exchanges);
    fprintf(o, "exchanges_startup %" PRIu64 "\n", c->exchanges_startup);
    if (!h->clock.paced) {
        fprintf(o, "grants %" PRIu64 "\n", c->grants);
        fprintf(o, "grants_shortened %" PRIu64 "\n", c->grants_shortened);
        fprintf(o, "grants_refused %" PRIu64 "\n", c->grants_refused);
    }
    fprintf(o, "flight_frames %" PRIu64 "\n", c->flight_frames);
    fprintf(o, "other_frames %" PRIu64 "\n", c->other_frames);
    fprintf(o, "unexpected_frames %" PRIu64 "\n", c->unexpected);
    fprintf(o, "model_full %" PRIu64 "\n", c->model_full + h->bus.dropped);
    fprintf(o, "sdo_writes %" PRIu64 "\n", h->ground.replies);
    fprintf(o, "sdo_skipped %d\n", h->sdo_skipped ? 1 : 0);
    fprintf(o, "tlm_frames %" PRIu64 "\n", g->tlm_frames);
    fprintf(o, "att_frames %" PRIu64 "\n", g->att_frames);
    fprintf(o, "mtq_commands %" PRIu32 "\n", h->mtq.commands);
    fprintf(o, "est_frames %" PRIu64 "\n", g->est_frames);
    fprintf(o, "board_rejected %" PRIu32 "\n",
            h->mag.base.rx_rejected_total + h->mtq.base.rx_rejected_total +
                h->asb.base.rx_rejected_total + h->css.base.rx_rejected_total);
    fprintf(o, "emergencies %" PRIu32 "\n",
            h->mag.base.emergencies + h->mtq.base.emergencies + h->asb.base.emergencies +
                h->css.base.emergencies);
    fprintf(o, "css_samples %" PRIu32 "\n", h->css.samples);
    fprintf(o, "mode_end %s\n", g->mode < 4u ? name[g->mode] : "none");
    for (int i = 0; i < 3; i++) {
        fprintf(o, "t_first_%s_s %.1f\n", name[i], g->t_mode_first_s[i]);
    }
    fprintf(o, "mode_changes_seen %" PRIu32 "\n", g->mode_changes);
    fprintf(o, "w_end_deg_s %.4f\n", norm3(h->w_bi_b) * 180.0 / M_PI);
    fprintf(o, "t_below_1deg_s %.1f\n", g->t_below1_s);
    fprintf(o, "t_below_0.5deg_s %.1f\n", g->t_below05_s);
    fprintf(o, "tilt_end_deg %.3f\n", g->tilt_deg);
    fprintf(o, "t_settle_10deg_s %.1f\n", g->t_settle10_s);
    fprintf(o, "know_err_max_deg %.4f\n", g->know_err_max_deg);
    fprintf(o, "know_err_end_deg %.4f\n", g->know_err_end_deg);
    fprintf(o, "know_valid_cycles %" PRIu32 "\n", g->know_valid_cycles);
    fprintf(o, "h_pointing_steps %" PRIu32 "\n", g->h_steps);
    fprintf(o, "h_rises %" PRIu32 "\n", g->h_rises);
    fprintf(o, "h_max_rise_J %.3e\n", g->h_max_rise_J);
    fprintf(o, "h_max_rise_rel %.3e\n", g->h_max_rise_rel);
    fprintf(o, "h_over_tol %" PRIu32 "\n", g->h_over_tol);
    fprintf(o, "h_max_rise_over_tol %.3f\n", g->h_max_rise_over_tol);
    fprintf(o, "h_end_J %.6e\n", g->h_J);
    static const char ax[3] = {'x', 'y', 'z'};
    for (int i = 0; i < 3; i++) {
        fprintf(o, "m_res_true_%c_Am2 %.6f\nm_res_est_%c_Am2 %.5f\n", ax[i], g->m_res_true_Am2[i], ax[i],
                g->m_res_est_Am2[i]);
    }
    fprintf(o, "obc_est_src %u\nobc_est_filter_end %u\nobc_est_rdip_end %u\n", (unsigned)g->est_src,
            (unsigned)g->est_filter, (unsigned)g->est_rdip);
    for (int i = 0; i < h->cfg.n_faults; i++) {
        fprintf(o, "fault_%d %s\nfault_%d_frames %" PRIu64 "\n", i, h->cfg.faults[i].spec, i,
                h->cfg.faults[i].frames);
    }
}
