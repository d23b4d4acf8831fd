/*
 * Attitude kinematics and propagation, int32 fixed point (att.h): q Q1.30, W Q3.28 rad/s,
 * A Q1.30, dt integer microseconds. The increment d of a step is carried with more fractional
 * bits than q (block format Q(40 - s), see att.h) so that a constant rate does not accumulate
 * the rounding of the increment.
 */
#include "adcs/att.h"

#include "../math/fx_internal.h"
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

/* round(2^30 / n!) [Q1.30] */
#define INV_FACT(n) ((int64_t)((FX_ONE64(SF) + (n) / 2) / (n)))

/* sin(x)/x and (1 - cos x)/x^2 [Q1.30] for x^2 [Q1.30] <= 1: Taylor series in x^2 to x^10
 * (truncation below 1.6e-10 and 1.2e-11 at x = 1), Horner in Q30. */
static void sinc_cosc(int32_t *sinc, int32_t *cosc, int64_t x2)
{
    int64_t p = INV_FACT(39916800);
    p = INV_FACT(362880) - ((x2 * p) >> SF);
    p = INV_FACT(5040) - ((x2 * p) >> SF);
    p = INV_FACT(120) - ((x2 * p) >> SF);
    p = INV_FACT(6) - ((x2 * p) >> SF);
    p = FX_ONE64(SF) - fx_rshift_round(x2 * p, SF);
    *sinc = (int32_t)p;
    p = INV_FACT(479001600);
    p = INV_FACT(3628800) - ((x2 * p) >> SF);
    p = INV_FACT(40320) - ((x2 * p) >> SF);
    p = INV_FACT(720) - ((x2 * p) >> SF);
    p = INV_FACT(24) - ((x2 * p) >> SF);
    p = INV_FACT(2) - fx_rshift_round(x2 * p, SF);
    *cosc = (int32_t)p;
}

static int64_t abs64(int64_t v)
{
    return v < 0 ? -v : v;
}

/* q+ = T / |T| for the un-normalised step result T [Q60, int64] with one rounding per
 * component: when |T|^2 = 1 + e, |e| < 2^-10, the factor 1/|T| = 1 - k with
 * k = e/2 - 3 e^2/8 (series of (1 + e)^-1/2, truncation 5/16 |e|^3 < 3e-10) is applied to the
 * 64-bit T before it is rounded to Q1.30, so the scaling itself adds no rounding of its own: no
 * square root, no division. Otherwise (large first-order steps, saturation) T is rounded and
 * normalised by fx_quat_normalize. */
static adcs_status_t normalise_q60(quat_fx_t *r, const int64_t t[4])
{
    const int64_t lim = (int64_t)3 << (2 * QF - 1); /* |T_i| < 1.5 */
    bool sat = false;
    bool fast = true;
    uint64_t n2 = 0u; /* |T|^2 [Q60], from T rounded to Q30; below 9 * 2^60 */
    for (int i = 0; i < 4; i++) {
        if (abs64(t[i]) >= lim) {
            fast = false;
            break;
        }
        const int64_t c = fx_rshift_round(t[i], QF);
        n2 += (uint64_t)(c * c);
    }
    const uint64_t one = (uint64_t)1 << (2 * QF), band = (uint64_t)1 << (2 * QF - 10);
    if (!fast || n2 >= one + band || n2 <= one - band) {
        const quat_fx_t q = {fx_shr_sat(t[0], QF, &sat), fx_shr_sat(t[1], QF, &sat),
                             fx_shr_sat(t[2], QF, &sat), fx_shr_sat(t[3], QF, &sat)};
        const adcs_status_t st = fx_quat_normalize(r, &q);
        return (st == ADCS_OK) ? fx_status(sat) : st;
    }
    const int64_t e = (int64_t)(n2 - one);        /* [Q60], |e| < 2^50 */
    const int64_t e24 = fx_rshift_round(e, 2 * QF - EF); /* [Q24], |e24| < 2^14 */
    /* k = e/2 - 3 e^2/8 [Q40]: the 1/2 and the 1/8 folded into the shifts */
    const int64_t k40 =
        fx_rshift_round(e, 2 * QF - KF + 1) - fx_rshift_round(3 * e24 * e24, 2 * EF - KF + 3);
    int32_t *o[4] = {&r->q0, &r->q1, &r->q2, &r->q3};
    for (int i = 0; i < 4; i++) {
        /* T_i k: (T_i [Q30] * k [Q40]) [Q70] >> 10 -> Q60; |T_i k| < 2^61 */
        const int64_t tk = fx_rshift_round(fx_rshift_round(t[i], QF) * k40, QF + KF - 2 * QF);
        *o[i] = fx_shr_sat(t[i] - tk, QF, &sat);
    }
    return fx_status(sat);
}

