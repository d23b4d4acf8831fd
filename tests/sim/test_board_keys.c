/*
 * The scenario's board keys (sim/scenario.h "Board keys", sim/board_keys.h): parsed when given,
 * absent without changing anything, rejected outside their limits with the key named; and put
 * into the boards so that the boards' own frames show them, each against a closed form:
 * bias and white-noise sigma from the magnetometer's samples, misalignments as the passive
 * rotations of Wisniewski eq. (3.32) written out for one axis, the coil strength as the ratio of two
 * boards' dipoles. Run from the repository root.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "sim/board_keys.h"
#include "sim/boards.h"
#include "sim/scenario.h"

static char base[65536];

static int setup(void **s)
{
    (void)s;
    FILE *f = fopen("sim/scenarios/cubesat-3u.scn", "rb");
    if (f == NULL) {
        fprintf(stderr, "run from the repository root\n");
        return -1;
    }
    size_t n = fread(base, 1, sizeof base - 1, f);
    fclose(f);
    base[n] = '\0';
    return 0;
}

/* The base scenario with `extra` lines appended, parsed. */
static adcs_status_t parse_with(sim_scenario_t *sc, const char *extra, char *err, size_t len)
{
    static char text[70000];
    (void)snprintf(text, sizeof text, "%s\n%s\n", base, extra);
    return sim_scenario_parse(sc, text, err, len);
}

static void rejects(const char *extra, const char *key)
{
    sim_scenario_t sc;
    char err[256] = "";
    assert_int_equal(parse_with(&sc, extra, err, sizeof err), ADCS_E_PARAM);
    if (strstr(err, key) == NULL) {
        fail_msg("`%s`: message `%s` does not name %s", extra, err, key);
    }
    printf("rejected: %s\n", err);
}

static void test_parse_and_absent(void **s)
{
    (void)s;
    sim_scenario_t sc;
    char err[256] = "";
    assert_int_equal(parse_with(&sc, "", err, sizeof err), ADCS_OK);
    for (int k = 0; k < SIM_BK_COUNT; k++) {
        assert_false(sc.boards.have[k]);
        assert_non_null(sim_board_key_name((sim_board_key_t)k));
    }
    assert_null(sim_board_key_name(SIM_BK_COUNT));
    /* without board keys the boards keep their defaults, field for field */
    sim_mag_params_t m0, m1;
    sim_mtq_params_t q0, q1;
    sim_asb_params_t a0, a1;
    sim_mag_params_default(&m0);
    sim_mtq_params_default(&q0);
    sim_asb_params_default(&a0);
    m1 = m0;
    q1 = q0;
    a1 = a0;
    assert_int_equal(sim_scenario_apply_boards(&sc, &m1, &q1, &a1, err, sizeof err), ADCS_OK);
    assert_memory_equal(&m0, &m1, sizeof m0);
    assert_memory_equal(&q0, &q1, sizeof q0);
    assert_memory_equal(&a0, &a1, sizeof a0);

    const char *all = "mag_bias_nT = 300 -200 100\n"
                      "mag_misalign_deg = 0 0 2\n"
                      "mag_noise_nT = 40\n"
                      "gyro_bias_rad_s = 1e-3 -2e-3 3e-3\n"
                      "gyro_arw_rad_sqrt_s = 1e-4\n"
                      "gyro_misalign_deg = 1 0 0\n"
                      "mtq_scale = 0.1 -0.05 0.02\n"
                      "mtq_misalign_deg = 0 3 0\n"
                      "css_scale = 0.01 -0.02 0.03 -0.04 0.05 -0.06\n"
                      "css_misalign_deg = 0 0 2  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n";
    assert_int_equal(parse_with(&sc, all, err, sizeof err), ADCS_OK);
    for (int k = 0; k < SIM_BK_COUNT; k++) {
        assert_true(sc.boards.have[k]);
    }
    assert_true(sc.boards.mag_bias_nT[1] == -200.0 && sc.boards.mag_noise_nT == 40.0);
    assert_true(sc.boards.gyro_bias_rad_s[2] == 3e-3 && sc.boards.gyro_arw_rad_sqrt_s == 1e-4);
    assert_true(sc.boards.mtq_scale[0] == 0.1 && sc.boards.mtq_misalign_deg[1] == 3.0);
    assert_int_equal(sim_scenario_apply_boards(&sc, &m1, &q1, &a1, err, sizeof err), ADCS_OK);
    assert_true(m1.bias_nT[0] == 300.0 && a1.bias_rad_s[1] == -2e-3 && a1.arw_rad_sqrt_s == 1e-4);
    assert_true(fabs(a1.misalign_rad[0] - M_PI / 180.0) < 1e-15 && q1.scale[2] == 0.02);
    assert_true(fabs(q1.misalign_rad[1] - 3.0 * M_PI / 180.0) < 1e-15);
    /* sigma = density / sqrt(2 T): the density for 40 nT at the default 10 ms */
    assert_true(fabs(m1.noise_density_nT - 40.0 * sqrt(0.02)) < 1e-12);
    assert_int_equal(sim_scenario_apply_boards(NULL, &m1, &q1, &a1, err, sizeof err), ADCS_E_NULL);
}

