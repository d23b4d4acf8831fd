/*
 * MEKF, single precision (adcs/mekf.h): square-root covariance, Potter's scalar update,
 * Householder triangularisation for the process noise.
 */
#include <math.h>
#include <string.h>

#include "adcs/att.h"
#include "adcs/mekf.h"

#define N MEKF_N
#define TB ((float)MEKF_BIAS_SCALE_S)

void mekf_float_init(mekf_float_t *k)
{
    memset(k, 0, sizeof(*k));
    k->q_bi.q0 = 1.0f;
}

static bool finite3(const vec3_fl_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

/* Row norms of S: the standard deviations, into the common part. */
static void sigmas(mekf_float_t *k)
{
    for (uint32_t i = 0u; i < N; i++) {
        float s2 = 0.0f;
        for (uint32_t j = 0u; j < N; j++) {
            s2 += k->s[i][j] * k->s[i][j];
        }
        const float sd = sqrtf(s2);
        if (i < 3u) {
            const float u = sd * 1e6f;
            k->c.att_sigma_urad[i] = u > 4e9f ? UINT32_MAX : (uint32_t)u;
            if (i == 0u || k->c.att_sigma_urad[i] > k->c.att_sigma_max_urad) {
                k->c.att_sigma_max_urad = k->c.att_sigma_urad[i];
            }
        } else {
            const float nb = sd / TB * 1e9f;
            k->c.bias_sigma_nrad_s[i - 3u] = nb > 4e9f ? UINT32_MAX : (uint32_t)nb;
        }
    }
}

adcs_status_t mekf_float_init_attitude(mekf_float_t *k, const mekf_params_t *p,
                                       const quat_fl_t *q_bi, const vec3_fl_t *bias_rad_s)
{
    if (k == 0 || p == 0 || q_bi == 0 || bias_rad_s == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (!finite3(bias_rad_s)) {
        return ADCS_E_NAN;
    }
    quat_fl_t q;
    const adcs_status_t st = fl_quat_normalize(&q, q_bi);
    if (st != ADCS_OK) {
        return st;
    }
    k->q_bi = q;
    k->bias_rad_s = *bias_rad_s;
    memset(k->s, 0, sizeof(k->s));
    for (uint32_t i = 0u; i < 3u; i++) {
        k->s[i][i] = (float)p->att0_sigma_urad * 1e-6f;
        k->s[i + 3u][i + 3u] = (float)p->bias0_sigma_nrad_s * 1e-9f * TB;
    }
    mekf_common_reset(&k->c);
    sigmas(k);
    return ADCS_OK;
}

/* S <- lower-triangular L with L L^T = S S^T + Q, Q per axis the Cholesky factor of the 2x2
 * block over t_s seconds (adcs/mekf.h). Householder reflections on the rows of [S | sqrt(Q)]. */
static void fold_q(mekf_float_t *k, const mekf_params_t *p, float t_s)
{
    const float sv = (float)p->arw_nrad_sqrt_s * 1e-9f;
    const float su = (float)p->rrw_prad_s_sqrt_s * 1e-12f;
    const float q11 = sv * sv * t_s + su * su * t_s * t_s * t_s / 3.0f;
    const float q12 = -su * su * t_s * t_s / 2.0f * TB;
    const float q22 = su * su * t_s * TB * TB;
    const float a = sqrtf(q11), c = q12 / a;
    const float d2 = q22 - c * c;
    const float d = d2 > 0.0f ? sqrtf(d2) : 0.0f;
    float m[N][2 * N];
    for (uint32_t i = 0u; i < N; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            m[i][j] = k->s[i][j];
            m[i][N + j] = 0.0f;
        }
    }
    for (uint32_t i = 0u; i < 3u; i++) {
        m[i][N + i] = a;
        m[i + 3u][N + i] = c;
        m[i + 3u][N + 3u + i] = d;
    }
    for (uint32_t i = 0u; i < N; i++) {
        float s2 = 0.0f;
        for (uint32_t j = i; j < 2u * N; j++) {
            s2 += m[i][j] * m[i][j];
        }
        const float sig = sqrtf(s2);
        if (sig <= 0.0f) {
            continue;
        }
        const float x0 = m[i][i];
        const float alpha = x0 >= 0.0f ? -sig : sig;
        /* v = x - alpha e_i, |v|^2 = 2 sig (sig + |x0|) */
        float v[2 * N];
        for (uint32_t j = i; j < 2u * N; j++) {
            v[j] = m[i][j];
        }
        v[i] -= alpha;
        const float vv = 2.0f * sig * (sig + fabsf(x0));
        for (uint32_t r = i + 1u; r < N; r++) {
            float t = 0.0f;
            for (uint32_t j = i; j < 2u * N; j++) {
                t += m[r][j] * v[j];
            }
            t = 2.0f * t / vv;
            for (uint32_t j = i; j < 2u * N; j++) {
                m[r][j] -= t * v[j];
            }
        }
        m[i][i] = alpha;
        for (uint32_t j = i + 1u; j < 2u * N; j++) {
            m[i][j] = 0.0f;
        }
    }
    for (uint32_t i = 0u; i < N; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            k->s[i][j] = j <= i ? m[i][j] : 0.0f;
        }
    }
    k->c.cnt.q_folds++;
}

