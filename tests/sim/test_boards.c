/*
 * The board emulators' error models, measured from their own output frames against the
 * configured values: magnetometer white noise density, bias, scale factor, quantisation step,
 * saturation, coil coupling and its flag; torquer coil time constant, limits, duration;
 * gyro angle random walk and bias; star-tracker noise; configuration request/reply;
 * determinism of the seeded noise.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "sim/boards.h"

#define MAXF 64

typedef struct {
    adcs_can_frame_t f[MAXF];
    uint32_t n;
} sink_t;

static adcs_status_t sink_tx(void *ctx, const adcs_can_frame_t *f)
{
    sink_t *s = ctx;
    if (s->n < MAXF) {
        s->f[s->n++] = *f;
    }
    return ADCS_OK;
}

static const adcs_can_frame_t *find(const sink_t *s, uint16_t id)
{
    for (uint32_t k = 0; k < s->n; k++) {
        if (s->f[k].id == id) {
            return &s->f[k];
        }
    }
    return 0;
}

typedef struct {
    double b_T[3];
    double i_A[3];
} mag_env_t;

static void mag_env(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    (void)t_us;
    const mag_env_t *e = ctx;
    memcpy(out->b_b_T, e->b_T, sizeof(out->b_b_T));
    memcpy(out->i_coil_A, e->i_A, sizeof(out->i_coil_A));
}

static adcs_can_frame_t sync_frame(uint8_t c, uint64_t t)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = 0x080;
    f.dlc = 1;
    f.data[0] = c;
    f.t_us = t;
    return f;
}

/* n samples of the magnetometer; returns the decoded x,y,z [nT] in out (n x 3). */
static void mag_samples(sim_mag_board_t *m, sink_t *s, uint32_t n, double *out, uint32_t *coils,
                        uint32_t *sat)
{
    uint8_t c = 1;
    *coils = 0;
    *sat = 0;
    for (uint32_t k = 0; k < n; k++) {
        s->n = 0;
        const uint64_t t = (uint64_t)(k + 1) * 100000u;
        sim_mag_tick(m, t);
        adcs_can_frame_t f = sync_frame(c, t);
        sim_mag_rx(m, &f);
        const adcs_can_frame_t *r = find(s, ADCS_ICD_MAG_MEAS_FRAME_ID);
        assert_non_null(r);
        struct adcs_icd_mag_meas_t mm;
        assert_int_equal(adcs_icd_mag_meas_unpack(&mm, r->data, r->dlc), 0);
        assert_int_equal(mm.mag_meas_sync_counter, c);
        /* sample time after SYNC: delay + integration + processing */
        assert_int_equal(r->t_us, t + 500 + 10000 + 300);
        out[3 * k + 0] = mm.mag_meas_x * 2.0;
        out[3 * k + 1] = mm.mag_meas_y * 2.0;
        out[3 * k + 2] = mm.mag_meas_z * 2.0;
        *coils += mm.mag_meas_coils_active;
        *sat += mm.mag_meas_saturated;
        c = (uint8_t)(c >= 240 ? 1 : c + 1);
    }
}

#define NS 20000
static double buf[3 * NS];

