/* Quaternions, int32 fixed point, components Q1.30 (quat.h). Conventions: fsw/README.md. */
#include "adcs/quat.h"

#include "adcs/fxmath.h"
#include "internal.h"

#define QF FX_QUAT_FRAC

adcs_status_t fx_quat_identity(quat_fx_t *r)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    const quat_fx_t e = {FX_ONE(QF), 0, 0, 0};
    *r = e;
    return ADCS_OK;
}

/* p0 + p1 + p2 + p3 (Q2.60 products) >> 30 -> Q1.30, saturating. */
static int32_t sum4(int64_t p0, int64_t p1, int64_t p2, int64_t p3, bool *sat)
{
    int64_t acc = fx_add64_sat(p0, p1, sat);
    acc = fx_add64_sat(acc, p2, sat);
    acc = fx_add64_sat(acc, p3, sat);
    return fx_shr_sat(acc, QF, sat);
}

static int64_t m64(int32_t a, int32_t b)
{
    return (int64_t)a * b;
}

adcs_status_t fx_quat_mul(quat_fx_t *r, const quat_fx_t *a, const quat_fx_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    /* eq. (3.12) */
    const quat_fx_t t = {
        sum4(m64(a->q0, b->q0), -m64(a->q1, b->q1), -m64(a->q2, b->q2), -m64(a->q3, b->q3), &sat),
        sum4(m64(a->q0, b->q1), m64(b->q0, a->q1), m64(a->q2, b->q3), -m64(a->q3, b->q2), &sat),
        sum4(m64(a->q0, b->q2), m64(b->q0, a->q2), m64(a->q3, b->q1), -m64(a->q1, b->q3), &sat),
        sum4(m64(a->q0, b->q3), m64(b->q0, a->q3), m64(a->q1, b->q2), -m64(a->q2, b->q1), &sat),
    };
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_quat_comp(quat_fx_t *q_si, const quat_fx_t *q_sr, const quat_fx_t *q_ri)
{
    /* A(q_si) = A(q_sr) A(q_ri), eq. (3.33): q_si = q_ri q_sr (fsw/README.md). */
    return fx_quat_mul(q_si, q_ri, q_sr);
}

adcs_status_t fx_quat_conj(quat_fx_t *r, const quat_fx_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    /* eq. (3.14); -INT32_MIN saturates */
    const quat_fx_t t = {q->q0, fx_sat32(-(int64_t)q->q1, &sat), fx_sat32(-(int64_t)q->q2, &sat),
                         fx_sat32(-(int64_t)q->q3, &sat)};
    *r = t;
    return fx_status(sat);
}

/* |q|^2 [Q2.60] as uint64, saturating at UINT64_MAX (only reached by |q_i| = 2 for all i). */
static uint64_t norm2_q60(const quat_fx_t *q)
{
    const int32_t c[4] = {q->q0, q->q1, q->q2, q->q3};
    uint64_t s = 0u;
    for (int i = 0; i < 4; i++) {
        const uint64_t p = (uint64_t)m64(c[i], c[i]);
        s = (s > UINT64_MAX - p) ? UINT64_MAX : s + p;
    }
    return s;
}

adcs_status_t fx_quat_norm(int32_t *r, const quat_fx_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    const uint64_t s = norm2_q60(q);
    uint64_t n = fx_isqrt64(s);
    if (s - n * n > n) { /* round to nearest */
        n++;
    }
    bool sat = false;
    *r = fx_sat32((int64_t)n, &sat);
    return fx_status(sat);
}

adcs_status_t fx_quat_normalize(quat_fx_t *r, const quat_fx_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    int64_t w[4] = {q->q0, q->q1, q->q2, q->q3};
    int64_t m = 0;
    for (int i = 0; i < 4; i++) {
        m |= (w[i] < 0) ? -w[i] : w[i];
    }
    if (m == 0) {
        return ADCS_E_ZERO_NORM;
    }
    /* Scale to max |w_i| in [2^29, 2^31) (the sum of squares stays below 2^64), so the root has
     * at least 29 significant bits whatever |q| is. */
    for (int i = 0; i < 31 && m < ((int64_t)1 << 29); i++) {
        m <<= 1;
        for (int j = 0; j < 4; j++) {
            w[j] *= 2;
        }
    }
    uint64_t s = 0u;
    for (int j = 0; j < 4; j++) {
        const uint64_t p = (uint64_t)(w[j] * w[j]);
        s = (s > UINT64_MAX - p) ? UINT64_MAX : s + p;
    }
    uint64_t n = fx_isqrt64(s);
    if (s - n * n > n) {
        n++;
    }
    bool sat = false;
    quat_fx_t t;
    int32_t *o[4] = {&t.q0, &t.q1, &t.q2, &t.q3};
    for (int j = 0; j < 4; j++) {
        /* w_j / n in Q30; |w_j| <= 2^31, shifted 2^61 */
        *o[j] = fx_sat32(fx_div_round64(w[j] * FX_ONE(QF), (int64_t)n), &sat);
    }
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_quat_inv(quat_fx_t *r, const quat_fx_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    /* eq. (3.19): q* / |q|^2, |q|^2 in Q30 */
    const int64_t n2 = (int64_t)(norm2_q60(q) >> (QF + 1)) * 2;
    if (n2 == 0) {
        return ADCS_E_ZERO_NORM;
    }
    bool sat = false;
    const quat_fx_t t = {
        fx_sat32(fx_div_round64((int64_t)q->q0 * FX_ONE(QF), n2), &sat),
        fx_sat32(fx_div_round64(-(int64_t)q->q1 * FX_ONE(QF), n2), &sat),
        fx_sat32(fx_div_round64(-(int64_t)q->q2 * FX_ONE(QF), n2), &sat),
        fx_sat32(fx_div_round64(-(int64_t)q->q3 * FX_ONE(QF), n2), &sat),
    };
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_quat_canonical(quat_fx_t *r, const quat_fx_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    if (q->q0 >= 0) {
        *r = *q;
        return ADCS_OK;
    }
    bool sat = false;
    const quat_fx_t t = {fx_sat32(-(int64_t)q->q0, &sat), fx_sat32(-(int64_t)q->q1, &sat),
                         fx_sat32(-(int64_t)q->q2, &sat), fx_sat32(-(int64_t)q->q3, &sat)};
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_quat_to_mat(mat3_fx_t *m, const quat_fx_t *q)
{
    if (m == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const int32_t q0 = q->q0, q1 = q->q1, q2 = q->q2, q3 = q->q3;
    const int64_t s00 = m64(q0, q0), s11 = m64(q1, q1), s22 = m64(q2, q2), s33 = m64(q3, q3);
    /* eq. (3.32); the 2(..) terms: Q2.60 sums of two products, >> 29 -> Q1.30 */
    m->m[0][0] = sum4(s00, s11, -s22, -s33, &sat);
    m->m[1][1] = sum4(s00, -s11, s22, -s33, &sat);
    m->m[2][2] = sum4(s00, -s11, -s22, s33, &sat);
    m->m[1][0] = fx_shr_sat(fx_add64_sat(m64(q1, q2), -m64(q3, q0), &sat), QF - 1, &sat);
    m->m[2][0] = fx_shr_sat(fx_add64_sat(m64(q1, q3), m64(q2, q0), &sat), QF - 1, &sat);
    m->m[0][1] = fx_shr_sat(fx_add64_sat(m64(q1, q2), m64(q3, q0), &sat), QF - 1, &sat);
    m->m[2][1] = fx_shr_sat(fx_add64_sat(m64(q2, q3), -m64(q1, q0), &sat), QF - 1, &sat);
    m->m[0][2] = fx_shr_sat(fx_add64_sat(m64(q1, q3), -m64(q2, q0), &sat), QF - 1, &sat);
    m->m[1][2] = fx_shr_sat(fx_add64_sat(m64(q2, q3), m64(q1, q0), &sat), QF - 1, &sat);
    return fx_status(sat);
}

adcs_status_t fx_quat_from_mat(quat_fx_t *q, const mat3_fx_t *m)
{
    if (q == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    const int32_t(*a)[3] = m->m;
    const int64_t one = FX_ONE(FX_UNIT_FRAC);
    /* Shepperd, as fl_quat_from_mat: 4 q_i^2 in Q30 (int64, up to 4) */
    const int64_t t[4] = {
        one + a[0][0] + a[1][1] + a[2][2],
        one + a[0][0] - a[1][1] - a[2][2],
        one - a[0][0] + a[1][1] - a[2][2],
        one - a[0][0] - a[1][1] + a[2][2],
    };
    int b = 0;
    for (int i = 1; i < 4; i++) {
        if (t[i] > t[b]) {
            b = i;
        }
    }
    /* 2 |q_b| [Q30] = sqrt(4 q_b^2 [Q30] << 30); t <= 2^32 so the shifted value fits 2^62 */
    const int64_t two_qb = (int64_t)fx_isqrt64((uint64_t)t[b] << FX_UNIT_FRAC);
    const int64_t four_qb = 2 * two_qb;
    const int64_t d12 = (int64_t)a[1][2] - a[2][1], s12 = (int64_t)a[1][2] + a[2][1];
    const int64_t d20 = (int64_t)a[2][0] - a[0][2], s20 = (int64_t)a[2][0] + a[0][2];
    const int64_t d01 = (int64_t)a[0][1] - a[1][0], s01 = (int64_t)a[0][1] + a[1][0];
    int64_t p[4]; /* numerators 4 q_b q_j [Q30] */
    switch (b) {
    case 0:
        p[0] = 0; p[1] = d12; p[2] = d20; p[3] = d01;
        break;
    case 1:
        p[0] = d12; p[1] = 0; p[2] = s01; p[3] = s20;
        break;
    case 2:
        p[0] = d20; p[1] = s01; p[2] = 0; p[3] = s12;
        break;
    default:
        p[0] = d01; p[1] = s20; p[2] = s12; p[3] = 0;
        break;
    }
    bool sat = false;
    int32_t c[4];
    for (int j = 0; j < 4; j++) {
        /* q_j = (4 q_b q_j) / (4 q_b): Q30 * 2^30 / Q30 -> Q30; |p| <= 2^32 */
        c[j] = (j == b) ? fx_sat32(fx_rshift_round(two_qb, 1), &sat)
                        : fx_sat32(fx_div_round64(p[j] * FX_ONE(QF), four_qb), &sat);
    }
    quat_fx_t r = {c[0], c[1], c[2], c[3]};
    adcs_status_t st = fx_quat_canonical(&r, &r);
    if (st == ADCS_OK) {
        st = fx_quat_normalize(&r, &r);
    }
    if (st == ADCS_OK || st == ADCS_E_SATURATED) {
        *q = r;
    }
    return (st == ADCS_OK) ? fx_status(sat) : st;
}

adcs_status_t fx_quat_from_axis_angle(quat_fx_t *q, const vec3_fx_t *axis, int32_t angle_q28)
{
    if (q == 0 || axis == 0) {
        return ADCS_E_NULL;
    }
    vec3_fx_t e;
    adcs_status_t st = fx_vec3_normalize(&e, axis);
    if (st != ADCS_OK && st != ADCS_E_SATURATED) {
        return st;
    }
    int32_t s, c;
    const adcs_status_t sc = fx_sincos_half(&s, &c, angle_q28);
    if (sc != ADCS_OK) {
        return sc;
    }
    /* eq. (3.26) */
    bool sat = false;
    q->q0 = c;
    q->q1 = fx_mul(e.x, s, FX_UNIT_FRAC, &sat);
    q->q2 = fx_mul(e.y, s, FX_UNIT_FRAC, &sat);
    q->q3 = fx_mul(e.z, s, FX_UNIT_FRAC, &sat);
    return (st == ADCS_OK) ? fx_status(sat) : st;
}

adcs_status_t fx_quat_to_axis_angle(vec3_fx_t *axis, int32_t *angle_q28, const quat_fx_t *q)
{
    if (axis == 0 || angle_q28 == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    quat_fx_t c;
    bool sat = (fx_quat_canonical(&c, q) != ADCS_OK);
    if (c.q0 == 0 && c.q1 == 0 && c.q2 == 0 && c.q3 == 0) {
        return ADCS_E_ZERO_NORM;
    }
    const vec3_fx_t v = {c.q1, c.q2, c.q3};
    int32_t s;
    if (fx_vec3_norm(&s, &v) != ADCS_OK) {
        sat = true; /* |q_vec| clipped */
    }
    /* inverse of (3.26): phi/2 = atan2(|q|, q0) in [0, pi/2] */
    int32_t half;
    const adcs_status_t sa = fx_atan2(&half, s, c.q0);
    if (sa != ADCS_OK) {
        return sa;
    }
    *angle_q28 = 2 * half;
    if (s > 0) {
        if (fx_vec3_normalize(axis, &v) != ADCS_OK) {
            sat = true;
        }
    } else {
        const vec3_fx_t x = {FX_ONE(FX_UNIT_FRAC), 0, 0};
        *axis = x;
    }
    return fx_status(sat);
}

adcs_status_t fx_quat_rotate(vec3_fx_t *v_s, const quat_fx_t *q_sr, const vec3_fx_t *v_r)
{
    if (v_s == 0 || q_sr == 0 || v_r == 0) {
        return ADCS_E_NULL;
    }
    /* v_s = A(q_sr) v_r, A of eq. (3.32) */
    mat3_fx_t a;
    const adcs_status_t st = fx_quat_to_mat(&a, q_sr);
    const adcs_status_t st2 = fx_mat3_mul_vec(v_s, &a, v_r);
    return (st != ADCS_OK) ? st : st2;
}
