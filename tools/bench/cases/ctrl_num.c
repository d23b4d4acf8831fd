/*
 * Bench set ctrl_fixed / ctrl_float (one source, tools/bench.mk): one control step of each
 * control law (fsw/ctrl) on a 3U-like state: B-dot with the derivative filter (each call a new
 * sample 1 s later, so the derivative path runs, not the first-sample path), B-cross, the
 * energy-based pointing law, the onboard Hamiltonian; the fixed set adds one mode-manager cycle
 * (fsw/mode, integer only: the same code in both builds). The float build is software floating
 * point on the Cortex-M3.
 */
#include <stdint.h>

#include "adcs/adcs_app.h"
#include "adcs/bdot.h"
#include "adcs/mode.h"
#include "adcs/num.h"
#include "adcs/pointing.h"
#include "adcs/qformat.h"
#include "bench.h"

#ifdef ADCS_NUM_FIXED
#define BDOT_INIT bdot_fixed_init
#define BDOT_STEP bdot_fixed_step
#define POINTING_STEP pointing_fixed_step
#define POINTING_ENERGY pointing_fixed_energy
#define NAME_BDOT_DERIV "bdot_fixed_step_deriv"
#define NAME_BDOT_BCROSS "bdot_fixed_step_bcross"
#define NAME_POINTING_STEP "pointing_fixed_step"
#define NAME_POINTING_ENERGY "pointing_fixed_energy"
typedef bdot_fixed_params_t bdot_params_t;
typedef bdot_fixed_state_t bdot_state_t;
typedef int64_t energy_t;
#define LIM_02 FX_CONST(0.2, FX_DIPOLE_FRAC) /* 0.2 A m^2 */
#define FIELD(x) ((x) * FX_ONE(FX_FIELD_FRAC))
#define RATE(x) FX_CONST(x, FX_RATE_FRAC)
static bdot_params_t bp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 29800u, .tau_us = 2000000u,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
    .b_min_nT = 1000, .deadband_nT_s = 0, .dt_max_us = 3000000u,
};
static bdot_params_t bpx = {
    .law = BDOT_LAW_BCROSS, .sat = CTRL_SAT_SCALE, .k_nNms = 29800u, .tau_us = 0u,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
    .b_min_nT = 1000, .deadband_nT_s = 0, .dt_max_us = 3000000u,
};
static const pointing_fixed_params_t pp = {
    .inertia_kgm2 = {FX_CONST(0.0415, FX_INERTIA_FRAC), FX_CONST(0.0425, FX_INERTIA_FRAC),
                     FX_CONST(0.0068, FX_INERTIA_FRAC)},
    .k_Am2_per_radsnT = FX_CONST(2e-3, FX_PGAIN_FRAC),
    .sat = CTRL_SAT_SCALE,
    .m_max_Am2 = {LIM_02, LIM_02, LIM_02},
};
/* a unit quaternion [Q1.30 FX_QUAT_FRAC], within 2 LSB of the float set's q */
static volatile quat_fx_t q = {985645946, 341518675, -227641082, 113877594};
#else
#define BDOT_INIT bdot_float_init
#define BDOT_STEP bdot_float_step
#define POINTING_STEP pointing_float_step
#define POINTING_ENERGY pointing_float_energy
#define NAME_BDOT_DERIV "bdot_float_step_deriv"
#define NAME_BDOT_BCROSS "bdot_float_step_bcross"
#define NAME_POINTING_STEP "pointing_float_step"
#define NAME_POINTING_ENERGY "pointing_float_energy"
typedef bdot_float_params_t bdot_params_t;
typedef bdot_float_state_t bdot_state_t;
typedef float energy_t;
#define FIELD(x) x##.0f
#define RATE(x) x##f
static bdot_params_t bp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = 2.98e-5f, .tau_s = 2.0f,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f, .dt_max_us = 3000000u,
};
static bdot_params_t bpx = {
    .law = BDOT_LAW_BCROSS, .sat = CTRL_SAT_SCALE, .k_Nms = 2.98e-5f, .tau_s = 0.0f,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
    .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f, .dt_max_us = 3000000u,
};
static const pointing_float_params_t pp = {
    .inertia_kgm2 = {0.0415f, 0.0425f, 0.0068f},
    .k_Am2_per_radsnT = 2e-3f,
    .sat = CTRL_SAT_SCALE,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f},
};
static volatile quat_fl_t q = {0.91795432f, 0.31806405f, -0.21200728f, 0.10605677f};
#endif

static bdot_state_t bs;
static int64_t t_us;
static volatile num_t flip = 1;
static volatile num_vec3_t b = {FIELD(20000), FIELD(-12000), FIELD(35000)};
static volatile num_vec3_t w = {RATE(0.01745), RATE(-0.00873), RATE(0.00436)};
static num_vec3_t m;
static volatile adcs_status_t st;
static volatile num_t w_o = RATE(1.107e-3);
static volatile energy_t h;

static void setup_bdot(void)
{
    BDOT_INIT(&bs);
    t_us = 0;
}

static void case_bdot_deriv(void)
{
    t_us += 1000000;
    num_vec3_t bb = b;
    bb.x += flip * FIELD(3000);
    flip = -flip;
    st = BDOT_STEP(&bs, &bp, &bb, t_us, 0, &m);
}

static void case_bdot_bcross(void)
{
    t_us += 1000000;
    num_vec3_t bb = b, ww = w;
    st = BDOT_STEP(&bs, &bpx, &bb, t_us, &ww, &m);
}

static void case_pointing_step(void)
{
    num_vec3_t ww = w, bb = b;
    num_quat_t qq = q;
    st = POINTING_STEP(&pp, &ww, &qq, w_o, &bb, &m);
}

static void case_pointing_energy(void)
{
    num_vec3_t ww = w;
    num_quat_t qq = q;
    energy_t hh;
    st = POINTING_ENERGY(&pp, &ww, &qq, w_o, &hh);
    h = hh;
}

#ifdef ADCS_NUM_FIXED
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
#endif

const bench_case_t bench_cases[] = {
    {NAME_BDOT_DERIV, setup_bdot, case_bdot_deriv, 0u},
    {NAME_BDOT_BCROSS, setup_bdot, case_bdot_bcross, 0u},
    {NAME_POINTING_STEP, 0, case_pointing_step, 0u},
    {NAME_POINTING_ENERGY, 0, case_pointing_energy, 0u},
#ifdef ADCS_NUM_FIXED
    {"mode_step", setup_mode, case_mode_step, 0u},
#endif
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
