/*
 * The MEKF's fixed-point arithmetic (private to fsw/est/mekf_num.c; twin: mekf_float.h): the
 * algorithm of mekf_num.c in int32 formats with 64-bit products. Formats and headroom
 * (qformat.h conventions):
 *
 *   S (square root of P)      Q1.30. Every entry is bounded by its row's standard deviation,
 *                             |S_ij| <= sqrt(P_ii), because the row norms of S are the standard
 *                             deviations. The states are scaled so that every one stays below
 *                             1: attitude <= 1 rad (the initial sigma is at most 1 rad and the
 *                             filter is DIVERGED beyond 30 deg), bias x 256 s <= 1 rad
 *                             (bias sigma <= 3.9e-3 rad/s, checked by mekf_params_validate).
 *                             Smallest useful sigma 1e-5 rad: 10,737 LSB. A row whose norm would
 *                             pass 1 after a fold is scaled back to 1 (counted saturation).
 *   Phi_11, Phi_12            Q1.30; th = w^ dt [Q1.30 rad] limited to |th_i| < 1 rad (a
 *                             second-order Phi is meaningless beyond), [th x]^2 / 2 <= 1.
 *   Phi S                     six Q2.60 products per entry in int64 (|row of Phi| <= 1.5,
 *                             |column of S| <= sqrt(3): < 2^62).
 *   sqrt(Q)                   Q1.30 (a 1 s fold of 0.15 deg/sqrt(h): 4.4e-5 rad = 46,850 LSB).
 *   Householder               row i: sigma = |row| (int64 Q60 sum <= 2^60 by the row bound, one
 *                             square root), v = row - alpha e_i, |v|^2 = 2 sigma (sigma + |x0|)
 *                             <= 2^62; v^ = v / |v| through one reciprocal (recip: |v| shifted
 *                             into [2^31, 2^32), m = 2^62 / that in (2^30, 2^31] by Newton-
 *                             Raphson, v^_j = (v_j m) >> (32 - shift) [Q30], |v_j| <= |v|).
 *                             Rows below: t = m_r . v^ [Q60], 2t [Q29] (|t| <= |m_r| <= 1),
 *                             m_r -= 2 t v^.
 *   square roots, divisions   fx_isqrt64 (exact, 32-bit divisions); no
 *                             64-bit division in the cycle's path: reciprocals by Newton-Raphson,
 *                             constant divisions as multiply-shifts. Per vector update: four
 *                             square roots (two per scalar) and one for e1; the standard
 *                             deviations of the flag at every fold only.
 *   Potter, per scalar        phi = S^T h [Q1.30]: |phi|^2 = h P h^T <= trace of the attitude
 *                             block <= 3, |phi_j| < 2; rho^2 = |phi|^2 and a = rho^2 + r in
 *                             int64 Q60 (< 2^62); rho, sqrt(a) by fx_isqrt64 [Q30].
 *                             Normalised quantities, each bounded by construction:
 *                               phi^ = phi / rho (one reciprocal as above)         |.| <= 1
 *                               g^ = S phi^ [Q30]                                   |g^_i| <= sigma_i
 *                               eta = nu / sqrt(a) [Q16, int64; the NIS term]
 *                               kappa = eta rho / sqrt(a) [Q28], eta clipped at 7.9
 *                                 for the state (a vector with |eta| > 4 is gated anyway)
 *                               beta = rho^2 / (a + sqrt(a r)) [Q30]               in [0, 1)
 *                             dx += kappa g^ [int64 Q28]; S -= beta g^ phi^^T.
 *                             (K nu = S phi nu / a = kappa g^; Potter's
 *                             S phi phi^T / (a + sqrt(a r)) = beta g^ phi^^T.)
 *   dx                        Q28 [rad]: the attitude part becomes dq = (1, dth/2) [Q1.30],
 *                             the bias part db T_B [Q28 rad] is db [Q36 rad/s], added to the
 *                             bias kept in int64 Q36 so that sub-LSB corrections accumulate.
 *   NIS                       eta^2 [Q32] summed, reported in Q16 (eta clipped at 256).
 */
#ifndef ADCS_EST_MEKF_FIXED_H
#define ADCS_EST_MEKF_FIXED_H

#include <string.h>

