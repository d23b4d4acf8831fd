/*
 * Bench set: the fixed-point primitives of qformat.h that every fixed-point routine is built
 * from, for scale against whole routines (a Q1.30 product with rounding and saturation, and a
 * four-term Q1.30 dot product as in a quaternion product), and the square roots of
 * adcs/fxmath.h on a LEO position's r^2 (the IGRF routine's) and on a Q60 sum of squares.
 */
#include <stdbool.h>
#include <stdint.h>

#include "adcs/fxmath.h"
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

static volatile uint64_t in_r2 = 46090000000000ull;          /* (6,789 km)^2 [m^2] */
static volatile uint64_t in_q60 = 1152921504606846976ull + 12345u; /* |q|^2 ~ 1 [Q60] */
static volatile uint32_t out_u;

static void case_fx_isqrt64_r2(void)
{
    out_u = fx_isqrt64(in_r2);
}

static void case_fx_isqrt64_q60(void)
{
    out_u = fx_isqrt64(in_q60);
}

static void case_fx_rsqrt64_r2(void)
{
    unsigned sh;
    out_u = fx_rsqrt64(in_r2, &sh) + sh;
}

const bench_case_t bench_cases[] = {
    {"fx_mul_q30", 0, case_fx_mul_q30, 0u},
    {"fx_dot4_q30", 0, case_fx_dot4_q30, 0u},
    {"fx_isqrt64_r2", 0, case_fx_isqrt64_r2, 0u},
    {"fx_isqrt64_q60", 0, case_fx_isqrt64_q60, 0u},
    {"fx_rsqrt64_r2", 0, case_fx_rsqrt64_r2, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
