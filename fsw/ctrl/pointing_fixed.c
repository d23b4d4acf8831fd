/*
 * Energy-based magnetic pointing, fixed point (no float, no libm). Law, energy and proof:
 * adcs/pointing.h. Formats: q Q1.30, unit vectors Q1.30, rates Q3.28, field Q19.12, W x B
 * Q19.12, gain Q3.28, dipole Q7.24, inertia Q11.20, energy int64 Q23.40. Every int64 product
 * whose bound depends on the inputs goes through ctrl_mul64_sat and raises ADCS_E_SATURATED.
 */
#include "adcs/pointing.h"

#include <stddef.h>

#include "adcs/qformat.h"
#define ADCS_NUM_FIXED
#include "ctrl_fixed.h"

static void ctrl_fx_get(int32_t a[3], const vec3_fx_t *v)
{
    a[0] = v->x;
    a[1] = v->y;
    a[2] = v->z;
}

static void ctrl_fx_put(vec3_fx_t *v, const int32_t a[3])
{
    v->x = a[0];
    v->y = a[1];
    v->z = a[2];
}

adcs_status_t pointing_fixed_params_validate(const pointing_fixed_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    int32_t in[3], lim[3];
    ctrl_fx_get(in, &p->inertia_kgm2);
    ctrl_fx_get(lim, &p->m_max_Am2);
    if (!(in[2] > 0 && in[0] >= in[2] && in[1] >= in[0])) {
        return ADCS_E_PARAM;
    }
    if (p->k_Am2_per_radsnT <= 0 || p->k_Am2_per_radsnT > 79 * (FX_ONE(FX_PGAIN_FRAC) / 10)) {
        return ADCS_E_PARAM;
    }
    if (p->sat != CTRL_SAT_PER_AXIS && p->sat != CTRL_SAT_SCALE) {
        return ADCS_E_PARAM;
    }
    for (int i = 0; i < 3; i++) {
        if (lim[i] <= 0 || lim[i] > 100 * FX_ONE(FX_DIPOLE_FRAC)) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

/* q_a q_b [Q1.30 * Q1.30 = Q60] -> Q30. */
static int64_t qq(int32_t a, int32_t b)
{
    return (int64_t)a * b;
}

/* j_o, k_o [Q1.30]: columns 2 and 3 of A(q_po) of eq. (3.32) (adcs/quat.h). */
static void lvlh_axes(const quat_fx_t *q, int32_t j[3], int32_t k[3], bool *sat)
{
    mat3_fx_t a;
    if (fx_quat_to_mat(&a, q) != ADCS_OK) {
        *sat = true;
    }
    for (int r = 0; r < 3; r++) {
        j[r] = a.m[r][1];
        k[r] = a.m[r][2];
    }
}

/* |q|^2 within 1 +- 0.02: squares shifted to Q58 so that four of them cannot overflow. */
static bool quat_norm_ok(const quat_fx_t *q)
{
    const int32_t c[4] = {q->q0, q->q1, q->q2, q->q3};
    int64_t n2 = 0;
    for (int i = 0; i < 4; i++) {
        n2 += qq(c[i], c[i]) >> 2;
    }
    const int64_t one = (int64_t)1 << (2 * FX_QUAT_FRAC - 2);
    return n2 > one - one / 50 && n2 < one + one / 50;
}

/* W_po = W_pi + w_o j_o [Q3.28], eq. (4.28). */
static void rate_po(const vec3_fx_t *w_pi, const int32_t j[3], int32_t w_o, int32_t w_po[3],
                    bool *sat)
{
    int32_t w[3];
    ctrl_fx_get(w, w_pi);
    for (int i = 0; i < 3; i++) {
        int32_t wj = fx_mul(w_o, j[i], FX_UNIT_FRAC, sat);
        w_po[i] = fx_add(w[i], wj, sat);
    }
}

adcs_status_t pointing_fixed_step(const pointing_fixed_params_t *p, const vec3_fx_t *w_pi_p_rad_s,
                                  const quat_fx_t *q_po, int32_t w_o_rad_s, const vec3_fx_t *b_p_nT,
                                  vec3_fx_t *m_Am2)
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || b_p_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (vec3_fx_t){0, 0, 0};
    if (!quat_norm_ok(q_po)) {
        return ADCS_E_ZERO_NORM;
    }
    bool sat = false;
    int32_t j[3], k[3], w[3];
    lvlh_axes(q_po, j, k, &sat);
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w, &sat);
    /* c = W_po x B: Q28 * Q12 = Q40 (each product < 2^61 for |W| < 8, |B| < 2^19, so the
     * difference fits int64), to Q12 by >> 28. */
    int32_t b[3], lim[3], m[3];
    ctrl_fx_get(b, b_p_nT);
    ctrl_fx_get(lim, &p->m_max_Am2);
    int64_t c40[3];
    c40[0] = (int64_t)w[1] * b[2] - (int64_t)w[2] * b[1];
    c40[1] = (int64_t)w[2] * b[0] - (int64_t)w[0] * b[2];
    c40[2] = (int64_t)w[0] * b[1] - (int64_t)w[1] * b[0];
    for (int i = 0; i < 3; i++) {
        int32_t c = fx_sat32(ctrl_rshift64(c40[i], FX_RATE_FRAC + FX_FIELD_FRAC - FX_RATE_FIELD_FRAC), &sat);
        /* m = k c: Q28 * Q12 -> Q24 by >> 16. */
        m[i] = fx_mul(p->k_Am2_per_radsnT, c, FX_PGAIN_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC, &sat);
    }
    /* An internal clip above keeps sign(m_i) = sign(c_i) (fx_sat32 is monotone), so the
     * dH/dt <= 0 argument survives it as it survives the coil limits. */
    bool clipped = ctrl_sat_fixed(m, lim, p->sat);
    ctrl_fx_put(m_Am2, m);
    return (clipped || sat) ? ADCS_E_SATURATED : ADCS_OK;
}

