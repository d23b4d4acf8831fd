/*
 * Attitude kinematics and propagation, int32 fixed point (att.h): q Q1.30, W Q3.28 rad/s,
 * A Q1.30, dt integer microseconds. The increment d of a step is carried with more fractional
 * bits than q (block format Q(40 - s), see att.h) so that a constant rate does not accumulate
 * the rounding of the increment.
 */
#include "adcs/att.h"

#include "internal.h"
#include "adcs/fxmath.h"

#define QF FX_QUAT_FRAC
#define RF FX_RATE_FRAC
/* Fractional bits of the half rotation vector h = W dt / 2 before the block shift. */
#define HF 40
/* The series of sinc_cosc and x^2: unitless, Q1.30. */
#define SF FX_UNIT_FRAC
/* normalise_q60: e = |T|^2 - 1 also in Q24 (EF) for its square, the factor k in Q40 (KF). */
#define EF 24
#define KF 40

adcs_status_t fx_att_quat_deriv(quat_fx_t *qdot, const quat_fx_t *q_sr, const vec3_fx_t *w_sr)
{
    if (qdot == 0 || q_sr == 0 || w_sr == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const int64_t q0 = q_sr->q0, q1 = q_sr->q1, q2 = q_sr->q2, q3 = q_sr->q3;
    const int64_t wx = w_sr->x, wy = w_sr->y, wz = w_sr->z;
    /* eq. (4.27) = 1/2 q (0, W): Q1.30 * Q3.28 = Q58, the 1/2 and -> Q30: >> (28 + 1).
     * Products below 2^62; the three-term sums saturate in 64 bits. */
    const int64_t r0 = fx_add64_sat(fx_add64_sat(-(q1 * wx), -(q2 * wy), &sat), -(q3 * wz), &sat);
    const int64_t r1 = fx_add64_sat(fx_add64_sat(q0 * wx, q2 * wz, &sat), -(q3 * wy), &sat);
    const int64_t r2 = fx_add64_sat(fx_add64_sat(q0 * wy, q3 * wx, &sat), -(q1 * wz), &sat);
    const int64_t r3 = fx_add64_sat(fx_add64_sat(q0 * wz, q1 * wy, &sat), -(q2 * wx), &sat);
    const quat_fx_t t = {fx_shr_sat(r0, RF + 1, &sat), fx_shr_sat(r1, RF + 1, &sat),
                         fx_shr_sat(r2, RF + 1, &sat), fx_shr_sat(r3, RF + 1, &sat)};
    *qdot = t;
    return fx_status(sat);
}

adcs_status_t fx_att_mat_deriv(mat3_fx_t *adot, const mat3_fx_t *a_sr, const vec3_fx_t *w_sr)
{
    if (adot == 0 || a_sr == 0 || w_sr == 0) {
        return ADCS_E_NULL;
    }
    mat3_fx_t s;
    bool sat = (fx_mat3_skew(&s, w_sr) != ADCS_OK);
    /* eq. (4.17): A' = S(W) A; S [Q28] * A [Q30] = Q58, >> 28 -> Q30 */
    mat3_fx_t t;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            int64_t acc = (int64_t)s.m[i][0] * a_sr->m[0][j];
            acc = fx_add64_sat(acc, (int64_t)s.m[i][1] * a_sr->m[1][j], &sat);
            acc = fx_add64_sat(acc, (int64_t)s.m[i][2] * a_sr->m[2][j], &sat);
            t.m[i][j] = fx_shr_sat(acc, RF, &sat);
        }
    }
    *adot = t;
    return fx_status(sat);
}

/* Taylor coefficients of sin(x)/x = sum_j (-x^2)^j / (2j+1)! and (1 - cos x)/x^2 =
 * sum_j (-x^2)^j / (2j+2)!, j = 0..5 [Q1.30]: round(2^30 / n!). */
