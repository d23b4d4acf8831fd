/*
 * Double-precision 3-vectors and 3x3 matrices for the plant (sim/ never uses fsw/num).
 * Output argument first; outputs may alias inputs unless a function says otherwise.
 * Matrices are row-major double[3][3]; a frame transformation A_ba maps v_a to v_b = A_ba v_a.
 */
#ifndef SIM_VEC3_H
#define SIM_VEC3_H

#include <math.h>

static inline void sim_v3_set(double r[3], double x, double y, double z)
{
    r[0] = x; r[1] = y; r[2] = z;
}

static inline void sim_v3_copy(double r[3], const double a[3])
{
    r[0] = a[0]; r[1] = a[1]; r[2] = a[2];
}

static inline double sim_v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double sim_v3_norm(const double a[3])
{
    return sqrt(sim_v3_dot(a, a));
}

/* r = a x b (r may alias a or b). */
static inline void sim_v3_cross(double r[3], const double a[3], const double b[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    r[0] = x; r[1] = y; r[2] = z;
}

static inline void sim_v3_add(double r[3], const double a[3], const double b[3])
{
    r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2];
}

static inline void sim_v3_sub(double r[3], const double a[3], const double b[3])
{
    r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}

static inline void sim_v3_scale(double r[3], const double a[3], double s)
{
    r[0] = a[0] * s; r[1] = a[1] * s; r[2] = a[2] * s;
}

/* r = a + s b */
static inline void sim_v3_axpy(double r[3], const double a[3], double s, const double b[3])
{
    r[0] = a[0] + s * b[0]; r[1] = a[1] + s * b[1]; r[2] = a[2] + s * b[2];
}

/* r = M v (r must not alias v). */
static inline void sim_m3_mul_v(double r[3], const double m[3][3], const double v[3])
{
    for (int i = 0; i < 3; i++) {
        r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    }
}

/* r = M^T v (r must not alias v). */
static inline void sim_m3_tmul_v(double r[3], const double m[3][3], const double v[3])
{
    for (int i = 0; i < 3; i++) {
        r[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
    }
}

/* r = A B (r must alias neither). */
static inline void sim_m3_mul(double r[3][3], const double a[3][3], const double b[3][3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
}

/* r = A B^T (r must alias neither). */
static inline void sim_m3_mul_t(double r[3][3], const double a[3][3], const double b[3][3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r[i][j] = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
}

#endif /* SIM_VEC3_H */