static adcs_status_t prop_step(mekf_float_t *k, const mekf_params_t *p, const vec3_fl_t *w_meas,
                               uint32_t dt_us)
{
    const vec3_fl_t w = {w_meas->x - k->bias_rad_s.x, w_meas->y - k->bias_rad_s.y,
                         w_meas->z - k->bias_rad_s.z};
    quat_fl_t q;
    const adcs_status_t st = fl_att_prop_exp(&q, &k->q_bi, &w, dt_us);
    if (st != ADCS_OK) {
        k->c.cnt.prop_errors++;
        return st;
    }
    k->q_bi = q;
    k->w_bi_b_rad_s = w;
    const float dt = (float)dt_us * 1e-6f;
    const float th[3] = {w.x * dt, w.y * dt, w.z * dt};
    /* [th x] */
    const float x[3][3] = {{0.0f, -th[2], th[1]}, {th[2], 0.0f, -th[0]}, {-th[1], th[0], 0.0f}};
    float f11[3][3], f12[3][3];
    const float cb = -dt / TB;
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
    float top[3][N];
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < N; j++) {
            float acc = 0.0f;
            for (uint32_t l = 0u; l < 3u; l++) {
                acc += f11[i][l] * k->s[l][j] + f12[i][l] * k->s[3u + l][j];
            }
            top[i][j] = acc;
        }
    }
    memcpy(k->s, top, sizeof(top));
    k->c.fold_us += dt_us;
    if (k->c.fold_us >= p->q_period_us) {
        fold_q(k, p, (float)k->c.fold_us * 1e-6f);
        k->c.fold_us = 0u;
    }
    k->c.cnt.propagations++;
    return ADCS_OK;
}