static void test_rejects(void **s)
{
    (void)s;
    rejects("mag_bias_nT = 20001 0 0", "mag_bias_nT");
    rejects("mag_bias_nT = 1 2", "mag_bias_nT");                   /* three numbers */
    rejects("mag_bias_nT = 1 2 nan", "mag_bias_nT");
    rejects("mag_noise_nT = -1", "mag_noise_nT");
    rejects("mag_noise_nT = 1000.5", "mag_noise_nT");
    rejects("mag_misalign_deg = 6 6 6", "mag_misalign_deg");       /* |rv| = 10.4 deg */
    rejects("gyro_bias_rad_s = 0 0 0.051", "gyro_bias_rad_s");
    rejects("gyro_arw_rad_sqrt_s = 0.02", "gyro_arw_rad_sqrt_s");
    rejects("gyro_misalign_deg = 0 0 -10.01", "gyro_misalign_deg");
    rejects("mtq_scale = 0.5 0 0", "mtq_scale");
    rejects("mtq_scale = 0 -0.6 0", "mtq_scale");
    rejects("mtq_misalign_deg = 11 0 0", "mtq_misalign_deg");
    rejects("mtq_scale = 0 0 0\nmtq_scale = 0 0 0", "mtq_scale");  /* repeated */
    rejects("css_scale = 0 0 0 0 0", "css_scale");                  /* six numbers */
    rejects("css_scale = 0 0 0 0 0 0.2", "css_scale");
    rejects("css_scale = 0 0 -0.21 0 0 0", "css_scale");
    rejects("css_misalign_deg = 0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0", "css_misalign_deg");
    rejects("css_misalign_deg = 0 0 0  0 0 0  0 0 0  6 6 6  0 0 0  0 0 0", "css_misalign_deg");
    rejects("css_misalign_deg = 0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 inf", "css_misalign_deg");
    /* the limits themselves are accepted */
    sim_scenario_t sc;
    char err[256] = "";
    assert_int_equal(parse_with(&sc, "mag_bias_nT = 20000 -20000 0\nmag_misalign_deg = 0 0 10\n"
                                     "mag_noise_nT = 1000\ngyro_arw_rad_sqrt_s = 0.01\n"
                                     "mtq_scale = 0.49 -0.49 0\ncss_scale = 0.19 -0.19 0 0 0 0\n"
                                     "css_misalign_deg = 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 10 0 0",
                                err, sizeof err), ADCS_OK);
}

/* ---- the boards' frames ---- */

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

static const adcs_can_frame_t *find(const sink_t *s, uint32_t id)
{
    for (uint32_t k = 0; k < s->n; k++) {
        if (s->f[k].id == id) {
            return &s->f[k];
        }
    }
    return NULL;
}

