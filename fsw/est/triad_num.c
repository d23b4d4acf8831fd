/*
 * TRIAD (adcs/triad.h), one source for both number systems; the arithmetic of each is in the
 * private pair triad_fixed.h / triad_float.h.
 */
#include <stdbool.h>

#include "adcs/triad.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "triad_fixed.h"
#define triad_num fx_triad /* adcs/triad.h */
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "triad_float.h"
#define triad_num fl_triad
#else
#error "triad_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

/* t1 = v1 / |v1|, t2 = (t1 x u2) / |t1 x u2|, t3 = t1 x t2. */
static adcs_status_t triad_frame(num_vec3_t t[3], const num_vec3_t *v1,
                                 const num_vec3_t *v2)
{
    num_vec3_t u2, c;
    num_t n;
    adcs_status_t st = num_vec3_normalize(&t[0], v1);
    if (st == ADCS_OK) {
        st = num_vec3_normalize(&u2, v2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    num_unit_cross(&c, &t[0], &u2);
    (void)num_vec3_norm(&n, &c);
    if (triad_k_singular(n)) {
        return ADCS_E_SINGULAR;
    }
    triad_k_unit(&t[1], &c, n);
    num_unit_cross(&t[2], &t[0], &t[1]);
    return ADCS_OK;
}

adcs_status_t triad_num(num_quat_t *q_bi, const num_vec3_t *b1, const num_vec3_t *b2,
                        const num_vec3_t *r1, const num_vec3_t *r2)
{
    if (q_bi == 0 || b1 == 0 || b2 == 0 || r1 == 0 || r2 == 0) {
        return ADCS_E_NULL;
    }
    num_vec3_t t[3], s[3];
    adcs_status_t st = triad_frame(t, b1, b2);
    if (st == ADCS_OK) {
        st = triad_frame(s, r1, r2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    /* A = sum_k t_k s_k^T */
    num_mat3_t a;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            num_wide_t acc = 0;
            for (int i = 0; i < 3; i++) {
                const num_t tr = r == 0 ? t[i].x : (r == 1 ? t[i].y : t[i].z);
                const num_t sc = c == 0 ? s[i].x : (c == 1 ? s[i].y : s[i].z);
                acc = num_mac(acc, tr, sc);
            }
            a.m[r][c] = triad_k_entry(acc);
        }
    }
    return num_quat_from_mat(q_bi, &a);
}