static void test_mag_noise_bias_scale(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.gm_sigma_nT = 0.0;            /* white noise alone first */
    memset(p.drift_nT_per_degC, 0, sizeof(p.drift_nT_per_degC));
    mag_env_t e = {{20000e-9, -35000e-9, 10000e-9}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 42, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    uint32_t coils, sat;
    mag_samples(&m, &s, NS, buf, &coils, &sat);
    assert_int_equal(coils, 0);
    assert_int_equal(sat, 0);
    const double sigma_cfg = p.noise_density_nT / sqrt(2.0 * p.integration_us * 1e-6);
    for (int i = 0; i < 3; i++) {
        double mean = 0, var = 0;
        for (uint32_t k = 0; k < NS; k++) {
            mean += buf[3 * k + i];
        }
        mean /= NS;
        for (uint32_t k = 0; k < NS; k++) {
            var += (buf[3 * k + i] - mean) * (buf[3 * k + i] - mean);
        }
        var /= NS - 1;
        /* expected mean: (1 + scale) B + bias; its standard error sigma/sqrt(N) = 0.1 nT */
        const double expect = (1.0 + p.scale[i]) * e.b_T[i] * 1e9 + p.bias_nT[i];
        assert_true(fabs(mean - expect) < 1.0);
        /* noise: the quantisation (2 nT LSB) adds LSB^2/12 to the variance */
        const double sigma = sqrt(var - 4.0 / 12.0);
        const double density = sigma * sqrt(2.0 * p.integration_us * 1e-6);
        assert_true(fabs(sigma - sigma_cfg) / sigma_cfg < 0.03);
        assert_true(fabs(density - p.noise_density_nT) / p.noise_density_nT < 0.03);
    }
}

static void test_mag_quantisation_saturation(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.noise_density_nT = 0.0;
    p.gm_sigma_nT = 0.0;
    memset(p.bias_nT, 0, sizeof(p.bias_nT));
    memset(p.scale, 0, sizeof(p.scale));
    memset(p.drift_nT_per_degC, 0, sizeof(p.drift_nT_per_degC));
    mag_env_t e = {{1.3e-9, -70000e-9, 80000e-9}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 1, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    uint32_t coils, sat;
    /* A ramp of the x field over 10 nT in 0.1 nT steps: the output is a staircase of 2 nT. */
    double steps_seen[64];
    int n_steps = 0;
    for (int k = 0; k < 100; k++) {
        e.b_T[0] = (1000.0 + 0.1 * k) * 1e-9;
        mag_samples(&m, &s, 1, buf, &coils, &sat);
        assert_true(fabs(buf[0] - e.b_T[0] * 1e9) <= 1.0 + 1e-9); /* half an LSB */
        if (n_steps == 0 || buf[0] != steps_seen[n_steps - 1]) {
            steps_seen[n_steps++] = buf[0];
        }
        assert_int_equal(sat, 1);           /* y and z beyond the 65,000 nT full scale */
        assert_true(buf[1] == -65000.0 && buf[2] == 65000.0);
    }
    assert_int_equal(n_steps, 6);           /* 1000 .. 1010 nT in 2 nT steps */
    for (int k = 1; k < n_steps; k++) {
        assert_true(fabs(steps_seen[k] - steps_seen[k - 1] - 2.0) < 1e-12);
    }
    /* an emergency went out when saturation began */
    assert_true(m.base.emergencies >= 1);
}

/* Misalignment: the sensor reads C_sb B_b (here 1 deg about z, 0.5 deg about x). */
static void test_mag_misalignment(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.noise_density_nT = 0.0;
    p.gm_sigma_nT = 0.0;
    memset(p.bias_nT, 0, sizeof(p.bias_nT));
    memset(p.scale, 0, sizeof(p.scale));
    memset(p.drift_nT_per_degC, 0, sizeof(p.drift_nT_per_degC));
    const double a = 1.0 * M_PI / 180.0, b = 0.5 * M_PI / 180.0;
    /* C_sb = R_x(b) R_z(a), passive rotations (frame transformations, fsw/README.md) */
    const double rz[3][3] = {{cos(a), sin(a), 0}, {-sin(a), cos(a), 0}, {0, 0, 1}};
    const double rx[3][3] = {{1, 0, 0}, {0, cos(b), sin(b)}, {0, -sin(b), cos(b)}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            p.c_sb[i][j] = 0;
            for (int k = 0; k < 3; k++) {
                p.c_sb[i][j] += rx[i][k] * rz[k][j];
            }
        }
    }
    mag_env_t e = {{40000e-9, 0, 20000e-9}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 1, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    uint32_t coils, sat;
    mag_samples(&m, &s, 1, buf, &coils, &sat);
    /* closed form of C_sb B_b */
    const double x = 40000.0 * cos(a);
    const double y0 = -40000.0 * sin(a);
    const double y = cos(b) * y0 + sin(b) * 20000.0;
    const double z = -sin(b) * y0 + cos(b) * 20000.0;
    assert_true(fabs(buf[0] - x) <= 1.0 && fabs(buf[1] - y) <= 1.0 && fabs(buf[2] - z) <= 1.0);
    assert_true(fabs(buf[1]) > 500.0);  /* the misalignment is visible, not rounded away */
}

static void test_mag_coil_coupling(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.noise_density_nT = 0.0;
    p.gm_sigma_nT = 0.0;
    memset(p.drift_nT_per_degC, 0, sizeof(p.drift_nT_per_degC));
    mag_env_t e = {{20000e-9, 0, 0}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 1, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    uint32_t coils, sat;
    double off[3];
    mag_samples(&m, &s, 1, off, &coils, &sat);
    assert_int_equal(coils, 0);
    /* 100 mA in each coil in turn: the field change is the coupling column, flagged */
    for (int j = 0; j < 3; j++) {
        memset(e.i_A, 0, sizeof(e.i_A));
        e.i_A[j] = 0.1;
        double on[3];
        mag_samples(&m, &s, 1, on, &coils, &sat);
        assert_int_equal(coils, 1);
        for (int i = 0; i < 3; i++) {
            const double k_meas = (on[i] - off[i]) / 100.0;  /* nT per mA */
            assert_true(fabs(k_meas - p.k_nT_per_mA[i][j]) < 2.0 / 100.0 + 1e-9);
        }
    }
    /* below the threshold: not flagged */
    memset(e.i_A, 0, sizeof(e.i_A));
    e.i_A[1] = 0.4e-3;
    mag_samples(&m, &s, 1, buf, &coils, &sat);
    assert_int_equal(coils, 0);
}

static void test_mag_gauss_markov(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.noise_density_nT = 0.0;
    p.gm_sigma_nT = 50.0;
    p.gm_tau_s = 20.0;          /* 200 samples */
    memset(p.drift_nT_per_degC, 0, sizeof(p.drift_nT_per_degC));
    mag_env_t e = {{0, 0, 0}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 7, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    uint32_t coils, sat;
    mag_samples(&m, &s, NS, buf, &coils, &sat);
    /* variance about the bias and lag-1 autocorrelation e^(-dt/tau), over 3 axes */
    double var = 0, cov = 0;
    for (int i = 0; i < 3; i++) {
        for (uint32_t k = 0; k + 1 < NS; k++) {
            const double a = buf[3 * k + i] - p.bias_nT[i], b = buf[3 * (k + 1) + i] - p.bias_nT[i];
            var += a * a;
            cov += a * b;
        }
    }
    const double sigma = sqrt(var / (3.0 * (NS - 1)));
    const double rho = cov / var;
    /* N/tau = 100 independent stretches per axis: sigma within ~10 %, tau within ~25 % */
    assert_true(fabs(sigma - 50.0) / 50.0 < 0.15);
    const double tau = -0.1 / log(rho);
    assert_true(fabs(tau - 20.0) / 20.0 < 0.3);
}

/* Temperature drift: the bias follows drift * (T - T_ref) of the board's temperature. */
static void test_mag_temperature_drift(void **state)
{
    (void)state;
    static sim_mag_board_t m;
    sink_t s = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    p.noise_density_nT = 0.0;
    p.gm_sigma_nT = 0.0;
    p.drift_nT_per_degC[0] = 3.0;
    mag_env_t e = {{0, 0, 0}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m, &p, 1, mag_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    m.base.temp_period_s = 100.0;       /* +-10 degC over 100 s */
    uint32_t coils, sat;
    /* regress the x reading on the board temperature over one period */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const uint32_t n = 1000;
    mag_samples(&m, &s, n, buf, &coils, &sat);
    for (uint32_t k = 0; k < n; k++) {
        const uint64_t t_mid = (uint64_t)(k + 1) * 100000u + 500 + 5000;
        const double dT = sim_board_temp_degC(&m.base, t_mid) - p.temp_ref_degC;
        sx += dT;
        sy += buf[3 * k];
        sxx += dT * dT;
        sxy += dT * buf[3 * k];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double icept = (sy - slope * sx) / n;
    assert_true(fabs(slope - 3.0) < 0.05);
    assert_true(fabs(icept - p.bias_nT[0]) < 1.0);
}

static void test_mag_determinism(void **state)
{
    (void)state;
    static sim_mag_board_t m1, m2, m3;
    sink_t s1 = {0}, s2 = {0}, s3 = {0};
    sim_mag_params_t p;
    sim_mag_params_default(&p);
    mag_env_t e = {{20000e-9, 1e-6, 3e-6}, {0, 0, 0}};
    assert_int_equal(sim_mag_init(&m1, &p, 5, mag_env, &e, (sim_tx_t){sink_tx, &s1}), ADCS_OK);
    assert_int_equal(sim_mag_init(&m2, &p, 5, mag_env, &e, (sim_tx_t){sink_tx, &s2}), ADCS_OK);
    assert_int_equal(sim_mag_init(&m3, &p, 6, mag_env, &e, (sim_tx_t){sink_tx, &s3}), ADCS_OK);
    static double b1[300], b2[300], b3[300];
    uint32_t c, sa;
    mag_samples(&m1, &s1, 100, b1, &c, &sa);
    mag_samples(&m2, &s2, 100, b2, &c, &sa);
    mag_samples(&m3, &s3, 100, b3, &c, &sa);
    assert_memory_equal(b1, b2, sizeof(b1));
    assert_memory_not_equal(b1, b3, sizeof(b1));
}

/* ---- torquer ---- */

static adcs_can_frame_t mtq_cmd(int16_t x, int16_t y, int16_t z, uint8_t dur, uint8_t ctr,
                                uint64_t t)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_mtq_cmd_t c = {x, y, z, dur, ctr, 1};
    f.id = 0x203;
    f.dlc = 8;
    (void)adcs_icd_mtq_cmd_pack(f.data, &c, 8);
    f.t_us = t;
    return f;
}

static void test_mtq_time_constant_and_limits(void **state)
{
    (void)state;
    static sim_mtq_board_t q;
    sink_t s = {0};
    sim_mtq_params_t p;
    sim_mtq_params_default(&p);
    memset(p.residual_Am2, 0, sizeof(p.residual_Am2));
    assert_int_equal(sim_mtq_init(&q, &p, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_mtq_tick(&q, 0);
    /* 0.1 A m^2 on x for 50 ms: sample the current the board reports at the pulse end for
     * pulses of 1..10 ms (the next command's telemetry), and fit i = i_ss (1 - e^(-d/tau)). */
    const double tau_cfg = p.l_H[0] / p.r_ohm[0];
    uint8_t ctr = 0;
    uint64_t t = 1000000;
    double i_d[11];
    for (int d = 1; d <= 10; d++) {
        adcs_can_frame_t f = mtq_cmd(200, 0, 0, (uint8_t)d, ctr++, t);
        sim_mtq_rx(&q, &f);
        t += 100000;
        s.n = 0;
        f = mtq_cmd(0, 0, 0, 0, ctr++, t);
        sim_mtq_rx(&q, &f);
        const adcs_can_frame_t *r = find(&s, 0x183);
        assert_non_null(r);
        struct adcs_icd_mtq_tlm_t tl;
        (void)adcs_icd_mtq_tlm_unpack(&tl, r->data, 8);
        i_d[d] = tl.mtq_tlm_i_x * 0.05e-3;
        t += 100000;
    }
    /* steady state from the duty actually set: 0.1 A m^2 / NA, quantised */
    const double steps = 255.0;
    const double duty = round(0.1 / p.na_m2[0] * p.r_ohm[0] / p.v_supply * steps) / steps;
    const double iss = duty * p.v_supply / p.r_ohm[0];
    /* tau from each point: -d / ln(1 - i/iss); current LSB 0.05 mA limits the precision */
    double tau_sum = 0;
    int n = 0;
    for (int d = 1; d <= 6; d++) {
        tau_sum += -(d * 1e-3) / log(1.0 - i_d[d] / iss);
        n++;
    }
    const double tau = tau_sum / n;
    assert_true(fabs(tau - tau_cfg) / tau_cfg < 0.02);
    /* Mean dipole of a full 70 ms pulse from the analytic integral vs a numerical one. */
    adcs_can_frame_t f = mtq_cmd(300, -100, 0, 70, ctr++, t);
    sim_mtq_rx(&q, &f);
    double m_mean[3], sum = 0;
    sim_mtq_dipole_mean_Am2(&q, t, t + 100000, m_mean);
    for (uint64_t u = t; u < t + 100000; u += 10) {
        double i_A[3];
        sim_mtq_current_A(&q, u + 5, i_A);
        sum += i_A[0] * p.na_m2[0] * 10;
    }
    assert_true(fabs(m_mean[0] - sum / 100000.0) < 1e-6);
    /* after the duration the coil is off (to e^-14 of its current 28 ms later) */
    double i_A[3];
    sim_mtq_current_A(&q, t + 200 + 70000 + 28000, i_A);
    assert_true(fabs(i_A[0]) < 1e-6);
    /* dipole and current limits: 1 A m^2 asked, 0.16 A * 1.2 = 0.192 A m^2 given, flagged */
    t += 100000;
    s.n = 0;
    f = mtq_cmd(2000, 0, 0, 80, ctr++, t);
    sim_mtq_rx(&q, &f);
    sim_mtq_current_A(&q, t + 200 + 50000, i_A);
    assert_true(fabs(i_A[0] - round(0.16 * 30 / 5 * 255) / 255 * 5 / 30) < 1e-9);
    const adcs_can_frame_t *r = find(&s, 0x183);
    struct adcs_icd_mtq_tlm_t tl;
    (void)adcs_icd_mtq_tlm_unpack(&tl, r->data, 8);
    assert_int_equal(tl.mtq_tlm_limited, 1);
    assert_non_null(find(&s, 0x083));   /* emergency: current limit */
    /* residual dipole */
    p.residual_Am2[2] = 0.003;
    static sim_mtq_board_t q2;
    assert_int_equal(sim_mtq_init(&q2, &p, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_mtq_dipole_mean_Am2(&q2, 0, 100000, m_mean);
    assert_true(fabs(m_mean[2] - 0.003) < 1e-15 && m_mean[0] == 0.0);
    /* bad commands are rejected and counted, and change nothing */
    const uint32_t rej = q.base.rx_rejected_total, cmds = q.commands;
    f = mtq_cmd(32001, 0, 0, 10, ctr++, t + 100000);
    sim_mtq_rx(&q, &f);
    f = mtq_cmd(0, 0, 0, 251, ctr++, t + 100000);
    sim_mtq_rx(&q, &f);
    f = mtq_cmd(0, 0, 0, 10, ctr, t + 100000);
    f.dlc = 6;
    sim_mtq_rx(&q, &f);
    assert_int_equal(q.base.rx_rejected_total, rej + 3);
    assert_int_equal(q.commands, cmds);
}

static void test_mtq_config_dipole_limit(void **state)
{
    (void)state;
    static sim_mtq_board_t q;
    sink_t s = {0};
    sim_mtq_params_t p;
    sim_mtq_params_default(&p);
    memset(p.residual_Am2, 0, sizeof(p.residual_Am2));
    assert_int_equal(sim_mtq_init(&q, &p, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_mtq_tick(&q, 0);
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_mtq_cfg_req_t r = {0x23, 0x2002, 0, 50};   /* 50 mA m^2 */
    f.id = 0x603;
    f.dlc = 8;
    (void)adcs_icd_mtq_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_mtq_rx(&q, &f);
    struct adcs_icd_mtq_cfg_rep_t rep;
    assert_non_null(find(&s, 0x583));
    (void)adcs_icd_mtq_cfg_rep_unpack(&rep, find(&s, 0x583)->data, 8);
    assert_int_equal(rep.mtq_cfg_rep_cmd, 0x60);
    /* above the hardware limit: refused */
    r.mtq_cfg_req_value = 500;
    (void)adcs_icd_mtq_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_mtq_rx(&q, &f);
    (void)adcs_icd_mtq_cfg_rep_unpack(&rep, find(&s, 0x583)->data, 8);
    assert_int_equal(rep.mtq_cfg_rep_cmd, 0x80);
    /* 0.15 A m^2 asked: 0.05 given (to the duty quantisation), flagged LIMITED */
    s.n = 0;
    f = mtq_cmd(300, 0, 0, 80, 0, 100000);
    sim_mtq_rx(&q, &f);
    double m[3];
    sim_mtq_dipole_mean_Am2(&q, 100000 + 200 + 40000, 100000 + 200 + 40001, m);
    assert_true(fabs(m[0] - 0.05) < 0.05 / 255.0 * 6.0);
    struct adcs_icd_mtq_tlm_t tl;
    (void)adcs_icd_mtq_tlm_unpack(&tl, find(&s, 0x183)->data, 8);
    assert_int_equal(tl.mtq_tlm_limited, 1);
}

static void test_mtq_timeout(void **state)
{
    (void)state;
    static sim_mtq_board_t q;
    sink_t s = {0};
    sim_mtq_params_t p;
    sim_mtq_params_default(&p);
    assert_int_equal(sim_mtq_init(&q, &p, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_mtq_tick(&q, 0);
    adcs_can_frame_t f = mtq_cmd(200, 0, 0, 70, 0, 100000);
    sim_mtq_rx(&q, &f);
    s.n = 0;
    sim_mtq_tick(&q, 200000);
    assert_null(find(&s, 0x083));
    sim_mtq_tick(&q, 300000);   /* 200 ms without a command, timeout 150 ms */
    const adcs_can_frame_t *e = find(&s, 0x083);
    assert_non_null(e);
    struct adcs_icd_mtq_emcy_t em;
    (void)adcs_icd_mtq_emcy_unpack(&em, e->data, 8);
    assert_int_equal(em.mtq_emcy_code, 0x8130);
}

/* ---- attitude sensor board ---- */

typedef struct {
    sim_asb_truth_t t;
} asb_env_t;

static void asb_env(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    (void)t_us;
    *out = ((asb_env_t *)ctx)->t;
}

static void test_asb_gyro_arw_bias_and_st_noise(void **state)
{
    (void)state;
    static sim_asb_board_t a;
    sink_t s = {0};
    sim_asb_params_t p;
    sim_asb_params_default(&p);
    p.bias_sigma_rad_s = 0.0;
    p.arw_rad_sqrt_s = 1e-3;        /* large enough to dominate the 2e-5 rad/s LSB */
    p.st_outage_prob = 0.0;
    p.st_sigma_rad = 1e-4;
    asb_env_t e = {{{1, 0, 0, 0}, {0.01, -0.02, 0.0}}};
    assert_int_equal(sim_asb_init(&a, &p, 3, asb_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_asb_tick(&a, 0);
    double sum[3] = {0}, sum2[3] = {0}, st2 = 0;
    uint32_t n = 0, nq = 0;
    for (uint32_t k = 0; k < NS; k++) {
        s.n = 0;
        adcs_can_frame_t f = sync_frame((uint8_t)(k % 240 + 1), (uint64_t)(k + 1) * 100000u);
        sim_asb_rx(&a, &f);
        const adcs_can_frame_t *g = find(&s, 0x184);
        assert_non_null(g);
        struct adcs_icd_asb_gyro_t gy;
        (void)adcs_icd_asb_gyro_unpack(&gy, g->data, 8);
        const double w[3] = {gy.asb_gyro_x * 2e-5, gy.asb_gyro_y * 2e-5, gy.asb_gyro_z * 2e-5};
        if (k > 0) {
            for (int i = 0; i < 3; i++) {
                const double d = w[i] - e.t.w_bi_b[i] - p.bias_rad_s[i];
                sum[i] += d;
                sum2[i] += d * d;
            }
            n++;
        }
        const adcs_can_frame_t *q = find(&s, 0x384);
        if (q != 0) {
            struct adcs_icd_asb_quat_t qq;
            (void)adcs_icd_asb_quat_unpack(&qq, q->data, 8);
            assert_int_equal(qq.asb_quat_valid, 1);
            /* q = [1, th/2]: th_i = 2 q_i */
            st2 += pow(2 * qq.asb_quat_q1 / 32768.0, 2) + pow(2 * qq.asb_quat_q2 / 32768.0, 2) +
                   pow(2 * qq.asb_quat_q3 / 32768.0, 2);
            nq++;
        }
    }
    assert_int_equal(nq, NS / 5);
    for (int i = 0; i < 3; i++) {
        const double mean = sum[i] / n;
        const double sd = sqrt(sum2[i] / n - mean * mean);
        const double arw = sd * sqrt(0.1);     /* sigma = ARW / sqrt(T) */
        assert_true(fabs(mean) < 3.0 * p.arw_rad_sqrt_s / sqrt(0.1) / sqrt(n) + 1e-5);
        assert_true(fabs(arw - p.arw_rad_sqrt_s) / p.arw_rad_sqrt_s < 0.03);
    }
    const double st_sigma = sqrt(st2 / (3.0 * nq));
    assert_true(fabs(st_sigma - p.st_sigma_rad) / p.st_sigma_rad < 0.05);
}

static void test_asb_outage_and_config(void **state)
{
    (void)state;
    static sim_asb_board_t a;
    sink_t s = {0};
    sim_asb_params_t p;
    sim_asb_params_default(&p);
    p.st_outage_prob = 0.05;
    asb_env_t e = {{{1, 0, 0, 0}, {0, 0, 0}}};
    assert_int_equal(sim_asb_init(&a, &p, 11, asb_env, &e, (sim_tx_t){sink_tx, &s}), ADCS_OK);
    sim_asb_tick(&a, 0);
    uint32_t invalid = 0, total = 0, emcy = 0;
    for (uint32_t k = 0; k < 5000; k++) {
        s.n = 0;
        adcs_can_frame_t f = sync_frame((uint8_t)(k % 240 + 1), (uint64_t)(k + 1) * 100000u);
        sim_asb_rx(&a, &f);
        const adcs_can_frame_t *q = find(&s, 0x384);
        if (q != 0) {
            total++;
            invalid += (q->data[7] & 0x10) == 0;
        }
        emcy += find(&s, 0x084) != 0;
    }
    assert_int_equal(total, 1000);
    assert_true(invalid > 100 && invalid < total);
    assert_true(emcy >= 2);
    /* configuration: read, write, out-of-range write, unknown index */
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    struct adcs_icd_asb_cfg_req_t r = {0x23, 0x2001, 0, 10};
    f.id = 0x604;
    f.dlc = 8;
    (void)adcs_icd_asb_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_asb_rx(&a, &f);
    struct adcs_icd_asb_cfg_rep_t rep;
    (void)adcs_icd_asb_cfg_rep_unpack(&rep, find(&s, 0x584)->data, 8);
    assert_int_equal(rep.asb_cfg_rep_cmd, 0x60);
    assert_int_equal(a.cfg_st_period, 10);
    r.asb_cfg_req_value = 51;
    (void)adcs_icd_asb_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_asb_rx(&a, &f);
    (void)adcs_icd_asb_cfg_rep_unpack(&rep, find(&s, 0x584)->data, 8);
    assert_int_equal(rep.asb_cfg_rep_cmd, 0x80);
    assert_int_equal(rep.asb_cfg_rep_value, 0x06090030);
    assert_int_equal(a.cfg_st_period, 10);
    r = (struct adcs_icd_asb_cfg_req_t){0x40, 0x2001, 0, 0};
    (void)adcs_icd_asb_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_asb_rx(&a, &f);
    (void)adcs_icd_asb_cfg_rep_unpack(&rep, find(&s, 0x584)->data, 8);
    assert_int_equal(rep.asb_cfg_rep_cmd, 0x43);
    assert_int_equal(rep.asb_cfg_rep_value, 10);
    r = (struct adcs_icd_asb_cfg_req_t){0x40, 0x3000, 0, 0};
    (void)adcs_icd_asb_cfg_req_pack(f.data, &r, 8);
    s.n = 0;
    sim_asb_rx(&a, &f);
    (void)adcs_icd_asb_cfg_rep_unpack(&rep, find(&s, 0x584)->data, 8);
    assert_int_equal(rep.asb_cfg_rep_value, 0x06020000);
}

static void test_rng(void **state)
{
    (void)state;
    sim_rng_t r;
    sim_rng_seed(&r, 0, 0);
    double s1 = 0, s2 = 0, s4 = 0;
    const int n = 200000;
    for (int k = 0; k < n; k++) {
        const double x = sim_rng_normal(&r);
        s1 += x;
        s2 += x * x;
        s4 += x * x * x * x;
    }
    assert_true(fabs(s1 / n) < 0.01);
    assert_true(fabs(s2 / n - 1.0) < 0.01);
    assert_true(fabs(s4 / n - 3.0) < 0.05);    /* normal kurtosis */
    sim_rng_t a, b;
    sim_rng_seed(&a, 9, 1);
    sim_rng_seed(&b, 9, 2);
    assert_true(sim_rng_u64(&a) != sim_rng_u64(&b));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mag_noise_bias_scale),
        cmocka_unit_test(test_mag_quantisation_saturation),
        cmocka_unit_test(test_mag_misalignment),
        cmocka_unit_test(test_mag_coil_coupling),
        cmocka_unit_test(test_mag_gauss_markov),
        cmocka_unit_test(test_mag_temperature_drift),
        cmocka_unit_test(test_mag_determinism),
        cmocka_unit_test(test_mtq_time_constant_and_limits),
        cmocka_unit_test(test_mtq_config_dipole_limit),
        cmocka_unit_test(test_mtq_timeout),
        cmocka_unit_test(test_asb_gyro_arw_bias_and_st_noise),
        cmocka_unit_test(test_asb_outage_and_config),
        cmocka_unit_test(test_rng),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
