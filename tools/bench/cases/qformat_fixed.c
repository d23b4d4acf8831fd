/*
 * Bench set: the fixed-point primitives of qformat.h that every fixed-point routine is built
 * from, for scale against whole routines (a Q1.30 product with rounding and saturation, and a
 * four-term Q1.30 dot product as in a quaternion product).
 */
#include <stdbool.h>
#include <stdint.h>

#include "adcs/qformat.h"
#include "bench.h"

#define R2 0.7071067811865476 /* sqrt(1/2) */
static volatile int32_t in_a = FX_CONST(R2, FX_UNIT_FRAC), in_b = FX_CONST(-0.5, FX_UNIT_FRAC);
static volatile int32_t out;
static volatile bool out_sat;
static volatile int32_t va[4] = {FX_CONST(R2, FX_UNIT_FRAC), FX_CONST(R2 / 2, FX_UNIT_FRAC),
                                  FX_CONST(-R2 / 4, FX_UNIT_FRAC), FX_CONST(R2 / 8, FX_UNIT_FRAC)};
static volatile int32_t vb[4] = {FX_CONST(-0.5, FX_UNIT_FRAC), FX_CONST(0.25, FX_UNIT_FRAC),
                                  FX_CONST(R2, FX_UNIT_FRAC), FX_CONST(-1.0, FX_UNIT_FRAC)};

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
