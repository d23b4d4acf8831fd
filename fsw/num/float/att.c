/* Attitude kinematics and propagation, single precision (att.h). Conventions: fsw/README.md. */
#include "adcs/att.h"

#include <math.h>

#include "internal.h"

adcs_status_t fl_att_quat_deriv(quat_fl_t *qdot, const quat_fl_t *q_sr, const vec3_fl_t *w_sr)
{
    if (qdot == 0 || q_sr == 0 || w_sr == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q_sr) || !fl_ok3(w_sr)) {
        return ADCS_E_NAN;
    }
    /* eq. (4.27): q0' = -1/2 <W, q>, q' = 1/2 q0 W - 1/2 W x q  (= 1/2 q (0, W), eq. 3.12) */
    const quat_fl_t w = {0.0f, 0.5f * w_sr->x, 0.5f * w_sr->y, 0.5f * w_sr->z};
    return fl_quat_mul(qdot, q_sr, &w);
}

adcs_status_t fl_att_mat_deriv(mat3_fl_t *adot, const mat3_fl_t *a_sr, const vec3_fl_t *w_sr)
{
    if (adot == 0 || a_sr == 0 || w_sr == 0) {
        return ADCS_E_NULL;
    }
    mat3_fl_t s;
    const adcs_status_t st = fl_mat3_skew(&s, w_sr);
    if (st != ADCS_OK) {
        return st;
    }
    return fl_mat3_mul(adot, &s, a_sr); /* eq. (4.17): A' = S(W) A */
}

/* q+ = normalise(q + q d): d = exp(h) - 1 (exact) or (0, h) (first order), h = W dt / 2. */
static adcs_status_t prop(quat_fl_t *q_next, const quat_fl_t *q, const vec3_fl_t *w,
                          uint32_t dt_us, bool exact)
{
    if (q_next == 0 || q == 0 || w == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok4(q) || !fl_ok3(w)) {
        return ADCS_E_NAN;
    }
    if (dt_us == 0u || dt_us > ATT_DT_MAX_US) {
        return ADCS_E_RANGE;
    }
    const float k = 0.5e-6f * (float)dt_us; /* dt / 2 [s] */
    const vec3_fl_t h = {w->x * k, w->y * k, w->z * k};
    const float x = sqrtf(h.x * h.x + h.y * h.y + h.z * h.z);
    if (!(2.0f * x <= ATT_STEP_MAX_RAD)) {
        return ADCS_E_RANGE;
    }
    quat_fl_t d = {0.0f, h.x, h.y, h.z};
    if (exact) {
        /* exp((0, h)) - 1 = (cos x - 1, sin(x)/x h); cos x - 1 = -2 sin^2(x/2) keeps its
         * relative precision for small x */
        const float sx2 = sinf(0.5f * x);
        const float sinc = (x < 1e-4f) ? 1.0f - x * x / 6.0f : sinf(x) / x;
        d.q0 = -2.0f * sx2 * sx2;
        d.q1 *= sinc;
        d.q2 *= sinc;
        d.q3 *= sinc;
    }
    quat_fl_t qd;
    const adcs_status_t st = fl_quat_mul(&qd, q, &d);
    if (st != ADCS_OK) {
        return st;
    }
    const quat_fl_t r = {q->q0 + qd.q0, q->q1 + qd.q1, q->q2 + qd.q2, q->q3 + qd.q3};
    return fl_quat_normalize(q_next, &r);
}

adcs_status_t fl_att_prop_first_order(quat_fl_t *q_next, const quat_fl_t *q_sr,
                                      const vec3_fl_t *w_sr, uint32_t dt_us)
{
    return prop(q_next, q_sr, w_sr, dt_us, false);
}

adcs_status_t fl_att_prop_exp(quat_fl_t *q_next, const quat_fl_t *q_sr, const vec3_fl_t *w_sr,
                              uint32_t dt_us)
{
    return prop(q_next, q_sr, w_sr, dt_us, true);
}

adcs_status_t fl_att_rate_lvlh(vec3_fl_t *w_po, const vec3_fl_t *w_pi, const quat_fl_t *q_po,
                               float w_o_rad_s)
{
    if (w_po == 0 || w_pi == 0 || q_po == 0) {
        return ADCS_E_NULL;
    }
    if (!fl_ok3(w_pi) || !isfinite(w_o_rad_s)) {
        return ADCS_E_NAN;
    }
    mat3_fl_t a;
    const adcs_status_t st = fl_quat_to_mat(&a, q_po);
    if (st != ADCS_OK) {
        return st;
    }
    /* eq. (4.28): W_po = W_pi + w_o j_o, j_o = second column of A(q_po) (3.31) */
    w_po->x = w_pi->x + w_o_rad_s * a.m[0][1];
    w_po->y = w_pi->y + w_o_rad_s * a.m[1][1];
    w_po->z = w_pi->z + w_o_rad_s * a.m[2][1];
    return ADCS_OK;
}
