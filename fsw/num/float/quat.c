/* Quaternions, single precision (quat.h). Conventions: fsw/README.md. */
#include "adcs/quat.h"

#include <math.h>

#include "internal.h"

adcs_status_t fl_quat_identity(quat_fl_t *r)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    const quat_fl_t e = {1.0f, 0.0f, 0.0f, 0.0f};
    *r = e;
    return ADCS_OK;
}

adcs_status_t fl_quat_mul(quat_fl_t *r, const quat_fl_t *a, const quat_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(a) || !fl_ok4(b)) {
        return ADCS_E_NAN;
    }
    /* eq. (3.12): (a0 b0 - <a, b>, a0 b + b0 a + a x b) */
    const quat_fl_t t = {
        a->q0 * b->q0 - a->q1 * b->q1 - a->q2 * b->q2 - a->q3 * b->q3,
        a->q0 * b->q1 + b->q0 * a->q1 + a->q2 * b->q3 - a->q3 * b->q2,
        a->q0 * b->q2 + b->q0 * a->q2 + a->q3 * b->q1 - a->q1 * b->q3,
        a->q0 * b->q3 + b->q0 * a->q3 + a->q1 * b->q2 - a->q2 * b->q1,
    };
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_quat_comp(quat_fl_t *q_si, const quat_fl_t *q_sr, const quat_fl_t *q_ri)
{
    /* A(q_si) = A(q_sr) A(q_ri), eq. (3.33), holds for q_si = q_ri q_sr (fsw/README.md). */
    return fl_quat_mul(q_si, q_ri, q_sr);
}

adcs_status_t fl_quat_conj(quat_fl_t *r, const quat_fl_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q)) {
        return ADCS_E_NAN;
    }
    /* eq. (3.14) */
    const quat_fl_t t = {q->q0, -q->q1, -q->q2, -q->q3};
    *r = t;
    return ADCS_OK;
}

static float norm2(const quat_fl_t *q)
{
    return q->q0 * q->q0 + q->q1 * q->q1 + q->q2 * q->q2 + q->q3 * q->q3;
}

adcs_status_t fl_quat_norm(float *r, const quat_fl_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q)) {
        return ADCS_E_NAN;
    }
    *r = sqrtf(norm2(q));
    return ADCS_OK;
}

/* Checks shared by the functions that need a non-zero quaternion. */
static adcs_status_t check_unit(const void *out, const quat_fl_t *q)
{
    if (out == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q)) {
        return ADCS_E_NAN;
    }
    if (!(norm2(q) >= FL_ZERO_NORM * FL_ZERO_NORM)) {
        return ADCS_E_ZERO_NORM;
    }
    return ADCS_OK;
}