static const int32_t sinc_q30[6] = {1073741824, 178956971, 8947849, 213044, 2959, 27};
static const int32_t cosc_q30[6] = {536870912, 44739243, 1491308, 26631, 296, 2};
/* The series stop at the first term j = J whose successor x^(2J+2) / (2J+3)! is below 2^-33
 * (1.2e-10, a tenth of an LSB of Q1.30) for every x^2 below sinc_x2_max[J] [Q1.30]: x^2 below
 * 1.2e-4 (|W| dt < 0.022 rad, 12 deg/s at 10 Hz) needs two terms, the whole range
 * (x^2 <= 1) six, whose truncation is below 1.6e-10 (1/13!). The cosine's truncation
 * x^(2J+2) / (2J+4)! is smaller still. */
static const int32_t sinc_x2_max[5] = {0, 126909, 8989042, 86565165, 366718687};

/* sin(x)/x and (1 - cos x)/x^2 [Q1.30] for x^2 [Q1.30] <= 1, Horner in Q30 with as many terms
 * as x^2 needs (above). */
static void sinc_cosc(int32_t *sinc, int32_t *cosc, int32_t x2)
{
    int j = 0;
    while (j < 5 && x2 >= sinc_x2_max[j]) {
        j++;
    }
    int32_t ps = sinc_q30[j];
    int32_t pc = cosc_q30[j];
    while (j > 0) {
        j--;
        ps = sinc_q30[j] - (int32_t)((fx_smull(x2, ps) + ((int64_t)1 << 29)) >> 30);
        pc = cosc_q30[j] - (int32_t)((fx_smull(x2, pc) + ((int64_t)1 << 29)) >> 30);
    }
    *sinc = ps;
    *cosc = pc;
}

/* Leading zeros of a non-zero 64-bit value. */
static unsigned clz64(uint64_t v)
{
    const uint32_t hi = (uint32_t)(v >> 32);
    return (hi != 0u) ? (unsigned)__builtin_clz(hi) : 32u + (unsigned)__builtin_clz((uint32_t)v);
}

/* K = floor(dt_us 2^51 / 10^6) = floor(dt_us 2^45 / 15625) < 2^51 + 1, the step factor that
 * makes h [Q40] = W [Q28] dt_us 2^12 / (2 10^6) = W K / 2^40. With 2^45 = 2251799813 x 15625 +
 * 10707: K = 2251799813 dt_us + floor(10707 dt_us / 15625), the last division in two 32-bit
 * halves (10707 dt_us < 2^34). One multiply-add per component replaces three 64-bit divisions;
 * floor(K) costs below 2^-9 LSB of h. */
static uint64_t step_factor(uint32_t dt_us)
{
    const uint64_t x = (uint64_t)dt_us * 10707u;
    const uint32_t xh = (uint32_t)(x >> 16);
    const uint32_t qh = xh / 15625u;
    const uint32_t rl = ((xh - qh * 15625u) << 16) | (uint32_t)(x & 0xffffu);
    return (uint64_t)dt_us * 2251799813u + (((uint64_t)qh << 16) + rl / 15625u);
}

static int64_t abs64(int64_t v)
{
    return v < 0 ? -v : v;
}

/* round(v / 2^sh) for 1 <= sh <= 31 when the result fits 32 bits (no test of sh). */
static inline int32_t shr_round32_lt32(int64_t v, unsigned sh)
{
    const uint32_t lo = (uint32_t)v;
    const uint32_t lo_r = lo + (1u << (sh - 1u));
    const uint32_t hi = (uint32_t)(v >> 32) + (lo_r < lo); /* carry */
    return (int32_t)((lo_r >> sh) | (hi << (32u - sh)));
}

/* round(v / 2^sh) for 1 <= sh <= 62 when the result fits 32 bits, on the two 32-bit words (the
 * compiler's generic 64-bit variable shift tests sh >= 32 at run time on both, and its 64-bit
 * rounding constant 1 << (sh - 1) is another variable shift). */