#include "adcs/att.h"
#include "adcs/fxmath.h"
#include "adcs/mekf.h"
#include "adcs/num.h"
#include "adcs/qformat.h"

#define MEKF_Q30 ((int64_t)1 << 30)
#define MEKF_ONE_Q60 ((int64_t)1 << 60)

/* num_t: S, Phi, unit vectors, z [Q1.30]; num_wide_t: sums of products [Q60], sigma [Q30],
 * dx [Q28], eta [Q16]. */
typedef mekf_fixed_t mekf_state_t;

/* fx_quat_rotate itself: through num_quat_rotate the Cortex-M3 build allocates one frame
 * differently. */
#define mekf_k_rotate fx_quat_rotate

#define MEKF_K_ONE ((int32_t)MEKF_Q30)
/* The standard deviations: the fixed build refreshes the largest attitude one at every fold
 * (one square root), the six only at the initialisation and on request. */
#define MEKF_K_SIGMAS_EACH_STEP 0
#define MEKF_K_SIGMA_MAX_AT_FOLD 1

static inline int32_t mekf_k_sat32(int64_t v, mekf_fixed_t *k)
{
    if (v > INT32_MAX || v < INT32_MIN) {
        k->c.cnt.saturations++;
        return v > 0 ? INT32_MAX : INT32_MIN;
    }
    return (int32_t)v;
}

/* A status the filter goes on with: a saturated result is kept (and counted). */
static inline bool mekf_k_usable(adcs_status_t st) { return st == ADCS_OK || st == ADCS_E_SATURATED; }

/* Normalising by a magnitude x (0 < x < 2^32) without a division per component: x is
 * shifted into [2^31, 2^32) (by sh) and m = 2^62 / (x << sh) lies in (2^30, 2^31]; then for
 * any |v| <= x, v / x [Q30] = (v m) >> (32 - sh), a single 32 x 32 -> 64 product. */
typedef struct {
    int32_t m;
    unsigned sh;
} mekf_recip_t;

static inline mekf_recip_t mekf_k_recip(uint32_t x)
{
    mekf_recip_t r = {0, 0u};
    /* x > 0 (every caller checks); CLZ is one Cortex-M3 instruction */
    r.sh = (unsigned)__builtin_clz(x);
    x <<= r.sh;
    /* d = x / 2^32 in [1/2, 1); 1/d [Q30] by Newton-Raphson y <- y + y (1 - d y) from the
     * linear seed 48/17 - 32/17 d (relative error <= 1/17): 6e-2, 3.5e-3, 1.2e-5, 1.5e-10,
     * four steps of two 32 x 32 -> 64 products each, no division (a 64-bit division is a
     * library loop of several hundred instructions on the Cortex-M3) */
    const uint32_t d31 = x >> 1; /* d [Q31] */
    int64_t y = 3031741621LL - (int64_t)(((uint64_t)d31 * 2021161081u) >> 31); /* [Q30] */
    for (int i = 0; i < 4; i++) {
        const int64_t e = ((int64_t)1 << 61) - (int64_t)(((uint64_t)d31 * (uint64_t)y)); /* [Q61] */
        y += (y * (e >> 31)) >> 30;
    }
    /* m = 2^62 / x = 2^30 / d = y [Q30 of 1/d]: in (2^30, 2^31] */
    r.m = y > INT32_MAX ? INT32_MAX : (int32_t)y;
    return r;
}

static inline int32_t mekf_k_recip_apply(int32_t v, mekf_recip_t r)
{
    return (int32_t)(((int64_t)v * r.m) >> (32u - r.sh));
}

/* Renormalisation of a near-unit quaternion or vector [Q1.30] without a square root:
 * with e = |v|^2 - 1, 1 / |v| = 1 - e/2 + 3 e^2 / 8 + O(e^3) (error below 1e-9 for
 * |e| < 2^-10, as in fsw/num); beyond, the full normalisation of fsw/num. */
static inline int32_t mekf_k_inv_norm_series(int64_t n2_q60, bool *ok)
{
    const int64_t e = n2_q60 - ((int64_t)1 << 60);
    *ok = e < ((int64_t)1 << 50) && e > -((int64_t)1 << 50);
    const int64_t e30 = e >> 30;
    return (int32_t)(MEKF_Q30 - e30 / 2 + (3 * ((e30 * e30) >> 30)) / 8);
}

