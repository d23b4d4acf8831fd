/*
 * adcs-sil --law adcs | adcs-float (sil_adcs.h).
 */
#include <math.h>
#include <string.h>

#include "hil/uplink.h"
#include "sil_adcs.h"

static int32_t q28(double v)
{
    return (int32_t)llround(v * 268435456.0);
}

int sil_adcs_setup(sil_adcs_t *a, const sim_scenario_t *sc, const sil_adcs_opts_t *o,
                   fsw_core_config_t *cc, FILE *err)
{
    memset(a, 0, sizeof(*a));
    a->fixed = o->fixed;
    for (int i = 0; i < 3; i++) {
        a->t_mode_first_s[i] = -1.0;
    }
    a->t_below1_s = a->t_below05_s = a->t_settle10_s = -1.0;
    a->mode_prev = 0xFF;
    a->m_full_Am2 = o->m_max_Am2;
    adcs_app_common_params_t cp;
    cp.mode = adcs_app_mode_params_10hz;
    cp.know = know_params_default;
    cp.mag_tol_pct = 25u;
    if (hil_uplink_from_scenario(&cp.uplink, sc) != ADCS_OK) {
        fprintf(err, "adcs-sil: no uplink for this orbit\n");
        return -1;
    }
    const double *in = sc->inertia_p_kgm2;
    const double jmin = fmin(in[0], fmin(in[1], in[2]));
    const double a_m = (double)cp.uplink.a_m;
    const double n = sqrt(3.986004418e14 / (a_m * a_m * a_m));
    double xi = sc->kepler.i_rad;
    xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
    float k_ag;
    if (!(o->gain > 0.0 && o->gain <= 100.0) ||
        bdot_float_gain_ag((float)n, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
        fprintf(err, "adcs-sil: bad --gain or scenario for the B-dot gain\n");
        return -1;
    }
    const double kb = o->gain * (double)k_ag;
    const float lim = (float)o->m_max_Am2;
    const int32_t lim_q = (int32_t)lround(o->m_max_Am2 * 16777216.0);
    double kp = o->k_point;
    if (!(kp > 0.0)) {
        kp = fmin(5e-5 * in[1] / 0.0425, 7.0);
    }
    if (o->fixed) {
        adcs_app_fixed_params_t p;
        p.c = cp;
        p.bdot = (bdot_fixed_params_t){
            .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = (uint32_t)llround(kb * 1e9),
            .tau_us = 0u, .m_max_Am2 = {lim_q, lim_q, lim_q}, .b_min_nT = 1000,
            .deadband_nT_s = 0, .dt_max_us = 300000u,
        };
        p.point = (pointing_fixed_params_t){
            .inertia_kgm2 = {(int32_t)lround(in[0] * 1048576.0), (int32_t)lround(in[1] * 1048576.0),
                             (int32_t)lround(in[2] * 1048576.0)},
            .k_Am2_per_radsnT = q28(kp), .sat = CTRL_SAT_SCALE, .m_max_Am2 = {lim_q, lim_q, lim_q},
        };
        if (adcs_app_fixed_init(&a->fx, &p) != ADCS_OK) {
            fprintf(err, "adcs-sil: ADCS tables rejected (fixed)\n");
            return -1;
        }
        cc->law = adcs_app_fixed;
        cc->law_ctx = &a->fx;
    } else {
        adcs_app_float_params_t p;
        p.c = cp;
        p.bdot = (bdot_float_params_t){
            .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)kb, .tau_s = 0.0f,
            .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f,
            .dt_max_us = 300000u,
        };
        p.point = (pointing_float_params_t){
            .inertia_kgm2 = {(float)in[0], (float)in[1], (float)in[2]},
            .k_Am2_per_radsnT = (float)kp, .sat = CTRL_SAT_SCALE, .m_max_Am2 = {lim, lim, lim},
        };
        if (adcs_app_float_init(&a->fl, &p) != ADCS_OK) {
            fprintf(err, "adcs-sil: ADCS tables rejected (float)\n");
            return -1;
        }
        cc->law = adcs_app_float;
        cc->law_ctx = &a->fl;
    }
    cc->law_owns_mode = true;
    cc->initial_mode = (uint8_t)FSW_MODE_SAFE;
    cc->need_gyro = true;
    if (o->duty_ms > 0u) {
        cc->duration_ms = o->duty_ms;
    }
    fprintf(err, "adcs-sil: ADCS app (%s), B-dot k = %.4g N m s (%.2f x A-G), pointing k = %.3g, "
                 "m_max %.3g A m^2\n",
            o->fixed ? "fixed" : "float", kb, o->gain, kp, o->m_max_Am2);
    return 0;
}

const adcs_app_tlm_t *sil_adcs_tlm(const sil_adcs_t *a)
{
    return a->fixed ? &a->fx.c.tlm : &a->fl.c.tlm;
}

