/*
 * Attitude sensor board emulator (sensor frames = body frame).
 *
 * Gyro, every SYNC: the mean rate over the last cycle plus bias plus noise,
 *   w_meas = w_bi_b + b0 + b_gm + n,   n ~ N(0, ARW^2 / T)
 * (white rate noise of angle random walk ARW averaged over T), with the bias instability a
 * first-order Gauss-Markov process propagated exactly from SYNC to SYNC; quantised to the
 * ICD's 2e-5 rad/s, saturated at full scale (flagged).
 *
 * Star tracker, every st_period_syncs SYNCs: q_meas = q_bi composed with a small random
 * rotation dq = [1, th/2] (th ~ N(0, sigma^2) per axis, renormalised), sign chosen so that
 * q0 >= 0, vector part quantised to 2^-15. Outages start with probability st_outage_prob per
 * sample and last st_outage_samples samples: the frames then say VALID 0, and an emergency
 * marks the start and the end. The ICD's vector-part encoding loses precision in q0 near
 * 180 deg rotations (q0 ~ 0); that is accepted and documented in the DBC.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "board_internal.h"

#define GYRO_LSB 2e-5
#define QUAT_LSB (1.0 / 32768.0)

void sim_asb_params_default(sim_asb_params_t *p)
{
    memset(p, 0, sizeof(*p));
    p->st_period_syncs = 5u;
    p->st_sigma_rad = 10.0 / 206264.806;    /* 10 arcsec */
    p->st_outage_prob = 0.002;
    p->st_outage_samples = 20u;             /* 10 s at 2 Hz */
    p->arw_rad_sqrt_s = 0.15 * M_PI / 180.0 / 60.0; /* 0.15 deg/sqrt(h) */
    p->bias_rad_s[0] = 2e-4;
    p->bias_rad_s[1] = -1e-4;
    p->bias_rad_s[2] = 5e-5;
    p->bias_sigma_rad_s = 1e-5;             /* ~2 deg/h */
    p->bias_tau_s = 500.0;
    p->full_scale_rad_s = 0.65;
    p->sample_delay_us = 400.0;
    p->st_delay_us = 800.0;
}