static inline adcs_status_t mekf_k_renorm_q(quat_fx_t *q)
{
    const int64_t n2 = (int64_t)q->q0 * q->q0 + (int64_t)q->q1 * q->q1 +
                       (int64_t)q->q2 * q->q2 + (int64_t)q->q3 * q->q3;
    bool ok;
    const int32_t f = mekf_k_inv_norm_series(n2, &ok);
    if (!ok) {
        return fx_quat_normalize(q, q);
    }
    q->q0 = (int32_t)fx_rshift_round((int64_t)q->q0 * f, 30u);
    q->q1 = (int32_t)fx_rshift_round((int64_t)q->q1 * f, 30u);
    q->q2 = (int32_t)fx_rshift_round((int64_t)q->q2 * f, 30u);
    q->q3 = (int32_t)fx_rshift_round((int64_t)q->q3 * f, 30u);
    return ADCS_OK;
}

/* A near-unit vector made unit (the measurement and its reference). */
static inline adcs_status_t mekf_k_unit(vec3_fx_t *r, const vec3_fx_t *v)
{
    const int64_t n2 = (int64_t)v->x * v->x + (int64_t)v->y * v->y + (int64_t)v->z * v->z;
    bool ok;
    const int32_t f = mekf_k_inv_norm_series(n2, &ok);
    if (!ok) {
        return fx_vec3_normalize(r, v);
    }
    r->x = (int32_t)fx_rshift_round((int64_t)v->x * f, 30u);
    r->y = (int32_t)fx_rshift_round((int64_t)v->y * f, 30u);
    r->z = (int32_t)fx_rshift_round((int64_t)v->z * f, 30u);
    return ADCS_OK;
}

/* num / den [Q30] for 0 <= num <= den, den > 0 (both int64, any common scale): den
 * shifted below 2^32 with num, then num times the reciprocal of den. */
static inline int32_t mekf_k_div_q30(int64_t num, int64_t den)
{
    if (den <= 0) {
        return 0;
    }
    const uint32_t hi = (uint32_t)((uint64_t)den >> 32);
    if (hi != 0u) {
        const unsigned sh = 32u - (unsigned)__builtin_clz(hi);
        num >>= sh;
        den >>= sh;
    }
    const mekf_recip_t r = mekf_k_recip((uint32_t)den);
    /* num / den [Q30] = num m >> (32 - sh); num <= den < 2^32, m <= 2^31: < 2^63 */
    const uint64_t q = ((uint64_t)num * (uint32_t)r.m) >> (32u - r.sh);
    return q > (uint64_t)MEKF_Q30 ? (int32_t)MEKF_Q30 : (int32_t)q;
}

/* acc + (a b + c d) [Q60]. */
static inline int64_t mekf_k_mac2(int64_t acc, int32_t a, int32_t b, int32_t c, int32_t d)
{
    return acc + ((int64_t)a * b + (int64_t)c * d);
}

/* A Q60 sum -> Q30, clipped (counted). */
static inline int32_t mekf_k_narrow(mekf_fixed_t *k, int64_t acc)
{
    return mekf_k_sat32(fx_rshift_round(acc, 30u), k);
}

/* sum_j r_j^2 of a row of S [Q60]. */
static inline int64_t mekf_k_row2(const int32_t r[MEKF_N])
{
    int64_t s2 = 0;
    for (uint32_t j = 0u; j < MEKF_N; j++) {
        s2 += (int64_t)r[j] * r[j];
    }
    return s2;
}

/* sqrt of a Q60 sum [Q30]. */
static inline int64_t mekf_k_sqrt(int64_t s2) { return (int64_t)fx_isqrt64((uint64_t)s2); }

/* A standard deviation [Q30 rad] in urad: * 1e6 / 2^30. */
static inline uint32_t mekf_k_urad(int64_t sd_q30)
{
    return (uint32_t)((sd_q30 * 1000000 + (MEKF_Q30 / 2)) >> 30);
}

/* A bias standard deviation [Q30, x T_B] in nrad/s: sd / T_B * 1e9 / 2^30. */
static inline uint32_t mekf_k_nrad_s(int64_t sd_q30)
{
    return (uint32_t)((sd_q30 * 1000000000 / MEKF_BIAS_SCALE_S + (MEKF_Q30 / 2)) >> 30);
}