/* Gyro resolution as a rate vector: one ICD LSB (2e-5 rad/s) on each axis [rad/s]. Near the
 * equilibrium W_po is the small difference W_pi + w_o j_o, of the order of this LSB, so the law
 * computes m = k (W_po x B) from a W_po that is wrong by up to this much. */
#define SIL_ADCS_DW_RAD_S (1.7320508 * 2e-5)

void sil_adcs_observe(sil_adcs_t *a, uint64_t t_us, const sim_truth_t *tr, uint8_t core_mode,
                      const double m_b[3])
{
    const double t = (double)t_us * 1e-6;
    if (core_mode < 3u && a->t_mode_first_s[core_mode] < 0.0) {
        a->t_mode_first_s[core_mode] = t;
    }
    if (a->mode_prev != 0xFF && core_mode != a->mode_prev) {
        a->mode_changes++;
    }
    a->mode_prev = core_mode;
    const double *w = tr->w_pi_p_rad_s;
    const double wd = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * 180.0 / M_PI;
    a->w_deg_s = wd;
    if (wd >= 1.0) {
        a->t_below1_s = -1.0;
    } else if (a->t_below1_s < 0.0) {
        a->t_below1_s = t;
    }
    if (wd >= 0.5) {
        a->t_below05_s = -1.0;
    } else if (a->t_below05_s < 0.0) {
        a->t_below05_s = t;
    }
    /* tilt of the minimum axis z_p from the LVLH z axis: A(q_po)[2][2] (eq. 3.32) */
    const double *q = tr->q_po;
    const double c33 = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    a->tilt_deg = acos(fmax(-1.0, fmin(1.0, fabs(c33)))) * 180.0 / M_PI;
    if (a->tilt_deg >= 10.0) {
        a->t_settle10_s = -1.0;
    } else if (a->t_settle10_s < 0.0) {
        a->t_settle10_s = t;
    }
    const adcs_app_tlm_t *m = sil_adcs_tlm(a);
    a->know_err_now_deg = -1.0;
    if (know_valid(m->know)) {
        /* q_err = q_true* q_onboard (products of eq. 3.12), both normalised in double; the
         * angle 2 atan2(|vec|, |scalar|) keeps its resolution near zero, where acos of a
         * dot product of single-precision quaternions does not */
        const double s = 1.0 / 1073741824.0;
        double p[4] = {m->q_po.q0 * s, m->q_po.q1 * s, m->q_po.q2 * s, m->q_po.q3 * s};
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
        a->know_valid_cycles++;
        a->know_err_end_deg = err;
        a->know_err_now_deg = err;
        if (err > a->know_err_max_deg) {
            a->know_err_max_deg = err;
        }
    }
    /* H = E_kin + E_gg + E_gyro of the truth (seed 6.1, 6.2, 6.4), step to step in POINTING */
    const double hj = tr->e_kin_J + tr->e_gg_J + tr->e_gyro_J;
    const bool pt = core_mode == (uint8_t)FSW_MODE_POINTING;
    if (pt && a->h_prev_pointing) {
        const double rise = hj - a->h_prev_J;
        a->h_steps++;
        if (rise > 0.0) {
            a->h_rises++;
        }
        if (rise > a->h_tol_prev_J) {
            a->h_over_tol++;
        }
        if (a->h_tol_prev_J > 0.0 && rise / a->h_tol_prev_J > a->h_max_rise_over_tol) {
            a->h_max_rise_over_tol = rise / a->h_tol_prev_J;
        }
        if (rise > a->h_max_rise_J) {
            a->h_max_rise_J = rise;
            a->h_max_rise_rel = a->h_prev_J > 0.0 ? rise / a->h_prev_J : 0.0;
        }
    }
    a->h_prev_J = hj;
    a->h_prev_pointing = pt;
    /* Tolerance of the step [t_k, t_k+1]: dH = integral of W_po . (m x B) dt (pointing.h); the
     * law makes it <= 0 for the W_po and m it computes, so the true step can rise by at most
     * dt |B| (|m| dW + |W_po| dm): dW the gyro's resolution above, dm the dipole the ICD and
     * the board can realise, sqrt(3) x (half the MTQ_CMD LSB 0.25 mA m^2 + half an 8-bit PWM
     * step of the board's full scale), plus 1e-15 J for the plant's integration (coils off:
     * one-step changes below 1e-18 J here). */
    const double mb = sqrt(m_b[0] * m_b[0] + m_b[1] * m_b[1] + m_b[2] * m_b[2]);
    const double bb = sqrt(tr->b_p_T[0] * tr->b_p_T[0] + tr->b_p_T[1] * tr->b_p_T[1] +
                           tr->b_p_T[2] * tr->b_p_T[2]);
    const double *wp = tr->w_po_p_rad_s;
    const double wpo = sqrt(wp[0] * wp[0] + wp[1] * wp[1] + wp[2] * wp[2]);
    const double dm = 1.7320508 * (0.25e-3 + 0.5 * a->m_full_Am2 / 255.0);
    a->h_tol_prev_J = 0.1 * bb * (mb * SIL_ADCS_DW_RAD_S + wpo * dm) + 1e-15;
}

