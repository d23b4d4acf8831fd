/*
 * floor(sqrt(v)) of a 64-bit unsigned integer, integer only: the one algorithm behind
 * fx_isqrt64 (adcs/fxmath.h, the fixed-point math) and drv_isqrt64 (adcs/drv.h, the integer
 * layer both number systems share). 32-bit divisions only (one instruction on the Cortex-M3),
 * about 100 instructions there against some 700 for the bit-by-bit root; exact (tests/fsw/
 * test_fxmath.c, test_drv.c).
 */
#ifndef ADCS_ISQRT_H
#define ADCS_ISQRT_H

#include <stdint.h>

/* Leading zeros of a non-zero 64-bit value (CLZ on the Cortex-M3). */
static inline unsigned adcs_clz64(uint64_t v)
{
    const uint32_t hi = (uint32_t)(v >> 32);
    return (hi != 0u) ? (unsigned)__builtin_clz(hi) : 32u + (unsigned)__builtin_clz((uint32_t)v);
}

/**
 * floor(sqrt(v)) of a 64-bit unsigned integer: exact, integer only, 0 for 0.
 * One out-of-line definition (fsw/num/isqrt.c, in the library both number systems link), so the
 * images carry one copy whoever calls it.
 * @param v the radicand.
 * @return floor(sqrt(v)), in [0, 2^32).
 */
uint32_t adcs_isqrt64(uint64_t v);

#endif /* ADCS_ISQRT_H */
