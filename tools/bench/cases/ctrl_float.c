/*
 * Bench set: the same control steps as ctrl_fixed.c in the single-precision build (software
 * floating point on the Cortex-M3): B-dot with the derivative filter, B-cross, the energy-based
 * pointing law, the onboard Hamiltonian, on the same 3U-like state.
 */
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/pointing.h"
#include "bench.h"

static bdot_float_params_t bp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = 2.98e-5f, .tau_s = 2.0f,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f, .dt_max_us = 3000000u,
};
static bdot_float_params_t bpx = {
    .law = BDOT_LAW_BCROSS, .sat = CTRL_SAT_SCALE, .k_Nms = 2.98e-5f, .tau_s = 0.0f,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f, .dt_max_us = 3000000u,
};
static bdot_float_state_t bs;
static int64_t t_us;
static volatile float flip = 1.0f;
static volatile vec3_fl_t b = {20000.0f, -12000.0f, 35000.0f};
static volatile vec3_fl_t w = {0.01745f, -0.00873f, 0.00436f};
static vec3_fl_t m;
static volatile adcs_status_t st;

static void setup_bdot(void)
{
    bdot_float_init(&bs);
    t_us = 0;
}

static void case_bdot_deriv(void)
{
    t_us += 1000000;
    vec3_fl_t bb = b;
    bb.x += flip * 3000.0f;
    flip = -flip;
    st = bdot_float_step(&bs, &bp, &bb, t_us, 0, &m);
}

static void case_bdot_bcross(void)
{
    t_us += 1000000;
    vec3_fl_t bb = b, ww = w;
    st = bdot_float_step(&bs, &bpx, &bb, t_us, &ww, &m);
}

static const pointing_float_params_t pp = {
    .inertia_kgm2 = {0.0415f, 0.0425f, 0.0068f},
    .k_Am2_per_radsnT = 2e-3f,
    .sat = CTRL_SAT_SCALE,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
};
static volatile quat_fl_t q = {0.91795432f, 0.31806405f, -0.21200728f, 0.10605677f};
static volatile float w_o = 1.107e-3f;
static volatile float h;

static void case_pointing_step(void)
{
    vec3_fl_t ww = w, bb = b;
    quat_fl_t qq = q;
    st = pointing_float_step(&pp, &ww, &qq, w_o, &bb, &m);
}

static void case_pointing_energy(void)
{
    vec3_fl_t ww = w;
    quat_fl_t qq = q;
    float hh;
    st = pointing_float_energy(&pp, &ww, &qq, w_o, &hh);
    h = hh;
}

const bench_case_t bench_cases[] = {
    {"bdot_float_step_deriv", setup_bdot, case_bdot_deriv, 0u},
    {"bdot_float_step_bcross", setup_bdot, case_bdot_bcross, 0u},
    {"pointing_float_step", 0, case_pointing_step, 0u},
    {"pointing_float_energy", 0, case_pointing_energy, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
