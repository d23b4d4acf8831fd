/*
 * Fixed-point scalar primitives: integer square root, sine/cosine, atan2, asin (fxmath.h).
 * Integer only: no float, no libm.
 */
#include "adcs/fxmath.h"

#include "adcs/isqrt.h"
#include "internal.h"

uint32_t fx_isqrt64(uint64_t v)
{
    return adcs_isqrt64(v);
}

/* 1/sqrt(f) for f = i/8 + 1/16 (the middle of [i/8, (i+1)/8)), i = 8..31 (f in [1, 4)), in
 * Q15: round(2^15 / sqrt(f)). The start of fx_rsqrt64's Newton steps, within 3.1 %. */
static const uint16_t rsqrt_seed_q15[24] = {
    31790u, 30070u, 28602u, 27330u, 26214u, 25225u, 24339u, 23541u, 22817u, 22155u, 21548u, 20988u,
    20470u, 19988u, 19539u, 19119u, 18725u, 18354u, 18004u, 17674u, 17361u, 17064u, 16782u, 16514u,
};

uint32_t fx_rsqrt64(uint64_t v, unsigned *shift)
{
    if (v == 0u) {
        *shift = 0u;
        return 0u;
    }
    /* x = v 4^k in [2^62, 2^64); f = x / 2^62 in [1, 4) is t [UQ2.30] (low word dropped:
     * relative error below 2^-30 in f, 2^-31 in the result). */
    const unsigned sh = adcs_clz64(v) & ~1u;
    const uint32_t t = (uint32_t)((v << sh) >> 32);
    /* y = 1/sqrt(f) in (1/2, 1] [UQ1.31]. Newton for 1/sqrt: y <- y (3 - f y^2) / 2, which
     * never overshoots (its maximum over y is the root) and squares the relative error times
     * 1.5: 3.1 % -> 1.4e-3 -> 3e-6 -> 1.4e-11, then the rounding of the Q31 products
     * (a few 2^-32). */
    uint32_t y = (uint32_t)rsqrt_seed_q15[(t >> 27) - 8u] << 16;
    for (int i = 0; i < 3; i++) {
        const uint32_t y2 = (uint32_t)(((uint64_t)y * y) >> 31);       /* y^2 [UQ1.31] */
        const uint32_t fy2 = (uint32_t)(((uint64_t)t * y2) >> 31);     /* f y^2 [UQ2.30] */
        const uint32_t h = 0xc0000000u - fy2;                          /* 3 - f y^2 [UQ2.30] */
        y = (uint32_t)(((uint64_t)y * h) >> 31);                       /* y h / 2 [UQ1.31] */
    }
    /* 1/sqrt(v) = 2^(sh/2) / sqrt(f 2^62) = y 2^(sh/2 - 62) */
    unsigned s = 62u - sh / 2u;
    if (y >= 0x80000000u) { /* f = 1 exactly: y = 1, returned as 2^30 with one shift less */
        y >>= 1;
        s--;
    }
    *shift = s;
    return y;
}

/* Q31 arithmetic of the polynomials: values below 1 in magnitude, products rounded. */
#define Q31_FRAC 31
#define Q31_ONE FX_ONE64(Q31_FRAC)
#define Q31_INV(n) ((Q31_ONE + (n) / 2) / (n)) /* round(2^31 / n) */

static int64_t mul31(int64_t a, int64_t b)
{
    return fx_rshift_round(a * b, Q31_FRAC);
}

/* pi/2 and pi/4 in Q60. */
#define HALF_PI_Q60    ((int64_t)1811004864519280640)
#define QUARTER_PI_Q60 ((int64_t)905502432259640320)

/* sin and cos of x [Q60 rad], |x| <= 8 rad, into Q1.30. Reduction by multiples of pi/2 in Q60
 * (exact to 1e-18), then Taylor series on [-pi/4, pi/4] in Q31: sin to r^11 (truncation
 * 7e-12), cos to r^12 (truncation 4e-13). */
static void sincos_q60(int32_t *s_q30, int32_t *c_q30, int64_t x)
{
    int32_t k = 0;
    for (int i = 0; i < 8 && x > QUARTER_PI_Q60; i++) {
        x -= HALF_PI_Q60;
        k++;
    }
    for (int i = 0; i < 8 && x < -QUARTER_PI_Q60; i++) {
        x += HALF_PI_Q60;
        k--;
    }
    const int64_t r = fx_rshift_round(x, 60 - 31); /* Q31, |r| <= pi/4 */
    const int64_t z = mul31(r, r);                 /* r^2 */

    /* sin r = r - r z (1/3! - z (1/5! - z (1/7! - z (1/9! - z / 11!)))) */
    int64_t p = Q31_INV(39916800);
    p = Q31_INV(362880) - mul31(z, p);
    p = Q31_INV(5040) - mul31(z, p);
    p = Q31_INV(120) - mul31(z, p);
    p = Q31_INV(6) - mul31(z, p);
    const int64_t s = r - mul31(mul31(r, z), p);

    /* cos r = 1 - z (1/2! - z (1/4! - z (1/6! - z (1/8! - z (1/10! - z / 12!))))) */
    p = Q31_INV(479001600);
    p = Q31_INV(3628800) - mul31(z, p);
    p = Q31_INV(40320) - mul31(z, p);
    p = Q31_INV(720) - mul31(z, p);
    p = Q31_INV(24) - mul31(z, p);
    p = Q31_INV(2) - mul31(z, p);
    const int64_t c = Q31_ONE - mul31(z, p);

    const int32_t s30 = (int32_t)fx_rshift_round(s, 1);
    const int32_t c30 = (int32_t)fx_rshift_round(c, 1);
    switch (k & 3) {
    case 0:
        *s_q30 = s30;
        *c_q30 = c30;
        break;
    case 1:
        *s_q30 = c30;
        *c_q30 = -s30;
        break;
    case 2:
        *s_q30 = -s30;
        *c_q30 = -c30;
        break;
    default:
        *s_q30 = -c30;
        *c_q30 = s30;
        break;
    }
}

