/*
 * Bench set: one quaternion propagation step of the fixed-point flight library (fsw/att), as the
 * 10 Hz control cycle runs it: q <- prop(q, w, 0.1 s) on the evolving attitude, rate
 * w = (0.10, -0.05, 0.12) rad/s (|w| = 9.6 deg/s). Counted on Cortex-M3 for the integer-only
 * build; compare prop_float.c (same step, single precision in software).
 */
#include <stdint.h>

#include "adcs/att.h"
#include "adcs/qformat.h"
#include "bench.h"

#define STEP_US 100000u

static const vec3_fx_t w_q28 = {FX_CONST(0.10, FX_RATE_FRAC), FX_CONST(-0.05, FX_RATE_FRAC),
                                FX_CONST(0.12, FX_RATE_FRAC)};
static quat_fx_t q;
static volatile adcs_status_t status_sink;

static void setup_identity(void)
{
    status_sink = fx_quat_identity(&q);
}

static void case_fx_att_prop_exp(void)
{
    status_sink = fx_att_prop_exp(&q, &q, &w_q28, STEP_US);
}

static void case_fx_att_prop_first_order(void)
{
    status_sink = fx_att_prop_first_order(&q, &q, &w_q28, STEP_US);
}

const bench_case_t bench_cases[] = {
    {"fx_att_prop_exp", setup_identity, case_fx_att_prop_exp, 0u},
    {"fx_att_prop_first_order", setup_identity, case_fx_att_prop_first_order, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
