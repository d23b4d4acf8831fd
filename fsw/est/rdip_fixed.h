/*
 * The residual dipole estimator's fixed-point arithmetic (private to fsw/est/rdip_num.c; twin:
 * rdip_float.h). Formats (qformat.h conventions) and bounds:
 *   w [Q3.28 rad/s], |w| <= w_max <= 0.2 rad/s; J [Q11.20], |J_ij| <= 4 kg m^2
 *   J w        Q20 x Q28 = Q48 >> 14 -> Q34 [N m s]      (<= 4 x 0.35 x 2^34)
 *   w x J w    Q28 x Q34 = Q62 >> 6  -> Q56 [N m]        (< 2^62 by the bounds)
 *   J k, k x Jk  Q50 >> 20 -> Q30, Q60 >> 30 -> Q30    (k unit [Q1.30])
 *   w_o^2      Q56 >> 10 -> Q46; 3 w_o^2 (k x J k): Q46 x Q30 = Q76 >> 20 -> Q56 [N m]
 *   m x B      m [Q7.24 A m^2] x B [nT] -> Q24 A m^2 nT (<= 2^44); x 1e-9 x 2^32 to Q56:
 *              (mB >> 8) x 18014399 (= 4.294967296 x 2^22) >> 14
 *   torque     Q56 [N m], clipped at 2^-6 N m (counted); x dt: (t >> 10) dt_us / 10^6 ->
 *              Q46 [N m s] (< 2^60)
 *   h          sum B dt [nT us], int64; per interval / 10^6 -> nT s (~5e5 for 10 s)
 *   y          Q46 >> 14 -> Q32 [N m s] (the gyro noise of an interval, 8.4e-7 N m s, is
 *              3,600 LSB); the model y [Q32] = (m x h) 4.294967296
 *   L, g       int64 sums: |h|^2 ~ 10^12 per interval, 10^5 intervals < 2^63; h y alike
 *   solve      L and g block-shifted below 2^30; cofactors (< 2^61) >> 30; det and the
 *              numerators < 2^63; m [Q24] = num / det 2^(s_g - s_L + 24) / 4.294967296
 */
#ifndef ADCS_EST_RDIP_FIXED_H
#define ADCS_EST_RDIP_FIXED_H

#include "adcs/fxmath.h"
#include "adcs/num.h"
#include "adcs/qformat.h"
#include "adcs/rdip.h"

/* num_wide_t: every quantity of the estimator, in its format above; num_t: a dipole component
 * [Q7.24 A m^2]. */
typedef rdip_fixed_t rdip_state_t;
typedef rdip_fixed_out_t rdip_out_t;
typedef int32_t rdip_field_in_t;   /* the field sample [nT, integer], three of them */
typedef int32_t rdip_rate_t;       /* w_o [Q3.28] */

/* The shifts of J v and of the cross products, by the formats above. */
#define RDIP_SH_JW 14u   /* J w: Q48 -> Q34 */
#define RDIP_SH_WJW 6u   /* w x J w: Q62 -> Q56 */
#define RDIP_SH_JK 20u   /* J k: Q50 -> Q30 */
#define RDIP_SH_KJK 30u  /* k x J k: Q60 -> Q30 */
#define RDIP_SH_JDW 2u   /* J dw: Q48 -> Q46 */

/* a x b >> sh, each component rounded. */
static inline void rdip_k_cross(int64_t r[3], const int64_t a[3], const int64_t b[3], unsigned sh)
{
    const int64_t t[3] = {fx_rshift_round(a[1] * b[2] - a[2] * b[1], sh),
                          fx_rshift_round(a[2] * b[0] - a[0] * b[2], sh),
                          fx_rshift_round(a[0] * b[1] - a[1] * b[0], sh)};
    memcpy(r, t, sizeof(t));
}

