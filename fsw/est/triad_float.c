/* TRIAD, single precision (adcs/triad.h). */
#include "adcs/triad.h"

static adcs_status_t triad_frame(vec3_fl_t t[3], const vec3_fl_t *v1, const vec3_fl_t *v2)
{
    vec3_fl_t u2, c;
    float n;
    adcs_status_t st = fl_vec3_normalize(&t[0], v1);
    if (st == ADCS_OK) {
        st = fl_vec3_normalize(&u2, v2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    (void)fl_vec3_cross(&c, &t[0], &u2);
    (void)fl_vec3_norm(&n, &c);
    if (!(n >= TRIAD_MIN_SIN)) {
        return ADCS_E_SINGULAR;
    }
    (void)fl_vec3_scale(&t[1], &c, 1.0f / n);
    (void)fl_vec3_cross(&t[2], &t[0], &t[1]);
    return ADCS_OK;
}

adcs_status_t fl_triad(quat_fl_t *q_bi, const vec3_fl_t *b1, const vec3_fl_t *b2,
                       const vec3_fl_t *r1, const vec3_fl_t *r2)
{
    if (q_bi == 0 || b1 == 0 || b2 == 0 || r1 == 0 || r2 == 0) {
        return ADCS_E_NULL;
    }
    vec3_fl_t t[3], s[3];
    adcs_status_t st = triad_frame(t, b1, b2);
    if (st == ADCS_OK) {
        st = triad_frame(s, r1, r2);
    }
    if (st != ADCS_OK) {
        return st;
    }
    mat3_fl_t a;
    for (int i = 0; i < 3; i++) {
        const float ti[3] = {t[i].x, t[i].y, t[i].z}, si[3] = {s[i].x, s[i].y, s[i].z};
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                a.m[r][c] = (i == 0 ? 0.0f : a.m[r][c]) + ti[r] * si[c];
            }
        }
    }
    return fl_quat_from_mat(q_bi, &a);
}
