/*
 * Onboard orbit, single precision (adcs/orb.h): the phases are the shared integer ones, the
 * trigonometry and the vectors float.
 */
#include <math.h>

#include "adcs/orb.h"
#include "adcs/qformat.h"

static float phase_rad(uint64_t phase)
{
    const int32_t s = (int32_t)(uint32_t)(phase >> (FX_PHASE_FRAC - FX_TURN_FRAC)); /* Q32 */
    return (float)s * (6.2831853071795864f / (float)FX_ONE64(FX_TURN_FRAC));
}

adcs_status_t orb_float_init(orb_float_t *o, const orb_uplink_t *u)
{
    if (o == 0 || u == 0) {
        return ADCS_E_NULL;
    }
    const float i = (float)u->i_q28 / (float)FX_ONE(FX_ANGLE_FRAC);
    const float e = (float)u->e_q30 / (float)FX_ONE(FX_UNIT_FRAC);
    o->sin_i = sinf(i);
    o->cos_i = cosf(i);
    o->e = e;
    const int32_t ci = (int32_t)lrintf(o->cos_i * (float)FX_ONE(FX_UNIT_FRAC));
    const int32_t sq = (int32_t)lrintf(sqrtf(1.0f - e * e) * (float)FX_ONE(FX_UNIT_FRAC));
    return orb_init_common(&o->o, u, ci, sq);
}

adcs_status_t orb_float_at(const orb_float_t *of, uint64_t t_us, orb_float_state_t *s)
{
    if (of == 0 || s == 0) {
        return ADCS_E_NULL;
    }
    const orb_t *o = &of->o;
    orb_phases_t ph;
    orb_phases(o, t_us, &ph);
    const float e = of->e;
    const float mm = phase_rad(ph.m), sm = sinf(mm), cm = cosf(mm);
    const float u = phase_rad(ph.argp + ph.m) + 2.0f * e * sm;
    const float su = sinf(u), cu = cosf(u);
    const float rr = phase_rad(ph.raan), sr = sinf(rr), cr = cosf(rr);
    const float th = phase_rad(ph.era), se = sinf(th), ce = cosf(th);
    const float si = of->sin_i, ci = of->cos_i;
    const vec3_fl_t r = {cr * cu - sr * su * ci, sr * cu + cr * su * ci, su * si};
    const vec3_fl_t t = {-cr * su - sr * cu * ci, -sr * su + cr * cu * ci, cu * si};
    const vec3_fl_t h = {sr * si, -cr * si, ci};
    s->r_hat_i = r;
    s->a_oi = (mat3_fl_t){{{t.x, t.y, t.z}, {-h.x, -h.y, -h.z}, {-r.x, -r.y, -r.z}}};
    s->q_oi = (quat_fl_t){1.0f, 0.0f, 0.0f, 0.0f}; /* if the matrix gives none */
    const adcs_status_t st = fl_quat_from_mat(&s->q_oi, &s->a_oi);
    if (s->q_oi.q0 < 0.0f) {
        s->q_oi = (quat_fl_t){-s->q_oi.q0, -s->q_oi.q1, -s->q_oi.q2, -s->q_oi.q3};
    }
    s->r_m = (float)o->up.a_m * (1.0f - e * cm);
    const float rx = s->r_m * r.x, ry = s->r_m * r.y, rz = s->r_m * r.z;
    s->r_i_m[0] = rx;
    s->r_i_m[1] = ry;
    s->r_i_m[2] = rz;
    s->sin_era = se;
    s->cos_era = ce;
    s->r_e_m[0] = ce * rx + se * ry;
    s->r_e_m[1] = -se * rx + ce * ry;
    s->r_e_m[2] = rz;
    /* 2 pi 1e6 / 2^64: turn/us Q64 -> rad/s (2^64 as the exact float product of 2^32 2^32) */
    const float two32 = (float)FX_ONE64(FX_TURN_FRAC);
    const float rad_s_per_q64 = 6.2831853071795864e6f / (two32 * two32);
    s->w_o_rad_s = ((float)o->argp_dot + (float)o->m_dot * (1.0f + 2.0f * e * cm)) * rad_s_per_q64;
    s->year = (float)orb_year_q20(o, t_us) / (float)FX_ONE(FX_YEAR_FRAC);
    return st;
}
