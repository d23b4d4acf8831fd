/*
 * Truncated IGRF-14, fixed point (int32, int64 products; no floating point, no libm, no 64-bit
 * division). Formats in adcs/igrf.h; the recursion, the loop order and the bound of every sum
 * in fsw/igrf/README.md. Reciprocal square root and sine/cosine from adcs/fxmath.h (scalar.c).
 *
 * The kernel is written for the Cortex-M3's 32 x 32 -> 64 multiplies (SMULL, SMLAL): a product
 * whose result is wanted in the high word is taken as the high word (no shift), the rest shift
 * once; the bounds of fsw/igrf/README.md show that nothing inside the recursion can leave its
 * format, so only the outputs saturate.
 */
#include "adcs/fxmath.h"
#include "adcs/igrf.h"

#include "internal.h"

#if FX_UNIT_FRAC != IGRF_RATIO_FRAC
#error "fx_sincos returns Q(FX_UNIT_FRAC); this file takes it as Q(IGRF_RATIO_FRAC)"
#endif
#if IGRF_LEG_FRAC != 27 || IGRF_COEF_FRAC != 16 || FX_FIELD_FRAC != 12 || IGRF_RATIO_FRAC != 30
#error "the shifts below are written for Q4.27 Legendre, Q15.16 coefficients, Q19.12 field"
#endif

#define ONE_LEG FX_ONE(IGRF_LEG_FRAC)     /* 1.0 in Q4.27 */
#define ONE_RATIO FX_ONE(IGRF_RATIO_FRAC) /* 1.0 in Q1.30 */

/* The high word of a 64-bit sum of products: (a [Qa] * b [Qb]) >> 32 -> Q(a + b - 32), rounded
 * down (one SMULL/SMLAL chain, no shift). Here the empty asm of fx_reg32 is enough for GCC to
 * emit the chains; fx_smull / fx_smlal (internal.h) write them out for the propagation, where
 * it is not. */
static inline int32_t hi32(int64_t v)
{
    return fx_reg32((int32_t)(v >> 32));
}

/* v >> sh narrowed to 32 bits, rounded down; the caller's bound keeps it in range. */
static inline int32_t shr32(int64_t v, unsigned sh)
{
    return fx_reg32((int32_t)(v >> sh));
}

