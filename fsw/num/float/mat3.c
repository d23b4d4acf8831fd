/* 3x3 matrices, single precision (mat3.h). */
#include "adcs/mat3.h"

#include "internal.h"

adcs_status_t fl_mat3_identity(mat3_fl_t *r)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    const mat3_fl_t e = {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    *r = e;
    return ADCS_OK;
}

adcs_status_t fl_mat3_mul(mat3_fl_t *r, const mat3_fl_t *a, const mat3_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(a) || !fl_ok9(b)) {
        return ADCS_E_NAN;
    }
    mat3_fl_t t;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            t.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j];
        }
    }
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_mat3_transpose(mat3_fl_t *r, const mat3_fl_t *a)
{
    if (r == 0 || a == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(a)) {
        return ADCS_E_NAN;
    }
    mat3_fl_t t;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            t.m[i][j] = a->m[j][i];
        }
    }
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_mat3_mul_vec(vec3_fl_t *r, const mat3_fl_t *m, const vec3_fl_t *v)
{
    if (r == 0 || m == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(m) || !fl_ok3(v)) {
        return ADCS_E_NAN;
    }
    const vec3_fl_t t = {
        m->m[0][0] * v->x + m->m[0][1] * v->y + m->m[0][2] * v->z,
        m->m[1][0] * v->x + m->m[1][1] * v->y + m->m[1][2] * v->z,
        m->m[2][0] * v->x + m->m[2][1] * v->y + m->m[2][2] * v->z,
    };
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_mat3_tmul_vec(vec3_fl_t *r, const mat3_fl_t *m, const vec3_fl_t *v)
{
    if (r == 0 || m == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(m) || !fl_ok3(v)) {
        return ADCS_E_NAN;
    }
    const vec3_fl_t t = {
        m->m[0][0] * v->x + m->m[1][0] * v->y + m->m[2][0] * v->z,
        m->m[0][1] * v->x + m->m[1][1] * v->y + m->m[2][1] * v->z,
        m->m[0][2] * v->x + m->m[1][2] * v->y + m->m[2][2] * v->z,
    };
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_mat3_add_scaled(mat3_fl_t *r, const mat3_fl_t *a, const mat3_fl_t *b, float s)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(a) || !fl_ok9(b) || !isfinite(s)) {
        return ADCS_E_NAN;
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r->m[i][j] = a->m[i][j] + s * b->m[i][j];
        }
    }
    return ADCS_OK;
}

adcs_status_t fl_mat3_skew(mat3_fl_t *r, const vec3_fl_t *v)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(v)) {
        return ADCS_E_NAN;
    }
    /* eq. (4.9) */
    const mat3_fl_t t = {{{0.0f, v->z, -v->y}, {-v->z, 0.0f, v->x}, {v->y, -v->x, 0.0f}}};
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_mat3_det(float *r, const mat3_fl_t *m)
{
    if (r == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok9(m)) {
        return ADCS_E_NAN;
    }
    const float(*a)[3] = m->m;
    *r = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    return ADCS_OK;
}