/* J v: J [Q20] x v [Qf] >> sh */
static inline void rdip_k_jmul(int64_t r[3], const rdip_params_t *p, const int64_t v[3], unsigned sh)
{
    for (int i = 0; i < 3; i++) {
        int64_t a = 0;
        for (int j = 0; j < 3; j++) {
            a += (int64_t)p->j_b_q20[i][j] * v[j];
        }
        r[i] = fx_rshift_round(a, sh);
    }
}

static inline void rdip_k_field(int64_t b[3], const rdip_field_in_t *b_nT)
{
    for (int i = 0; i < 3; i++) {
        b[i] = b_nT[i];
    }
}

/* The size of the rate that the step tests: |w|^2 [Q56]. */
typedef uint64_t rdip_wsize_t;

static inline rdip_wsize_t rdip_k_wsize(const int64_t w[3])
{
    return (uint64_t)(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

/* Every input is a number (always, in integers). */
static inline bool rdip_k_finite(rdip_wsize_t w2, rdip_rate_t w_o) { (void)w2; (void)w_o; return true; }

/* |w| above w_max, or w_o outside [0, 2^-8 rad/s]. */
static inline bool rdip_k_fast(rdip_wsize_t w2, rdip_rate_t w_o_q28, const rdip_params_t *p)
{
    /* w_max [urad/s] in Q28: * 2^28 / 10^6 */
    const uint64_t wmax = ((uint64_t)p->w_max_urad_s << 28) / 1000000u;
    return w2 > wmax * wmax || w_o_q28 < 0 || w_o_q28 > (1 << 20);
}

/* The step [us] as the integrals take it. */
typedef uint32_t rdip_dt_t;

static inline rdip_dt_t rdip_k_dt(uint32_t dt_us) { return dt_us; }

/* w_o^2 [Q46]: the gravity-gradient factor. */
static inline int64_t rdip_k_gg(rdip_rate_t w_o_q28)
{
    return fx_rshift_round((int64_t)w_o_q28 * w_o_q28, 10u);
}

/* w x J w - 3 w_o^2 (k x J k) - m x B [Q56 N m], clipped at 2^-6 N m (counted). */
static inline int64_t rdip_k_torque(rdip_state_t *e, int64_t wjw, int64_t wo2, int64_t kjk, int64_t mb)
{
    const int64_t tmax = (int64_t)1 << 50; /* 2^-6 N m in Q56 */
    const int64_t ngg = 3 * fx_rshift_round(wo2 * kjk, 20u);
    const int64_t mbq = fx_rshift_round(fx_rshift_round(mb, 8u) * 18014399, 14u);
    int64_t tq = wjw - ngg - mbq;
    if (tq > tmax || tq < -tmax) {
        tq = tq > 0 ? tmax : -tmax;
        e->cnt.saturations++;
    }
    return tq;
}

/* tq dt [Q46 N m s]. */
static inline int64_t rdip_k_dmom(int64_t tq, rdip_dt_t dt_us)
{
    return fx_rshift_round(tq, 10u) * (int64_t)dt_us / 1000000;
}

/* B dt [nT us]. */
static inline int64_t rdip_k_dh(int64_t b, rdip_dt_t dt_us) { return b * (int64_t)dt_us; }

/* y [Q32 N m s] from its sum [Q46]. */
static inline int64_t rdip_k_y(int64_t s) { return fx_rshift_round(s, 14u); }

/* h [nT s] from its sum [nT us]. */
static inline int64_t rdip_k_h(int64_t s) { return s / 1000000; }

static inline int64_t rdip_k_abs(int64_t v) { return v < 0 ? -v : v; }

/* The scale of the normal equations (the block shifts of L and g) and sigma_y [Q32 N m s]. */
typedef struct {
    int sl, sg;
    int64_t sy;
} rdip_scale_t;

/* L and g block-shifted below 2^30 (the determinant of the raw sums overflows). */
static inline bool rdip_k_normalise(int64_t a[3][3], int64_t g[3], rdip_scale_t *sc,
                                    const rdip_state_t *e, const rdip_params_t *p)
{
    int64_t big = 0, gbig = 0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            big = rdip_k_abs(e->l[i][j]) > big ? rdip_k_abs(e->l[i][j]) : big;
        }
        gbig = rdip_k_abs(e->g[i]) > gbig ? rdip_k_abs(e->g[i]) : gbig;
    }
    int sl = 0, sg = 0;
    while ((big >> sl) >= ((int64_t)1 << 30)) {
        sl++;
    }
    while ((gbig >> sg) >= ((int64_t)1 << 30)) {
        sg++;
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = e->l[i][j] >> sl;
        }
        g[i] = e->g[i] >> sg;
    }
    sc->sl = sl;
    sc->sg = sg;
    sc->sy = ((int64_t)p->sigma_y_fnms << 32) / 1000000000000000;
    return true;
}