static adcs_status_t prop(quat_fx_t *q_next, const quat_fx_t *q, const vec3_fx_t *w,
                          uint32_t dt_us, bool exact)
{
    if (q_next == 0 || q == 0 || w == 0) {
        return ADCS_E_NULL;
    }
    if (dt_us == 0u || dt_us > ATT_DT_MAX_US) {
        return ADCS_E_RANGE;
    }
    /* h_i [Q40] = W_i [Q28] dt_us 2^12 / (2 10^6) = W_i dt_us 2^11 / 10^6;
     * |W_i dt_us| < 2^31 2^20 = 2^51, times 2^11 < 2^62. */
    const int32_t wc[3] = {w->x, w->y, w->z};
    int64_t h[3];
    int64_t m = 0;
    for (int i = 0; i < 3; i++) {
        h[i] = fx_div_round64((int64_t)wc[i] * (int64_t)dt_us * FX_ONE64(HF - RF - 1), 1000000);
        m |= abs64(h[i]);
    }
    if (m > FX_ONE64(HF)) { /* a component above 1 rad: |W| dt > 2 rad */
        return ADCS_E_RANGE;
    }
    /* block shift: |h_i >> s| < 2^30, so |d| < 2^31 and each four-term sum of q d below is at
     * most |q| |d| < 2^62 (Cauchy-Schwarz, |q| < 2) */
    unsigned s = 0u;
    for (int i = 0; i < 16 && (m >> s) >= FX_ONE64(QF); i++) {
        s++;
    }
    const unsigned f = HF - s; /* d is Q(f), 29 <= f <= 40 */
    int32_t d[4];
    int64_t x2 = 0; /* |h|^2 [Q(2f)] */
    for (int i = 0; i < 3; i++) {
        d[i + 1] = (int32_t)fx_rshift_round(h[i], s);
        x2 += (int64_t)d[i + 1] * d[i + 1];
    }
    /* x^2 in Q30: 2f - 30 >= 28 */
    const int64_t x2_q30 = fx_rshift_round(x2, 2u * f - SF);
    if (x2_q30 > FX_ONE64(SF)) { /* |h| > 1 rad */
        return ADCS_E_RANGE;
    }
    d[0] = 0;
    if (exact) {
        /* exp((0, h)) - 1 = (cos x - 1, sin(x)/x h) = (-x^2 cosc, sinc h) */
        int32_t sinc, cosc;
        sinc_cosc(&sinc, &cosc, x2_q30);
        for (int i = 1; i < 4; i++) {
            d[i] = (int32_t)fx_rshift_round((int64_t)d[i] * sinc, SF);
        }
        const int64_t x2_f = fx_rshift_round(x2, f); /* Q(f), below 3 2^31 */
        d[0] = -(int32_t)fx_rshift_round(x2_f * cosc, SF);
    }
    /* q+ = q + q d (3.12): Q30 * Q(f) = Q(30 + f); each sum below 2^62 (see the block shift) */
    const int64_t q0 = q->q0, q1 = q->q1, q2 = q->q2, q3 = q->q3;
    const int64_t r[4] = {
        q0 * d[0] - q1 * d[1] - q2 * d[2] - q3 * d[3],
        q0 * d[1] + d[0] * q1 + q2 * d[3] - q3 * d[2],
        q0 * d[2] + d[0] * q2 + q3 * d[1] - q1 * d[3],
        q0 * d[3] + d[0] * q3 + q1 * d[2] - q2 * d[1],
    };
    /* T = q + q d in Q60 (f - 30 in [-1, 10]); |q d| <= |q| |d| <= 2 in Q60, below 2^61 */
    int64_t t[4];
    const int64_t qc[4] = {q0, q1, q2, q3};
    for (int i = 0; i < 4; i++) {
        const int64_t rd = (f >= QF) ? fx_rshift_round(r[i], f - QF)
                                     : r[i] * FX_ONE64(QF - f);
        t[i] = qc[i] * FX_ONE64(QF) + rd;
    }
    return normalise_q60(q_next, t);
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
