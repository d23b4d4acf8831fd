/* Residual dipole estimator, single precision (adcs/rdip.h). */
#include <math.h>
#include <string.h>

#include "adcs/rdip.h"

void rdip_float_init(rdip_float_t *e)
{
    memset(e, 0, sizeof(*e));
}

static void cross(float r[3], const float a[3], const float b[3])
{
    const float t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0]};
    memcpy(r, t, sizeof(t));
}

static void jmul(float r[3], const rdip_params_t *p, const float v[3])
{
    for (int i = 0; i < 3; i++) {
        r[i] = 0.0f;
        for (int j = 0; j < 3; j++) {
            r[i] += (float)p->j_b_q20[i][j] * (1.0f / 1048576.0f) * v[j];
        }
    }
}

static void drop_window(rdip_float_t *e)
{
    e->n = 0u;
    e->have_prev = false;
    memset(e->wsum, 0, sizeof(e->wsum));
    memset(e->t1, 0, sizeof(e->t1));
    memset(e->t2, 0, sizeof(e->t2));
    memset(e->h1, 0, sizeof(e->h1));
    memset(e->h2, 0, sizeof(e->h2));
    e->cnt.dropped_windows++;
}

adcs_status_t rdip_float_step(rdip_float_t *e, const rdip_params_t *p, const vec3_fl_t *w_b,
                              const vec3_fl_t *b_b_nT, const vec3_fl_t *m_cmd_b,
                              const vec3_fl_t *nadir_b, float w_o_rad_s, uint32_t dt_us,
                              bool valid)
{
    if (e == 0 || p == 0 || w_b == 0 || b_b_nT == 0 || m_cmd_b == 0 || nadir_b == 0) {
        return ADCS_E_NULL;
    }
    if (rdip_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    if (dt_us == 0u || dt_us > 1000000u) {
        return ADCS_E_RANGE;
    }
    const float w[3] = {w_b->x, w_b->y, w_b->z}, b[3] = {b_b_nT->x, b_b_nT->y, b_b_nT->z};
    const float m[3] = {m_cmd_b->x, m_cmd_b->y, m_cmd_b->z}, k[3] = {nadir_b->x, nadir_b->y, nadir_b->z};
    const float wn = sqrtf(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!valid || !(wn == wn) || !isfinite(w_o_rad_s)) {
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    if (wn > (float)p->w_max_urad_s * 1e-6f) {
        e->cnt.skipped_fast++;
        if (e->n > 0u || e->have_prev) {
            drop_window(e);
        }
        return ADCS_OK;
    }
    e->cnt.steps++;
    const float dt = (float)dt_us * 1e-6f;
    float jw[3], wjw[3], jk[3], kjk[3], mb[3];
    jmul(jw, p, w);
    cross(wjw, w, jw);
    jmul(jk, p, k);
    cross(kjk, k, jk);
    cross(mb, m, b);
    const float g3 = 3.0f * w_o_rad_s * w_o_rad_s;
    const bool first = e->n < p->window_steps / 2u;
    for (int i = 0; i < 3; i++) {
        /* torque terms [N m]: the field in nT */
        const float tq = wjw[i] - g3 * kjk[i] - mb[i] * 1e-9f;
        e->wsum[i] += w[i];
        if (first) {
            e->t1[i] += tq * dt;
            e->h1[i] += b[i] * dt;
        } else {
            e->t2[i] += tq * dt;
            e->h2[i] += b[i] * dt;
        }
    }
    e->n++;
    if (e->n < p->window_steps) {
        return ADCS_OK;
    }
    float wbar[3];
    for (int i = 0; i < 3; i++) {
        wbar[i] = e->wsum[i] / (float)p->window_steps;
    }
    if (e->have_prev) {
        float dw[3], jdw[3], y[3], h[3], hy[3];
        for (int i = 0; i < 3; i++) {
            dw[i] = wbar[i] - e->wbar_prev[i];
        }
        jmul(jdw, p, dw);
        for (int i = 0; i < 3; i++) {
            y[i] = (jdw[i] + e->t_prev[i] + e->t1[i]) * 1e9f;
            h[i] = e->h_prev[i] + e->h1[i];
        }
        const float hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
        cross(hy, h, y);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                e->l[i][j] += (i == j ? hh : 0.0f) - h[i] * h[j];
            }
            e->g[i] += hy[i];
        }
        e->cnt.intervals++;
    }
    memcpy(e->wbar_prev, wbar, sizeof(wbar));
    memcpy(e->t_prev, e->t2, sizeof(e->t2));
    memcpy(e->h_prev, e->h2, sizeof(e->h2));
    memset(e->wsum, 0, sizeof(e->wsum));
    memset(e->t1, 0, sizeof(e->t1));
    memset(e->t2, 0, sizeof(e->t2));
    memset(e->h1, 0, sizeof(e->h1));
    memset(e->h2, 0, sizeof(e->h2));
    e->have_prev = true;
    e->n = 0u;
    return ADCS_OK;
}

adcs_status_t rdip_float_estimate(rdip_float_out_t *out, const rdip_float_t *e,
                                  const rdip_params_t *p)
{
    if (out == 0 || e == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    if (rdip_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    memset(out, 0, sizeof(*out));
    out->intervals = e->cnt.intervals;
    if (e->cnt.intervals < 3u) {
        return ADCS_E_STATE;
    }
    /* normalise by the largest diagonal entry (the determinant of the raw sums overflows a
     * float), then the adjugate */
    float s = fmaxf(e->l[0][0], fmaxf(e->l[1][1], e->l[2][2]));
    if (!(s > 0.0f)) {
        return ADCS_E_STATE;
    }
    s = 1.0f / s;
    float a[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = e->l[i][j] * s;
        }
    }
    float c[3][3];
    c[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    c[0][1] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
    c[0][2] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    c[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    c[1][2] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    c[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    c[1][0] = c[0][1];
    c[2][0] = c[0][2];
    c[2][1] = c[1][2];
    const float det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
    if (!(det > 1e-12f)) {
        return ADCS_E_STATE;
    }
    float m[3], sg[3];
    const float sy = (float)p->sigma_y_fnms * 1e-15f * 1e9f; /* [1e-9 N m s] */
    bool ok = e->cnt.intervals >= p->min_intervals;
    for (int i = 0; i < 3; i++) {
        m[i] = (c[i][0] * e->g[0] + c[i][1] * e->g[1] + c[i][2] * e->g[2]) * s / det;
        sg[i] = sy * sqrtf(c[i][i] * s / det);
        ok = ok && sg[i] * 1e6f < (float)p->sigma_valid_uAm2;
    }
    out->m_res_Am2 = (vec3_fl_t){m[0], m[1], m[2]};
    out->sigma_Am2 = (vec3_fl_t){sg[0], sg[1], sg[2]};
    out->valid = ok;
    return ADCS_OK;
}