adcs_status_t igrf_tab_check_fixed(const igrf_tab_fixed_t *tab)
{
    if (tab == 0) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = igrf_tab_check_shape(tab->coef != 0 && tab->rc != 0, tab->nmax,
                                                  tab->n_epochs, tab->step_yr);
    if (st != ADCS_OK) {
        return st;
    }
    /* The last node must stay inside Q11.20. */
    if (igrf_tab_last_yr(tab->epoch0_yr, tab->step_yr, tab->n_epochs) >= 2047 ||
        tab->epoch0_yr <= -2048) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

/* Checks the arguments shared by both entry points. */
static adcs_status_t check_common(const igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab,
                                  unsigned nmax, int32_t year_q)
{
    if (b == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = igrf_tab_check_fixed(tab);
    if (st != ADCS_OK) {
        return st;
    }
    if (nmax < 1u || nmax > tab->nmax) {
        return ADCS_E_RANGE;
    }
    const int32_t first = (int32_t)tab->epoch0_yr * FX_ONE(IGRF_YEAR_FRAC);
    const int32_t last = igrf_tab_last_yr(tab->epoch0_yr, tab->step_yr, tab->n_epochs) *
                         FX_ONE(IGRF_YEAR_FRAC);
    if (year_q < first || year_q > last) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

/* The time interpolation: node row c0 (c1 = c0 + ncoef) and the weights u = 1 - w, w of c0 and
 * c1 [Q30], w = (t - E_k) / step in [0, 1) (1 - 2^-30 for 1). */
typedef struct {
    const int32_t *c0;
    const int32_t *c1;
    int32_t u;
    int32_t w;
} interp_t;

static interp_t interp_setup(const igrf_tab_fixed_t *tab, int32_t year_q)
{
    const uint32_t step_yr = (uint32_t)tab->step_yr;
    const uint32_t step_q = step_yr << IGRF_YEAR_FRAC; /* < 2^31: step_yr < 2^11 by the check */
    const uint32_t dt = (uint32_t)(year_q - (int32_t)tab->epoch0_yr * FX_ONE(IGRF_YEAR_FRAC));
    uint32_t k = dt / step_q; /* dt >= 0, checked */
    if (k > (uint32_t)tab->n_epochs - 2u) {
        k = (uint32_t)tab->n_epochs - 2u; /* t on the last node: weight 1 of the last interval */
    }
    /* w = rem [Q20] / (step_yr 2^20) in Q30 = rem 2^10 / step_yr, exact floor with two 32-bit
     * divisions: rem = q step_yr + r (q < 2^20, r < step_yr < 2^12), w = q 2^10 + r 2^10 / step_yr. */
    const uint32_t rem = dt - k * step_q;
    const uint32_t q = rem / step_yr;
    const uint32_t r = rem - q * step_yr;
    interp_t it;
    const unsigned ncoef = IGRF_NCOEF((unsigned)tab->nmax);
    it.c0 = tab->coef + k * ncoef;
    it.c1 = it.c0 + ncoef;
    it.w = (int32_t)((q << 10) + (r << 10) / step_yr);
    it.u = ONE_RATIO - it.w;
    /* 1.0 is taken as 1 - 2^-30 (relative 1e-9): then u cos, w cos [Q60] < 2^60 and the order
     * weights below need no saturation */
    it.u -= (it.u == ONE_RATIO);
    it.w -= (it.w == ONE_RATIO);
    return it;
}

/* Per order m: the Legendre values of the two previous degrees, S_{n-1}^m and S_{n-2}^m
 * (after the recursion step of degree n: S_n^m, S_{n-1}^m), dP_n^m [Q27] (m = 0: P instead of
 * S); m; and the weights that turn the two nodes' (g, h) into
 *   A = g cos(m phi) + h sin(m phi),  B = g sin(m phi) - h cos(m phi)
 * at the date in one sum of four products each: u cos, w cos, u sin, w sin, -u cos, -w cos
 * [Q0.31] (|u cos| + |w cos| < 1; m = 0: u, w). One record per order keeps each inner loop on
 * one pointer. */
typedef struct {
    int32_t s1, s2, dp;
    int32_t m;
    int32_t ucm, wcm, usm, wsm, nucm, nwcm;
} ord_t;

/* g_n^m, h_n^m of one node [Q16], adjacent in a coefficient row (m >= 1). */
typedef struct {
    int32_t g, h;
} gh_t;

/* a [Q30] * b [Q30] -> Q31, truncated; |a| < 2^30, |b| <= 2^30 so |a b| < 2^60. */
static inline int32_t q31_of(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b) >> 29);
}

/* A cosine or sine [Q30] held in [-1, 1]: the angle-sum recursion and the reciprocal square
 * root leave it up to a few tens of LSB outside (|(cp, sp)| = 1 to 3e-9), which would take
 * the order weights out of Q0.31 on a node date. */
static inline int32_t unit_clamp(int32_t v)
{
    return (v > ONE_RATIO) ? ONE_RATIO : ((v < -ONE_RATIO) ? -ONE_RATIO : v);
}

/*
 * The field from cos/sin of colatitude (c31, s31 [Q31]), longitude (cp, sp [Q30]) and a/r
 * [Q30]. Degree n outer, order m inner (the table's own order), so every degree's three sums
 * are complete when its m loops end and the table pointers only advance. Per degree, one pass
 * over the orders runs the Legendre recursion (few live values), a second one the sums (their
 * three 64-bit accumulators and three pointers: a single pass needed more registers than the
 * Cortex-M3 has and spilled every sum).
 */
static adcs_status_t field_core(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                                int32_t year_q, int32_t c31, int32_t s31, int32_t cp, int32_t sp,
                                int32_t ratio)
{
    bool sat = false;
    const interp_t it = interp_setup(tab, year_q);

    /* cos(m phi), sin(m phi) [Q30] by the angle-sum formulas, and the order records. */
    ord_t ow[IGRF_NMAX + 1u];
    ow[0] = (ord_t){.s1 = ONE_LEG, .ucm = q31_of(it.u, ONE_RATIO), .wcm = q31_of(it.w, ONE_RATIO)};
    {
        int32_t cm = ONE_RATIO;
        int32_t sm = 0;
        for (unsigned m = 1u; m <= nmax; m++) {
            const int32_t cn = (int32_t)fx_rshift_round((int64_t)cm * cp - (int64_t)sm * sp, 30u);
            sm = unit_clamp((int32_t)fx_rshift_round((int64_t)sm * cp + (int64_t)cm * sp, 30u));
            cm = unit_clamp(cn);
            ord_t *o = &ow[m];
            o->s1 = 0;
            o->s2 = 0;
            o->m = (int32_t)m;
            o->ucm = q31_of(it.u, cm);
            o->wcm = q31_of(it.w, cm);
            o->usm = q31_of(it.u, sm);
            o->wsm = q31_of(it.w, sm);
            o->nucm = -o->ucm;
            o->nwcm = -o->wcm;
        }
    }
    int32_t sdiag = ONE_LEG; /* S_{n-1}^{n-1} */

    const int32_t *p0 = it.c0; /* g_1^0 of the two nodes */
    const int32_t *p1 = it.c1;
    const int32_t *k = tab->rc; /* (1, 0): k1 [Q27], -k2 [Q26], -k3 [Q27] */
    int32_t rho = (int32_t)fx_rshift_round((int64_t)ratio * ratio, 30u); /* (a/r)^2 [Q30] */
    int64_t br = 0; /* sum (n + 1) (a/r)^(n+2) Z_n [Q39] */
    int64_t bt = 0; /* -sum (a/r)^(n+2) X_n [Q43] */
    int64_t bp = 0; /* sum (a/r)^(n+2) Y_n [Q43] */
    for (unsigned n = 1u; n <= nmax; n++) {
        const int32_t nc = (int32_t)n * (c31 >> 4); /* n cos(theta) [Q27] */
        ord_t *const o_end = &ow[n];
        const int32_t nk3_0 = k[2]; /* -sqrt(n(n+1)/2) of (n, 0) [Q27] */

        /* 0 <= m < n: S_n^m = k1 c S_{n-1}^m - k2 S_{n-2}^m (m = 0: P_n^0, Legendre),
         * dP_n^m = n c S_n^m - k3 S_{n-1}^m; c S_{n-1} is Q26 (high word of Q31 x Q27). */
        {
            const int32_t *kk = k;
            for (ord_t *o = &ow[0]; o != o_end; o++) {
                const int32_t s1 = o->s1;
                const int32_t snm = (int32_t)(((int64_t)kk[0] * hi32((int64_t)c31 * s1) +
                                               (int64_t)kk[1] * o->s2) >> 26);
                o->s2 = s1;
                o->s1 = snm;
                o->dp = (int32_t)(((int64_t)nc * snm + (int64_t)kk[2] * s1) >> 27);
                kk += 3;
            }
            k += 3u * n;
        }
        /* m = n: S_1^1 = 1, S_n^n = k1 sin(theta) S_{n-1}^{n-1}; S_{n-1}^n = 0, so
         * dP_n^n = n c S_n^n. */
        if (n >= 2u) {
            sdiag = (int32_t)(((int64_t)k[0] * hi32((int64_t)s31 * sdiag)) >> 26);
        }
        o_end->s1 = sdiag;
        o_end->dp = (int32_t)(((int64_t)nc * sdiag) >> 27);
        k += 3;
        /* m = 0: dP_n^0/dtheta = -sqrt(n(n+1)/2) sin(theta) S_n^1 (the (n, 0) k3) */
        ow[0].dp = (int32_t)(((int64_t)nk3_0 * hi32((int64_t)s31 * ow[1].s1)) >> 26);

        /* Sums [Q42]: Z0 = A_0 P_n^0, Z' = sum_{m>=1} A S_n^m (times sin(theta) below),
         * X = sum_m A dP_n^m, Y = sum_m m B S_n^m. */
        const int32_t a0 = hi32((int64_t)p0[0] * ow[0].ucm + (int64_t)p1[0] * ow[0].wcm); /* [Q15] */
        const int64_t z0 = (int64_t)a0 * ow[0].s1;
        int64_t zs = 0;
        int64_t x = (int64_t)a0 * ow[0].dp;
        int64_t y = 0;
        const gh_t *c0 = (const gh_t *)(p0 + 1);
        const gh_t *c1 = (const gh_t *)(p1 + 1);
        for (const ord_t *o = &ow[1]; o != o_end + 1; o++) {
            const int32_t a = hi32((int64_t)c0->g * o->ucm + (int64_t)c1->g * o->wcm +
                                   (int64_t)c0->h * o->usm + (int64_t)c1->h * o->wsm); /* [Q15] */
            const int32_t bb = hi32((int64_t)c0->g * o->usm + (int64_t)c1->g * o->wsm +
                                    (int64_t)c0->h * o->nucm + (int64_t)c1->h * o->nwcm);
            zs += (int64_t)a * o->s1;
            x += (int64_t)a * o->dp;
            y += (int64_t)(o->m * bb) * o->s1;
            c0++;
            c1++;
        }
        p0 += 1u + 2u * n; /* g_{n+1}^0 follows h_n^n */
        p1 += 1u + 2u * n;

        /* Degree sums into Q13: Z_n = Z0 + sin(theta) Z', X_n, Y_n; below the per-degree bound
         * of the README (< 2^17 nT), so Q14 and Q13 hold them in int32. */
        const int32_t z13 = shr32(z0, 29u) + hi32((int64_t)s31 * shr32(zs, 28u));
        const int32_t x13 = shr32(x, 29u);
        const int32_t y13 = shr32(y, 29u);
        /* (a/r)^(n+2) [Q30]; (n + 1) (a/r)^(n+2) [Q26] (<= 14 x 1.51 < 32) */
        rho = (int32_t)fx_rshift_round((int64_t)rho * ratio, 30u);
        const int32_t rho1 = (int32_t)(n + 1u) * (rho >> 4);
        br += (int64_t)z13 * rho1;
        bt -= (int64_t)x13 * rho;
        bp += (int64_t)y13 * rho;
    }
    const int32_t b_r = fx_sat32(fx_rshift_round(br, 27u), &sat); /* Q39 -> Q12 */
    const int32_t b_t = fx_sat32(fx_rshift_round(bt, 31u), &sat); /* Q43 -> Q12 */
    const int32_t b_p = fx_sat32(fx_rshift_round(bp, 31u), &sat);

    b->ned_nT[0] = fx_sat32(-(int64_t)b_t, &sat);
    b->ned_nT[1] = b_p;
    b->ned_nT[2] = fx_sat32(-(int64_t)b_r, &sat);
    /* B_e = B_r r^ + B_theta theta^ + B_phi phi^, r^ = (s cp, s sp, c),
     * theta^ = (c cp, c sp, -s), phi^ = (-sp, cp, 0); c, s [Q31], cp, sp [Q30]. */
    const int32_t hz = fx_sat32(fx_rshift_round((int64_t)b_r * s31 + (int64_t)b_t * c31, 31u), &sat);
    b->e_nT[0] = fx_sat32(fx_rshift_round((int64_t)hz * cp - (int64_t)b_p * sp, 30u), &sat);
    b->e_nT[1] = fx_sat32(fx_rshift_round((int64_t)hz * sp + (int64_t)b_p * cp, 30u), &sat);
    b->e_nT[2] = fx_sat32(fx_rshift_round((int64_t)b_r * c31 - (int64_t)b_t * s31, 31u), &sat);
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}

/* v y / 2^sh rounded, for |v| <= 1e8 and y < 2^31 (a fx_rsqrt64 mantissa): a direction cosine
 * or a/r. A cosine of exactly 1 in Q31 is clipped by one LSB, which is not an error. */
static int32_t mul_shift(int32_t v, uint32_t y, unsigned sh)
{
    return fx_sat32(fx_rshift_round((int64_t)v * (int32_t)y, sh), 0);
}

adcs_status_t igrf_ecef_fixed(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                              int32_t year_q, const int32_t r_e_m[3])
{
    if (r_e_m == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = check_common(b, tab, nmax, year_q);
    if (st != ADCS_OK) {
        return st;
    }
    for (unsigned i = 0u; i < 3u; i++) {
        if (r_e_m[i] > IGRF_R_MAX_M || r_e_m[i] < -IGRF_R_MAX_M) {
            return ADCS_E_RANGE;
        }
    }
    /* |x|, |y|, |z| <= 1e8 m: r^2 <= 3e16 < 2^55 */
    const uint64_t rho2 = (uint64_t)((int64_t)r_e_m[0] * r_e_m[0]) +
                          (uint64_t)((int64_t)r_e_m[1] * r_e_m[1]);
    const uint64_t r2 = rho2 + (uint64_t)((int64_t)r_e_m[2] * r_e_m[2]);
    if (r2 < (uint64_t)IGRF_R_MIN_M * IGRF_R_MIN_M || r2 > (uint64_t)IGRF_R_MAX_M * IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    /* 1/r = yr / 2^shr and 1/rho = yp / 2^shp (fx_rsqrt64: relative error < 4e-9, no
     * division): every direction cosine is a component times a reciprocal, so (cp, sp) is a
     * unit vector to 1e-8 however close to the axis the position is. (Dividing by a rho rounded
     * to 1/16 m, as before, scaled the horizontal field near the poles by up to a few %.)
     * shr >= 62 - 56/2 = 34 as r^2 < 2^56; shp >= 34 likewise. */
    unsigned shr;
    const uint32_t yr = fx_rsqrt64(r2, &shr);
    const int32_t c31 = mul_shift(r_e_m[2], yr, shr - 31u);
    const int32_t ratio = mul_shift(IGRF_A_M, yr, shr - 30u);
    int32_t s31 = 0;
    int32_t cp = ONE_RATIO; /* on the axis: longitude 0 (north/east then follow the x axis) */
    int32_t sp = 0;
    if (rho2 > 0u) {
        unsigned shp;
        const uint32_t yp = fx_rsqrt64(rho2, &shp);
        cp = mul_shift(r_e_m[0], yp, shp - 30u);
        sp = mul_shift(r_e_m[1], yp, shp - 30u);
        /* rho = x cp + y sp [m, Q30] (< 2^57.1), sin(theta) = rho / r = rho yr / 2^shr [Q31]:
         * the 88-bit product taken in two parts, rho = rho_hi 2^30 + rho_lo. */
        const int64_t rho_q = (int64_t)r_e_m[0] * cp + (int64_t)r_e_m[1] * sp;
        const int64_t rho_yr = (rho_q >> 30) * (int64_t)yr +
                               (((rho_q & (((int64_t)1 << 30) - 1)) * (int64_t)yr) >> 30);
        s31 = fx_sat32(fx_rshift_round(rho_yr, shr - 31u), 0);
    }
    return field_core(b, tab, nmax, year_q, c31, s31, cp, sp, ratio);
}

adcs_status_t igrf_sph_fixed(igrf_field_fixed_t *b, const igrf_tab_fixed_t *tab, unsigned nmax,
                             int32_t year_q, int32_t r_m, int32_t lat_rad, int32_t lon_rad)
{
    adcs_status_t st = check_common(b, tab, nmax, year_q);
    if (st != ADCS_OK) {
        return st;
    }
    /* pi/2 in Q3.28, rounded up so that the rounded +-pi/2 is accepted. */
    const int32_t half_pi = 421657429;
    if (lat_rad > half_pi || lat_rad < -half_pi || r_m < IGRF_R_MIN_M || r_m > IGRF_R_MAX_M) {
        return ADCS_E_RANGE;
    }
    int32_t clat;
    int32_t slat;
    int32_t cp;
    int32_t sp;
    st = adcs_status_keep(fx_sincos(&slat, &clat, lat_rad), fx_sincos(&sp, &cp, lon_rad));
    if (st != ADCS_OK) {
        return st;
    }
    if (clat < 0) {
        clat = 0; /* cos(lat) >= 0 for |lat| <= pi/2; rounding at the pole */
    }
    /* a / r [Q30] from 1/r = y / 2^sh (r^2 < 2^54) */
    unsigned sh;
    const uint32_t y = fx_rsqrt64((uint64_t)((int64_t)r_m * r_m), &sh);
    const int32_t ratio = mul_shift(IGRF_A_M, y, sh - 30u);
    /* Colatitude theta = pi/2 - lat: cos(theta) = sin(lat), sin(theta) = cos(lat), in Q31. */
    const int32_t c31 = fx_sat32((int64_t)slat * 2, 0);
    const int32_t s31 = fx_sat32((int64_t)clat * 2, 0);
    return field_core(b, tab, nmax, year_q, c31, s31, cp, sp, ratio);
}