static inline void mekf_k_bias_out(mekf_fixed_t *k)
{
    k->bias_rad_s.x = (int32_t)fx_rshift_round(k->bias_q36[0], 8u);
    k->bias_rad_s.y = (int32_t)fx_rshift_round(k->bias_q36[1], 8u);
    k->bias_rad_s.z = (int32_t)fx_rshift_round(k->bias_q36[2], 8u);
}

/* The bias [Q3.28] as the filter keeps it [Q36]. */
static inline void mekf_k_set_bias(mekf_fixed_t *k, const vec3_fx_t *bias_rad_s)
{
    k->bias_q36[0] = (int64_t)bias_rad_s->x * 256;
    k->bias_q36[1] = (int64_t)bias_rad_s->y * 256;
    k->bias_q36[2] = (int64_t)bias_rad_s->z * 256;
    mekf_k_bias_out(k);
}

/* The initial attitude sigma [urad] -> Q30 rad. */
static inline int32_t mekf_k_att0(const mekf_params_t *p)
{
    return (int32_t)(((int64_t)p->att0_sigma_urad * MEKF_Q30) / 1000000);
}

/* The initial bias sigma [nrad/s] x 256 s -> Q30 rad. */
static inline int32_t mekf_k_bias0(const mekf_params_t *p)
{
    return (int32_t)(((int64_t)p->bias0_sigma_nrad_s * MEKF_BIAS_SCALE_S * MEKF_Q30) / 1000000000);
}

/* The per-axis Cholesky factor (a, 0; c, d) of the process noise over t_us (adcs/mekf.h)
 * [Q30]: time [Q30 s] (<= 4 s + one step), sigmas [Q30], with st = sqrt(t) [Q30] and every
 * term a square of a Q30 value (so that no variance is ever rounded to Q30):
 *   Q11 = (sv st)^2 + (su t st)^2 / 3,  a = sqrt(Q11)
 *   Q12 = -su^2 T_B t^2 / 2 = -(su T_B t)^2 / (2 T_B),  c = Q12 / a
 *   Q22 = (su T_B st)^2,  d = sqrt(Q22 - c^2)                         [Q60 -> Q30] */
static inline void mekf_k_noise(const mekf_params_t *p, uint64_t t_us, int32_t *a_out,
                                int32_t *c_out, int32_t *d_out)
{
    const int64_t t = (int64_t)((t_us << 30) / 1000000u);
    const int64_t sv = ((int64_t)p->arw_nrad_sqrt_s * MEKF_Q30) / 1000000000;
    const int64_t sut = ((int64_t)p->rrw_prad_s_sqrt_s * MEKF_BIAS_SCALE_S * MEKF_Q30) / 1000000000000;
    const int64_t st = (int64_t)fx_isqrt64((uint64_t)t << 30);
    const int64_t sv_st = fx_rshift_round(sv * st, 30u);
    const int64_t sut_t = fx_rshift_round(sut * t, 30u);
    const int64_t su_t_st = fx_rshift_round(sut_t * st, 30u) / MEKF_BIAS_SCALE_S;
    const int64_t a = (int64_t)fx_isqrt64((uint64_t)(sv_st * sv_st + su_t_st * su_t_st / 3));
    const int64_t q12 = -(sut_t * sut_t) / (2 * MEKF_BIAS_SCALE_S);
    const int64_t c = a > 0 ? q12 / a : 0;
    const int64_t sut_st = fx_rshift_round(sut * st, 30u);
    const int64_t d2 = sut_st * sut_st - c * c;
    const int64_t d = d2 > 0 ? (int64_t)fx_isqrt64((uint64_t)d2) : 0;
    *a_out = (int32_t)a;
    *c_out = (int32_t)c;
    *d_out = (int32_t)d;
}

/* A row of [S | sqrt(Q)] whose sigma would pass 1: scaled back to 1 (covariance clipped,
 * counted). */
