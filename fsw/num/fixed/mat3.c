/* 3x3 matrices, int32 fixed point; rotation matrices Q1.30 (mat3.h). */
#include "adcs/mat3.h"

#include "internal.h"

adcs_status_t fx_mat3_identity(mat3_fx_t *r)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    const int32_t one = FX_ONE(FX_UNIT_FRAC);
    const mat3_fx_t e = {{{one, 0, 0}, {0, one, 0}, {0, 0, one}}};
    *r = e;
    return ADCS_OK;
}

/* a0 b0 + a1 b1 + a2 b2 >> shift, 64-bit saturating sum. */
static int32_t dot3(int32_t a0, int32_t b0, int32_t a1, int32_t b1, int32_t a2, int32_t b2,
                    unsigned shift, bool *sat)
{
    int64_t acc = (int64_t)a0 * b0;
    acc = fx_add64_sat(acc, (int64_t)a1 * b1, sat);
    acc = fx_add64_sat(acc, (int64_t)a2 * b2, sat);
    return fx_shr_sat(acc, shift, sat);
}

adcs_status_t fx_mat3_mul(mat3_fx_t *r, const mat3_fx_t *a, const mat3_fx_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    mat3_fx_t t;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            /* Q1.30 * Q1.30 -> Q2.60, >> 30 -> Q1.30 */
            t.m[i][j] = dot3(a->m[i][0], b->m[0][j], a->m[i][1], b->m[1][j], a->m[i][2],
                             b->m[2][j], FX_UNIT_FRAC, &sat);
        }
    }
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_mat3_transpose(mat3_fx_t *r, const mat3_fx_t *a)
{
    if (r == 0 || a == 0) {
        return ADCS_E_NULL;
    }
    mat3_fx_t t;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            t.m[i][j] = a->m[j][i];
        }
    }
    *r = t;
    return ADCS_OK;
}

adcs_status_t fx_mat3_mul_vec(vec3_fx_t *r, const mat3_fx_t *m, const vec3_fx_t *v)
{
    if (r == 0 || m == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const unsigned s = FX_UNIT_FRAC; /* Q1.30 * Qf -> Q(30 + f), >> 30 -> Qf */
    const vec3_fx_t t = {
        dot3(m->m[0][0], v->x, m->m[0][1], v->y, m->m[0][2], v->z, s, &sat),
        dot3(m->m[1][0], v->x, m->m[1][1], v->y, m->m[1][2], v->z, s, &sat),
        dot3(m->m[2][0], v->x, m->m[2][1], v->y, m->m[2][2], v->z, s, &sat),
    };
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_mat3_tmul_vec(vec3_fx_t *r, const mat3_fx_t *m, const vec3_fx_t *v)
{
    if (r == 0 || m == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const unsigned s = FX_UNIT_FRAC;
    const vec3_fx_t t = {
        dot3(m->m[0][0], v->x, m->m[1][0], v->y, m->m[2][0], v->z, s, &sat),
        dot3(m->m[0][1], v->x, m->m[1][1], v->y, m->m[2][1], v->z, s, &sat),
        dot3(m->m[0][2], v->x, m->m[1][2], v->y, m->m[2][2], v->z, s, &sat),
    };
    *r = t;
    return fx_status(sat);
}

adcs_status_t fx_mat3_add_scaled(mat3_fx_t *r, const mat3_fx_t *a, const mat3_fx_t *b,
                                 int32_t s, unsigned s_frac)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (s_frac > 62u) {
        return ADCS_E_RANGE;
    }
    bool sat = false;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r->m[i][j] = fx_add(a->m[i][j], fx_mul(b->m[i][j], s, s_frac, &sat), &sat);
        }
    }
    return fx_status(sat);
}

adcs_status_t fx_mat3_skew(mat3_fx_t *r, const vec3_fx_t *v)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    /* eq. (4.9); -INT32_MIN saturates */
    const int32_t nx = fx_sat32(-(int64_t)v->x, &sat);
    const int32_t ny = fx_sat32(-(int64_t)v->y, &sat);
    const int32_t nz = fx_sat32(-(int64_t)v->z, &sat);
    const mat3_fx_t t = {{{0, v->z, ny}, {nz, 0, v->x}, {v->y, nx, 0}}};
    *r = t;
    return fx_status(sat);
}

/* (a b - c d) >> 30, a 2x2 minor of Q1.30 entries in Q1.30, 64-bit saturating */
static int32_t minor2(int32_t a, int32_t b, int32_t c, int32_t d, bool *sat)
{
    return fx_shr_sat(fx_add64_sat((int64_t)a * b, -((int64_t)c * d), sat), FX_UNIT_FRAC, sat);
}

adcs_status_t fx_mat3_det(int32_t *r, const mat3_fx_t *m)
{
    if (r == 0 || m == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    const int32_t(*a)[3] = m->m;
    /* cofactors in Q1.30 (for a rotation matrix each equals an entry, |c| <= 1) */
    const int32_t c0 = minor2(a[1][1], a[2][2], a[1][2], a[2][1], &sat);
    const int32_t c1 = minor2(a[1][0], a[2][2], a[1][2], a[2][0], &sat);
    const int32_t c2 = minor2(a[1][0], a[2][1], a[1][1], a[2][0], &sat);
    *r = dot3(a[0][0], c0, a[0][1], fx_sat32(-(int64_t)c1, &sat), a[0][2], c2, FX_UNIT_FRAC, &sat);
    return fx_status(sat);
}