static adcs_can_frame_t sync_frame(uint8_t c, uint64_t t)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = 0x080;
    f.dlc = 1;
    f.data[0] = c;
    f.t_us = t;
    return f;
}

/* The boards' defaults with the board keys of the base scenario + extra applied. */
typedef struct {
    sim_mag_params_t mag;
    sim_mtq_params_t mtq;
    sim_asb_params_t asb;
} boards_t;

static void boards_with(boards_t *b, const char *extra)
{
    sim_scenario_t sc;
    char err[256] = "";
    assert_int_equal(parse_with(&sc, extra, err, sizeof err), ADCS_OK);
    sim_mag_params_default(&b->mag);
    sim_mtq_params_default(&b->mtq);
    sim_asb_params_default(&b->asb);
    assert_int_equal(sim_scenario_apply_boards(&sc, &b->mag, &b->mtq, &b->asb, err, sizeof err), ADCS_OK);
}

static const double B_T[3] = {30000e-9, 10000e-9, -20000e-9};

static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    (void)ctx;
    (void)t_us;
    memset(out, 0, sizeof *out);
    memcpy(out->b_b_T, B_T, sizeof B_T);
}

static void test_mag(void **s)
{
    (void)s;
    boards_t b;
    boards_with(&b, "mag_bias_nT = 400 -300 200\nmag_misalign_deg = 0 0 3\nmag_noise_nT = 30");
    sim_mag_params_t mp = b.mag;
    mp.gm_sigma_nT = 0.0; /* white noise alone, for its sigma */
    memset(mp.scale, 0, sizeof mp.scale);
    memset(mp.drift_nT_per_degC, 0, sizeof mp.drift_nT_per_degC);
    static sim_mag_board_t m;
    sink_t sk = {0};
    assert_int_equal(sim_mag_init(&m, &mp, 7, mag_truth, NULL, (sim_tx_t){sink_tx, &sk}), ADCS_OK);
    /* passive rotation by 3 deg about z (eq. 3.32 with q = (cos 1.5 deg, 0, 0, sin 1.5 deg)):
     * x_s = cos a x_b + sin a y_b, y_s = -sin a x_b + cos a y_b */
    const double a = 3.0 * M_PI / 180.0;
    const double want[3] = {cos(a) * 30000.0 + sin(a) * 10000.0 + 400.0,
                            -sin(a) * 30000.0 + cos(a) * 10000.0 - 300.0, -20000.0 + 200.0};
    enum { N = 4000 };
    double sum[3] = {0}, sum2[3] = {0};
    uint8_t c = 1;
    for (uint32_t k = 0; k < N; k++) {
        sk.n = 0;
        const uint64_t t = (uint64_t)(k + 1) * 100000u;
        sim_mag_tick(&m, t);
        adcs_can_frame_t f = sync_frame(c, t);
        sim_mag_rx(&m, &f);
        const adcs_can_frame_t *r = find(&sk, ADCS_ICD_MAG_MEAS_FRAME_ID);
        assert_non_null(r);
        struct adcs_icd_mag_meas_t mm;
        assert_int_equal(adcs_icd_mag_meas_unpack(&mm, r->data, r->dlc), 0);
        const double v[3] = {mm.mag_meas_x * 2.0, mm.mag_meas_y * 2.0, mm.mag_meas_z * 2.0};
        for (int i = 0; i < 3; i++) {
            sum[i] += v[i] - want[i];
            sum2[i] += (v[i] - want[i]) * (v[i] - want[i]);
        }
        c = (uint8_t)(c >= 240 ? 1 : c + 1);
    }
    for (int i = 0; i < 3; i++) {
        const double mean = sum[i] / N, sd = sqrt(sum2[i] / N - mean * mean);
        /* mean within 4 sigma / sqrt(N) (+ half an LSB), sigma within 5 % (2 nT LSB included) */
        assert_true(fabs(mean) < 4.0 * 30.0 / sqrt((double)N) + 1.0);
        assert_true(fabs(sd - 30.0) < 1.5);
    }
}