void sil_adcs_print(const sil_adcs_t *a, FILE *o)
{
    const adcs_app_common_t *c = a->fixed ? &a->fx.c : &a->fl.c;
    static const char *const name[3] = {"safe", "detumble", "pointing"};
    fprintf(o, "app_num %s\n", a->fixed ? "fixed" : "float");
    fprintf(o, "mode_end %s\n", name[c->mode.mode]);
    for (int i = 0; i < 3; i++) {
        fprintf(o, "t_first_%s_s %.1f\n", name[i], a->t_mode_first_s[i]);
    }
    for (int f = 0; f < 3; f++) {
        for (int t = 0; t < 3; t++) {
            if (f != t) {
                fprintf(o, "transitions_%s_%s %u\n", name[f], name[t], c->mode.transitions[f][t]);
            }
        }
    }
    fprintf(o, "mode_changes_seen %u\n", a->mode_changes);
    fprintf(o, "fallbacks %u\n", c->mode.fallbacks);
    fprintf(o, "w_end_deg_s %.4f\n", a->w_deg_s);
    fprintf(o, "t_below_1deg_s %.1f\n", a->t_below1_s);
    fprintf(o, "t_below_0.5deg_s %.1f\n", a->t_below05_s);
    fprintf(o, "tilt_end_deg %.3f\n", a->tilt_deg);
    fprintf(o, "t_settle_10deg_s %.1f\n", a->t_settle10_s);
    fprintf(o, "know_err_max_deg %.4f\n", a->know_err_max_deg);
    fprintf(o, "know_err_end_deg %.4f\n", a->know_err_end_deg);
    fprintf(o, "know_valid_cycles %u\n", a->know_valid_cycles);
    fprintf(o, "h_pointing_steps %u\n", a->h_steps);
    fprintf(o, "h_rises %u\n", a->h_rises);
    fprintf(o, "h_max_rise_J %.3e\n", a->h_max_rise_J);
    fprintf(o, "h_max_rise_rel %.3e\n", a->h_max_rise_rel);
    fprintf(o, "h_over_tol %u\n", a->h_over_tol);
    fprintf(o, "h_max_rise_over_tol %.3f\n", a->h_max_rise_over_tol);
    fprintf(o, "h_end_J %.6e\n", a->h_prev_J);
    fprintf(o, "app_mag_used %u\n", c->cnt.mag_used);
    fprintf(o, "app_mag_missing %u\n", c->cnt.mag_missing);
    fprintf(o, "app_mag_flagged %u\n", c->cnt.mag_flagged);
    fprintf(o, "app_mag_stuck %u\n", c->cnt.mag_stuck);
    fprintf(o, "app_mag_implausible %u\n", c->cnt.mag_implausible);
    fprintf(o, "app_att_used %u\n", c->cnt.att_used);
    fprintf(o, "app_pointing_steps %u\n", c->cnt.pointing_steps);
    fprintf(o, "app_pointing_errors %u\n", c->cnt.pointing_errors);
    fprintf(o, "app_igrf_errors %u\n", c->cnt.igrf_errors);
    const know_common_t *k = a->fixed ? &a->fx.know.c : &a->fl.know.c;
    fprintf(o, "know_fixes %u\n", k->cnt.fixes);
    fprintf(o, "know_propagated %u\n", k->cnt.propagated);
    fprintf(o, "know_uncertain %u\n", k->cnt.uncertain);
    fprintf(o, "know_dropped %u\n", k->cnt.dropped);
    fprintf(o, "know_flag_end %d\n", (int)k->flag);
    fprintf(o, "know_bias_updates %u\n", k->cnt.bias_updates);
    fprintf(o, "know_gated %u\n", k->cnt.gated);
    fprintf(o, "know_rejected_fixes %u\n", k->cnt.rejected_fixes);
    if (a->fixed) {
        const vec3_fx_t *b = &a->fx.know.bias_rad_s;
        fprintf(o, "know_bias_urad_s %.2f %.2f %.2f\n", b->x / 268.435456, b->y / 268.435456,
                b->z / 268.435456);
    } else {
        const vec3_fl_t *b = &a->fl.know.bias_rad_s;
        fprintf(o, "know_bias_urad_s %.2f %.2f %.2f\n", b->x * 1e6, b->y * 1e6, b->z * 1e6);
    }
    fprintf(o, "b_exp_nT %d\n", (int)c->tlm.b_exp_nT);
    fprintf(o, "b_meas_nT %d\n", (int)c->tlm.b_meas_nT);
}
