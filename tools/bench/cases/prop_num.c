/*
 * Bench set prop_fixed / prop_float (one source, tools/bench.mk): one quaternion propagation
 * step of the flight library (fsw/num) as the 10 Hz control cycle runs it: q <- prop(q, w,
 * 0.1 s) on the evolving attitude, rate w = (0.10, -0.05, 0.12) rad/s (|w| = 9.6 deg/s).
 * Counted on the Cortex-M3 for the integer-only build and for the float one, where (no FPU)
 * every float operation is a call into the compiler's software floating point.
 */
#include <stdint.h>

#include "adcs/att.h"
#include "adcs/num.h"
#include "adcs/qformat.h"
#include "bench.h"

#ifdef ADCS_NUM_FIXED
#define QUAT_IDENTITY fx_quat_identity
#define ATT_PROP_EXP fx_att_prop_exp
#define ATT_PROP_FIRST_ORDER fx_att_prop_first_order
#define NAME_PROP_EXP "fx_att_prop_exp"
#define NAME_PROP_FIRST_ORDER "fx_att_prop_first_order"
#define RATE(x) FX_CONST(x, FX_RATE_FRAC) /* [Q3.28 rad/s] */
#else
#define QUAT_IDENTITY fl_quat_identity
#define ATT_PROP_EXP fl_att_prop_exp
#define ATT_PROP_FIRST_ORDER fl_att_prop_first_order
#define NAME_PROP_EXP "fl_att_prop_exp"
#define NAME_PROP_FIRST_ORDER "fl_att_prop_first_order"
#define RATE(x) x##f /* [rad/s] */
#endif

#define STEP_US 100000u

static const num_vec3_t w_rad_s = {RATE(0.10), RATE(-0.05), RATE(0.12)};
static num_quat_t q;
static volatile adcs_status_t status_sink;

static void setup_identity(void)
{
    status_sink = QUAT_IDENTITY(&q);
}

static void case_att_prop_exp(void)
{
    status_sink = ATT_PROP_EXP(&q, &q, &w_rad_s, STEP_US);
}

static void case_att_prop_first_order(void)
{
    status_sink = ATT_PROP_FIRST_ORDER(&q, &q, &w_rad_s, STEP_US);
}

const bench_case_t bench_cases[] = {
    {NAME_PROP_EXP, setup_identity, case_att_prop_exp, 0u},
    {NAME_PROP_FIRST_ORDER, setup_identity, case_att_prop_first_order, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