adcs_status_t mekf_float_propagate(mekf_float_t *k, const mekf_params_t *p,
                                   const vec3_fl_t *w_meas_rad_s, uint32_t dt_us)
{
    if (k == 0 || p == 0 || w_meas_rad_s == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (k->c.flag == MEKF_NONE) {
        return ADCS_E_STATE;
    }
    if (!finite3(w_meas_rad_s)) {
        k->c.cnt.prop_errors++;
        return ADCS_E_NAN;
    }
    if (dt_us == 0u || dt_us > MEKF_PROP_MAX_STEPS * MEKF_DT_MAX_US) {
        k->c.cnt.prop_errors++;
        return ADCS_E_RANGE;
    }
    uint32_t left = dt_us;
    for (uint32_t n = 0u; n < MEKF_PROP_MAX_STEPS && left > 0u; n++) {
        const uint32_t step = left > MEKF_DT_MAX_US ? MEKF_DT_MAX_US : left;
        const adcs_status_t st = prop_step(k, p, w_meas_rad_s, step);
        if (st != ADCS_OK) {
            return st;
        }
        left -= step;
    }
    sigmas(k);
    mekf_common_flag(&k->c, p);
    return ADCS_OK;
}

/* One scalar Potter update of S and dx for h = (u, 0): returns the normalised innovation eta,
 * or false for no information (h P h^T = 0). */
static bool potter(float s[N][N], float dx[N], const float u[3], float z, float r, float *eta)
{
    float phi[N];
    float rho2 = 0.0f;
    for (uint32_t j = 0u; j < N; j++) {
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
    float g[N];
    for (uint32_t i = 0u; i < N; i++) {
        float acc = 0.0f;
        for (uint32_t j = 0u; j < N; j++) {
            acc += s[i][j] * phi[j];
        }
        g[i] = acc;
        dx[i] += g[i] * kn;
    }
    for (uint32_t i = 0u; i < N; i++) {
        const float bg = beta * g[i];
        for (uint32_t j = 0u; j < N; j++) {
            s[i][j] -= bg * phi[j];
        }
    }
    return true;
}

adcs_status_t mekf_float_update(mekf_float_t *k, const mekf_params_t *p, mekf_meas_t kind,
                                const vec3_fl_t *m_b, const vec3_fl_t *r_i, uint32_t sigma_urad)
{
    if (k == 0 || p == 0 || m_b == 0 || r_i == 0) {
        return ADCS_E_NULL;
    }
    if (mekf_params_validate(p) != ADCS_OK || (unsigned)kind >= MEKF_MEAS_N) {
        return ADCS_E_PARAM;
    }
    if (k->c.flag == MEKF_NONE) {
        return ADCS_E_STATE;
    }
    if (sigma_urad < 10u || sigma_urad > 1000000u) {
        k->c.cnt.rejected[kind]++;
        return ADCS_E_RANGE;
    }
    vec3_fl_t m, r, b;
    adcs_status_t st = fl_vec3_normalize(&m, m_b);
    if (st == ADCS_OK) {
        st = fl_vec3_normalize(&r, r_i);
    }
    if (st == ADCS_OK) {
        st = fl_quat_rotate(&b, &k->q_bi, &r);
    }
    if (st != ADCS_OK) {
        k->c.cnt.rejected[kind]++;
        return st;
    }
    /* e1 = b x a / |b x a| with a the axis least aligned with b, e2 = b x e1 */
    const float ax = fabsf(b.x), ay = fabsf(b.y), az = fabsf(b.z);
    vec3_fl_t a = {0.0f, 0.0f, 0.0f}, e1, e2;
    if (ax <= ay && ax <= az) {
        a.x = 1.0f;
    } else if (ay <= az) {
        a.y = 1.0f;
    } else {
        a.z = 1.0f;
    }
    (void)fl_vec3_cross(&e1, &b, &a);
    (void)fl_vec3_normalize(&e1, &e1);
    (void)fl_vec3_cross(&e2, &b, &e1);
    const float z1 = e1.x * m.x + e1.y * m.y + e1.z * m.z;
    const float z2 = e2.x * m.x + e2.y * m.y + e2.z * m.z;
    const float u1[3] = {-e2.x, -e2.y, -e2.z}, u2[3] = {e1.x, e1.y, e1.z};
    const float sig = (float)sigma_urad * 1e-6f, rr = sig * sig;
    float s[N][N], dx[N] = {0};
    memcpy(s, k->s, sizeof(s));
    float eta1, eta2;
    (void)potter(s, dx, u1, z1, rr, &eta1);
    (void)potter(s, dx, u2, z2, rr, &eta2);
    const float nis = eta1 * eta1 + eta2 * eta2;
    const float nq = nis * 65536.0f;
    const uint32_t nis_q16 = nq > 4e9f ? UINT32_MAX : (uint32_t)nq;
    const bool apply = nis_q16 <= p->gate_nis_q16;
    if (apply) {
        memcpy(k->s, s, sizeof(s));
        /* reset: q <- comp(dq, q), dq = (1, dth/2) normalised; b += db / T_B */
        quat_fl_t dq = {1.0f, 0.5f * dx[0], 0.5f * dx[1], 0.5f * dx[2]}, q;
        (void)fl_quat_normalize(&dq, &dq);
        (void)fl_quat_comp(&q, &dq, &k->q_bi);
        (void)fl_quat_normalize(&k->q_bi, &q);
        k->bias_rad_s.x += dx[3] / TB;
        k->bias_rad_s.y += dx[4] / TB;
        k->bias_rad_s.z += dx[5] / TB;
        sigmas(k);
    }
    mekf_common_vector(&k->c, p, kind, nis_q16, apply);
    return apply ? ADCS_OK : ADCS_E_FLAG;
}

void mekf_float_sigmas(mekf_float_t *k)
{
    if (k != 0) {
        sigmas(k);
    }
}
