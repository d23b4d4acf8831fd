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

/* floor(sqrt(v)) of a 64-bit integer (exact, integer only; 0 for 0). */
static inline uint32_t adcs_isqrt64(uint64_t v)
{
    if (v == 0u) {
        return 0u;
    }
    /* x = v 4^k in [2^62, 2^64): floor(sqrt(v)) = floor(floor(sqrt(x)) / 2^k). */
    const unsigned sh = adcs_clz64(v) & ~1u;
    const uint64_t x = v << sh;
    const uint32_t t = (uint32_t)(x >> 32); /* [2^30, 2^32) */
    /* s = floor(sqrt(t)) in [2^15, 2^16): Newton s <- (s + t/s)/2 from the tangent of sqrt at
     * 2^31 (above the concave root, within 6.1 % on the interval, so three steps leave an
     * overshoot below 1e-9 relative: s is floor or floor + 1), 32-bit divisions only. */
    uint32_t s = 46341u + (uint32_t)(((int32_t)(t - 0x80000000u)) / 92682);
    for (int i = 0; i < 3; i++) {
        s = (s + t / s) >> 1;
    }
    if ((uint64_t)s * s > t) {
        s--;
    }
    /* One Newton step in 64 bits from r0 = s 2^16 <= sqrt(x): r = r0 + (x - r0^2) / (2 r0)
     * overshoots sqrt(x) by (sqrt(x) - r0)^2 / (2 r0) < 1 (sqrt(x) - r0 < 2^16, r0 >= 2^31);
     * x - r0^2 < (2 s + 1) 2^32 < 2^49, so (x - r0^2) >> 17 is a 32-bit dividend. The two floors
     * take up to 1 more: r is within 1 of floor(sqrt(x)), fixed below with exact squares. */
    const uint64_t e = x - ((uint64_t)s * s << 32);
    uint64_t r = ((uint64_t)s << 16) + (uint32_t)(e >> 17) / s;
    if (r > 0xffffffffu) {
        r = 0xffffffffu;
    }
    if (r * r > x) {
        r--;
    }
    if (r < 0xffffffffu && (r + 1u) * (r + 1u) <= x) {
        r++;
    }
    return (uint32_t)(r >> (sh / 2u));
}

#endif /* ADCS_ISQRT_H */
