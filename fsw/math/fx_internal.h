/* Private helpers of the fixed-point units (fsw/math, fsw/att). Integer only. */
#ifndef ADCS_FX_INTERNAL_H
#define ADCS_FX_INTERNAL_H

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

static inline int32_t fx_abs32_sat(int32_t v)
{
    return (v == INT32_MIN) ? INT32_MAX : (v < 0 ? -v : v);
}

#endif /* ADCS_FX_INTERNAL_H */