static inline int32_t shr_round32(int64_t v, unsigned sh)
{
    const uint32_t lo = (uint32_t)v;
    int32_t hi = (int32_t)(v >> 32);
    if (sh < 32u) {
        const uint32_t lo_r = lo + (1u << (sh - 1u));
        hi += (lo_r < lo); /* carry */
        return (int32_t)((lo_r >> sh) | ((uint32_t)hi << (32u - sh)));
    }
    if (sh == 32u) {
        return hi + (int32_t)(lo >> 31);
    }
    /* the low word cannot carry the rounded quotient across a multiple of 2^(sh - 32) */
    return (hi + (int32_t)(1u << (sh - 33u))) >> (sh - 32u);
}

/* The rare path of prop: q + q d rounded to Q30 (saturated) and normalised by
 * fx_quat_normalize. */
static adcs_status_t slow_step(quat_fx_t *q_next, const quat_fx_t *q, const int32_t d[4],
                               unsigned f)
{
    const int32_t q0 = q->q0, q1 = q->q1, q2 = q->q2, q3 = q->q3;
    const int64_t r[4] = {
        fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, d[0]), q1, -d[1]), q2, -d[2]), q3, -d[3]),
        fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, d[1]), q1, d[0]), q2, d[3]), q3, -d[2]),
        fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, d[2]), q2, d[0]), q3, d[1]), q1, -d[3]),
        fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, d[3]), q3, d[0]), q1, d[2]), q2, -d[1]),
    };
    const int32_t qc[4] = {q0, q1, q2, q3};
    int32_t c[4];
    bool sat = false;
    for (int i = 0; i < 4; i++) {
        c[i] = fx_sat32((int64_t)qc[i] + fx_rshift_round(r[i], f), &sat);
    }
    const quat_fx_t t = {c[0], c[1], c[2], c[3]};
    const adcs_status_t st = fx_quat_normalize(q_next, &t);
    return (st == ADCS_OK) ? fx_status(sat) : st;
}

/*
 * One step q+ = normalise(q (1 + d)) with the increment d (exp(W dt/2) - 1, or (0, W dt/2) for
 * first order) in Q(f), 29 <= f <= 40, chosen per step so that |d_i| <= 2^30 (block format):
 *  - h = W dt / 2 from W [Q28] and the step factor K (step_factor: no division), as
 *    g_i = floor(W_i K / 2^31) [Q49], then d_i = round(g_i / 2^(49 - f));
 *  - exp: sin(x)/x and (1 - cos x)/x^2 from their Taylor series with as many terms as x^2
 *    needs (sinc_cosc, truncation below 2^-33);
 *  - the normalisation folded into the increment: q+ = q (1 + d) (1 - k) = q (1 + d'),
 *    d' = d - k (1 + d), with 1 - k = (1 + e)^-1/2 to second order and e = |q|^2 |1 + d|^2 - 1
 *    from the input q and d (no pass over the result, no square root, no division);
 *  - the product q d' (3.12) [Q(30 + f)], each component one chain of four multiply-
 *    accumulates (|q d'| <= |q| |d'| < 2^62, Cauchy-Schwarz), added to q with one rounding.
 * Steps above 1 rad (f < 31) and |e| >= 2^-10 (large first-order steps, q far from unit) take
 * the unnormalised update and fx_quat_normalize (slow_step).
 */
