/*
 * Energy-based magnetic pointing (adcs/pointing.h: law, energy and proof), one source for both
 * number systems (adcs/num.h): the parameter check, the step and the Hamiltonian. The
 * arithmetic of each system (W_po x B and the gain in Q formats, the energy's terms with their
 * Q shifts, the input checks) is ctrl_fixed.h / ctrl_float.h.
 */
#include "adcs/pointing.h"

#include <stddef.h>

#include "adcs/num.h"

#ifdef ADCS_NUM_FIXED
#include "ctrl_fixed.h"
#define pointing_num_params_validate pointing_fixed_params_validate /* adcs/pointing.h */
#define pointing_num_step pointing_fixed_step
#define pointing_num_energy pointing_fixed_energy
#define pointing_num_tilt_validate pointing_fixed_tilt_validate
#define pointing_num_tilt_step pointing_fixed_tilt_step
#define ctrl_num_sat ctrl_sat_fixed /* adcs/ctrl.h */
typedef pointing_fixed_params_t pointing_num_params_t;
typedef pointing_fixed_tilt_t pointing_num_tilt_t;
#else
#include "ctrl_float.h"
#define pointing_num_params_validate pointing_float_params_validate
#define pointing_num_step pointing_float_step
#define pointing_num_energy pointing_float_energy
#define pointing_num_tilt_validate pointing_float_tilt_validate
#define pointing_num_tilt_step pointing_float_tilt_step
#define ctrl_num_sat ctrl_sat_float
typedef pointing_float_params_t pointing_num_params_t;
typedef pointing_float_tilt_t pointing_num_tilt_t;
#endif

/* Every range check is written as !(in range), so that a float NaN fails it. */
adcs_status_t pointing_num_params_validate(const pointing_num_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    const num_t in[3] = {p->inertia_kgm2.x, p->inertia_kgm2.y, p->inertia_kgm2.z};
    const num_t lim[3] = {p->m_max_Am2.x, p->m_max_Am2.y, p->m_max_Am2.z};
    if (!(in[2] > 0 && in[0] >= in[2] && in[1] >= in[0] && pointing_inertia_max_ok(in[1]))) {
        return ADCS_E_PARAM;
    }
    if (!(p->k_Am2_per_radsnT > 0 && p->k_Am2_per_radsnT <= POINTING_K_MAX)) {
        return ADCS_E_PARAM;
    }
    if (p->sat != CTRL_SAT_PER_AXIS && p->sat != CTRL_SAT_SCALE) {
        return ADCS_E_PARAM;
    }
    for (int i = 0; i < 3; i++) {
        if (!(lim[i] > 0 && lim[i] <= CTRL_DIPOLE_MAX)) {
            return ADCS_E_PARAM;
        }
    }
    return ADCS_OK;
}

/* i_o, j_o, k_o: columns 1, 2 and 3 of A(q_po) of eq. (3.32) (adcs/quat.h); i may be NULL. */
static adcs_status_t lvlh_axes(const num_quat_t *q, num_t *i, num_t j[3], num_t k[3], bool *sat)
{
    ctrl_mat3_t a;
    const adcs_status_t st = pointing_quat_to_mat(&a, q, sat);
    for (int r = 0; r < 3; r++) {
        if (i != NULL) {
            i[r] = a.m[r][0];
        }
        j[r] = a.m[r][1];
        k[r] = a.m[r][2];
    }
    return st;
}

/* W_po = W_pi + w_o j_o, eq. (4.28). */
static void rate_po(const num_vec3_t *w_pi, const num_t j[3], num_t w_o, num_t w_po[3],
                    bool *sat)
{
    const num_t w[3] = {w_pi->x, w_pi->y, w_pi->z};
    for (int i = 0; i < 3; i++) {
        w_po[i] = pointing_add_wj(w[i], w_o, j[i], sat);
    }
}

/* What both steps begin with: every pointer given, m zeroed, q_po usable, B finite; b and the
 * limits as arrays. */
static adcs_status_t step_in(const pointing_num_params_t *p, const num_vec3_t *w_pi, const num_quat_t *q,
                             num_t w_o, const num_vec3_t *b_p_nT, num_vec3_t *m_Am2, num_t b[3],
                             num_t lim[3])
{
    if (p == NULL || w_pi == NULL || q == NULL || b_p_nT == NULL || m_Am2 == NULL) {
        return ADCS_E_NULL;
    }
    *m_Am2 = (num_vec3_t){0, 0, 0};
    const adcs_status_t st = pointing_check_in(w_pi, q, w_o);
    if (st != ADCS_OK) {
        return st;
    }
    b[0] = b_p_nT->x;
    b[1] = b_p_nT->y;
    b[2] = b_p_nT->z;
    lim[0] = p->m_max_Am2.x;
    lim[1] = p->m_max_Am2.y;
    lim[2] = p->m_max_Am2.z;
    return pointing_finite(b) ? ADCS_OK : ADCS_E_NAN;
}

