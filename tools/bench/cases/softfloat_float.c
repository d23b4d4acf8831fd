/*
 * Bench set: single-precision arithmetic as the float flight build runs it, for scale against
 * whole routines (in software on the Cortex-M3, which has no FPU: __aeabi_fmul and __aeabi_fadd;
 * on the host in hardware).
 */
#include <stdint.h>

#include "bench.h"

static volatile float in_a = 0.70710678f, in_b = -0.5f;
static volatile float out;
static volatile float va[4] = {0.70710678f, 0.35355339f, -0.1767767f, 0.08838835f};
static volatile float vb[4] = {-0.5f, 0.25f, 0.70710678f, -1.0f};

static void case_fl_mul(void)
{
    out = in_a * in_b;
}

static void case_fl_dot4(void)
{
    float acc = 0.0f;
    for (unsigned i = 0u; i < 4u; i++) {
        acc += va[i] * vb[i];
    }
    out = acc;
}

const bench_case_t bench_cases[] = {
    {"fl_mul", 0, case_fl_mul, 0u},
    {"fl_dot4", 0, case_fl_dot4, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
