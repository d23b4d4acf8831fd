/*
 * floor(sqrt(v)) of a 64-bit unsigned integer (adcs/isqrt.h): integer only, no float, no libm.
 * The layer's one routine that is the same in both number systems: it sits beside fixed/ and
 * float/ and the Makefile compiles it into libadcs_fsw_common.a, which both flavours link
 * (fx_isqrt64 of the fixed layer, drv_isqrt64 of the drivers, fault management call it).
 */
#include "adcs/isqrt.h"

uint32_t adcs_isqrt64(uint64_t v)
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
