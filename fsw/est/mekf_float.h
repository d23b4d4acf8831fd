/*
 * The MEKF's single-precision arithmetic (private to fsw/est/mekf_num.c; twin: mekf_fixed.h):
 * square-root covariance, Potter's scalar update, Householder triangularisation for the
 * process noise, in the units of the states (rad, rad x T_B).
 */
#ifndef ADCS_EST_MEKF_FLOAT_H
#define ADCS_EST_MEKF_FLOAT_H

#include <math.h>
#include <string.h>

#include "adcs/att.h"
#include "adcs/mekf.h"
#include "adcs/num.h"

#define MEKF_TB ((float)MEKF_BIAS_SCALE_S)

typedef mekf_float_t mekf_state_t;

#define mekf_k_rotate fl_quat_rotate /* as mekf_fixed.h */

#define MEKF_K_ONE 1.0f
/* The float build refreshes every standard deviation after each propagation and each applied
 * vector. */
#define MEKF_K_SIGMAS_EACH_STEP 1
#define MEKF_K_SIGMA_MAX_AT_FOLD 0

static inline bool mekf_k_usable(adcs_status_t st) { return st == ADCS_OK; }

static inline adcs_status_t mekf_k_unit(vec3_fl_t *r, const vec3_fl_t *v)
{
    return fl_vec3_normalize(r, v);
}

static inline float mekf_k_mac2(float acc, float a, float b, float c, float d)
{
    return acc + (a * b + c * d);
}

static inline float mekf_k_narrow(mekf_float_t *k, float acc) { (void)k; return acc; }

static inline float mekf_k_row2(const float r[MEKF_N])
{
    float s2 = 0.0f;
    for (uint32_t j = 0u; j < MEKF_N; j++) {
        s2 += r[j] * r[j];
    }
    return s2;
}

static inline float mekf_k_sqrt(float s2) { return sqrtf(s2); }

static inline uint32_t mekf_k_urad(float sd)
{
    const float u = sd * 1e6f;
    return u > 4e9f ? UINT32_MAX : (uint32_t)u;
}

static inline uint32_t mekf_k_nrad_s(float sd)
{
    const float nb = sd / MEKF_TB * 1e9f;
    return nb > 4e9f ? UINT32_MAX : (uint32_t)nb;
}

static inline void mekf_k_set_bias(mekf_float_t *k, const vec3_fl_t *bias_rad_s)
{
    k->bias_rad_s = *bias_rad_s;
}

static inline float mekf_k_att0(const mekf_params_t *p) { return (float)p->att0_sigma_urad * 1e-6f; }

static inline float mekf_k_bias0(const mekf_params_t *p)
{
    return (float)p->bias0_sigma_nrad_s * 1e-9f * MEKF_TB;
}

/* The per-axis Cholesky factor (a, 0; c, d) of the process noise over t_us (adcs/mekf.h). */
static inline void mekf_k_noise(const mekf_params_t *p, uint64_t t_us, float *a_out, float *c_out,
                                float *d_out)
{
    const float t_s = (float)t_us * 1e-6f;
    const float sv = (float)p->arw_nrad_sqrt_s * 1e-9f;
    const float su = (float)p->rrw_prad_s_sqrt_s * 1e-12f;
    const float q11 = sv * sv * t_s + su * su * t_s * t_s * t_s / 3.0f;
    const float q12 = -su * su * t_s * t_s / 2.0f * MEKF_TB;
    const float q22 = su * su * t_s * MEKF_TB * MEKF_TB;
    const float a = sqrtf(q11), c = q12 / a;
    const float d2 = q22 - c * c;
    *a_out = a;
    *c_out = c;
    *d_out = d2 > 0.0f ? sqrtf(d2) : 0.0f;
}

/* No clipping of a row in floats. */
static inline void mekf_k_row_clip(mekf_float_t *k, float row[2 * MEKF_N], uint32_t i, float *s2)
{
    (void)k;
    (void)row;
    (void)i;
    (void)s2;
}

/* The Householder reflection of row i (|row| = sig > 0) applied to the rows below, row i
 * becoming (alpha, 0...): v = x - alpha e_i, |v|^2 = 2 sig (sig + |x0|). */
static inline void mekf_k_reflect(mekf_float_t *k, float m[MEKF_N][2 * MEKF_N], uint32_t i, float sig)
{
    (void)k;
    const float x0 = m[i][i];
    const float alpha = x0 >= 0.0f ? -sig : sig;
    float v[2 * MEKF_N];
    for (uint32_t j = i; j < 2u * MEKF_N; j++) {
        v[j] = m[i][j];
    }
    v[i] -= alpha;
    const float vv = 2.0f * sig * (sig + fabsf(x0));
    for (uint32_t r = i + 1u; r < MEKF_N; r++) {
        float t = 0.0f;
        for (uint32_t j = i; j < 2u * MEKF_N; j++) {
            t += m[r][j] * v[j];
        }
        t = 2.0f * t / vv;
        for (uint32_t j = i; j < 2u * MEKF_N; j++) {
            m[r][j] -= t * v[j];
        }
    }
    m[i][i] = alpha;
    for (uint32_t j = i + 1u; j < 2u * MEKF_N; j++) {
        m[i][j] = 0.0f;
    }
}