adcs_status_t sim_asb_params_check(const sim_asb_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->st_period_syncs < 1u || p->st_period_syncs > 50u || !(p->st_sigma_rad >= 0.0) ||
        !(p->st_sigma_rad < 0.1) || !(p->st_outage_prob >= 0.0 && p->st_outage_prob <= 1.0) ||
        !(p->arw_rad_sqrt_s >= 0.0 && p->arw_rad_sqrt_s < 0.1) || !sim_finite3(p->bias_rad_s) ||
        !(p->bias_sigma_rad_s >= 0.0 && p->bias_sigma_rad_s < 0.1) || !(p->bias_tau_s > 0.0) ||
        !(p->full_scale_rad_s > 0.0 && p->full_scale_rad_s <= 32767 * GYRO_LSB) ||
        !(p->sample_delay_us >= 0.0 && p->sample_delay_us < 50000.0) ||
        !(p->st_delay_us >= 0.0 && p->st_delay_us < 50000.0) || !sim_board_misalign_ok(p->misalign_rad)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t sim_asb_init(sim_asb_board_t *a, const sim_asb_params_t *p, uint64_t seed,
                           sim_asb_truth_fn truth, void *truth_ctx, sim_tx_t tx)
{
    if (a == 0 || p == 0 || truth == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = sim_asb_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    memset(a, 0, sizeof(*a));
    sim_board_init(&a->base, 4u, tx);
    a->p = *p;
    a->truth = truth;
    a->truth_ctx = truth_ctx;
    sim_rng_seed(&a->rng_st, seed, 0x4153420001ull);
    sim_rng_seed(&a->rng_outage, seed, 0x4153420002ull);
    sim_rng_seed(&a->rng_arw, seed, 0x4153420003ull);
    sim_rng_seed(&a->rng_bias, seed, 0x4153420004ull);
    for (int i = 0; i < 3; i++) {
        a->bias_gm[i] = p->bias_sigma_rad_s * sim_rng_normal(&a->rng_bias);
    }
    sim_board_misalign_dcm(a->c_gb, p->misalign_rad);
    a->cfg_st_period = (int32_t)p->st_period_syncs;
    sim_board_add_param(&a->base, 0x2001u, 1, 50, &a->cfg_st_period);
    return ADCS_OK;
}

static int16_t quant(double v, double lsb, double full, bool *sat)
{
    if (v > full) {
        v = full;
        *sat = true;
    } else if (v < -full) {
        v = -full;
        *sat = true;
    }
    long r = lround(v / lsb);
    r = r > 32767 ? 32767 : (r < -32767 ? -32767 : r);
    return (int16_t)r;
}

static void send_gyro(sim_asb_board_t *a, uint8_t sync, uint64_t t_sync, const sim_asb_truth_t *tr)
{
    const double T = a->have_sync ? (double)(t_sync - a->last_sync_us) * 1e-6 : 0.1;
    const double e = exp(-T / a->p.bias_tau_s);
    const double sb = a->p.bias_sigma_rad_s * sqrt(1.0 - e * e);
    const double sn = T > 0.0 ? a->p.arw_rad_sqrt_s / sqrt(T) : 0.0;
    bool sat = false;
    int16_t raw[3];
    /* the body rate on the gyro's axes, w_g = C_gb w_bi_b (unchanged arithmetic when aligned,
     * so that runs without a misalignment stay bit for bit as they were) */
    const double *rv = a->p.misalign_rad;
    const bool aligned = rv[0] == 0.0 && rv[1] == 0.0 && rv[2] == 0.0;
    double w_g[3];
    for (int i = 0; i < 3; i++) {
        w_g[i] = aligned ? tr->w_bi_b[i]
                         : a->c_gb[i][0] * tr->w_bi_b[0] + a->c_gb[i][1] * tr->w_bi_b[1] +
                               a->c_gb[i][2] * tr->w_bi_b[2];
    }
    for (int i = 0; i < 3; i++) {
        a->bias_gm[i] = e * a->bias_gm[i] + sb * sim_rng_normal(&a->rng_bias);
        const double w = w_g[i] + a->p.bias_rad_s[i] + a->bias_gm[i] +
                         sn * sim_rng_normal(&a->rng_arw) + a->p.fail_bias_rad_s[i];
        a->last_gyro_analog[i] = w;
        raw[i] = quant(w, GYRO_LSB, a->p.full_scale_rad_s, &sat);
    }
    sim_board_stuck_axes(raw, a->p.fail_stuck_axis, a->axis_stuck_raw, a->have_axis_stuck);
    struct adcs_icd_asb_gyro_t s = {
        .asb_gyro_x = raw[0], .asb_gyro_y = raw[1], .asb_gyro_z = raw[2],
        .asb_gyro_sync_counter = sync,
        .asb_gyro_counter = (uint8_t)(a->gyro_counter & 0x0Fu),
        .asb_gyro_valid = 1u,
        .asb_gyro_saturated = sat ? 1u : 0u,
    };
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
    f.dlc = ADCS_ICD_ASB_GYRO_LENGTH;
    (void)adcs_icd_asb_gyro_pack(f.data, &s, sizeof(f.data));
    a->gyro_counter = (uint8_t)((a->gyro_counter + 1u) & 0x0Fu);
    sim_board_send(&a->base, &f, t_sync + (uint64_t)a->p.sample_delay_us);
}

static void send_quat(sim_asb_board_t *a, uint8_t sync, uint64_t t_sync, const sim_asb_truth_t *tr)
{
    bool valid = true;
    if (a->outage_left > 0u) {
        a->outage_left--;
        valid = false;
    } else if (sim_rng_uniform(&a->rng_outage) < a->p.st_outage_prob) {
        a->outage_left = a->p.st_outage_samples > 0u ? a->p.st_outage_samples - 1u : 0u;
        valid = false;
    }
    const uint64_t t_tx = t_sync + (uint64_t)a->p.st_delay_us;
    if (!valid && !a->in_outage_reported) {
        sim_board_emcy(&a->base, t_tx + 20u, EMCY_ST_OUTAGE, 0u);
        a->in_outage_reported = true;
        a->base.state = 2u;
    } else if (valid && a->in_outage_reported) {
        sim_board_emcy(&a->base, t_tx + 20u, EMCY_RESET, 0u);
        a->in_outage_reported = false;
        a->base.state = 1u;
    }
    /* q_meas = q_bi dq (product of eq. 3.12): a small error rotation dq = [1, th/2]
     * (renormalised) about the sensor axes, th_i ~ N(0, sigma^2). */
    double th[3], dq[4], q[4];
    for (int i = 0; i < 3; i++) {
        th[i] = a->p.st_sigma_rad * sim_rng_normal(&a->rng_st);
    }
    dq[0] = 1.0;
    dq[1] = th[0] / 2.0;
    dq[2] = th[1] / 2.0;
    dq[3] = th[2] / 2.0;
    const double *fw = a->p.fail_quat_rad;
    if (fw[0] != 0.0 || fw[1] != 0.0 || fw[2] != 0.0) {
        /* fault injection (hil/fault.h quat-wrong): dq <- dq * [cos(|f|/2), sin(|f|/2) f/|f|] */
        const double ang = sqrt(fw[0] * fw[0] + fw[1] * fw[1] + fw[2] * fw[2]);
        const double c = cos(ang / 2.0), s = sin(ang / 2.0) / ang;
        const double r[4] = {c, s * fw[0], s * fw[1], s * fw[2]};
        const double d0[4] = {dq[0], dq[1], dq[2], dq[3]};
        dq[0] = d0[0] * r[0] - d0[1] * r[1] - d0[2] * r[2] - d0[3] * r[3];
        dq[1] = d0[0] * r[1] + r[0] * d0[1] + d0[2] * r[3] - d0[3] * r[2];
        dq[2] = d0[0] * r[2] + r[0] * d0[2] + d0[3] * r[1] - d0[1] * r[3];
        dq[3] = d0[0] * r[3] + r[0] * d0[3] + d0[1] * r[2] - d0[2] * r[1];
    }
    const double *p = tr->q_bi;
    /* Hamilton product p * dq (eq. 3.12). */
    q[0] = p[0] * dq[0] - p[1] * dq[1] - p[2] * dq[2] - p[3] * dq[3];
    q[1] = p[0] * dq[1] + dq[0] * p[1] + p[2] * dq[3] - p[3] * dq[2];
    q[2] = p[0] * dq[2] + dq[0] * p[2] + p[3] * dq[1] - p[1] * dq[3];
    q[3] = p[0] * dq[3] + dq[0] * p[3] + p[1] * dq[2] - p[2] * dq[1];
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double sgn = q[0] < 0.0 ? -1.0 : 1.0;
    bool sat = false;
    int16_t raw[3];
    for (int i = 0; i < 3; i++) {
        raw[i] = quant(sgn * q[i + 1] / n, QUAT_LSB, 32767 * QUAT_LSB, &sat);
    }
    /* Near 180 deg (q0 ~ 0) rounding can push |q_vec| above 1, which the ICD forbids (the
     * scalar part would be imaginary): shorten the largest component by one LSB at a time. */
    for (int it = 0; it < 8; it++) {
        int64_t n2 = 0;
        int big = 0;
        for (int i = 0; i < 3; i++) {
            n2 += (int64_t)raw[i] * raw[i];
            if (abs(raw[i]) > abs(raw[big])) {
                big = i;
            }
        }
        if (n2 <= (int64_t)32768 * 32768) {
            break;
        }
        raw[big] = (int16_t)(raw[big] > 0 ? raw[big] - 1 : raw[big] + 1);
    }
    struct adcs_icd_asb_quat_t s = {
        .asb_quat_q1 = valid ? raw[0] : 0, .asb_quat_q2 = valid ? raw[1] : 0,
        .asb_quat_q3 = valid ? raw[2] : 0,
        .asb_quat_sync_counter = sync,
        .asb_quat_counter = (uint8_t)(a->quat_counter & 0x0Fu),
        .asb_quat_valid = valid ? 1u : 0u,
    };
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_ASB_QUAT_FRAME_ID;
    f.dlc = ADCS_ICD_ASB_QUAT_LENGTH;
    (void)adcs_icd_asb_quat_pack(f.data, &s, sizeof(f.data));
    a->quat_counter = (uint8_t)((a->quat_counter + 1u) & 0x0Fu);
    sim_board_send(&a->base, &f, t_tx);
}

void sim_asb_rx(sim_asb_board_t *a, const adcs_can_frame_t *f)
{
    if (f->id == ADCS_ICD_SYNC_FRAME_ID) {
        if (f->dlc != 1u || f->data[0] == 0u || f->data[0] > 240u) {
            sim_board_reject(&a->base);
            return;
        }
        if (!a->p.fail_silent && a->base.booted) {
            sim_asb_truth_t tr;
            a->truth(a->truth_ctx, f->t_us, &tr);
            send_gyro(a, f->data[0], f->t_us, &tr);
            if (a->syncs % (uint32_t)a->cfg_st_period == 0u) {
                send_quat(a, f->data[0], f->t_us, &tr);
            }
            a->syncs++;
        }
        a->last_sync_us = f->t_us;
        a->have_sync = true;
        return;
    }
    (void)sim_board_cfg_rx(&a->base, f, 200.0);
}

void sim_asb_tick(sim_asb_board_t *a, uint64_t now_us)
{
    if (!a->p.fail_silent) {
        sim_board_tick(&a->base, now_us);
    }
}
