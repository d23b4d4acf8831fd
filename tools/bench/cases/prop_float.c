/*
 * Bench set: one quaternion propagation step of the float flight library (fsw/att), the same
 * step as prop_fixed.c: q <- prop(q, w, 0.1 s), w = (0.10, -0.05, 0.12) rad/s. On the Cortex-M3
 * (no FPU) every float operation is a call into the compiler's software floating point.
 */
#include <stdint.h>

#include "adcs/att.h"
#include "bench.h"

#define STEP_US 100000u

static const vec3_fl_t w_rad_s = {0.10f, -0.05f, 0.12f};
static quat_fl_t q;
static volatile adcs_status_t status_sink;

static void setup_identity(void)
{
    status_sink = fl_quat_identity(&q);
}

static void case_fl_att_prop_exp(void)
{
    status_sink = fl_att_prop_exp(&q, &q, &w_rad_s, STEP_US);
}

static void case_fl_att_prop_first_order(void)
{
    status_sink = fl_att_prop_first_order(&q, &q, &w_rad_s, STEP_US);
}

const bench_case_t bench_cases[] = {
    {"fl_att_prop_exp", setup_identity, case_fl_att_prop_exp, 0u},
    {"fl_att_prop_first_order", setup_identity, case_fl_att_prop_first_order, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
