/*
 * Magnetometer board emulator. On each SYNC it samples at t_sync + sample_delay (integrating
 * for integration_us), and sends MAG_MEAS after processing_us:
 *
 *   B_s = diag(1 + scale) C_sb B_b + bias + drift (T - T_ref) + GM + white + K i_coil
 *
 * then saturation at full scale (flagged), quantisation to 2 nT counts (the ICD's LSB), and
 * the coils-active flag when any coil carries more than coil_active_mA. White noise of
 * one-sided density d averaged over the integration time T has sigma = d / sqrt(2 T).
 * The Gauss-Markov term is propagated exactly between samples:
 *   x(t + dt) = e^(-dt/tau) x(t) + sigma sqrt(1 - e^(-2 dt/tau)) w.
 */
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "board_internal.h"

#define MAG_LSB_NT 2.0
#define MAG_RAW_MAX 32767

void sim_mag_params_default(sim_mag_params_t *p)
{
    memset(p, 0, sizeof(*p));
    for (int i = 0; i < 3; i++) {
        p->c_sb[i][i] = 1.0;
    }
    p->bias_nT[0] = 120.0;
    p->bias_nT[1] = -80.0;
    p->bias_nT[2] = 50.0;
    p->scale[0] = 0.002;
    p->scale[1] = -0.001;
    p->scale[2] = 0.0015;
    p->drift_nT_per_degC[0] = 0.5;
    p->drift_nT_per_degC[1] = -0.3;
    p->drift_nT_per_degC[2] = 0.2;
    p->temp_ref_degC = 20.0;
    p->noise_density_nT = 2.0;      /* sigma = 2 / sqrt(0.02) = 14.1 nT at 10 ms */
    p->integration_us = 10000.0;
    p->gm_sigma_nT = 20.0;
    p->gm_tau_s = 300.0;
    p->full_scale_nT = 65000.0;
    /* The torquer coils' field at the sensor: mostly along each coil's own axis. */
    p->k_nT_per_mA[0][0] = 8.0;
    p->k_nT_per_mA[1][1] = 8.0;
    p->k_nT_per_mA[2][2] = 6.0;
    p->k_nT_per_mA[0][1] = 1.0;
    p->k_nT_per_mA[2][0] = -0.5;
    p->coil_active_mA = 0.5;
    p->sample_delay_us = 500.0;
    p->processing_us = 300.0;
}

