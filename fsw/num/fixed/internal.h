/* Private helpers of the fixed-point layer (the .c files of fsw/num/fixed). Integer only. */
#ifndef ADCS_NUM_FIXED_INTERNAL_H
#define ADCS_NUM_FIXED_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/qformat.h"
#include "adcs/status.h"

static inline adcs_status_t fx_status(bool sat)
{
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}

/* a + b in 64 bits, clipped to the int64 range (sets *sat). */
static inline int64_t fx_add64_sat(int64_t a, int64_t b, bool *sat)
{
    if (b > 0 && a > INT64_MAX - b) {
        *sat = true;
        return INT64_MAX;
    }
    if (b < 0 && a < INT64_MIN - b) {
        *sat = true;
        return INT64_MIN;
    }
    return a + b;
}

/* round(v / 2^shift) saturated to int32, safe for any int64 v. */
static inline int32_t fx_shr_sat(int64_t v, unsigned shift, bool *sat)
{
    if (shift == 0u) {
        return fx_sat32(v, sat);
    }
    /* (v + 2^(shift-1)) >> shift without the overflow of the addition */
    return fx_sat32((v >> shift) + ((v >> (shift - 1u)) & 1), sat);
}

/* round(n / d) for d > 0, half away from zero. */
static inline int64_t fx_div_round64(int64_t n, int64_t d)
{
    if (n >= 0) {
        return (n + d / 2) / d;
    }
    return -((-n + d / 2) / d);
}

/* v as a plain 32-bit register value. GCC keeps a value it narrowed from a 64-bit expression
 * (a shift of a product, a high word) as that 64-bit expression and then multiplies it by the
 * next factor in 64 x 64 bits (MUL + MLA + UMULL, three instructions and a register pair more
 * than one SMULL/SMLAL); the empty asm makes it forget where the value came from. */
static inline int32_t fx_reg32(int32_t v)
{
    __asm__("" : "+r"(v));
    return v;
}

/* a * b widened to 64 bits, and acc + a * b: one SMULL / SMLAL on the Cortex-M3. In C, GCC
 * recognises the widening multiply only while both factors are visibly sign-extended 32-bit
 * values; when it shares one sign extension between several products (a quaternion product
 * has each factor in four of them) it falls back to 64 x 64 bits (MUL + MLA + UMULL and a
 * register pair per factor), so on Thumb-2 the instructions are written out. Elsewhere (host
 * tests) the C expression, with the same value. */
#if defined(__thumb2__)
static inline int64_t fx_smull(int32_t a, int32_t b)
{
    uint32_t lo;
    int32_t hi;
    __asm__("smull %0, %1, %2, %3" : "=&r"(lo), "=&r"(hi) : "r"(a), "r"(b));
    return (int64_t)(((uint64_t)(uint32_t)hi << 32) | lo);
}

static inline int64_t fx_smlal(int64_t acc, int32_t a, int32_t b)
{
    uint32_t lo = (uint32_t)acc;
    uint32_t hi = (uint32_t)((uint64_t)acc >> 32);
    __asm__("smlal %0, %1, %2, %3" : "+r"(lo), "+r"(hi) : "r"(a), "r"(b));
    return (int64_t)(((uint64_t)hi << 32) | lo);
}
#else
static inline int64_t fx_smull(int32_t a, int32_t b)
{
    return (int64_t)a * b;
}

static inline int64_t fx_smlal(int64_t acc, int32_t a, int32_t b)
{
    return (int64_t)((uint64_t)acc + (uint64_t)((int64_t)a * b));
}
#endif

static inline int32_t fx_abs32_sat(int32_t v)
{
    return (v == INT32_MIN) ? INT32_MAX : (v < 0 ? -v : v);
}

#endif /* ADCS_NUM_FIXED_INTERNAL_H */
