/*
 * Fixed-point scalar primitives (integer only, no libm, no float): square root, sine and cosine,
 * arctangent, arcsine. Used by the fixed-point vector, quaternion, Euler and propagation units
 * and by any other fixed-point unit (IGRF, controllers).
 *
 * Formats (qformat.h): angles FX_ANGLE_FRAC (Q3.28 rad), sin/cos/unit values FX_UNIT_FRAC (Q1.30).
 *
 * Accuracy (held by tests/fsw/test_fxmath.c against libm in double over many arguments):
 *   fx_sincos       |error| <= 2 LSB of Q1.30 (1.9e-9) against the exact sin/cos of the Q28 input
 *   fx_atan2        |error| <= 2 LSB of Q3.28 (7.5e-9 rad) against atan2 of the exact inputs
 *   fx_asin         as fx_atan2 plus the conditioning of asin near |s| = 1
 *   fx_isqrt64      exact floor
 *   fx_rsqrt64      relative error below 4e-9
 */
#ifndef ADCS_FXMATH_H
#define ADCS_FXMATH_H

#include <stdint.h>

#include "adcs/qformat.h"
#include "adcs/status.h"

/* pi in Q3.28 (round(pi * 2^28) = 843314857), and its multiples. */
#define FX_PI_Q28       ((int32_t)843314857)
#define FX_HALF_PI_Q28  ((int32_t)421657428)

/* floor(sqrt(v)) for any 64-bit unsigned v. A norm of Q-f components: the sum of squares is
 * Q(2f) in 64 bits, its root Q(f). */
uint32_t fx_isqrt64(uint64_t v);

/* Reciprocal square root of v > 0 as a normalised mantissa and a shift:
 * 1/sqrt(v) = y / 2^(*shift) with y in [2^30, 2^31) (so y is a non-negative int32) and
 * 31 <= *shift <= 62; relative error below 4e-9 (tests/fsw/test_fxmath.c). No division.
 * v = 0 gives y = 0, *shift = 0. A norm's reciprocal: x_i / |x| = x_i y / 2^shift. */
uint32_t fx_rsqrt64(uint64_t v, unsigned *shift);

/* sin and cos of angle [Q3.28 rad, any value of the format, +-8 rad] into Q1.30.
 * Returns ADCS_OK, or ADCS_E_NULL (nothing written). */
adcs_status_t fx_sincos(int32_t *sin_q30, int32_t *cos_q30, int32_t angle_q28);

/* sin and cos of half the angle [Q3.28 rad]: sin(a/2), cos(a/2) into Q1.30, without losing the
 * angle's last bit (quaternion half angles, eq. 3.26). Returns ADCS_OK or ADCS_E_NULL. */
adcs_status_t fx_sincos_half(int32_t *sin_q30, int32_t *cos_q30, int32_t angle_q28);

/* atan2(y, x) [Q3.28 rad] in [-pi, pi] for y and x in any common scale (|y|, |x| < 2^62).
 * atan2(0, 0) = 0. Returns ADCS_OK or ADCS_E_NULL. */
adcs_status_t fx_atan2(int32_t *angle_q28, int64_t y, int64_t x);

/* asin(s) [Q3.28 rad] in [-pi/2, pi/2] for s [Q1.30]. |s| > 1 is clipped to +-1 and reported as
 * ADCS_E_SATURATED (output written); ADCS_E_NULL otherwise nothing written. */
adcs_status_t fx_asin(int32_t *angle_q28, int32_t s_q30);

#endif /* ADCS_FXMATH_H */