adcs_status_t sim_mag_params_check(const sim_mag_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    for (int i = 0; i < 3; i++) {
        if (!sim_finite3(p->c_sb[i]) || !sim_finite3(p->k_nT_per_mA[i])) {
            return ADCS_E_PARAM;
        }
    }
    if (!sim_finite3(p->scale) || !sim_finite3(p->bias_nT) || !sim_finite3(p->drift_nT_per_degC) ||
        !(fabs(p->scale[0]) < 0.5 && fabs(p->scale[1]) < 0.5 && fabs(p->scale[2]) < 0.5) ||
        !(p->noise_density_nT >= 0.0 && p->noise_density_nT < 1e4) ||
        !(p->integration_us >= 100.0 && p->integration_us <= 50000.0) ||
        !(p->gm_sigma_nT >= 0.0 && p->gm_sigma_nT < 1e5) || !(p->gm_tau_s > 0.0) ||
        !(p->full_scale_nT > 0.0 && p->full_scale_nT <= MAG_RAW_MAX * MAG_LSB_NT) ||
        !(p->coil_active_mA >= 0.0) || !(p->sample_delay_us >= 0.0 && p->sample_delay_us <= 50000.0) ||
        !(p->processing_us >= 0.0 && p->processing_us <= 50000.0) || !isfinite(p->temp_ref_degC)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t sim_mag_init(sim_mag_board_t *m, const sim_mag_params_t *p, uint64_t seed,
                           sim_mag_truth_fn truth, void *truth_ctx, sim_tx_t tx)
{
    if (m == 0 || p == 0 || truth == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = sim_mag_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    memset(m, 0, sizeof(*m));
    sim_board_init(&m->base, 2u, tx);
    m->p = *p;
    m->truth = truth;
    m->truth_ctx = truth_ctx;
    sim_rng_seed(&m->rng_white, seed, 0x4D41470001ull);
    sim_rng_seed(&m->rng_gm, seed, 0x4D41470002ull);
    m->cfg_sample_delay_us = (int32_t)p->sample_delay_us;
    m->cfg_integration_us = (int32_t)p->integration_us;
    sim_board_add_param(&m->base, 0x2001u, 0, 50000, &m->cfg_sample_delay_us);
    sim_board_add_param(&m->base, 0x2002u, 100, 50000, &m->cfg_integration_us);
    return ADCS_OK;
}

static void gm_advance(sim_mag_board_t *m, uint64_t t_us)
{
    const double sig = m->p.gm_sigma_nT;
    if (!m->gm_started) {
        for (int i = 0; i < 3; i++) {
            m->gm_nT[i] = sig * sim_rng_normal(&m->rng_gm);
        }
        m->gm_started = true;
    } else {
        const double dt = (double)(t_us - m->gm_t_us) * 1e-6;
        const double a = exp(-dt / m->p.gm_tau_s);
        const double s = sig * sqrt(1.0 - a * a);
        for (int i = 0; i < 3; i++) {
            m->gm_nT[i] = a * m->gm_nT[i] + s * sim_rng_normal(&m->rng_gm);
        }
    }
    m->gm_t_us = t_us;
}

static void sample(sim_mag_board_t *m, uint8_t sync_counter, uint64_t t_sync_us)
{
    const uint64_t t0 = t_sync_us + (uint64_t)m->cfg_sample_delay_us;
    const double t_int = (double)m->cfg_integration_us;
    /* Truth at the middle of the integration window. */
    const uint64_t t_mid = t0 + (uint64_t)(t_int / 2.0);
    sim_mag_truth_t tr;
    m->truth(m->truth_ctx, t_mid, &tr);
    gm_advance(m, t_mid);
    const double temp = sim_board_temp_degC(&m->base, t_mid);
    const double sigma_w = m->p.noise_density_nT / sqrt(2.0 * t_int * 1e-6);
    double b_nT[3];
    bool coils = false;
    for (int i = 0; i < 3; i++) {
        if (fabs(tr.i_coil_A[i]) * 1e3 > m->p.coil_active_mA) {
            coils = true;
        }
    }
    int16_t raw[3];
    bool sat = false;
    for (int i = 0; i < 3; i++) {
        double t_s = 0.0, k = 0.0;
        for (int j = 0; j < 3; j++) {
            t_s += m->p.c_sb[i][j] * tr.b_b_T[j] * 1e9;
            k += m->p.k_nT_per_mA[i][j] * tr.i_coil_A[j] * 1e3;
        }
        m->last_true_s_nT[i] = t_s;
        b_nT[i] = (1.0 + m->p.scale[i]) * t_s + m->p.bias_nT[i] +
                  m->p.drift_nT_per_degC[i] * (temp - m->p.temp_ref_degC) + m->gm_nT[i] + k +
                  sigma_w * sim_rng_normal(&m->rng_white);
        if (m->p.fail_scale[i] != 0.0 || m->p.fail_bias_nT[i] != 0.0) {
            /* fault injection (hil/fault.h mag-scale, mag-bias) */
            b_nT[i] = (m->p.fail_scale[i] != 0.0 ? m->p.fail_scale[i] : 1.0) * b_nT[i] +
                      m->p.fail_bias_nT[i];
        }
        m->last_analog_nT[i] = b_nT[i];
        double v = b_nT[i];
        if (v > m->p.full_scale_nT) {
            v = m->p.full_scale_nT;
            sat = true;
        } else if (v < -m->p.full_scale_nT) {
            v = -m->p.full_scale_nT;
            sat = true;
        }
        long r = lround(v / MAG_LSB_NT);
        r = r > MAG_RAW_MAX ? MAG_RAW_MAX : (r < -MAG_RAW_MAX ? -MAG_RAW_MAX : r);
        raw[i] = (int16_t)r;
    }
    m->last_sample_us = t_mid;
    sim_board_stuck_axes(raw, m->p.fail_stuck_axis, m->axis_stuck_raw, m->have_axis_stuck);
    if (m->p.fail_stuck) {
        if (!m->have_stuck) {
            memcpy(m->stuck_raw, raw, sizeof(raw));
            m->have_stuck = true;
        }
        memcpy(raw, m->stuck_raw, sizeof(raw));
    }
    struct adcs_icd_mag_meas_t s = {
        .mag_meas_x = raw[0],
        .mag_meas_y = raw[1],
        .mag_meas_z = raw[2],
        .mag_meas_sync_counter = sync_counter,
        .mag_meas_counter = (uint8_t)(m->counter & 0x0Fu),
        .mag_meas_coils_active = coils ? 1u : 0u,
        .mag_meas_saturated = sat ? 1u : 0u,
        .mag_meas_valid = m->p.fail_invalid ? 0u : 1u,
    };
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_MAG_MEAS_FRAME_ID;
    f.dlc = ADCS_ICD_MAG_MEAS_LENGTH;
    (void)adcs_icd_mag_meas_pack(f.data, &s, sizeof(f.data));
    m->counter = (uint8_t)((m->counter + 1u) & 0x0Fu);
    m->samples++;
    const uint64_t t_tx = t0 + (uint64_t)t_int + (uint64_t)m->p.processing_us;
    sim_board_send(&m->base, &f, t_tx);
    if (sat != m->was_saturated) {
        sim_board_emcy(&m->base, t_tx + 10u, sat ? EMCY_SATURATED : EMCY_RESET, 0u);
        m->base.state = sat ? 2u : 1u;
        m->was_saturated = sat;
    }
}

void sim_mag_rx(sim_mag_board_t *m, const adcs_can_frame_t *f)
{
    if (f->id == ADCS_ICD_SYNC_FRAME_ID) {
        if (f->dlc != ADCS_ICD_SYNC_LENGTH || f->data[0] == 0u || f->data[0] > 240u) {
            sim_board_reject(&m->base);
            return;
        }
        if (!m->p.fail_silent && m->base.booted) {
            sample(m, f->data[0], f->t_us);
        }
        return;
    }
    (void)sim_board_cfg_rx(&m->base, f, m->p.processing_us);
}

void sim_mag_tick(sim_mag_board_t *m, uint64_t now_us)
{
    if (!m->p.fail_silent) {
        sim_board_tick(&m->base, now_us);
    }
}
