/* Double-precision reference of the attitude-math tests (ref_math.h). */
#include "ref_math.h"

#include <math.h>

uint64_t ref_rand_u64(uint64_t *s)
{
    uint64_t x = *s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *s = x;
    return x * 2685821657736338717ull;
}

double ref_rand_uniform(uint64_t *s, double lo, double hi)
{
    const double u = (double)(ref_rand_u64(s) >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
}

ref_quat_t ref_rand_quat(uint64_t *s)
{
    ref_quat_t q = {{1.0, 0.0, 0.0, 0.0}};
    for (int tries = 0; tries < 100; tries++) {
        double n2 = 0.0;
        for (int i = 0; i < 4; i++) {
            q.q[i] = ref_rand_uniform(s, -1.0, 1.0);
            n2 += q.q[i] * q.q[i];
        }
        if (n2 > 1e-4 && n2 <= 1.0) {
            const double k = 1.0 / sqrt(n2);
            for (int i = 0; i < 4; i++) {
                q.q[i] *= k;
            }
            return q;
        }
    }
    return q;
}

ref_quat_t ref_quat_mul(const ref_quat_t *a, const ref_quat_t *b)
{
    /* (a0 b0 - <a, b>) e + a0 b + b0 a + a x b */
    const double *p = a->q, *r = b->q;
    ref_quat_t t;
    t.q[0] = p[0] * r[0] - (p[1] * r[1] + p[2] * r[2] + p[3] * r[3]);
    t.q[1] = p[0] * r[1] + r[0] * p[1] + (p[2] * r[3] - p[3] * r[2]);
    t.q[2] = p[0] * r[2] + r[0] * p[2] + (p[3] * r[1] - p[1] * r[3]);
    t.q[3] = p[0] * r[3] + r[0] * p[3] + (p[1] * r[2] - p[2] * r[1]);
    return t;
}

ref_mat_t ref_quat_to_mat(const ref_quat_t *q)
{
    const double q0 = q->q[0], q1 = q->q[1], q2 = q->q[2], q3 = q->q[3];
    /* i_r, j_r, k_r of (3.32) are the columns */
    const double ir[3] = {q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q3 * q0),
                          2 * (q1 * q3 + q2 * q0)};
    const double jr[3] = {2 * (q1 * q2 + q3 * q0), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
                          2 * (q2 * q3 - q1 * q0)};
    const double kr[3] = {2 * (q1 * q3 - q2 * q0), 2 * (q2 * q3 + q1 * q0),
                          q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3};
    ref_mat_t a;
    for (int i = 0; i < 3; i++) {
        a.m[i][0] = ir[i];
        a.m[i][1] = jr[i];
        a.m[i][2] = kr[i];
    }
    return a;
}

ref_mat_t ref_mat_mul(const ref_mat_t *a, const ref_mat_t *b)
{
    ref_mat_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = 0.0;
            for (int k = 0; k < 3; k++) {
                r.m[i][j] += a->m[i][k] * b->m[k][j];
            }
        }
    }
    return r;
}

ref_mat_t ref_mat_transpose(const ref_mat_t *a)
{
    ref_mat_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a->m[j][i];
        }
    }
    return r;
}

double ref_mat_det(const ref_mat_t *a)
{
    const double(*m)[3] = a->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

double ref_mat_maxdiff(const ref_mat_t *a, const ref_mat_t *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            const double e = fabs(a->m[i][j] - b->m[i][j]);
            if (e > d) {
                d = e;
            }
        }
    }
    return d;
}

ref_mat_t ref_rot_axis(int k, double a)
{
    /* (3.35): about z [c s 0; -s c 0; 0 0 1]; (3.36): about x and about y */
    const double c = cos(a), s = sin(a);
    ref_mat_t r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    if (k == 2) {
        r.m[0][0] = c; r.m[0][1] = s; r.m[1][0] = -s; r.m[1][1] = c;
    } else if (k == 0) {
        r.m[1][1] = c; r.m[1][2] = s; r.m[2][1] = -s; r.m[2][2] = c;
    } else {
        r.m[0][0] = c; r.m[0][2] = -s; r.m[2][0] = s; r.m[2][2] = c;
    }
    return r;
}

double ref_quat_angle(const ref_quat_t *a, const ref_quat_t *b)
{
    /* angle of a* b: its scalar part is <a, b>; use atan2 for accuracy at small angles */
    const ref_quat_t ac = {{a->q[0], -a->q[1], -a->q[2], -a->q[3]}};
    const ref_quat_t d = ref_quat_mul(&ac, b);
    const double v = sqrt(d.q[1] * d.q[1] + d.q[2] * d.q[2] + d.q[3] * d.q[3]);
    return 2.0 * atan2(v, fabs(d.q[0]));
}

double ref_mat_angle(const ref_mat_t *a, const ref_mat_t *b)
{
    const ref_mat_t at = ref_mat_transpose(a);
    const ref_mat_t d = ref_mat_mul(&at, b);
    /* |sin| from the skew part, cos from the trace */
    const double sx = d.m[1][2] - d.m[2][1], sy = d.m[2][0] - d.m[0][2], sz = d.m[0][1] - d.m[1][0];
    const double s = 0.5 * sqrt(sx * sx + sy * sy + sz * sz);
    const double c = 0.5 * (d.m[0][0] + d.m[1][1] + d.m[2][2] - 1.0);
    return atan2(s, c);
}
