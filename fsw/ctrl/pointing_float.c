/* Energy-based magnetic pointing, single precision. Law, energy and proof: adcs/pointing.h. */
#include "adcs/pointing.h"

#include <math.h>
#include <stddef.h>

#include "ctrl_sat_float.h"

adcs_status_t pointing_float_params_validate(const pointing_float_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    const float *in = p->inertia_kgm2;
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
        if (!(p->m_max_Am2[i] > 0.0f && p->m_max_Am2[i] <= 100.0f)) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

/* j_o, k_o: second and third columns of A(q) of eq. (3.32),
 * A = (q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q), S of eq. (4.9). */
static void lvlh_axes(const float q[4], float j[3], float k[3])
{
    float q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
    j[0] = 2.0f * (q1 * q2 + q0 * q3);
    j[1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3;
    j[2] = 2.0f * (q2 * q3 - q0 * q1);
    k[0] = 2.0f * (q1 * q3 - q0 * q2);
    k[1] = 2.0f * (q2 * q3 + q0 * q1);
    k[2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
}

static adcs_status_t check_in(const float w[3], const float q[4], float w_o)
{
    for (int i = 0; i < 3; i++) {
        if (!isfinite(w[i])) {
            return ADCS_E_NAN;
        }
    }
    float n2 = 0.0f;
    for (int i = 0; i < 4; i++) {
        if (!isfinite(q[i])) {
            return ADCS_E_NAN;
        }
        n2 += q[i] * q[i];
    }
    if (!isfinite(w_o)) {
        return ADCS_E_NAN;
    }
    if (!(n2 > 0.98f && n2 < 1.02f)) {
        return ADCS_E_ZERO_NORM;
    }
    return ADCS_OK;
}

/* W_po = W_pi + w_o j_o, eq. (4.28). */
static void rate_po(const float w_pi[3], const float j[3], float w_o, float w_po[3])
{
    for (int i = 0; i < 3; i++) {
        w_po[i] = w_pi[i] + w_o * j[i];
    }
}

adcs_status_t pointing_float_step(const pointing_float_params_t *p, const float w_pi_p_rad_s[3],
                                  const float q_po[4], float w_o_rad_s, const float b_p_nT[3],
                                  float m_Am2[3])
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || b_p_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    m_Am2[0] = 0.0f;
    m_Am2[1] = 0.0f;
    m_Am2[2] = 0.0f;
    adcs_status_t st = check_in(w_pi_p_rad_s, q_po, w_o_rad_s);
    if (st != ADCS_OK) {
        return st;
    }
    if (!isfinite(b_p_nT[0]) || !isfinite(b_p_nT[1]) || !isfinite(b_p_nT[2])) {
        return ADCS_E_NAN;
    }
    float j[3], k[3], w[3];
    lvlh_axes(q_po, j, k);
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w);
    /* m = k (W_po x B): dH/dt = -k |W_po x B|^2 (adcs/pointing.h). */
    const float *b = b_p_nT;
    float g = p->k_Am2_per_radsnT;
    m_Am2[0] = g * (w[1] * b[2] - w[2] * b[1]);
    m_Am2[1] = g * (w[2] * b[0] - w[0] * b[2]);
    m_Am2[2] = g * (w[0] * b[1] - w[1] * b[0]);
    if (ctrl_sat_float(m_Am2, p->m_max_Am2, p->sat)) {
        return ADCS_E_SATURATED;
    }
    return ADCS_OK;
}

adcs_status_t pointing_float_energy(const pointing_float_params_t *p,
                                    const float w_pi_p_rad_s[3], const float q_po[4],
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
    float j[3], k[3], w[3];
    lvlh_axes(q_po, j, k);
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w);
    const float *in = p->inertia_kgm2;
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