static inline vec3_fl_t mekf_k_rate(const mekf_float_t *k, const vec3_fl_t *w_meas, bool *sat)
{
    (void)sat;
    return (vec3_fl_t){w_meas->x - k->bias_rad_s.x, w_meas->y - k->bias_rad_s.y,
                       w_meas->z - k->bias_rad_s.z};
}

/* Phi_11 = E - [th x] + [th x]^2 / 2 and Phi_12 = -dt/T_B (E - [th x]/2) for th = w dt. */
static inline void mekf_k_phi(mekf_float_t *k, const vec3_fl_t *w, uint32_t dt_us, float f11[3][3],
                              float f12[3][3])
{
    (void)k;
    const float dt = (float)dt_us * 1e-6f;
    const float th[3] = {w->x * dt, w->y * dt, w->z * dt};
    /* [th x] */
    const float x[3][3] = {{0.0f, -th[2], th[1]}, {th[2], 0.0f, -th[0]}, {-th[1], th[0], 0.0f}};
    const float cb = -dt / MEKF_TB;
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < 3u; j++) {
            float xx = 0.0f;
            for (uint32_t l = 0u; l < 3u; l++) {
                xx += x[i][l] * x[l][j];
            }
            const float e = i == j ? 1.0f : 0.0f;
            f11[i][j] = e - x[i][j] + 0.5f * xx;
            f12[i][j] = cb * (e - 0.5f * x[i][j]);
        }
    }
}

static inline float mekf_k_abs(float v) { return fabsf(v); }

/* e1 = b x a made unit (never degenerate: a is the axis least aligned with b). */
static inline bool mekf_k_unit_e1(vec3_fl_t *e1) { (void)fl_vec3_normalize(e1, e1); return true; }

/* sigma [rad] and r = sigma^2. */
static inline void mekf_k_meas_noise(uint32_t sigma_urad, float *sig, float *r)
{
    *sig = (float)sigma_urad * 1e-6f;
    *r = *sig * *sig;
}

/* One scalar Potter update of S and dx for h = (u, 0): *eta the normalised innovation;
 * false for no information (h P h^T = 0). */
static inline bool mekf_k_potter(float s[MEKF_N][MEKF_N], float dx[MEKF_N], const float u[3], float z,
                                 float r, float sig, float *eta)
{
    (void)sig;
    float phi[MEKF_N];
    float rho2 = 0.0f;
    for (uint32_t j = 0u; j < MEKF_N; j++) {
        phi[j] = s[0][j] * u[0] + s[1][j] * u[1] + s[2][j] * u[2];
        rho2 += phi[j] * phi[j];
    }
    const float hx = u[0] * dx[0] + u[1] * dx[1] + u[2] * dx[2];
    const float nu = z - hx;
    const float a = rho2 + r;
    const float sa = sqrtf(a);
    *eta = nu / sa;
    if (!(rho2 > 0.0f)) {
        return false;
    }
    /* K nu = S phi nu / a; S+ = S - S phi phi^T / (a + sqrt(a r)) */
    const float kn = nu / a, beta = 1.0f / (a + sa * sqrtf(r));
    float g[MEKF_N];
    for (uint32_t i = 0u; i < MEKF_N; i++) {
        float acc = 0.0f;
        for (uint32_t j = 0u; j < MEKF_N; j++) {
            acc += s[i][j] * phi[j];
        }
        g[i] = acc;
        dx[i] += g[i] * kn;
    }
    for (uint32_t i = 0u; i < MEKF_N; i++) {
        const float bg = beta * g[i];
        for (uint32_t j = 0u; j < MEKF_N; j++) {
            s[i][j] -= bg * phi[j];
        }
    }
    return true;
}

/* NIS [Q16] */
static inline uint32_t mekf_k_nis_q16(float eta1, float eta2)
{
    const float nis = eta1 * eta1 + eta2 * eta2;
    const float nq = nis * 65536.0f;
    return nq > 4e9f ? UINT32_MAX : (uint32_t)nq;
}

/* The reset: q <- comp(dq, q), dq = (1, dth/2) normalised; b += db / T_B. */
static inline void mekf_k_reset(mekf_float_t *k, const float dx[MEKF_N])
{
    quat_fl_t dq = {1.0f, 0.5f * dx[0], 0.5f * dx[1], 0.5f * dx[2]}, q;
    (void)fl_quat_normalize(&dq, &dq);
    (void)fl_quat_comp(&q, &dq, &k->q_bi);
    (void)fl_quat_normalize(&k->q_bi, &q);
    k->bias_rad_s.x += dx[3] / MEKF_TB;
    k->bias_rad_s.y += dx[4] / MEKF_TB;
    k->bias_rad_s.z += dx[5] / MEKF_TB;
}

#endif /* ADCS_EST_MEKF_FLOAT_H */
