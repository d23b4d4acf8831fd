/*
 * Onboard orbit (adcs/orb.h), one source for both number systems: the LVLH frame, the position
 * and the orbit rate from the integer phases and J2 rates of orb.c; the formats and the
 * trigonometry of each system are in the private pair orb_fixed.h / orb_float.h.
 */
#include "adcs/orb.h"

#if defined(ADCS_NUM_FIXED) && !defined(ADCS_NUM_FLOAT)
#include "orb_fixed.h"
#define orb_num_init orb_fixed_init /* adcs/orb.h */
#define orb_num_at orb_fixed_at
#elif defined(ADCS_NUM_FLOAT) && !defined(ADCS_NUM_FIXED)
#include "orb_float.h"
#define orb_num_init orb_float_init
#define orb_num_at orb_float_at
#else
#error "orb_num.c: compiled with exactly one of -DADCS_NUM_FIXED, -DADCS_NUM_FLOAT"
#endif

adcs_status_t orb_num_init(orb_num_orb_t *o, const orb_uplink_t *u)
{
    if (o == 0 || u == 0) {
        return ADCS_E_NULL;
    }
    int32_t ci_q30 = 0, sq_q30 = 0;
    const adcs_status_t st = orb_k_inclination(o, u, &ci_q30, &sq_q30);
    if (st != ADCS_OK) {
        return st;
    }
    return orb_init_common(&o->o, u, ci_q30, sq_q30);
}

adcs_status_t orb_num_at(const orb_num_orb_t *of, uint64_t t_us, orb_num_state_t *s)
{
    if (of == 0 || s == 0) {
        return ADCS_E_NULL;
    }
    const orb_t *o = &of->o;
    orb_phases_t ph;
    orb_phases(o, t_us, &ph);
    const num_t e = orb_k_e(of);
    num_t sm, cm, su, cu, sr, cr, se, ce, si, ci;
    adcs_status_t st = orb_k_sincos(&sm, &cm, orb_k_angle(ph.m));
    st = adcs_status_keep(st, orb_k_sincos(&su, &cu, orb_k_angle_u(ph.argp + ph.m, e, sm)));
    st = adcs_status_keep(st, orb_k_sincos(&sr, &cr, orb_k_angle(ph.raan)));
    st = adcs_status_keep(st, orb_k_sincos(&se, &ce, orb_k_angle(ph.era)));
    orb_k_inc(of, &si, &ci);
    /* r_hat, t_hat = d r_hat / du, h_hat in ECI */
    const num_vec3_t r = {orb_k_mul(cr, cu) - orb_k_mul3(sr, su, ci),
                          orb_k_mul(sr, cu) + orb_k_mul3(cr, su, ci), orb_k_mul(su, si)};
    const num_vec3_t t = {-orb_k_mul(cr, su) - orb_k_mul3(sr, cu, ci),
                          -orb_k_mul(sr, su) + orb_k_mul3(cr, cu, ci), orb_k_mul(cu, si)};
    const num_vec3_t h = {orb_k_mul(sr, si), -orb_k_mul(cr, si), ci};
    s->r_hat_i = r;
    s->a_oi = (num_mat3_t){{{t.x, t.y, t.z}, {-h.x, -h.y, -h.z}, {-r.x, -r.y, -r.z}}};
    s->q_oi = orb_k_quat_identity(); /* if the matrix gives none */
    st = adcs_status_keep(st, num_quat_from_mat(&s->q_oi, &s->a_oi));
    if (s->q_oi.q0 < 0) {
        s->q_oi = (num_quat_t){-s->q_oi.q0, -s->q_oi.q1, -s->q_oi.q2, -s->q_oi.q3};
    }
    orb_k_radius(s, o->up.a_m, e, cm);
    const num_wide_t rx = orb_k_pos(s, r.x), ry = orb_k_pos(s, r.y), rz = orb_k_pos(s, r.z);
    s->r_i_m[0] = rx;
    s->r_i_m[1] = ry;
    s->r_i_m[2] = rz;
    orb_k_earth(s, se, ce, rx, ry, rz);
    orb_k_rate_year(s, o, e, cm, t_us);
    return st;
}
