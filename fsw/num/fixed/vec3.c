/* 3-vectors, int32 fixed point (vec3.h). */
#include "adcs/vec3.h"

#include "adcs/fxmath.h"
#include "internal.h"

adcs_status_t fx_vec3_set(vec3_fx_t *r, int32_t x, int32_t y, int32_t z)
{
    if (r == 0) {
        return ADCS_E_NULL;
    }
    r->x = x;
    r->y = y;
    r->z = z;
    return ADCS_OK;
}

adcs_status_t fx_vec3_add(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    r->x = fx_add(a->x, b->x, &sat);
    r->y = fx_add(a->y, b->y, &sat);
    r->z = fx_add(a->z, b->z, &sat);
    return fx_status(sat);
}

adcs_status_t fx_vec3_sub(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    bool sat = false;
    r->x = fx_sub(a->x, b->x, &sat);
    r->y = fx_sub(a->y, b->y, &sat);
    r->z = fx_sub(a->z, b->z, &sat);
    return fx_status(sat);
}

adcs_status_t fx_vec3_scale(vec3_fx_t *r, const vec3_fx_t *v, int32_t s, unsigned s_frac)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (s_frac > 62u) {
        return ADCS_E_RANGE;
    }
    bool sat = false;
    r->x = fx_mul(v->x, s, s_frac, &sat);
    r->y = fx_mul(v->y, s, s_frac, &sat);
    r->z = fx_mul(v->z, s, s_frac, &sat);
    return fx_status(sat);
}

adcs_status_t fx_vec3_dot(int32_t *r, const vec3_fx_t *a, const vec3_fx_t *b, unsigned shift)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (shift > 62u) {
        return ADCS_E_RANGE;
    }
    bool sat = false;
    int64_t acc = (int64_t)a->x * b->x;
    acc = fx_add64_sat(acc, (int64_t)a->y * b->y, &sat);
    acc = fx_add64_sat(acc, (int64_t)a->z * b->z, &sat);
    *r = fx_shr_sat(acc, shift, &sat);
    return fx_status(sat);
}

adcs_status_t fx_vec3_cross(vec3_fx_t *r, const vec3_fx_t *a, const vec3_fx_t *b, unsigned shift)
{
    if (r == 0 || a == 0 || b == 0) {
        return ADCS_E_NULL;
    }
    if (shift > 62u) {
        return ADCS_E_RANGE;
    }
    bool sat = false;
    const int64_t cx = fx_add64_sat((int64_t)a->y * b->z, -((int64_t)a->z * b->y), &sat);
    const int64_t cy = fx_add64_sat((int64_t)a->z * b->x, -((int64_t)a->x * b->z), &sat);
    const int64_t cz = fx_add64_sat((int64_t)a->x * b->y, -((int64_t)a->y * b->x), &sat);
    r->x = fx_shr_sat(cx, shift, &sat);
    r->y = fx_shr_sat(cy, shift, &sat);
    r->z = fx_shr_sat(cz, shift, &sat);
    return fx_status(sat);
}

/* Sum of squares of three int32 in 64 bits (at most 3 * 2^62 < 2^64: unsigned). */
static uint64_t sumsq3(const vec3_fx_t *v)
{
    return (uint64_t)((int64_t)v->x * v->x) + (uint64_t)((int64_t)v->y * v->y) +
           (uint64_t)((int64_t)v->z * v->z);
}

adcs_status_t fx_vec3_norm(int32_t *r, const vec3_fx_t *v)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    const uint64_t s = sumsq3(v);
    uint64_t n = fx_isqrt64(s);
    if (s - n * n > n) { /* round to nearest: s > (n + 1/2)^2 */
        n++;
    }
    bool sat = false;
    *r = fx_sat32((int64_t)n, &sat);
    return fx_status(sat);
}

adcs_status_t fx_vec3_normalize(vec3_fx_t *r, const vec3_fx_t *v)
{
    if (r == 0 || v == 0) {
        return ADCS_E_NULL;
    }
    if (v->x == 0 && v->y == 0 && v->z == 0) {
        return ADCS_E_ZERO_NORM;
    }
    /* Scale to |v_i| in [2^29, 2^31) first so that the root has 30 significant bits whatever
     * the format of v (the direction does not depend on the scale). */
    int64_t w[3] = {v->x, v->y, v->z};
    int64_t m = (w[0] < 0 ? -w[0] : w[0]) | (w[1] < 0 ? -w[1] : w[1]) | (w[2] < 0 ? -w[2] : w[2]);
    for (int i = 0; i < 31 && m < ((int64_t)1 << 29); i++) {
        m <<= 1;
        w[0] *= 2;
        w[1] *= 2;
        w[2] *= 2;
    }
    const uint64_t s = (uint64_t)(w[0] * w[0]) + (uint64_t)(w[1] * w[1]) + (uint64_t)(w[2] * w[2]);
    const int64_t n = (int64_t)fx_isqrt64(s);
    /* w_i / n in Q30: (w_i << 30) / n; |w_i| <= 2^31 so the shifted value fits 2^61. */
    bool sat = false;
    const vec3_fx_t t = {
        fx_sat32(fx_div_round64(w[0] * FX_ONE(FX_UNIT_FRAC), n), &sat),
        fx_sat32(fx_div_round64(w[1] * FX_ONE(FX_UNIT_FRAC), n), &sat),
        fx_sat32(fx_div_round64(w[2] * FX_ONE(FX_UNIT_FRAC), n), &sat),
    };
    *r = t;
    return fx_status(sat);
}