static inline void mekf_k_row_clip(mekf_fixed_t *k, int32_t row[2 * MEKF_N], uint32_t i, int64_t *s2)
{
    if (*s2 > MEKF_ONE_Q60) {
        const int64_t sd = (int64_t)fx_isqrt64((uint64_t)*s2);
        for (uint32_t j = i; j < 2u * MEKF_N; j++) {
            row[j] = (int32_t)(((int64_t)row[j] * MEKF_Q30) / sd);
        }
        k->c.cnt.saturations++;
        *s2 = MEKF_ONE_Q60;
    }
}

/* The Householder reflection of row i (|row| = sig > 0) applied to the rows below, row i
 * becoming (alpha, 0...): v = row - alpha e_i, |v|^2 = 2 sig (sig + |x0|), v^ = v / |v|
 * through one reciprocal; rows below: t = m_r . v^ [Q60], 2t [Q29], m_r -= 2 t v^. */
static inline void mekf_k_reflect(mekf_fixed_t *k, int32_t m[MEKF_N][2 * MEKF_N], uint32_t i,
                                  int64_t sig)
{
    const int64_t x0 = m[i][i];
    const int64_t alpha = x0 >= 0 ? -sig : sig;
    const int64_t ax0 = x0 >= 0 ? x0 : -x0;
    const uint64_t vv = (uint64_t)(2 * sig * (sig + ax0));
    const uint32_t vn = fx_isqrt64(vv);
    if (vn == 0u) {
        return;
    }
    const mekf_recip_t inv = mekf_k_recip(vn);
    int32_t vh[2 * MEKF_N];
    /* v_i = x0 - alpha may reach 2^31: halve it around the product */
    vh[i] = (int32_t)((((x0 - alpha) / 2) * inv.m) >> (31u - inv.sh));
    for (uint32_t j = i + 1u; j < 2u * MEKF_N; j++) {
        vh[j] = mekf_k_recip_apply(m[i][j], inv);
    }
    for (uint32_t r = i + 1u; r < MEKF_N; r++) {
        int64_t tr = 0;
        for (uint32_t j = i; j < 2u * MEKF_N; j++) {
            tr += (int64_t)m[r][j] * vh[j];
        }
        /* 2 t [Q29]: |t| <= |m_r| <= 1 */
        const int32_t t2 = (int32_t)fx_rshift_round(tr, 30u);
        for (uint32_t j = i; j < 2u * MEKF_N; j++) {
            m[r][j] = mekf_k_sat32((int64_t)m[r][j] - fx_rshift_round((int64_t)t2 * vh[j], 29u), k);
        }
    }
    m[i][i] = (int32_t)alpha;
    for (uint32_t j = i + 1u; j < 2u * MEKF_N; j++) {
        m[i][j] = 0;
    }
}

/* w^ = w_meas - b^ [Q3.28], saturated (*sat set). */
static inline vec3_fx_t mekf_k_rate(const mekf_fixed_t *k, const vec3_fx_t *w_meas, bool *sat)
{
    return (vec3_fx_t){fx_sub(w_meas->x, k->bias_rad_s.x, sat),
                       fx_sub(w_meas->y, k->bias_rad_s.y, sat),
                       fx_sub(w_meas->z, k->bias_rad_s.z, sat)};
}

/* Phi_11 = E - [th x] + [th x]^2 / 2 and Phi_12 = -dt/T_B (E - [th x]/2) [Q30] for th = w dt:
 * |th_i| < 1 (clipped, counted) so every entry is below 2. */
