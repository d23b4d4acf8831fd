/*
 * Onboard Sun model: the parameters and the integer phases shared by both builds
 * (adcs/sun.h).
 */
#include "adcs/sun.h"

/* 1950.0 .. 2100.0 relative to J2000.0 [us]: -18262.5 .. 36525 days. */
#define T_MIN_US (-18262LL * SUN_US_PER_DAY)
#define T_MAX_US (36525LL * SUN_US_PER_DAY)

/* Rates [turn/day, Q48] and phases at J2000.0 [turn, Q32] of adcs/sun.h (held against the
 * decimal constants by tests/fsw/test_sun.c):
 *   L: (0.9856474 deg/day - 5029.0966 arcsec / 36525 days) / 360 deg
 *   g: 0.9856003 deg/day / 360 deg
 *   L0 = 280.460 / 360, g0 = 357.528 / 360 */
#define SUN_L_RATE_Q48 770623092749ull
#define SUN_G_RATE_Q48 770616170801ull
#define SUN_L0_Q32 3346018133u
#define SUN_G0_Q32 4265475187u

adcs_status_t sun_params_validate(const sun_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    if (p->tt_j2000_us_at_t0 < T_MIN_US || p->tt_j2000_us_at_t0 > T_MAX_US) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t sun_phases(uint32_t *l_q32, uint32_t *g_q32, const sun_params_t *p, uint64_t t_us)
{
    if (l_q32 == 0 || g_q32 == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (p->tt_j2000_us_at_t0 < T_MIN_US || p->tt_j2000_us_at_t0 > T_MAX_US ||
        t_us > (uint64_t)(T_MAX_US - p->tt_j2000_us_at_t0)) {
        return ADCS_E_RANGE;
    }
    const int64_t t = p->tt_j2000_us_at_t0 + (int64_t)t_us;
    /* days since J2000 [Q16]: floored division, then the remainder's 16 fraction bits */
    int64_t days = t / SUN_US_PER_DAY, rem = t % SUN_US_PER_DAY;
    if (rem < 0) {
        rem += SUN_US_PER_DAY;
        days -= 1;
    }
    const int64_t n_q16 = days * 65536 + (rem * 65536) / SUN_US_PER_DAY;
    /* rate [Q48] x n [Q16] = phase [Q64]: bits 32..63 of the 64-bit (wrapping) product are the
     * fraction of a turn in Q32 */
    const uint64_t n = (uint64_t)n_q16;
    *l_q32 = SUN_L0_Q32 + (uint32_t)((SUN_L_RATE_Q48 * n) >> 32);
    *g_q32 = SUN_G0_Q32 + (uint32_t)((SUN_G_RATE_Q48 * n) >> 32);
    return ADCS_OK;
}
