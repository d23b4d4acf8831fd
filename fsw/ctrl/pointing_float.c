/* Energy-based magnetic pointing, single precision. Law, energy and proof: adcs/pointing.h. */
#include "adcs/pointing.h"

#include <math.h>
#include <stddef.h>

#define ADCS_NUM_FLOAT
#include "ctrl_float.h"

static void ctrl_fl_get(float a[3], const vec3_fl_t *v)
{
    a[0] = v->x;
    a[1] = v->y;
    a[2] = v->z;
}

static void ctrl_fl_put(vec3_fl_t *v, const float a[3])
{
    v->x = a[0];
    v->y = a[1];
    v->z = a[2];
}

adcs_status_t pointing_float_params_validate(const pointing_float_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    float in[3], lim[3];
    ctrl_fl_get(in, &p->inertia_kgm2);
    ctrl_fl_get(lim, &p->m_max_Am2);
    if (!(in[2] > 0.0f && in[0] >= in[2] && in[1] >= in[0] && in[1] <= 2048.0f)) {
        return ADCS_E_PARAM;
    }
    if (!(p->k_Am2_per_radsnT > 0.0f && p->k_Am2_per_radsnT <= 7.9f)) {
        return ADCS_E_PARAM;
    }
    if (p->sat != CTRL_SAT_PER_AXIS && p->sat != CTRL_SAT_SCALE) {
        return ADCS_E_PARAM;
    }
    for (int i = 0; i < 3; i++) {
        if (!(lim[i] > 0.0f && lim[i] <= 100.0f)) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

/* j_o, k_o: second and third columns of A(q_po) of eq. (3.32) (adcs/quat.h). */
static adcs_status_t lvlh_axes(const quat_fl_t *q, float j[3], float k[3])
{
    mat3_fl_t a;
    adcs_status_t st = fl_quat_to_mat(&a, q);
    for (int r = 0; r < 3; r++) {
        j[r] = a.m[r][1];
        k[r] = a.m[r][2];
    }
    return st;
}

/* Inputs finite, |q|^2 within 1 +- 0.02. */
static adcs_status_t check_in(const vec3_fl_t *w, const quat_fl_t *q, float w_o)
{
    if (!isfinite(w->x) || !isfinite(w->y) || !isfinite(w->z) || !isfinite(w_o)) {
        return ADCS_E_NAN;
    }
    if (!isfinite(q->q0) || !isfinite(q->q1) || !isfinite(q->q2) || !isfinite(q->q3)) {
        return ADCS_E_NAN;
    }
    float n2 = q->q0 * q->q0 + q->q1 * q->q1 + q->q2 * q->q2 + q->q3 * q->q3;
    if (!(n2 > 0.98f && n2 < 1.02f)) {
        return ADCS_E_ZERO_NORM;
    }
    return ADCS_OK;
}

/* W_po = W_pi + w_o j_o, eq. (4.28). */
static void rate_po(const vec3_fl_t *w_pi, const float j[3], float w_o, float w_po[3])
{
    float w[3];
    ctrl_fl_get(w, w_pi);
    for (int i = 0; i < 3; i++) {
        w_po[i] = w[i] + w_o * j[i];
    }
}

adcs_status_t pointing_float_step(const pointing_float_params_t *p, const vec3_fl_t *w_pi_p_rad_s,
                                  const quat_fl_t *q_po, float w_o_rad_s, const vec3_fl_t *b_p_nT,
                                  vec3_fl_t *m_Am2)
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || b_p_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (vec3_fl_t){0.0f, 0.0f, 0.0f};
    adcs_status_t st = check_in(w_pi_p_rad_s, q_po, w_o_rad_s);
    if (st != ADCS_OK) {
        return st;
    }
    float b[3], lim[3], m[3];
    ctrl_fl_get(b, b_p_nT);
    ctrl_fl_get(lim, &p->m_max_Am2);
    if (!isfinite(b[0]) || !isfinite(b[1]) || !isfinite(b[2])) {
        return ADCS_E_NAN;
    }
    float j[3], k[3], w[3];
    if ((st = lvlh_axes(q_po, j, k)) != ADCS_OK) {
        return st;
    }
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w);
    /* m = k (W_po x B): dH/dt = -k |W_po x B|^2 (adcs/pointing.h). */
    float g = p->k_Am2_per_radsnT;
    m[0] = g * (w[1] * b[2] - w[2] * b[1]);
    m[1] = g * (w[2] * b[0] - w[0] * b[2]);
    m[2] = g * (w[0] * b[1] - w[1] * b[0]);
    bool sat = ctrl_sat_float(m, lim, p->sat);
    ctrl_fl_put(m_Am2, m);
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}

adcs_status_t pointing_float_energy(const pointing_float_params_t *p,
                                    const vec3_fl_t *w_pi_p_rad_s, const quat_fl_t *q_po,
                                    float w_o_rad_s, float *h_J)
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || h_J == NULL) {
        return ADCS_E_NULL;
    }
    *h_J = 0.0f;
    adcs_status_t st = check_in(w_pi_p_rad_s, q_po, w_o_rad_s);
    if (st != ADCS_OK) {
        return st;
    }
    float j[3], k[3], w[3], in[3];
    if ((st = lvlh_axes(q_po, j, k)) != ADCS_OK) {
        return st;
    }
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w);
    ctrl_fl_get(in, &p->inertia_kgm2);
    float e_kin = 0.5f * (in[0] * w[0] * w[0] + in[1] * w[1] * w[1] + in[2] * w[2] * w[2]);
    /* k^T I k - I_z and I_y - j^T I j, written as sums of non-negative terms with a unit
     * vector's components so that they do not lose the small differences near the minimum:
     * k^T I k - I_z = (I_x - I_z) k_x^2 + (I_y - I_z) k_y^2 + I_z (|k|^2 - 1), and likewise. */
    float kk = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
    float jj = j[0] * j[0] + j[1] * j[1] + j[2] * j[2];
    float gg = (in[0] - in[2]) * k[0] * k[0] + (in[1] - in[2]) * k[1] * k[1] + in[2] * (kk - 1.0f);
    float gy = (in[1] - in[0]) * j[0] * j[0] + (in[1] - in[2]) * j[2] * j[2] - in[1] * (jj - 1.0f);
    float w2 = w_o_rad_s * w_o_rad_s;
    *h_J = e_kin + 1.5f * w2 * gg + 0.5f * w2 * gy;
    return ADCS_OK;
}
