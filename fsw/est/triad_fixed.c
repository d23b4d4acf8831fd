/*
 * TRIAD, fixed point (adcs/triad.h). Unit vectors and the matrix Q1.30; cross products of two
 * Q1.30 vectors shifted by 30 (Q1.30, |.| <= 1); A_rc = sum of three Q2.60 products >> 30.
 */
#include "adcs/qformat.h"
#include "adcs/triad.h"

static adcs_status_t triad_frame(vec3_fx_t t[3], const vec3_fx_t *v1, const vec3_fx_t *v2)
{
    vec3_fx_t u2, c;
    int32_t n;
    adcs_status_t st = fx_vec3_normalize(&t[0], v1);
    if (st == ADCS_OK) {
        st = fx_vec3_normalize(&u2, v2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    (void)fx_vec3_cross(&c, &t[0], &u2, FX_UNIT_FRAC);
    (void)fx_vec3_norm(&n, &c);
    if (n < TRIAD_MIN_SIN_Q30) {
        return ADCS_E_SINGULAR;
    }
    (void)fx_vec3_normalize(&t[1], &c);
    (void)fx_vec3_cross(&t[2], &t[0], &t[1], FX_UNIT_FRAC);
    return ADCS_OK;
}

adcs_status_t fx_triad(quat_fx_t *q_bi, const vec3_fx_t *b1, const vec3_fx_t *b2,
                       const vec3_fx_t *r1, const vec3_fx_t *r2)
{
    if (q_bi == 0 || b1 == 0 || b2 == 0 || r1 == 0 || r2 == 0) {
        return ADCS_E_NULL;
    }
    vec3_fx_t t[3], s[3];
    adcs_status_t st = triad_frame(t, b1, b2);
    if (st == ADCS_OK) {
        st = triad_frame(s, r1, r2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    mat3_fx_t a;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            int64_t acc = 0;
            for (int i = 0; i < 3; i++) {
                const int32_t tr = r == 0 ? t[i].x : (r == 1 ? t[i].y : t[i].z);
                const int32_t sc = c == 0 ? s[i].x : (c == 1 ? s[i].y : s[i].z);
                acc += (int64_t)tr * sc;
            }
            a.m[r][c] = fx_sat32(fx_rshift_round(acc, FX_UNIT_FRAC), 0);
        }
    }
    return fx_quat_from_mat(q_bi, &a);
}