/* A cofactor a b - c d (< 2^61) >> 30. */
static inline int64_t rdip_k_cof(int64_t a, int64_t b, int64_t c, int64_t d)
{
    return (a * b - c * d) >> 30;
}

static inline bool rdip_k_det_ok(int64_t det) { return det > 0; }

/* round(num / den * 2^ex) for den > 0, saturated to +-(2^62): both normalised below 2^31
 * first (the exponent keeps the scale). */
static inline int64_t rdip_k_ratio_pow2(int64_t num, int64_t den, int ex)
{
    while (rdip_k_abs(num) >= ((int64_t)1 << 31)) {
        num >>= 1;
        ex++;
    }
    while (den >= ((int64_t)1 << 31)) {
        den >>= 1;
        ex--;
    }
    if (den <= 0) {
        return 0;
    }
    /* q = num 2^31 / den, |q| < 2^62 / den * ... num < 2^31 so num << 31 < 2^62 */
    int64_t q = (num * ((int64_t)1 << 31)) / den;
    ex -= 31;
    if (ex < 0) {
        return ex < -62 ? 0 : fx_rshift_round(q, (unsigned)(-ex));
    }
    for (; ex > 0; ex--) {
        if (rdip_k_abs(q) >= ((int64_t)1 << 61)) {
            return q > 0 ? ((int64_t)1 << 62) : -((int64_t)1 << 62);
        }
        q *= 2;
    }
    return q;
}

/* Component i of the solution m = L^-1 g [Q7.24 A m^2] from its numerator (adj(L) g)_i; its
 * sigma [uA m^2] from c_ii = adj(L)_ii into out, *small whether that is below sigma_valid. */
static inline int32_t rdip_k_solution(rdip_out_t *out, int i, int64_t num, int64_t c_ii, int64_t det,
                                      const rdip_scale_t *sc, const rdip_params_t *p, bool *small)
{
    /* mu [Q24] = num / det 2^(sg - sl + 24); m = mu / 4.294967296 = mu 10^9 / 2^32 */
    int64_t mu = rdip_k_ratio_pow2(num, det, sc->sg - sc->sl + 24);
    mu = mu > ((int64_t)1 << 40) ? ((int64_t)1 << 40) : (mu < -((int64_t)1 << 40) ? -((int64_t)1 << 40) : mu);
    /* (L^-1)_ii [Q70] = c_ii / det 2^(70 - sl); sigma_mu [Q35] = sy sqrt(.);
     * sigma [uA m^2] = sigma_mu / (4.294967296 2^35 / 10^6) = sigma_mu / 147573.95 */
    const int64_t v = rdip_k_ratio_pow2(c_ii, det, 70 - sc->sl);
    const int64_t sq = v > 0 ? (int64_t)fx_isqrt64((uint64_t)v) : 0;
    const int64_t sig = sc->sy * sq / 147574;
    out->sigma_uAm2[i] = sig > (int64_t)UINT32_MAX ? UINT32_MAX : (uint32_t)sig;
    *small = out->sigma_uAm2[i] < p->sigma_valid_uAm2;
    return fx_sat32(fx_rshift_round(mu * 1000000000, 32u), 0);
}

#endif /* ADCS_EST_RDIP_FIXED_H */
