/* Euler angles of the ZXY, 1-2-3 and 2-3-1 sequences, int32 fixed point (euler.h): angles
 * Q3.28, matrices and quaternions Q1.30. Same algorithm as ../float/euler.c. */
#include "adcs/euler.h"

#include "adcs/fxmath.h"
#include "internal.h"

/* The angles in rotation order, after the checks of a conversion from angles to out:
 * ADCS_E_NULL, ADCS_E_RANGE (unknown sequence). */
static adcs_status_t in_order(int32_t b[3], const void *out, const euler_fx_t *e, euler_seq_t seq)
{
    if (out == 0 || e == 0) {
        return ADCS_E_NULL;
    }
    if (!euler_seq_ok(seq)) {
        return ADCS_E_RANGE;
    }
    const int32_t a[3] = {e->a1, e->a2, e->a3};
    for (int n = 0; n < 3; n++) {
        b[n] = a[euler_seq_angle(seq, n)];
    }
    return ADCS_OK;
}

/* C_k(a) [Q1.30], eqs. (3.35)-(3.36); a [Q3.28]. */
static adcs_status_t elem(mat3_fx_t *r, int k, int32_t a)
{
    int32_t s, c;
    const adcs_status_t st = fx_sincos(&s, &c, a);
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const adcs_status_t si = fx_mat3_identity(r);
    r->m[i][i] = c;
    r->m[i][j] = s;
    r->m[j][i] = -s;
    r->m[j][j] = c;
    return adcs_status_keep(st, si);
}

adcs_status_t fx_euler_to_mat(mat3_fx_t *m, const euler_fx_t *e, euler_seq_t seq)
{
    int32_t b[3];
    const adcs_status_t sc = in_order(b, m, e, seq);
    if (sc != ADCS_OK) {
        return sc;
    }
    mat3_fx_t c1, c2, c3, t;
    adcs_status_t st = elem(&c1, euler_seq_axis(seq, 0), b[0]);
    st = adcs_status_keep(st, elem(&c2, euler_seq_axis(seq, 1), b[1]));
    st = adcs_status_keep(st, elem(&c3, euler_seq_axis(seq, 2), b[2]));
    st = adcs_status_keep(st, fx_mat3_mul(&t, &c2, &c1));
    return adcs_status_keep(st, fx_mat3_mul(m, &c3, &t)); /* eq. (3.34) */
}

adcs_status_t fx_euler_to_quat(quat_fx_t *q, const euler_fx_t *e, euler_seq_t seq)
{
    int32_t b[3];
    const adcs_status_t sc = in_order(b, q, e, seq);
    if (sc != ADCS_OK) {
        return sc;
    }
    /* q = q_first q_second q_third, as fl_euler_to_quat */
    quat_fx_t r = {FX_ONE(FX_QUAT_FRAC), 0, 0, 0};
    adcs_status_t st = ADCS_OK;
    for (int n = 0; n < 3 && st == ADCS_OK; n++) {
        int32_t s, c;
        st = fx_sincos_half(&s, &c, b[n]);
        if (st != ADCS_OK) {
            break;
        }
        const int k = euler_seq_axis(seq, n);
        const quat_fx_t p = {c, (k == 0) ? s : 0, (k == 1) ? s : 0, (k == 2) ? s : 0};
        st = fx_quat_mul(&r, &r, &p);
    }
    *q = r;
    return st;
}

/* round(sqrt(x^2 + y^2)) for Q30 x, y: Q30 */
static int64_t hyp(int32_t x, int32_t y)
{
    return (int64_t)fx_isqrt64((uint64_t)((int64_t)x * x) + (uint64_t)((int64_t)y * y));
}

/* x1 y1 - x2 y2 in Q60, saturating */
static int64_t cross2(int32_t x1, int32_t y1, int32_t x2, int32_t y2)
{
    bool sat = false;
    return fx_add64_sat((int64_t)x1 * y1, -((int64_t)x2 * y2), &sat);
}

adcs_status_t fx_euler_from_mat(euler_fx_t *e, const mat3_fx_t *m, euler_seq_t seq)
{
    if (e == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    if (!euler_seq_ok(seq)) {
        return ADCS_E_RANGE;
    }
    const int32_t(*a)[3] = m->m;
    adcs_status_t st = ADCS_OK;
    adcs_status_t at = ADCS_OK; /* the atan2 calls (ADCS_E_NULL only, on locals) */
    int32_t first, mid, last;
    /* See euler_float.c for the derivation of each line. */
    if (seq == EULER_SEQ_ZXY) {
        const int64_t h = hyp(a[1][0], a[1][1]);
        at = adcs_status_keep(at, fx_atan2(&mid, a[1][2], h));
        if (h < FX_EULER_SINGULAR) {
            first = 0;
            at = adcs_status_keep(at, fx_atan2(&last, a[2][0], a[0][0]));
            st = ADCS_E_SINGULAR;
        } else {
            at = adcs_status_keep(at, fx_atan2(&first, -(int64_t)a[1][0], a[1][1]));
            at = adcs_status_keep(at, fx_atan2(&last, cross2(a[2][0], a[1][1], a[2][1], a[1][0]),
                           cross2(a[0][0], a[1][1], a[0][1], a[1][0])));
        }
        e->a1 = first; e->a2 = mid; e->a3 = last;
    } else if (seq == EULER_SEQ_123) {
        const int64_t h = hyp(a[0][0], a[0][1]);
        at = adcs_status_keep(at, fx_atan2(&mid, -(int64_t)a[0][2], h));
        if (h < FX_EULER_SINGULAR) {
            first = 0;
            at = adcs_status_keep(at, fx_atan2(&last, -(int64_t)a[2][1], a[1][1]));
            st = ADCS_E_SINGULAR;
        } else {
            at = adcs_status_keep(at, fx_atan2(&first, a[0][1], a[0][0]));
            at = adcs_status_keep(at, fx_atan2(&last, -cross2(a[2][1], a[0][0], a[2][0], a[0][1]),
                           cross2(a[1][1], a[0][0], a[1][0], a[0][1])));
        }
        e->a1 = last; e->a2 = mid; e->a3 = first;
    } else {
        const int64_t h = hyp(a[0][0], a[0][2]);
        at = adcs_status_keep(at, fx_atan2(&mid, a[0][1], h));
        if (h < FX_EULER_SINGULAR) {
            first = 0;
            at = adcs_status_keep(at, fx_atan2(&last, a[1][2], a[2][2]));
            st = ADCS_E_SINGULAR;
        } else {
            at = adcs_status_keep(at, fx_atan2(&first, -(int64_t)a[0][2], a[0][0]));
            at = adcs_status_keep(at, fx_atan2(&last, cross2(a[1][2], a[0][0], a[1][0], a[0][2]),
                           cross2(a[2][2], a[0][0], a[2][0], a[0][2])));
        }
        e->a1 = last; e->a2 = first; e->a3 = mid;
    }
    return adcs_status_keep(at, st);
}

adcs_status_t fx_euler_from_quat(euler_fx_t *e, const quat_fx_t *q, euler_seq_t seq)
{
    if (e == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    mat3_fx_t m;
    const adcs_status_t st = fx_quat_to_mat(&m, q);
    const adcs_status_t st2 = fx_euler_from_mat(e, &m, seq);
    return (st2 != ADCS_OK) ? st2 : st;
}
