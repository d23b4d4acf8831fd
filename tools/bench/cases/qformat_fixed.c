/*
 * Bench set: the fixed-point primitives of qformat.h that every fixed-point routine is built
 * from, for scale against whole routines (a Q1.30 product with rounding and saturation, and a
 * four-term Q1.30 dot product as in a quaternion product).
 */
#include <stdbool.h>
#include <stdint.h>

#include "adcs/qformat.h"
#include "bench.h"

static volatile int32_t in_a = 759250125, in_b = -536870912; /* 0.7071, -0.5 in Q1.30 */
static volatile int32_t out;
static volatile bool out_sat;
static volatile int32_t va[4] = {759250125, 379625062, -189812531, 94906266};
static volatile int32_t vb[4] = {-536870912, 268435456, 759250125, -1073741824};

static void case_fx_mul_q30(void)
{
    bool sat = false;
    out = fx_mul(in_a, in_b, FX_QUAT_FRAC, &sat);
    out_sat = sat;
}

/* sum a_i b_i in 64 bits, one rounding and saturation at the end (the quaternion product's form) */
static void case_fx_dot4_q30(void)
{
    bool sat = false;
    int64_t acc = 0;
    for (unsigned i = 0u; i < 4u; i++) {
        acc += (int64_t)va[i] * (int64_t)vb[i];
    }
    out = fx_sat32(fx_rshift_round(acc, FX_QUAT_FRAC), &sat);
    out_sat = sat;
}

const bench_case_t bench_cases[] = {
    {"fx_mul_q30", 0, case_fx_mul_q30, 0u},
    {"fx_dot4_q30", 0, case_fx_dot4_q30, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