static void asb_truth(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    (void)ctx;
    (void)t_us;
    memset(out, 0, sizeof *out);
    out->q_bi[0] = 1.0;
    out->w_bi_b[0] = 0.1;
    out->w_bi_b[2] = 0.05;
}

static void test_gyro(void **s)
{
    (void)s;
    boards_t b;
    boards_with(&b, "gyro_bias_rad_s = 1e-3 -2e-3 5e-4\ngyro_arw_rad_sqrt_s = 0\ngyro_misalign_deg = 0 4 0");
    sim_asb_params_t ap = b.asb;
    ap.bias_sigma_rad_s = 0.0;
    static sim_asb_board_t a;
    sink_t sk = {0};
    assert_int_equal(sim_asb_init(&a, &ap, 3, asb_truth, NULL, (sim_tx_t){sink_tx, &sk}), ADCS_OK);
    sim_asb_tick(&a, 0);
    adcs_can_frame_t f = sync_frame(1, 100000u);
    sim_asb_rx(&a, &f);
    const adcs_can_frame_t *g = find(&sk, ADCS_ICD_ASB_GYRO_FRAME_ID);
    assert_non_null(g);
    struct adcs_icd_asb_gyro_t gy;
    (void)adcs_icd_asb_gyro_unpack(&gy, g->data, 8);
    /* passive rotation by 4 deg about y: x_g = cos e x_b - sin e z_b, z_g = sin e x_b + cos e z_b */
    const double e = 4.0 * M_PI / 180.0;
    const double want[3] = {cos(e) * 0.1 - sin(e) * 0.05 + 1e-3, -2e-3, sin(e) * 0.1 + cos(e) * 0.05 + 5e-4};
    const double got[3] = {gy.asb_gyro_x * 2e-5, gy.asb_gyro_y * 2e-5, gy.asb_gyro_z * 2e-5};
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(got[i] - want[i]) <= 1e-5 + 1e-12); /* half the 2e-5 rad/s LSB */
    }
    assert_true(fabs(got[2] - (0.05 + 5e-4)) > 5e-3);          /* the misalignment shows */
}

static adcs_can_frame_t mtq_cmd(int16_t x, uint8_t dur, uint64_t t)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof f);
    struct adcs_icd_mtq_cmd_t c = {x, 0, 0, dur, 0, 1};
    f.id = 0x203;
    f.dlc = 8;
    (void)adcs_icd_mtq_cmd_pack(f.data, &c, 8);
    f.t_us = t;
    return f;
}

/* Mean body dipole over 100 ms after a 0.1 A m^2 command on coil x, residual off. */
static void mtq_dipole(const char *extra, double m_Am2[3])
{
    boards_t b;
    boards_with(&b, extra);
    sim_mtq_params_t qp = b.mtq;
    memset(qp.residual_Am2, 0, sizeof qp.residual_Am2);
    static sim_mtq_board_t q;
    sink_t sk = {0};
    assert_int_equal(sim_mtq_init(&q, &qp, (sim_tx_t){sink_tx, &sk}), ADCS_OK);
    sim_mtq_tick(&q, 0);
    adcs_can_frame_t f = mtq_cmd(200, 80, 1000000u);
    sim_mtq_rx(&q, &f);
    sim_mtq_dipole_mean_Am2(&q, 1000000u, 1100000u, m_Am2);
}

