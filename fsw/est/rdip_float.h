/*
 * The residual dipole estimator's single-precision arithmetic (private to fsw/est/rdip_num.c;
 * twin: rdip_fixed.h): values in the units of rdip_float_t (adcs/rdip.h).
 */
#ifndef ADCS_EST_RDIP_FLOAT_H
#define ADCS_EST_RDIP_FLOAT_H

#include <math.h>

#include "adcs/num.h"
#include "adcs/rdip.h"

typedef rdip_float_t rdip_state_t;
typedef rdip_float_out_t rdip_out_t;
typedef vec3_fl_t rdip_field_in_t; /* the field sample [nT] */
typedef float rdip_rate_t;         /* w_o [rad/s] */

/* No scaling in floats. */
#define RDIP_SH_JW 0u
#define RDIP_SH_WJW 0u
#define RDIP_SH_JK 0u
#define RDIP_SH_KJK 0u
#define RDIP_SH_JDW 0u

static inline void rdip_k_cross(float r[3], const float a[3], const float b[3], unsigned sh)
{
    (void)sh;
    const float t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0]};
    memcpy(r, t, sizeof(t));
}

static inline void rdip_k_jmul(float r[3], const rdip_params_t *p, const float v[3], unsigned sh)
{
    (void)sh;
    for (int i = 0; i < 3; i++) {
        r[i] = 0.0f;
        for (int j = 0; j < 3; j++) {
            r[i] += (float)p->j_b_q20[i][j] * (1.0f / 1048576.0f) * v[j];
        }
    }
}

static inline void rdip_k_field(float b[3], const rdip_field_in_t *b_nT)
{
    b[0] = b_nT->x;
    b[1] = b_nT->y;
    b[2] = b_nT->z;
}

/* |w| [rad/s]. */
typedef float rdip_wsize_t;

static inline rdip_wsize_t rdip_k_wsize(const float w[3])
{
    return sqrtf(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

/* |w| and w_o are numbers. */
static inline bool rdip_k_finite(rdip_wsize_t wn, rdip_rate_t w_o) { return wn == wn && isfinite(w_o); }

/* |w| above w_max. */
static inline bool rdip_k_fast(rdip_wsize_t wn, rdip_rate_t w_o, const rdip_params_t *p)
{
    (void)w_o;
    return wn > (float)p->w_max_urad_s * 1e-6f;
}

/* The step [s]. */
typedef float rdip_dt_t;

static inline rdip_dt_t rdip_k_dt(uint32_t dt_us) { return (float)dt_us * 1e-6f; }

/* 3 w_o^2: the gravity-gradient factor. */
static inline float rdip_k_gg(rdip_rate_t w_o) { return 3.0f * w_o * w_o; }

/* w x J w - 3 w_o^2 (k x J k) - m x B [N m]: the field in nT. */
static inline float rdip_k_torque(rdip_state_t *e, float wjw, float g3, float kjk, float mb)
{
    (void)e;
    return wjw - g3 * kjk - mb * 1e-9f;
}

static inline float rdip_k_dmom(float tq, rdip_dt_t dt) { return tq * dt; }

static inline float rdip_k_dh(float b, rdip_dt_t dt) { return b * dt; }

/* y [1e-9 N m s] */
static inline float rdip_k_y(float s) { return s * 1e9f; }

static inline float rdip_k_h(float s) { return s; }

/* The scale of the normal equations (1 / their largest diagonal entry) and sigma_y
 * [1e-9 N m s]. */
typedef struct {
    float s, sy;
} rdip_scale_t;

/* L normalised by its largest diagonal entry (the determinant of the raw sums overflows a
 * float); false if that is not positive. */
static inline bool rdip_k_normalise(float a[3][3], float g[3], rdip_scale_t *sc, const rdip_state_t *e,
                                    const rdip_params_t *p)
{
    float s = fmaxf(e->l[0][0], fmaxf(e->l[1][1], e->l[2][2]));
    if (!(s > 0.0f)) {
        return false;
    }
    s = 1.0f / s;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = e->l[i][j] * s;
        }
        g[i] = e->g[i];
    }
    sc->s = s;
    sc->sy = (float)p->sigma_y_fnms * 1e-15f * 1e9f;
    return true;
}

static inline float rdip_k_cof(float a, float b, float c, float d) { return a * b - c * d; }

static inline bool rdip_k_det_ok(float det) { return det > 1e-12f; }

/* Component i of m = L^-1 g [A m^2]; its sigma into out, *small whether that is below
 * sigma_valid. */
static inline float rdip_k_solution(rdip_out_t *out, int i, float num, float c_ii, float det,
                                    const rdip_scale_t *sc, const rdip_params_t *p, bool *small)
{
    float *sg[3] = {&out->sigma_Am2.x, &out->sigma_Am2.y, &out->sigma_Am2.z};
    *sg[i] = sc->sy * sqrtf(c_ii * sc->s / det);
    *small = *sg[i] * 1e6f < (float)p->sigma_valid_uAm2;
    return num * sc->s / det;
}

#endif /* ADCS_EST_RDIP_FLOAT_H */
