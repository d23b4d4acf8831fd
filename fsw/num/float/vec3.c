/* 3-vectors, single precision (vec3.h). */
#include "adcs/vec3.h"

#include <math.h>

#include "internal.h"

adcs_status_t fl_vec3_set(vec3_fl_t *r, float x, float y, float z)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
        return ADCS_E_NAN;
    }
    r->x = x;
    r->y = y;
    r->z = z;
    return ADCS_OK;
}

adcs_status_t fl_vec3_add(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(a) || !fl_ok3(b)) {
        return ADCS_E_NAN;
    }
    r->x = a->x + b->x;
    r->y = a->y + b->y;
    r->z = a->z + b->z;
    return ADCS_OK;
}

adcs_status_t fl_vec3_sub(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(a) || !fl_ok3(b)) {
        return ADCS_E_NAN;
    }
    r->x = a->x - b->x;
    r->y = a->y - b->y;
    r->z = a->z - b->z;
    return ADCS_OK;
}

adcs_status_t fl_vec3_scale(vec3_fl_t *r, const vec3_fl_t *v, float s)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(v) || !isfinite(s)) {
        return ADCS_E_NAN;
    }
    r->x = s * v->x;
    r->y = s * v->y;
    r->z = s * v->z;
    return ADCS_OK;
}

adcs_status_t fl_vec3_dot(float *r, const vec3_fl_t *a, const vec3_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(a) || !fl_ok3(b)) {
        return ADCS_E_NAN;
    }
    *r = a->x * b->x + a->y * b->y + a->z * b->z;
    return ADCS_OK;
}

adcs_status_t fl_vec3_cross(vec3_fl_t *r, const vec3_fl_t *a, const vec3_fl_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(a) || !fl_ok3(b)) {
        return ADCS_E_NAN;
    }
    const vec3_fl_t t = {
        a->y * b->z - a->z * b->y,
        a->z * b->x - a->x * b->z,
        a->x * b->y - a->y * b->x,
    };
    *r = t;
    return ADCS_OK;
}

adcs_status_t fl_vec3_norm(float *r, const vec3_fl_t *v)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(v)) {
        return ADCS_E_NAN;
    }
    *r = sqrtf(v->x * v->x + v->y * v->y + v->z * v->z);
    return ADCS_OK;
}

adcs_status_t fl_vec3_normalize(vec3_fl_t *r, const vec3_fl_t *v)
{
    float n;
    const adcs_status_t st = fl_vec3_norm(&n, v);
    if (st != ADCS_OK) {
        return st;
    }
    if (r == 0) {
        return ADCS_E_NULL;
    }
    if (!(n >= FL_ZERO_NORM)) {
        return ADCS_E_ZERO_NORM;
    }
    const float k = 1.0f / n;
    r->x = v->x * k;
    r->y = v->y * k;
    r->z = v->z * k;
    return ADCS_OK;
}
