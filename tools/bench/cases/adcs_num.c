/*
 * Bench set adcs_fixed / adcs_float (one source, tools/bench.mk; the build's names and law tables
 * in adcs_fixed.h / adcs_float.h; soft float on the Cortex-M3): one full control step of the
 * flight software, the core's SYNC step, then the step that takes the gyro, star-tracker (every
 * 5th cycle, 2 Hz as on the board) and magnetometer frames through the drivers, runs the ADCS
 * application behind the hook (onboard orbit, knowledge with gyro propagation, truncated IGRF at
 * the flight degree, mode manager, the law of the mode) and sends command and telemetry. Two
 * cases: held in DETUMBLE (B-dot) and in POINTING (energy law) by a mode command frame in the
 * first cycle.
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

static APP_T app;
static fsw_core_t core;
static adcs_can_frame_t mag_f, gyro_f, quat_f, cmd_f, out[8];
static volatile int32_t sink;
static uint64_t t_us;
static uint32_t n;
static bool send_cmd;

static void setup(uint8_t mode)
{
    APP_PARAMS_T p;
    bench_app_params(&p);
    /* 500 km, 97.4 deg, as ctrl-detumble-3u.scn */
    p.c.uplink = (orb_uplink_t){.a_m = 6878137, .n_rev_day_q32 = 65365194424ull,
                                .e_q30 = FX_CONST(0.001, FX_UNIT_FRAC),
                                .i_q28 = 457197040, .raan_q28 = 843314856, .j2 = 1u,
                                .year0_q20 = 2026 << FX_YEAR_FRAC};
    bench_app_start(&app, &p, &core);
    struct adcs_icd_mag_meas_t m = {12000, -9000, 7000, 1, 0, 0, 0, 1};
    mag_f.id = ADCS_ICD_MAG_MEAS_FRAME_ID;
    mag_f.dlc = 8;
    (void)adcs_icd_mag_meas_pack(mag_f.data, &m, 8);
    struct adcs_icd_asb_gyro_t g = {1000, -2000, 300, 1, 0, 1, 0};
    gyro_f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
    gyro_f.dlc = 8;
    (void)adcs_icd_asb_gyro_pack(gyro_f.data, &g, 8);
    struct adcs_icd_asb_quat_t q = {3000, -2000, 1000, 1, 0, 1};
    quat_f.id = ADCS_ICD_ASB_QUAT_FRAME_ID;
    quat_f.dlc = 8;
    (void)adcs_icd_asb_quat_pack(quat_f.data, &q, 8);
    (void)drv_mode_cmd_encode(&cmd_f, mode, 1u);
    t_us = 0u;
    n = 0u;
    send_cmd = true;
}

static void setup_detumble(void)
{
    setup((uint8_t)FSW_MODE_DETUMBLE);
}

static void setup_pointing(void)
{
    setup((uint8_t)FSW_MODE_POINTING);
}

static void case_step(void)
{
    uint32_t k;
    (void)fsw_core_step(&core, t_us, 0, 0u, out, 8u, &k);
    /* answer this SYNC: counter echo, next rolling counter, a field that moves (never stuck) */
    const uint8_t sync = core.sync_counter, ctr = (uint8_t)(n & 0x0Fu);
    mag_f.data[0] = (uint8_t)(n & 0x3Fu);
    mag_f.data[6] = sync;
    mag_f.data[7] = (uint8_t)(ctr | 0x40u);
    gyro_f.data[6] = sync;
    gyro_f.data[7] = (uint8_t)(ctr | 0x10u);
    quat_f.data[6] = sync;
    quat_f.data[7] = (uint8_t)(((n / 5u) & 0x0Fu) | 0x10u);
    adcs_can_frame_t in[4];
    uint32_t n_in = 0u;
    if (send_cmd) {
        in[n_in++] = cmd_f;
    }
    in[n_in++] = gyro_f;
    if (n % 5u == 0u) {
        in[n_in++] = quat_f;
    }
    in[n_in++] = mag_f;
    (void)fsw_core_step(&core, t_us + 11000u, in, n_in, out, 8u, &k);
    send_cmd = false;
    sink = (int32_t)k + (int32_t)core.mode;
    t_us += 100000u;
    n++;
}

const bench_case_t bench_cases[] = {
    {"control_step_detumble", setup_detumble, case_step, 500u},
    {"control_step_pointing", setup_pointing, case_step, 500u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
