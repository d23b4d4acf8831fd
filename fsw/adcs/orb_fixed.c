/*
 * Onboard orbit, fixed point (adcs/orb.h).
 */
#include "adcs/fxmath.h"
#include "adcs/orb.h"
#include "adcs/qformat.h"

adcs_status_t orb_fixed_init(orb_fixed_t *o, const orb_uplink_t *u)
{
    if (o == 0 || u == 0) {
        return ADCS_E_NULL;
    }
    int32_t si = 0, ci = FX_ONE(FX_UNIT_FRAC);
    const adcs_status_t st = fx_sincos(&si, &ci, u->i_q28);
    if (st != ADCS_OK) {
        return st;
    }
    /* sqrt(1 - e^2) [Q30] from e^2 [Q60] */
    const int64_t e2_q60 = (int64_t)u->e_q30 * u->e_q30;
    const int32_t sq = (int32_t)fx_isqrt64((uint64_t)(((int64_t)1 << (2 * FX_UNIT_FRAC)) - e2_q60));
    o->sin_i_q30 = si;
    o->cos_i_q30 = ci;
    return orb_init_common(&o->o, u, ci, sq);
}

/* a b for Q1.30 a [Q1.30] b, truncated toward -inf (b of any format f: result Qf). */
static int32_t mul30(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b) >> FX_UNIT_FRAC);
}

adcs_status_t orb_fixed_at(const orb_fixed_t *of, uint64_t t_us, orb_fixed_state_t *s)
{
    if (of == 0 || s == 0) {
        return ADCS_E_NULL;
    }
    const orb_t *o = &of->o;
    orb_phases_t ph;
    orb_phases(o, t_us, &ph);
    const int32_t e = o->up.e_q30;
    int32_t sm, cm, su, cu, sr, cr, se, ce;
    adcs_status_t st = fx_sincos(&sm, &cm, orb_phase_rad_q28(ph.m));
    /* nu - M = 2 e sin M [rad, Q28]: e [Q30] sin M [Q30] >> 31 (the 2 folded into the shift) */
    const int32_t dnu_q28 = (int32_t)(((int64_t)e * sm) >> (FX_UNIT_FRAC + FX_UNIT_FRAC - FX_ANGLE_FRAC - 1));
    const uint64_t u_ph = ph.argp + ph.m + orb_rad_q28_phase(dnu_q28);
    st = adcs_status_keep(st, fx_sincos(&su, &cu, orb_phase_rad_q28(u_ph)));
    st = adcs_status_keep(st, fx_sincos(&sr, &cr, orb_phase_rad_q28(ph.raan)));
    st = adcs_status_keep(st, fx_sincos(&se, &ce, orb_phase_rad_q28(ph.era)));
    const int32_t si = of->sin_i_q30, ci = of->cos_i_q30;
    /* r_hat, t_hat = d r_hat / du, h_hat in ECI [Q30] */
    const vec3_fx_t r = {mul30(cr, cu) - mul30(sr, mul30(su, ci)),
                         mul30(sr, cu) + mul30(cr, mul30(su, ci)), mul30(su, si)};
    const vec3_fx_t t = {-mul30(cr, su) - mul30(sr, mul30(cu, ci)),
                         -mul30(sr, su) + mul30(cr, mul30(cu, ci)), mul30(cu, si)};
    const vec3_fx_t h = {mul30(sr, si), -mul30(cr, si), ci};
    s->r_hat_i = r;
    s->a_oi = (mat3_fx_t){{{t.x, t.y, t.z}, {-h.x, -h.y, -h.z}, {-r.x, -r.y, -r.z}}};
    s->q_oi = (quat_fx_t){FX_ONE(FX_QUAT_FRAC), 0, 0, 0}; /* if the matrix gives none */
    st = adcs_status_keep(st, fx_quat_from_mat(&s->q_oi, &s->a_oi));
    if (s->q_oi.q0 < 0) {
        s->q_oi = (quat_fx_t){-s->q_oi.q0, -s->q_oi.q1, -s->q_oi.q2, -s->q_oi.q3};
    }
    /* r = a (1 - e cos M) */
    const int64_t a = o->up.a_m;
    s->r_m = (int32_t)(a - ((a * mul30(e, cm)) >> FX_UNIT_FRAC));
    const int64_t rx = ((int64_t)s->r_m * r.x) >> FX_UNIT_FRAC,
                  ry = ((int64_t)s->r_m * r.y) >> FX_UNIT_FRAC,
                  rz = ((int64_t)s->r_m * r.z) >> FX_UNIT_FRAC;
    s->r_i_m[0] = (int32_t)rx;
    s->r_i_m[1] = (int32_t)ry;
    s->r_i_m[2] = (int32_t)rz;
    s->sin_era_q30 = se;
    s->cos_era_q30 = ce;
    /* r_e = R3(theta) r_i */
    s->r_e_m[0] = (int32_t)((ce * rx + se * ry) >> FX_UNIT_FRAC);
    s->r_e_m[1] = (int32_t)((-(int64_t)se * rx + (int64_t)ce * ry) >> FX_UNIT_FRAC);
    s->r_e_m[2] = (int32_t)rz;
    /* du/dt = dargp/dt + dM/dt (1 + 2 e cos M) */
    const int64_t ecm2 = 2 * (int64_t)mul30(e, cm); /* Q30 */
    const int64_t udot = o->argp_dot + o->m_dot + ((o->m_dot * ecm2) >> FX_UNIT_FRAC);
    s->w_o_q28 = orb_rate_rad_s_q28(udot);
    s->year_q20 = orb_year_q20(o, t_us);
    return st;
}