adcs_status_t fl_quat_normalize(quat_fl_t *r, const quat_fl_t *q)
{
    const adcs_status_t st = check_unit(r, q);
    if (st != ADCS_OK) {
        return st;
    }
    const float k = 1.0f / sqrtf(norm2(q));
    const quat_fl_t t = {q->q0 * k, q->q1 * k, q->q2 * k, q->q3 * k};
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_quat_inv(quat_fl_t *r, const quat_fl_t *q)
{
    const adcs_status_t st = check_unit(r, q);
    if (st != ADCS_OK) {
        return st;
    }
    /* eq. (3.19): q^-1 = q* / |q|^2 */
    const float k = 1.0f / norm2(q);
    const quat_fl_t t = {q->q0 * k, -q->q1 * k, -q->q2 * k, -q->q3 * k};
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_quat_canonical(quat_fl_t *r, const quat_fl_t *q)
{
    if (r == 0 || q == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q)) {
        return ADCS_E_NAN;
    }
    const float s = (q->q0 < 0.0f) ? -1.0f : 1.0f;
    const quat_fl_t t = {s * q->q0, s * q->q1, s * q->q2, s * q->q3};
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_quat_to_mat(mat3_fl_t *m, const quat_fl_t *q)
{
    const adcs_status_t st = check_unit(m, q);
    if (st != ADCS_OK) {
        return st;
    }
    const float k = 1.0f / norm2(q);
    const float q0 = q->q0, q1 = q->q1, q2 = q->q2, q3 = q->q3;
    /* eq. (3.32): columns i_r, j_r, k_r; divided by |q|^2 */
    m->m[0][0] = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * k;
    m->m[1][0] = 2.0f * (q1 * q2 - q3 * q0) * k;
    m->m[2][0] = 2.0f * (q1 * q3 + q2 * q0) * k;
    m->m[0][1] = 2.0f * (q1 * q2 + q3 * q0) * k;
    m->m[1][1] = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * k;
    m->m[2][1] = 2.0f * (q2 * q3 - q1 * q0) * k;
    m->m[0][2] = 2.0f * (q1 * q3 - q2 * q0) * k;
    m->m[1][2] = 2.0f * (q2 * q3 + q1 * q0) * k;
    m->m[2][2] = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * k;
    return ADCS_OK;
}

adcs_status_t fl_quat_from_mat(quat_fl_t *q, const mat3_fl_t *m)
{
    if (q == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(m)) {
        return ADCS_E_NAN;
    }
    const float(*a)[3] = m->m;
    /* From (3.32): 4 q0^2 = 1 + tr, 4 q1^2 = 1 + a00 - a11 - a22, ...;
     * 4 q0 q1 = a12 - a21, 4 q0 q2 = a20 - a02, 4 q0 q3 = a01 - a10,
     * 4 q1 q2 = a01 + a10, 4 q1 q3 = a02 + a20, 4 q2 q3 = a12 + a21. */
    const float t[4] = {
        1.0f + a[0][0] + a[1][1] + a[2][2],
        1.0f + a[0][0] - a[1][1] - a[2][2],
        1.0f - a[0][0] + a[1][1] - a[2][2],
        1.0f - a[0][0] - a[1][1] + a[2][2],
    };
    int b = 0;
    for (int i = 1; i < 4; i++) {
        if (t[i] > t[b]) {
            b = i;
        }
    }
    const float h = 0.5f * sqrtf(t[b]); /* |q_b| */
    const float k = 0.25f / h;          /* 1 / (4 q_b) */
    quat_fl_t r;
    switch (b) {
    case 0:
        r.q0 = h;
        r.q1 = (a[1][2] - a[2][1]) * k;
        r.q2 = (a[2][0] - a[0][2]) * k;
        r.q3 = (a[0][1] - a[1][0]) * k;
        break;
    case 1:
        r.q0 = (a[1][2] - a[2][1]) * k;
        r.q1 = h;
        r.q2 = (a[0][1] + a[1][0]) * k;
        r.q3 = (a[0][2] + a[2][0]) * k;
        break;
    case 2:
        r.q0 = (a[2][0] - a[0][2]) * k;
        r.q1 = (a[0][1] + a[1][0]) * k;
        r.q2 = h;
        r.q3 = (a[1][2] + a[2][1]) * k;
        break;
    default:
        r.q0 = (a[0][1] - a[1][0]) * k;
        r.q1 = (a[0][2] + a[2][0]) * k;
        r.q2 = (a[1][2] + a[2][1]) * k;
        r.q3 = h;
        break;
    }
    adcs_status_t st = fl_quat_canonical(&r, &r);
    if (st == ADCS_OK) {
        st = fl_quat_normalize(&r, &r);
    }
    if (st == ADCS_OK) {
        *q = r;
    }
    return st;
}

adcs_status_t fl_quat_from_axis_angle(quat_fl_t *q, const vec3_fl_t *axis, float angle_rad)
{
    if (q == 0 || axis == 0) {
        return ADCS_E_NULL;
    }
    if (!isfinite(angle_rad)) {
        return ADCS_E_NAN;
    }
    vec3_fl_t e;
    const adcs_status_t st = fl_vec3_normalize(&e, axis);
    if (st != ADCS_OK) {
        return st;
    }
    /* eq. (3.26) */
    const float s = sinf(0.5f * angle_rad);
    q->q0 = cosf(0.5f * angle_rad);
    q->q1 = e.x * s;
    q->q2 = e.y * s;
    q->q3 = e.z * s;
    return ADCS_OK;
}

adcs_status_t fl_quat_to_axis_angle(vec3_fl_t *axis, float *angle_rad, const quat_fl_t *q)
{
    if (angle_rad == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = check_unit(axis, q);
    if (st != ADCS_OK) {
        return st;
    }
    quat_fl_t c;
    st = fl_quat_canonical(&c, q);
    if (st != ADCS_OK) {
        return st;
    }
    const float s = sqrtf(c.q1 * c.q1 + c.q2 * c.q2 + c.q3 * c.q3);
    /* inverse of (3.26): tan(phi/2) = |q| / q0, phi in [0, pi] for q0 >= 0 */
    const float phi = 2.0f * atan2f(s, c.q0);
    if (s > 0.0f) {
        const float k = 1.0f / s;
        axis->x = c.q1 * k;
        axis->y = c.q2 * k;
        axis->z = c.q3 * k;
    } else {
        axis->x = 1.0f;
        axis->y = 0.0f;
        axis->z = 0.0f;
    }
    *angle_rad = phi;
    return ADCS_OK;
}

adcs_status_t fl_quat_rotate(vec3_fl_t *v_s, const quat_fl_t *q_sr, const vec3_fl_t *v_r)
{
    adcs_status_t st = check_unit(v_s, q_sr);
    if (st != ADCS_OK) {
        return st;
    }
    if (v_r == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(v_r)) {
        return ADCS_E_NAN;
    }
    /* A(q) v = (q0^2 - |q|^2) v + 2 <q, v> q + 2 q0 (v x q), since S(q) v = v x q (4.9);
     * divided by |q|^2 like fl_quat_to_mat. */
    const float k = 1.0f / norm2(q_sr);
    const float q0 = q_sr->q0, x = q_sr->q1, y = q_sr->q2, z = q_sr->q3;
    const float a = q0 * q0 - (x * x + y * y + z * z);
    const float d = 2.0f * (x * v_r->x + y * v_r->y + z * v_r->z);
    const float b = 2.0f * q0;
    const vec3_fl_t t = {
        (a * v_r->x + d * x + b * (v_r->y * z - v_r->z * y)) * k,
        (a * v_r->y + d * y + b * (v_r->z * x - v_r->x * z)) * k,
        (a * v_r->z + d * z + b * (v_r->x * y - v_r->y * x)) * k,
    };
    *v_s = t;
    return ADCS_OK;
}