adcs_status_t pointing_num_step(const pointing_num_params_t *p, const num_vec3_t *w_pi_p_rad_s,
                                const num_quat_t *q_po, num_t w_o_rad_s, const num_vec3_t *b_p_nT,
                                num_vec3_t *m_Am2)
{
    num_t b[3], lim[3];
    adcs_status_t st = step_in(p, w_pi_p_rad_s, q_po, w_o_rad_s, b_p_nT, m_Am2, b, lim);
    if (st != ADCS_OK) {
        return st;
    }
    bool sat = false;
    num_t j[3], k[3], w[3], m[3];
    if ((st = lvlh_axes(q_po, NULL, j, k, &sat)) != ADCS_OK) {
        return st;
    }
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w, &sat);
    pointing_dipole(m, p->k_Am2_per_radsnT, w, b, &sat);
    const bool clipped = ctrl_num_sat(m, lim, p->sat);
    *m_Am2 = (num_vec3_t){m[0], m[1], m[2]};
    return (clipped || sat) ? ADCS_E_SATURATED : ADCS_OK;
}

adcs_status_t pointing_num_energy(const pointing_num_params_t *p, const num_vec3_t *w_pi_p_rad_s,
                                  const num_quat_t *q_po, num_t w_o_rad_s, pointing_energy_t *h_J)
{
    if (p == NULL || w_pi_p_rad_s == NULL || q_po == NULL || h_J == NULL) {
        return ADCS_E_NULL;
    }
    *h_J = 0;
    adcs_status_t st = pointing_check_in(w_pi_p_rad_s, q_po, w_o_rad_s);
    if (st != ADCS_OK) {
        return st;
    }
    bool sat = false;
    num_t j[3], k[3], w[3];
    if ((st = lvlh_axes(q_po, NULL, j, k, &sat)) != ADCS_OK) {
        return st;
    }
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w, &sat);
    const num_t in[3] = {p->inertia_kgm2.x, p->inertia_kgm2.y, p->inertia_kgm2.z};
    *h_J = pointing_hamiltonian(in, j, k, w, w_o_rad_s, &sat);
    return sat ? ADCS_E_SATURATED : ADCS_OK;
}

adcs_status_t pointing_num_tilt_validate(const pointing_tilt_params_t *t)
{
    if (t == NULL) {
        return ADCS_E_NULL;
    }
    return (t->on <= 1u && t->kp_pNm_rad <= TILT_GAIN_MAX && t->kd_nNms_rad <= TILT_GAIN_MAX &&
            t->ki_pNm_rad_s <= TILT_GAIN_MAX && t->n_i_max_pNm <= TILT_GAIN_MAX &&
            t->kdz_nNms_rad <= TILT_GAIN_MAX)
               ? ADCS_OK
               : ADCS_E_PARAM;
}

adcs_status_t pointing_num_tilt_step(pointing_num_tilt_t *s, const pointing_tilt_params_t *t,
                                     const pointing_num_params_t *p, const num_vec3_t *w_pi_p_rad_s,
                                     const num_quat_t *q_po, num_t w_o_rad_s, const num_vec3_t *b_p_nT,
                                     uint64_t t_us, num_vec3_t *m_Am2)
{
    if (s == NULL || t == NULL) {
        return ADCS_E_NULL;
    }
    num_t b[3], lim[3];
    adcs_status_t st = step_in(p, w_pi_p_rad_s, q_po, w_o_rad_s, b_p_nT, m_Am2, b, lim);
    if (st != ADCS_OK) {
        return st;
    }
    const bdot_b2_t b2 = bdot_b2(b);
    if (tilt_weak(b2)) {
        return ADCS_E_RANGE;
    }
    bool sat = false;
    num_t i[3], j[3], k[3], w[3], m[3];
    if ((st = lvlh_axes(q_po, i, j, k, &sat)) != ADCS_OK) {
        return st;
    }
    rate_po(w_pi_p_rad_s, j, w_o_rad_s, w, &sat);
    /* e = z_p x s k_o, s the sign of k_o,z (the nearer end of the vertical) */
    const num_t e[3] = {k[2] >= 0 ? -k[1] : k[1], k[2] >= 0 ? k[0] : -k[0], 0};
    /* the integral in LVLH over the time since the last call; a gap restarts it */
    uint32_t dt_us = 0u;
    if (!s->have || t_us <= s->t_us || t_us - s->t_us > TILT_GAP_MAX_US) {
        s->n_i[0] = s->n_i[1] = 0;
    } else {
        dt_us = (uint32_t)(t_us - s->t_us);
    }
    s->t_us = t_us;
    s->have = true;
    tilt_integrate(&s->n_i[0], t->ki_pNm_rad_s, tilt_dot2(i[0], i[1], e[0], e[1]), dt_us, t->n_i_max_pNm);
    tilt_integrate(&s->n_i[1], t->ki_pNm_rad_s, tilt_dot2(j[0], j[1], e[0], e[1]), dt_us, t->n_i_max_pNm);
    const tilt_torque_t ni[2] = {tilt_int_out(s->n_i[0]), tilt_int_out(s->n_i[1])};
    tilt_torque_t n[3];
    for (int r = 0; r < 3; r++) {
        n[r] = tilt_torque(t->kp_pNm_rad, e[r], r == 2 ? t->kdz_nNms_rad : t->kd_nNms_rad, w[r], i[r], j[r],
                           ni, &sat);
    }
    tilt_dipole(m, b, n, b2, &sat);
    const bool clipped = ctrl_num_sat(m, lim, p->sat);
    *m_Am2 = (num_vec3_t){m[0], m[1], m[2]};
    return (clipped || sat) ? ADCS_E_SATURATED : ADCS_OK;
}