static inline void mekf_k_phi(mekf_fixed_t *k, const vec3_fx_t *w, uint32_t dt_us,
                              int32_t f11[3][3], int32_t f12[3][3])
{
    /* dt [Q32 s]; th = w dt [Q30 rad]: |w dt| <= 2 rad (fsw/num) so w [Q28] dt [Q32] < 2^62 */
    /* dt [Q32 s] = dt_us 2^32 / 10^6 = (dt_us 9223372036855) >> 31 (no 64-bit division) */
    const int64_t dt32 = (int64_t)(((uint64_t)dt_us * 9223372036855ull) >> 31);
    int64_t th[3] = {fx_rshift_round((int64_t)w->x * dt32, 30u), fx_rshift_round((int64_t)w->y * dt32, 30u),
                     fx_rshift_round((int64_t)w->z * dt32, 30u)};
    for (uint32_t i = 0u; i < 3u; i++) {
        if (th[i] >= MEKF_Q30 || th[i] <= -MEKF_Q30) {
            th[i] = th[i] > 0 ? MEKF_Q30 - 1 : -MEKF_Q30 + 1;
            k->c.cnt.saturations++;
        }
    }
    /* [th x] [Q30] */
    const int32_t x[3][3] = {{0, (int32_t)-th[2], (int32_t)th[1]},
                             {(int32_t)th[2], 0, (int32_t)-th[0]},
                             {(int32_t)-th[1], (int32_t)th[0], 0}};
    /* -dt / T_B [Q30] = -(dt [Q32] >> 10) */
    const int32_t cb = (int32_t)-fx_rshift_round(dt32, 10u);
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < 3u; j++) {
            const int64_t xx = (int64_t)x[i][0] * x[0][j] + (int64_t)x[i][1] * x[1][j] +
                               (int64_t)x[i][2] * x[2][j];
            const int32_t e = i == j ? (int32_t)MEKF_Q30 : 0;
            f11[i][j] = (int32_t)((int64_t)e - x[i][j] + fx_rshift_round(xx, 31u));
            f12[i][j] = (int32_t)fx_rshift_round((int64_t)cb * (e - x[i][j] / 2), 30u);
        }
    }
}

static inline int32_t mekf_k_abs(int32_t v) { return v < 0 ? -v : v; }

/* e1 = b x a made unit: |b x a|^2 = 1 - b_a^2 lies in [2/3, 1] (a: the axis least aligned
 * with b); false (degenerate geometry) below 1/2. */
static inline bool mekf_k_unit_e1(vec3_fx_t *e1)
{
    const int64_t n2 = (int64_t)e1->x * e1->x + (int64_t)e1->y * e1->y + (int64_t)e1->z * e1->z;
    const uint32_t n = fx_isqrt64((uint64_t)n2);
    if (n < (1u << 29)) {
        return false;
    }
    const mekf_recip_t rn = mekf_k_recip(n);
    e1->x = mekf_k_recip_apply(e1->x, rn);
    e1->y = mekf_k_recip_apply(e1->y, rn);
    e1->z = mekf_k_recip_apply(e1->z, rn);
    return true;
}

/* sigma [Q30 rad] = sigma_urad 2^30 / 10^6 = (sigma_urad 4611686018427) >> 32; r = sigma^2
 * [Q60]. */
static inline void mekf_k_meas_noise(uint32_t sigma_urad, int64_t *sig, int64_t *r)
{
    *sig = (int64_t)(((uint64_t)sigma_urad * 4611686018427ull) >> 32);
    *r = *sig * *sig;
}

#define MEKF_ETA_CLIP_Q16 ((int64_t)256 << 16)
#define MEKF_ETA_STATE_Q16 ((int64_t)518000) /* 7.9 */

/* One scalar Potter update for h = (u, 0) (see the header comment). s [Q30], dx [Q28 int64],
 * u [Q30], z [Q30], r [Q60], sig [Q30]. *eta [Q16]. Returns false if h P h^T carries no
 * information. */