static adcs_status_t prop(quat_fx_t *q_next, const quat_fx_t *q, const vec3_fx_t *w,
                          uint32_t dt_us, bool exact)
{
    if (q_next == 0 || q == 0 || w == 0) {
        return ADCS_E_NULL;
    }
    if (dt_us == 0u || dt_us > ATT_DT_MAX_US) {
        return ADCS_E_RANGE;
    }
    /* g_i = floor(W_i K / 2^31) = h_i [Q49], K = K_hi 2^31 + K_lo: W K_hi < 2^51 and
     * (W K_lo) >> 31 < 2^31, so g is one multiply, one multiply-shift and one add */
    const uint64_t kstep = step_factor(dt_us);
    const int32_t k_hi = (int32_t)(uint32_t)(kstep >> 31);
    const int32_t k_lo = (int32_t)(uint32_t)(kstep & 0x7fffffffu);
    const int32_t wc[3] = {w->x, w->y, w->z};
    int64_t g[3];
    uint64_t m = 0u;
    for (int i = 0; i < 3; i++) {
        g[i] = fx_smull(wc[i], k_hi) + (fx_smull(wc[i], k_lo) >> 31);
        m |= (uint64_t)abs64(g[i]);
    }
    if (m > ((uint64_t)1 << (HF + 9))) { /* a component above 1 rad: |W| dt > 2 rad */
        return ADCS_E_RANGE;
    }
    /* block format: d = g / 2^sh [Q(f)], f = 49 - sh <= 40, |d_i| <= 2^30 */
    const unsigned bits = (m == 0u) ? 0u : 64u - clz64(m);
    const unsigned sh = (bits > 39u) ? bits - 30u : 9u;
    const unsigned f = HF + 9u - sh; /* 29 <= f <= 40 */
    int32_t d[4];
    for (int i = 0; i < 3; i++) {
        d[i + 1] = fx_reg32(shr_round32_lt32(g[i], sh));
    }
    /* |h|^2 [Q(2f)], below 3 2^60 < 2^(2f) for f >= 31; |h| <= 1 rad */
    const int64_t x2 = fx_smlal(fx_smlal(fx_smull(d[1], d[1]), d[2], d[2]), d[3], d[3]);
    if (f < 31u && x2 > ((int64_t)1 << (2u * f))) {
        return ADCS_E_RANGE;
    }
    d[0] = 0;
    if (exact) {
        /* exp((0, h)) - 1 = (cos x - 1, sin(x)/x h) = (-x^2 cosc, sinc h) */
        int32_t sinc, cosc;
        /* x^2 [Q(f)] < 2^31 for |h| <= 1 (x^2 <= 2^f |h|^2 and |h|^2 < 3 2^(60 - 2f)) */
        const int32_t x2_f = fx_reg32(shr_round32(x2, f));
        /* x^2 [Q30] <= 2^30 for the series (from Q(f): one rounding more, below 1 LSB) */
        const int32_t x2_q30 = (f > 30u) ? (int32_t)(((uint32_t)x2_f + (1u << (f - 31u))) >> (f - 30u))
                                         : x2_f << (30u - f);
        sinc_cosc(&sinc, &cosc, x2_q30);
        for (int i = 1; i < 4; i++) {
            d[i] = fx_reg32(shr_round32(fx_smull(d[i], sinc), 30u));
        }
        d[0] = fx_reg32(-shr_round32(fx_smull(x2_f, cosc), 30u));
    }
    /* Normalisation folded into the increment: |q (1 + d)| = |q| |1 + d| = sqrt(1 + e) with
     * e = (|q|^2 - 1) + (|1 + d|^2 - 1) (their product, below 2^-40, neglected), so
     * q+ = q (1 + d) (1 - k), k = e/2 - 3e^2/8 (series of (1 + e)^-1/2, truncation
     * 5/16 |e|^3 < 3e-10 for |e| < 2^-10), = q (1 + d') with d' = d - k (1 + d) in Q(f): one
     * product and one rounding per component, as for the unnormalised update. */
    const int32_t q0 = q->q0, q1 = q->q1, q2 = q->q2, q3 = q->q3;
    const int64_t eq = fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, q0), q1, q1), q2, q2), q3, q3) -
                       ((int64_t)1 << (2 * QF)); /* |q|^2 - 1 [Q60] */
    /* |1 + d|^2 - 1 = 2 d0 + |d|^2 [Q(f)]; |d|^2 [Q(2f)] < 4 2^60 */
    const int64_t dd = fx_smlal(fx_smlal(fx_smlal(fx_smull(d[0], d[0]), d[1], d[1]), d[2], d[2]),
                                d[3], d[3]);
    /* fast path: |q|^2 - 1 within 2^-10 and f >= 31 (|h| < 2^-1; then |d|^2 / 2^f < 2^31);
     * otherwise (a far from unit q, steps above 1 rad) the unnormalised update, then
     * fx_quat_normalize */
    if (f < 31u || abs64(eq) >= ((int64_t)1 << (2 * QF - 10))) {
        return slow_step(q_next, q, d, f);
    }
    const int64_t ef = (int64_t)shr_round32(eq, 60u - f) + 2 * (int64_t)d[0] +
                       (int64_t)shr_round32(dd, f); /* e [Q(f)] */
    if (ef >= ((int64_t)1 << (f - 10u)) || ef <= -((int64_t)1 << (f - 10u))) {
        return slow_step(q_next, q, d, f); /* |e| >= 2^-10: large first-order steps */
    }
    int32_t k = (int32_t)ef / 2; /* [Q(f)] */
    if (ef >= ((int64_t)1 << (f - 20u)) || ef <= -((int64_t)1 << (f - 20u))) {
        k -= shr_round32(3 * fx_smull((int32_t)ef, (int32_t)ef), f + 3u); /* 3 e^2 / 8 */
    }
    /* d' = d - k (1 + d): k d [Q(2f)] -> Q(f) */
    int32_t dn[4];
    dn[0] = d[0] - k - shr_round32(fx_smull(k, d[0]), f);
    for (int i = 1; i < 4; i++) {
        dn[i] = d[i] - shr_round32(fx_smull(k, d[i]), f);
    }
    /* q+ = q + q d' (3.12): Q30 x Q(f), each sum one multiply-accumulate chain; rounded once */
    const int32_t m1 = -dn[1], m2 = -dn[2], m3 = -dn[3];
    int32_t o[4];
    o[0] = q0 + shr_round32(fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, dn[0]), q1, m1), q2, m2), q3, m3), f);
    o[1] = q1 + shr_round32(fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, dn[1]), q1, dn[0]), q2, dn[3]), q3, m2), f);
    o[2] = q2 + shr_round32(fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, dn[2]), q2, dn[0]), q3, dn[1]), q1, m3), f);
    o[3] = q3 + shr_round32(fx_smlal(fx_smlal(fx_smlal(fx_smull(q0, dn[3]), q3, dn[0]), q1, dn[2]), q2, m1), f);
    q_next->q0 = o[0];
    q_next->q1 = o[1];
    q_next->q2 = o[2];
    q_next->q3 = o[3];
    return ADCS_OK;
}