static void test_mtq(void **s)
{
    (void)s;
    double m0[3], m1[3];
    mtq_dipole("", m0);
    mtq_dipole("mtq_scale = 0.1 0 0\nmtq_misalign_deg = 0 0 5", m1);
    assert_true(m0[0] > 0.05 && m0[1] == 0.0 && m0[2] == 0.0);
    /* the same current, 1.1 times the dipole, turned back to the body: m_b = A^T m_c, A the
     * passive rotation by 5 deg about z, so m_b = 1.1 m0_x (cos c, sin c, 0) */
    const double c = 5.0 * M_PI / 180.0;
    assert_true(fabs(m1[0] - 1.1 * m0[0] * cos(c)) < 1e-12);
    assert_true(fabs(m1[1] - 1.1 * m0[0] * sin(c)) < 1e-12);
    assert_true(fabs(m1[2]) < 1e-15);
}

/* The sun sensor keys: absent, nothing changes; css_scale multiplies each gain; css_misalign_deg
 * turns each boresight actively by its rotation vector (n_b = A^T n, A the passive rotation):
 * 3 deg about z takes (x, y, z) to (x cos c - y sin c, x sin c + y cos c, z). */
static void test_css(void **s)
{
    (void)s;
    sim_scenario_t sc;
    char err[256] = "";
    sim_css_params_t c0, c1;
    sim_css_params_default(&c0);
    c1 = c0;
    assert_int_equal(parse_with(&sc, "", err, sizeof err), ADCS_OK);
    assert_int_equal(sim_scenario_apply_css(&sc, &c1, err, sizeof err), ADCS_OK);
    assert_memory_equal(&c0, &c1, sizeof c0);
    assert_int_equal(parse_with(&sc, "css_scale = 0.01 -0.02 0.03 -0.04 0.05 -0.06\n"
                                     "css_misalign_deg = 0 0 3  0 0 0  0 0 0  0 0 0  0 0 0  1 0 0",
                                err, sizeof err), ADCS_OK);
    assert_int_equal(sim_scenario_apply_css(&sc, &c1, err, sizeof err), ADCS_OK);
    const double sc6[6] = {0.01, -0.02, 0.03, -0.04, 0.05, -0.06};
    for (int k = 0; k < 6; k++) {
        assert_true(fabs(c1.gain_uA[k] - c0.gain_uA[k] * (1.0 + sc6[k])) < 1e-9);
    }
    const double c = 3.0 * M_PI / 180.0, *n = c0.normal_b[0];
    assert_true(fabs(c1.normal_b[0][0] - (n[0] * cos(c) - n[1] * sin(c))) < 1e-12);
    assert_true(fabs(c1.normal_b[0][1] - (n[0] * sin(c) + n[1] * cos(c))) < 1e-12);
    assert_true(fabs(c1.normal_b[0][2] - n[2]) < 1e-12);
    /* diode 5 (-z) turned 1 deg about x: y and z mix, x stays */
    const double d = M_PI / 180.0, *n5 = c0.normal_b[5];
    assert_true(fabs(c1.normal_b[5][0] - n5[0]) < 1e-12);
    assert_true(fabs(c1.normal_b[5][1] - (n5[1] * cos(d) - n5[2] * sin(d))) < 1e-12);
    assert_true(fabs(c1.normal_b[5][2] - (n5[1] * sin(d) + n5[2] * cos(d))) < 1e-12);
    for (int k = 1; k < 5; k++) { /* a zero rotation: the boresight to rounding */
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(c1.normal_b[k][i] - c0.normal_b[k][i]) < 1e-15);
        }
    }
    /* a gain the board cannot take (above 1020 uA) is refused by the board's own check */
    sim_css_params_t c2 = c0;
    c2.gain_uA[2] = 900.0;
    assert_int_equal(parse_with(&sc, "css_scale = 0 0 0.15 0 0 0", err, sizeof err), ADCS_OK);
    assert_int_equal(sim_scenario_apply_css(&sc, &c2, err, sizeof err), ADCS_E_PARAM);
    assert_non_null(strstr(err, "css_"));
    assert_int_equal(sim_scenario_apply_css(&sc, NULL, err, sizeof err), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_and_absent),
        cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_mag),
        cmocka_unit_test(test_gyro),
        cmocka_unit_test(test_mtq),
        cmocka_unit_test(test_css),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