static inline bool mekf_k_potter(int32_t s[MEKF_N][MEKF_N], int64_t dx[MEKF_N], const int32_t u[3],
                                 int32_t z, int64_t r, int64_t sig, int64_t *eta)
{
    int32_t phi[MEKF_N];
    int64_t rho2 = 0;
    for (uint32_t j = 0u; j < MEKF_N; j++) {
        const int64_t acc = (int64_t)s[0][j] * u[0] + (int64_t)s[1][j] * u[1] +
                            (int64_t)s[2][j] * u[2];
        phi[j] = (int32_t)fx_rshift_round(acc, 30u); /* |phi_j| <= sqrt(3) < 2: no clipping */
        rho2 += (int64_t)phi[j] * phi[j];
    }
    /* nu = z - u . dth [Q30] */
    const int64_t hx = fx_rshift_round((int64_t)u[0] * dx[0] + (int64_t)u[1] * dx[1] + (int64_t)u[2] * dx[2], 28u);
    const int64_t nu = (int64_t)z - hx;
    const int64_t a = rho2 + r;
    const int64_t sa = (int64_t)fx_isqrt64((uint64_t)a);
    /* eta = nu / sqrt(a) [Q16]: nu clipped to +-2 rad (an innovation beyond is gated anyway) */
    const int64_t nuc = nu > INT32_MAX ? INT32_MAX : (nu < -INT32_MAX ? -INT32_MAX : nu);
    int64_t e = 0;
    if (sa > 0) {
        const mekf_recip_t rs = mekf_k_recip((uint32_t)sa);
        /* nu [Q30] / sa [Q30] in Q16 = (nu m) >> (32 - sh) >> 14 */
        e = (nuc * rs.m) >> (46u - rs.sh);
    }
    e = e > MEKF_ETA_CLIP_Q16 ? MEKF_ETA_CLIP_Q16 : (e < -MEKF_ETA_CLIP_Q16 ? -MEKF_ETA_CLIP_Q16 : e);
    *eta = e;
    const int64_t rho = (int64_t)fx_isqrt64((uint64_t)rho2);
    if (rho < 16) {
        return false;
    }
    const mekf_recip_t inv = mekf_k_recip((uint32_t)rho);
    int32_t ph[MEKF_N], g[MEKF_N];
    for (uint32_t j = 0u; j < MEKF_N; j++) {
        ph[j] = mekf_k_recip_apply(phi[j], inv);
    }
    for (uint32_t i = 0u; i < MEKF_N; i++) {
        int64_t acc = 0;
        for (uint32_t j = 0u; j < MEKF_N; j++) {
            acc += (int64_t)s[i][j] * ph[j];
        }
        g[i] = (int32_t)fx_rshift_round(acc, 30u); /* |g_i| <= sigma_i <= 1 */
    }
    const int64_t es = e > MEKF_ETA_STATE_Q16 ? MEKF_ETA_STATE_Q16 : (e < -MEKF_ETA_STATE_Q16 ? -MEKF_ETA_STATE_Q16 : e);
    const int64_t ratio = mekf_k_div_q30(rho, sa);                  /* rho / sqrt(a) [Q30] */
    const int32_t kappa = (int32_t)fx_rshift_round(es * ratio, 18u);     /* [Q28], |.| < 8 */
    const int32_t beta = mekf_k_div_q30(rho2, a + sa * sig);        /* [Q30] */
    for (uint32_t i = 0u; i < MEKF_N; i++) {
        dx[i] += fx_rshift_round((int64_t)kappa * g[i], 30u);
        const int32_t bg = (int32_t)fx_rshift_round((int64_t)beta * g[i], 30u);
        for (uint32_t j = 0u; j < MEKF_N; j++) {
            /* the update only shrinks each row's norm: no clipping */
            s[i][j] -= (int32_t)fx_rshift_round((int64_t)bg * ph[j], 30u);
        }
    }
    return true;
}

/* NIS [Q16] = (eta1^2 + eta2^2) [Q32] >> 16 */
static inline uint32_t mekf_k_nis_q16(int64_t eta1, int64_t eta2)
{
    const uint64_t nis = (uint64_t)((eta1 * eta1 + eta2 * eta2) >> 16);
    return nis > UINT32_MAX ? UINT32_MAX : (uint32_t)nis;
}

/* The reset: dq = (1, dth / 2) (dth [Q28] / 2 -> Q30 is x 2), composed unnormalised with q,
 * then one renormalisation (|dq|^2 = 1 + |dth|^2/4); the bias correction db T_B [Q28] is db
 * [Q36]. */
static inline void mekf_k_reset(mekf_fixed_t *k, const int64_t dx[MEKF_N])
{
    bool sat = false;
    quat_fx_t dq = {(int32_t)MEKF_Q30, fx_sat32(dx[0] * 2, &sat), fx_sat32(dx[1] * 2, &sat),
                    fx_sat32(dx[2] * 2, &sat)};
    quat_fx_t q;
    (void)fx_quat_comp(&q, &dq, &k->q_bi);
    if (mekf_k_renorm_q(&q) == ADCS_OK) {
        k->q_bi = q;
    }
    for (uint32_t i = 0u; i < 3u; i++) {
        k->bias_q36[i] += dx[3u + i];
    }
    mekf_k_bias_out(k);
    if (sat) {
        k->c.cnt.saturations++;
    }
}

#endif /* ADCS_EST_MEKF_FIXED_H */