adcs_status_t fx_att_prop_first_order(quat_fx_t *q_next, const quat_fx_t *q_sr,
                                      const vec3_fx_t *w_sr, uint32_t dt_us)
{
    return prop(q_next, q_sr, w_sr, dt_us, false);
}

adcs_status_t fx_att_prop_exp(quat_fx_t *q_next, const quat_fx_t *q_sr, const vec3_fx_t *w_sr,
                              uint32_t dt_us)
{
    return prop(q_next, q_sr, w_sr, dt_us, true);
}

adcs_status_t fx_att_rate_lvlh(vec3_fx_t *w_po, const vec3_fx_t *w_pi, const quat_fx_t *q_po,
                               int32_t w_o_q28)
{
    if (w_po == 0 || w_pi == 0 || q_po == 0) {
        return ADCS_E_NULL;
    }
    mat3_fx_t a;
    bool sat = (fx_quat_to_mat(&a, q_po) != ADCS_OK);
    /* eq. (4.28): W_po = W_pi + w_o j_o; w_o [Q28] * A [Q30] >> 30 -> Q28 */
    w_po->x = fx_add(w_pi->x, fx_mul(w_o_q28, a.m[0][1], FX_UNIT_FRAC, &sat), &sat);
    w_po->y = fx_add(w_pi->y, fx_mul(w_o_q28, a.m[1][1], FX_UNIT_FRAC, &sat), &sat);
    w_po->z = fx_add(w_pi->z, fx_mul(w_o_q28, a.m[2][1], FX_UNIT_FRAC, &sat), &sat);
    return fx_status(sat);
}
