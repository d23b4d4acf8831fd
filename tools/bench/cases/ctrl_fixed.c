/*
 * Bench set: one control step of each fixed-point control law (fsw/ctrl, fsw/mode) on a 3U-like
 * state: B-dot with the derivative filter (each call a new sample 1 s later, so the derivative
 * path runs, not the first-sample path), B-cross, the energy-based pointing law, the onboard
 * Hamiltonian, and one mode-manager cycle.
 */
#include <stdint.h>

#include "adcs/adcs_app.h"
#include "adcs/bdot.h"
#include "adcs/mode.h"
#include "adcs/pointing.h"
#include "adcs/qformat.h"
#include "bench.h"

#define LIM_02 FX_CONST(0.2, FX_DIPOLE_FRAC) /* 0.2 A m^2 */

static bdot_fixed_params_t bp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 29800u, .tau_us = 2000000u,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
    .b_min_nT = 1000, .deadband_nT_s = 0, .dt_max_us = 3000000u,
};
static bdot_fixed_state_t bs;
static int64_t t_us;
static volatile int32_t flip = 1;
static volatile vec3_fx_t b = {20000 * FX_ONE(FX_FIELD_FRAC), -12000 * FX_ONE(FX_FIELD_FRAC),
                                35000 * FX_ONE(FX_FIELD_FRAC)};
static volatile vec3_fx_t w = {FX_CONST(0.01745, FX_RATE_FRAC), FX_CONST(-0.00873, FX_RATE_FRAC),
                                FX_CONST(0.00436, FX_RATE_FRAC)};
static vec3_fx_t m;
static volatile adcs_status_t st;

static void setup_bdot(void)
{
    bdot_fixed_init(&bs);
    t_us = 0;
}

static void case_bdot_deriv(void)
{
    t_us += 1000000;
    vec3_fx_t bb = b;
    bb.x += flip * 3000 * FX_ONE(FX_FIELD_FRAC);
    flip = -flip;
    st = bdot_fixed_step(&bs, &bp, &bb, t_us, 0, &m);
}

static bdot_fixed_params_t bpx = {
    .law = BDOT_LAW_BCROSS, .sat = CTRL_SAT_SCALE, .k_nNms = 29800u, .tau_us = 0u,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
    .b_min_nT = 1000, .deadband_nT_s = 0, .dt_max_us = 3000000u,
};

static void case_bdot_bcross(void)
{
    t_us += 1000000;
    vec3_fx_t bb = b, ww = w;
    st = bdot_fixed_step(&bs, &bpx, &bb, t_us, &ww, &m);
}

static const pointing_fixed_params_t pp = {
    .inertia_kgm2 = {FX_CONST(0.0415, FX_INERTIA_FRAC), FX_CONST(0.0425, FX_INERTIA_FRAC),
                     FX_CONST(0.0068, FX_INERTIA_FRAC)},
    .k_Am2_per_radsnT = FX_CONST(2e-3, FX_PGAIN_FRAC),
    .sat = CTRL_SAT_SCALE,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
};
/* a unit quaternion [Q1.30 FX_QUAT_FRAC], within 2 LSB of the float bench's q */
static volatile quat_fx_t q = {985645946, 341518675, -227641082, 113877594};
static volatile int32_t w_o = FX_CONST(1.107e-3, FX_RATE_FRAC);
static volatile int64_t h;

static void case_pointing_step(void)
{
    vec3_fx_t ww = w, bb = b;
    quat_fx_t qq = q;
    st = pointing_fixed_step(&pp, &ww, &qq, w_o, &bb, &m);
}

static void case_pointing_energy(void)
{
    vec3_fx_t ww = w;
    quat_fx_t qq = q;
    int64_t hh;
    st = pointing_fixed_energy(&pp, &ww, &qq, w_o, &hh);
    h = hh;
}

static mode_state_t ms;
static void setup_mode(void)
{
    mode_init(&ms);
}

static void case_mode_step(void)
{
    mode_input_t in = {.mag_fresh = true, .att_fresh = true, .rate_urad_s = 20000u,
                       .dbdt_nT_s = 800u, .cmd = MODE_CMD_NONE};
    st = mode_step(&ms, &adcs_app_mode_params_10hz, &in);
}

const bench_case_t bench_cases[] = {
    {"bdot_fixed_step_deriv", setup_bdot, case_bdot_deriv, 0u},
    {"bdot_fixed_step_bcross", setup_bdot, case_bdot_bcross, 0u},
    {"pointing_fixed_step", 0, case_pointing_step, 0u},
    {"pointing_fixed_energy", 0, case_pointing_energy, 0u},
    {"mode_step", setup_mode, case_mode_step, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