adcs_status_t fx_sincos(int32_t *sin_q30, int32_t *cos_q30, int32_t angle_q28)
{
    if (sin_q30 == 0 || cos_q30 == 0) {
        return ADCS_E_NULL;
    }
    sincos_q60(sin_q30, cos_q30, (int64_t)angle_q28 * ((int64_t)1 << (60 - FX_ANGLE_FRAC)));
    return ADCS_OK;
}

adcs_status_t fx_sincos_half(int32_t *sin_q30, int32_t *cos_q30, int32_t angle_q28)
{
    if (sin_q30 == 0 || cos_q30 == 0) {
        return ADCS_E_NULL;
    }
    /* angle / 2 [Q60] = angle [Q28] * 2^(60 - 28 - 1) */
    sincos_q60(sin_q30, cos_q30, (int64_t)angle_q28 * ((int64_t)1 << (60 - FX_ANGLE_FRAC - 1)));
    return ADCS_OK;
}

/* atan(2^-i) in Q32 (round(atan(2^-i) * 2^32)), i = 0..30. */
static const uint32_t atan_tab_q32[31] = {
    3373259426u, 1991351318u, 1052175346u, 534100635u, 268086748u, 134174063u, 67103403u,
    33553749u,   16777131u,   8388597u,    4194303u,   2097152u,   1048576u,   524288u,
    262144u,     131072u,     65536u,      32768u,     16384u,     8192u,      4096u,
    2048u,       1024u,       512u,        256u,       128u,       64u,        32u,
    16u,         8u,          4u,
};
#define HALF_PI_Q32 ((int64_t)6746518852)

adcs_status_t fx_atan2(int32_t *angle_q28, int64_t y, int64_t x)
{
    if (angle_q28 == 0) {
        return ADCS_E_NULL;
    }
    /* Clip the documented range |y|, |x| < 2^62 so that negation cannot overflow. */
    const int64_t lim = ((int64_t)1 << 62) - 1;
    y = y > lim ? lim : (y < -lim ? -lim : y);
    x = x > lim ? lim : (x < -lim ? -lim : x);
    if (x == 0 && y == 0) {
        *angle_q28 = 0;
        return ADCS_OK;
    }
    /* Scale so that max(|x|, |y|) is in [2^59, 2^60): CORDIC keeps full resolution and the
     * gain 1.647 times sqrt(2) stays below 2^62. */
    int64_t m = (x < 0 ? -x : x) | (y < 0 ? -y : y);
    for (int i = 0; i < 62 && m < ((int64_t)1 << 59); i++) {
        m <<= 1;
        x *= 2;
        y *= 2;
    }
    for (int i = 0; i < 3 && m >= ((int64_t)1 << 60); i++) {
        m >>= 1;
        x /= 2;
        y /= 2;
    }
    int64_t z = 0; /* Q32 rad */
    if (x < 0) {
        /* Rotate by -+pi/2 into the right half plane. */
        const int64_t t = x;
        if (y >= 0) {
            x = y;
            y = -t;
            z = HALF_PI_Q32;
        } else {
            x = -y;
            y = t;
            z = -HALF_PI_Q32;
        }
    }
    /* CORDIC vectoring: drive y to 0; residual angle < atan(2^-30) = 9.3e-10 rad. */
    for (int i = 0; i < 31; i++) {
        const int64_t xs = x >> i;
        const int64_t ys = y >> i;
        if (y > 0) {
            x += ys;
            y -= xs;
            z += atan_tab_q32[i];
        } else {
            x -= ys;
            y += xs;
            z -= atan_tab_q32[i];
        }
    }
    *angle_q28 = (int32_t)fx_rshift_round(z, 32 - FX_ANGLE_FRAC);
    return ADCS_OK;
}

adcs_status_t fx_asin(int32_t *angle_q28, int32_t s_q30)
{
    if (angle_q28 == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const int32_t one = FX_ONE(FX_UNIT_FRAC);
    if (s_q30 > one) {
        s_q30 = one;
        sat = true;
    } else if (s_q30 < -one) {
        s_q30 = -one;
        sat = true;
    }
    /* cos = sqrt(1 - s^2): Q60 under the root, Q30 out. */
    const int64_t c2 = ((int64_t)1 << (2 * FX_UNIT_FRAC)) - (int64_t)s_q30 * s_q30;
    const int64_t c = (int64_t)fx_isqrt64((uint64_t)c2);
    const adcs_status_t st = fx_atan2(angle_q28, s_q30, c);
    return st != ADCS_OK ? st : fx_status(sat);
}
