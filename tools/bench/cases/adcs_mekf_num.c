/*
 * Bench set adcs_mekf_fixed / adcs_mekf_float (one source, tools/bench.mk; the build's names, law
 * tables and synthetic measurements in adcs_fixed.h / adcs_float.h): one full control step with
 * the MEKF as the knowledge source (adcs/adcs_est.h). The spacecraft holds an inertial attitude
 * chosen so that three photodiodes see the Sun; its magnetometer and sun sensor frames are
 * computed in the set-up from the flight's own onboard orbit, truncated IGRF and Sun model (the
 * references the filter uses: the filter then runs its steady state, every vector applied), so
 * that the measured cycles are the ones a converged filter runs: drivers (gyro, magnetometer, sun
 * sensors) + core + onboard orbit + IGRF + MEKF propagation (the process noise folded once a
 * second) + one vector update a cycle (the sun on odd cycles with its least squares, else the
 * magnetometer) + the Sun model and shadow test once a second + the mode manager + the law + the
 * residual-dipole step (solved once per 10 s window) and OBC_EST. The set-up runs WARM_STEPS
 * cycles first (not counted): the TRIAD start, CONVERGED, then POINTING or DETUMBLE by a mode
 * command.
 */
#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "adcs/fsw_core.h"
#include "adcs/qformat.h"
#include "bench.h"
#include "adcs/num.h"
#ifdef ADCS_NUM_FIXED
#include "adcs_fixed.h"
#else
#include "adcs_float.h"
#endif
#include "adcs_setup.h"

#define WARM_STEPS 300u
#define RUN_STEPS 500u
#define N_STEPS (WARM_STEPS + RUN_STEPS + 8u)

static APP_T app;
static fsw_core_t core;
static adcs_can_frame_t mag_f[N_STEPS], css_f[N_STEPS], gyro_f, cmd_f, out[8];
static volatile int32_t sink;
static uint64_t t_us;
static uint32_t n;
static uint8_t want_mode;

static void step(void)
{
    uint32_t k;
    (void)fsw_core_step(&core, t_us, 0, 0u, out, 8u, &k);
    const uint8_t sync = core.sync_counter, ctr = (uint8_t)(n & 0x0Fu);
    adcs_can_frame_t in[4];
    uint32_t n_in = 0u;
    if (core.mode != want_mode) {
        (void)drv_mode_cmd_encode(&cmd_f, want_mode, (uint8_t)(n & 0x0Fu));
        in[n_in++] = cmd_f;
    }
    gyro_f.data[6] = sync;
    gyro_f.data[7] = (uint8_t)(ctr | 0x10u);
    in[n_in++] = gyro_f;
    in[n_in] = mag_f[n];
    in[n_in].data[6] = sync;
    in[n_in].data[7] = (uint8_t)(ctr | 0x40u);
    n_in++;
    in[n_in] = css_f[n];
    in[n_in].data[6] = sync;
    in[n_in].data[7] = (uint8_t)(ctr | 0x10u);
    n_in++;
    (void)fsw_core_step(&core, t_us + 11000u, in, n_in, out, 8u, &k);
    sink = (int32_t)k + (int32_t)core.mode;
    t_us += 100000u;
    n++;
}

static void setup(uint8_t mode)
{
    APP_PARAMS_T p;
    bench_app_params(&p);
    p.c.est.src = (uint8_t)ADCS_KNOW_SRC_MEKF;
    p.c.est.rdip_on = true;
    /* 500 km, 97.4 deg, node at 180 deg as ctrl-detumble-3u.scn, at the Sun model's epoch
     * (2026-03-20: a noon-midnight orbit), half an orbit from the node: on the sunlit side */
    p.c.uplink = (orb_uplink_t){.a_m = 6878137, .n_rev_day_q32 = 65365194424ull,
                                .e_q30 = FX_CONST(0.001, FX_UNIT_FRAC),
                                .i_q28 = 457197040, .raan_q28 = 843314856, .m_q28 = 843314856,
                                .j2 = 1u, .year0_q20 = 2124640492};
    bench_app_start(&app, &p, &core);
    for (uint32_t k = 0u; k < N_STEPS; k++) {
        int32_t b_counts[3], c_raw[6];
        bench_synth(&p.c, (uint64_t)k * 100000u, b_counts, c_raw);
        const struct adcs_icd_mag_meas_t m = {(int16_t)b_counts[0], (int16_t)b_counts[1], (int16_t)b_counts[2],
                                              0, 0, 0, 0, 1};
        mag_f[k].id = ADCS_ICD_MAG_MEAS_FRAME_ID;
        mag_f[k].dlc = 8;
        (void)adcs_icd_mag_meas_pack(mag_f[k].data, &m, 8);
        const struct adcs_icd_css_meas_t c = {(uint8_t)c_raw[0], (uint8_t)c_raw[1], (uint8_t)c_raw[2],
                                              (uint8_t)c_raw[3], (uint8_t)c_raw[4], (uint8_t)c_raw[5],
                                              0, 0, 1, 0};
        css_f[k].id = ADCS_ICD_CSS_MEAS_FRAME_ID;
        css_f[k].dlc = 8;
        (void)adcs_icd_css_meas_pack(css_f[k].data, &c, 8);
    }
    /* an inertially fixed body: the gyro reads zero */
    const struct adcs_icd_asb_gyro_t g = {0, 0, 0, 1, 0, 1, 0};
    gyro_f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
    gyro_f.dlc = 8;
    (void)adcs_icd_asb_gyro_pack(gyro_f.data, &g, 8);
    t_us = 0u;
    n = 0u;
    want_mode = mode;
    for (uint32_t k = 0u; k < WARM_STEPS; k++) {
        step();
    }
}

static void setup_detumble(void)
{
    setup((uint8_t)FSW_MODE_DETUMBLE);
}

static void setup_pointing(void)
{
    setup((uint8_t)FSW_MODE_POINTING);
}

const bench_case_t bench_cases[] = {
    {"mekf_step_detumble", setup_detumble, step, RUN_STEPS},
    {"mekf_step_pointing", setup_pointing, step, RUN_STEPS},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
