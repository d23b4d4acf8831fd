/*
 * Bench set: the board drivers and the flight core (fsw/drv, fsw/core), integer only.
 *   drv_mag_rx       validate and decode one magnetometer measurement
 *   drv_mtq_encode   range-check and pack one dipole command
 *   core_cycle       one control cycle of the core: the SYNC step, then the step that takes
 *                    the magnetometer and gyro frames and sends command and telemetry
 *                    (no control law: coils off; the law's own cost is not in this figure)
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "adcs/fsw_core.h"
#include "bench.h"

static drv_mag_t mag;
static drv_mtq_t mtq;
static fsw_core_t core;
static adcs_can_frame_t mag_f, gyro_f, out[8];
static volatile int32_t sink;
static uint64_t t_us;
static uint8_t ctr;

static void setup_mag(void)
{
    drv_mag_init(&mag);
    struct adcs_icd_mag_meas_t s = {12000, -23000, 7000, 5, 0, 0, 0, 1};
    mag_f.id = ADCS_ICD_MAG_MEAS_FRAME_ID;
    mag_f.dlc = 8;
    (void)adcs_icd_mag_meas_pack(mag_f.data, &s, 8);
}

static void case_mag_rx(void)
{
    mag.fresh = false;
    mag.meas_seq.have = false;
    (void)drv_mag_rx(&mag, &mag_f, 5);
    sink = mag.sample.b_s_nT[0];
}

static void setup_mtq(void)
{
    drv_mtq_init(&mtq);
}

static void case_mtq_encode(void)
{
    static const int32_t m[3] = {150000, -75000, 1200};
    (void)drv_mtq_cmd_encode(&mtq, &out[0], m, 70u, true);
    sink = out[0].data[0];
}

static void setup_core(void)
{
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    cfg.need_gyro = true;
    (void)fsw_core_init(&core, &cfg);
    setup_mag();
    struct adcs_icd_asb_gyro_t g = {1000, -2000, 300, 1, 0, 1, 0};
    gyro_f.id = ADCS_ICD_ASB_GYRO_FRAME_ID;
    gyro_f.dlc = 8;
    (void)adcs_icd_asb_gyro_pack(gyro_f.data, &g, 8);
    t_us = 0u;
    ctr = 0u;
}

static void case_core_cycle(void)
{
    uint32_t n;
    (void)fsw_core_step(&core, t_us, 0, 0u, out, 8u, &n);
    /* answer this SYNC: its counter echo and the next rolling counter, written in place */
    const uint8_t sync = core.sync_counter;
    mag_f.data[6] = sync;
    mag_f.data[7] = (uint8_t)(ctr | 0x40u);
    gyro_f.data[6] = sync;
    gyro_f.data[7] = (uint8_t)(ctr | 0x10u);
    ctr = (uint8_t)((ctr + 1u) & 0x0Fu);
    adcs_can_frame_t in[2] = {gyro_f, mag_f};
    (void)fsw_core_step(&core, t_us + 11000u, in, 2u, out, 8u, &n);
    sink = (int32_t)n;
    t_us += 100000u;
}

const bench_case_t bench_cases[] = {
    {"drv_mag_rx", setup_mag, case_mag_rx, 0u},
    {"drv_mtq_encode", setup_mtq, case_mtq_encode, 0u},
    {"core_cycle", setup_core, case_core_cycle, 1000u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
