/* Euler angles of the ZXY, 1-2-3 and 2-3-1 sequences, single precision (euler.h). */
#include "adcs/euler.h"

#include <math.h>

#include "internal.h"

/* The angles in rotation order, after the checks of a conversion from angles to out:
 * ADCS_E_NULL, ADCS_E_RANGE (unknown sequence), ADCS_E_NAN. */
static adcs_status_t in_order(float b[3], const void *out, const euler_fl_t *e, euler_seq_t seq)
{
    if (out == 0 || e == 0) {
        return ADCS_E_NULL;
    }
    if (!euler_seq_ok(seq)) {
        return ADCS_E_RANGE;
    }
    if (!isfinite(e->a1) || !isfinite(e->a2) || !isfinite(e->a3)) {
        return ADCS_E_NAN;
    }
    const float a[3] = {e->a1, e->a2, e->a3};
    for (int n = 0; n < 3; n++) {
        b[n] = a[euler_seq_angle(seq, n)];
    }
    return ADCS_OK;
}

/* C_k(a): frame rotation about axis k, eqs. (3.35)-(3.36). */
static adcs_status_t elem(mat3_fl_t *r, int k, float a)
{
    const float c = cosf(a), s = sinf(a);
    const int i = (k + 1) % 3, j = (k + 2) % 3; /* (k, i, j) cyclic */
    const adcs_status_t st = fl_mat3_identity(r);
    r->m[i][i] = c;
    r->m[i][j] = s;
    r->m[j][i] = -s;
    r->m[j][j] = c;
    return st;
}

adcs_status_t fl_euler_to_mat(mat3_fl_t *m, const euler_fl_t *e, euler_seq_t seq)
{
    float b[3];
    const adcs_status_t sc = in_order(b, m, e, seq);
    if (sc != ADCS_OK) {
        return sc;
    }
    mat3_fl_t c1, c2, c3, t;
    adcs_status_t st = elem(&c1, euler_seq_axis(seq, 0), b[0]);
    st = adcs_status_keep(st, elem(&c2, euler_seq_axis(seq, 1), b[1]));
    st = adcs_status_keep(st, elem(&c3, euler_seq_axis(seq, 2), b[2]));
    st = adcs_status_keep(st, fl_mat3_mul(&t, &c2, &c1));
    return adcs_status_keep(st, fl_mat3_mul(m, &c3, &t)); /* C_third C_second C_first, (3.34) */
}

adcs_status_t fl_euler_to_quat(quat_fl_t *q, const euler_fl_t *e, euler_seq_t seq)
{
    float b[3];
    const adcs_status_t sc = in_order(b, q, e, seq);
    if (sc != ADCS_OK) {
        return sc;
    }
    /* q = q_first q_second q_third (3.12): A(q) = A(q_third) A(q_second) A(q_first), each
     * q_k(a) = (cos a/2, sin a/2 e_k) of (3.26) with A(q_k(a)) = C_k(a). */
    quat_fl_t r = {1.0f, 0.0f, 0.0f, 0.0f};
    for (int n = 0; n < 3; n++) {
        quat_fl_t p = {cosf(0.5f * b[n]), 0.0f, 0.0f, 0.0f};
        const float s = sinf(0.5f * b[n]);
        const int k = euler_seq_axis(seq, n);
        p.q1 = (k == 0) ? s : 0.0f;
        p.q2 = (k == 1) ? s : 0.0f;
        p.q3 = (k == 2) ? s : 0.0f;
        const adcs_status_t st = fl_quat_mul(&r, &r, &p);
        if (st != ADCS_OK) {
            return st;
        }
    }
    *q = r;
    return ADCS_OK;
}

adcs_status_t fl_euler_from_mat(euler_fl_t *e, const mat3_fl_t *m, euler_seq_t seq)
{
    if (e == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    if (!euler_seq_ok(seq)) {
        return ADCS_E_RANGE;
    }
    if (!fl_ok9(m)) {
        return ADCS_E_NAN;
    }
    const float(*a)[3] = m->m;
    /* Row "third axis" of A holds the first two angles, its entry on the first axis' column the
     * middle sine. The last angle comes from A with the first rotation removed, A C_first^T,
     * whose cosine and sine are taken unnormalised from that row (atan2 ignores the scale). */
    adcs_status_t st = ADCS_OK;
    float first, mid, last;
    if (seq == EULER_SEQ_ZXY) {
        /* (3.37): a21 = -ct sphi, a22 = ct cphi, a23 = st; a11 a22 - a12 a21 ~ cpsi,
         * a31 a22 - a32 a21 ~ spsi */
        const float h = hypotf(a[1][0], a[1][1]);
        mid = atan2f(a[1][2], h);
        if (h < FL_EULER_SINGULAR) {
            first = 0.0f;
            last = atan2f(a[2][0], a[0][0]);
            st = ADCS_E_SINGULAR;
        } else {
            first = atan2f(-a[1][0], a[1][1]);
            last = atan2f(a[2][0] * a[1][1] - a[2][1] * a[1][0],
                          a[0][0] * a[1][1] - a[0][1] * a[1][0]);
        }
        e->a1 = first; e->a2 = mid; e->a3 = last;
    } else if (seq == EULER_SEQ_123) {
        /* (before 6.150): c11 = c2 c3, c12 = c2 s3, c13 = -s2; then theta1 from column 2 of
         * C C_3^T = C_1 C_2: (0, c1, -s1) */
        const float h = hypotf(a[0][0], a[0][1]);
        mid = atan2f(-a[0][2], h);
        if (h < FL_EULER_SINGULAR) {
            first = 0.0f;
            last = atan2f(-a[2][1], a[1][1]);
            st = ADCS_E_SINGULAR;
        } else {
            first = atan2f(a[0][1], a[0][0]);
            last = atan2f(-(a[2][1] * a[0][0] - a[2][0] * a[0][1]),
                          a[1][1] * a[0][0] - a[1][0] * a[0][1]);
        }
        e->a1 = last; e->a2 = mid; e->a3 = first;
    } else {
        /* problem 6.10(a): c11 = c2 c3, c12 = s3, c13 = -s2 c3; then theta1 from column 3 of
         * C C_2^T = C_1 C_3: (0, s1, c1) */
        const float h = hypotf(a[0][0], a[0][2]);
        mid = atan2f(a[0][1], h);
        if (h < FL_EULER_SINGULAR) {
            first = 0.0f;
            last = atan2f(a[1][2], a[2][2]);
            st = ADCS_E_SINGULAR;
        } else {
            first = atan2f(-a[0][2], a[0][0]);
            last = atan2f(a[1][2] * a[0][0] - a[1][0] * a[0][2],
                          a[2][2] * a[0][0] - a[2][0] * a[0][2]);
        }
        e->a1 = last; e->a2 = first; e->a3 = mid;
    }
    return st;
}

adcs_status_t fl_euler_from_quat(euler_fl_t *e, const quat_fl_t *q, euler_seq_t seq)
{
    if (e == 0) {
        return ADCS_E_NULL;
    }
    mat3_fl_t m;
    const adcs_status_t st = fl_quat_to_mat(&m, q);
    if (st != ADCS_OK) {
        return st;
    }
    return fl_euler_from_mat(e, &m, seq);
}