adcs_status_t pointing_fixed_energy(const pointing_fixed_params_t *p,
                                    const vec3_fx_t *w_pi_p_rad_s, const quat_fx_t *q_po,
                                    int32_t w_o_rad_s, int64_t *h_J)
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || h_J == NULL) {
        return ADCS_E_NULL;
    }
    *h_J = 0;
    if (!quat_norm_ok(q_po)) {
        return ADCS_E_ZERO_NORM;
    }
    bool sat = false;
    int32_t j[3], k[3], w[3];
    lvlh_axes(q_po, j, k, &sat);
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w, &sat);
    int32_t in[3];
    ctrl_fx_get(in, &p->inertia_kgm2);

    /* E_kin = 1/2 sum I_i W_i^2: W_i^2 Q56 (< 2^62) -> Q36; I_i W_i^2 Q20 * Q36 = Q56
     * (saturating beyond 2^63, i.e. 64 J); the half and the step to Q40 in one shift of 17.
     * Q36 keeps a 1e-3 rad/s rate to 1.5e-5 and costs at most 2^-37 I J per axis. */
    int64_t e_kin = 0;
    for (int i = 0; i < 3; i++) {
        int64_t w2_36 = fx_rshift_round((int64_t)w[i] * w[i], 2u * FX_RATE_FRAC - 36u);
        int64_t iw2_56 = ctrl_mul64_sat(w2_36, in[i], &sat);
        e_kin = ctrl_add64_sat(e_kin, ctrl_rshift64(iw2_56, 36u + FX_INERTIA_FRAC - FX_ENERGY_FRAC + 1u), &sat);
    }

    /* The inertia differences times squared unit-vector components, as in pointing_float.c:
     *   gg = (I_x - I_z) k_x^2 + (I_y - I_z) k_y^2 + I_z (|k|^2 - 1)
     *   gy = (I_y - I_x) j_x^2 + (I_y - I_z) j_z^2 - I_y (|j|^2 - 1)
     * squares Q60 -> Q30; inertia Q20 * Q30 = Q50 (< 2^62); sums Q50 -> Q30. */
    const unsigned u2 = 2u * FX_UNIT_FRAC - FX_UNIT_FRAC;
    int64_t kx2 = fx_rshift_round(qq(k[0], k[0]), u2), ky2 = fx_rshift_round(qq(k[1], k[1]), u2);
    int64_t kz2 = fx_rshift_round(qq(k[2], k[2]), u2);
    int64_t jx2 = fx_rshift_round(qq(j[0], j[0]), u2), jy2 = fx_rshift_round(qq(j[1], j[1]), u2);
    int64_t jz2 = fx_rshift_round(qq(j[2], j[2]), u2);
    int64_t one = (int64_t)1 << FX_UNIT_FRAC;
    int64_t dxz = (int64_t)in[0] - in[2], dyz = (int64_t)in[1] - in[2], dyx = (int64_t)in[1] - in[0];
    int64_t gg50 = dxz * kx2 + dyz * ky2 + (int64_t)in[2] * (kx2 + ky2 + kz2 - one);
    int64_t gy50 = dyx * jx2 + dyz * jz2 - (int64_t)in[1] * (jx2 + jy2 + jz2 - one);
    const unsigned to30 = FX_INERTIA_FRAC + FX_UNIT_FRAC - 30u;
    int64_t gg30 = ctrl_rshift64(gg50, to30);
    int64_t gy30 = ctrl_rshift64(gy50, to30);

    /* w_o^2 x (3/2 gg + 1/2 gy): t = (3 gg + gy) [Q30] * w_o [Q28] -> Q30; t * w_o -> Q58;
     * the half and the step to Q40 in one shift of 19. */
    int64_t t30 = ctrl_add64_sat(ctrl_mul64_sat(gg30, 3, &sat), gy30, &sat);
    int64_t t_w = ctrl_rshift64(ctrl_mul64_sat(t30, w_o_rad_s, &sat), FX_RATE_FRAC);
    int64_t e_pot = ctrl_rshift64(ctrl_mul64_sat(t_w, w_o_rad_s, &sat),
                                  30u + FX_RATE_FRAC - FX_ENERGY_FRAC + 1u);
    *h_J = ctrl_add64_sat(e_kin, e_pot, &sat);
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}
