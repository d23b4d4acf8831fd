/*
 * The onboard orbit's single-precision arithmetic (private to fsw/adcs/orb_num.c; twin:
 * orb_fixed.h): the phases are the shared integer ones, the trigonometry and the vectors float.
 */
#ifndef ADCS_ADCS_ORB_FLOAT_H
#define ADCS_ADCS_ORB_FLOAT_H

#include <math.h>

#include "adcs/num.h"
#include "adcs/orb.h"
#include "adcs/qformat.h"

typedef orb_float_t orb_num_orb_t;
typedef orb_float_state_t orb_num_state_t;

/* A phase [turn, Q64] as an angle [rad]. */
static inline float orb_k_angle(uint64_t phase)
{
    const int32_t s = (int32_t)(uint32_t)(phase >> (FX_PHASE_FRAC - FX_TURN_FRAC)); /* Q32 */
    return (float)s * (6.2831853071795864f / (float)FX_ONE64(FX_TURN_FRAC));
}

/* sin i, cos i, e into o; cos i and sqrt(1 - e^2) [Q1.30], rounded, for orb_init_common. */
static inline adcs_status_t orb_k_inclination(orb_float_t *o, const orb_uplink_t *u, int32_t *ci_q30,
                                              int32_t *sq_q30)
{
    const float i = (float)u->i_q28 / (float)FX_ONE(FX_ANGLE_FRAC);
    const float e = (float)u->e_q30 / (float)FX_ONE(FX_UNIT_FRAC);
    o->sin_i = sinf(i);
    o->cos_i = cosf(i);
    o->e = e;
    *ci_q30 = (int32_t)lrintf(o->cos_i * (float)FX_ONE(FX_UNIT_FRAC));
    *sq_q30 = (int32_t)lrintf(sqrtf(1.0f - e * e) * (float)FX_ONE(FX_UNIT_FRAC));
    return ADCS_OK;
}

static inline num_t orb_k_e(const orb_float_t *o) { return o->e; }

static inline void orb_k_inc(const orb_float_t *o, num_t *si, num_t *ci)
{
    *si = o->sin_i;
    *ci = o->cos_i;
}

static inline adcs_status_t orb_k_sincos(float *s, float *c, float a)
{
    *s = sinf(a);
    *c = cosf(a);
    return ADCS_OK;
}

/* The argument of latitude u = argp + M + 2 e sin M [rad]. */
static inline float orb_k_angle_u(uint64_t argp_m, num_t e, num_t sm)
{
    return orb_k_angle(argp_m) + 2.0f * e * sm;
}

static inline num_t orb_k_mul(num_t a, num_t b) { return a * b; }

/* (a b) c */
static inline num_t orb_k_mul3(num_t a, num_t b, num_t c) { return a * b * c; }

static inline num_quat_t orb_k_quat_identity(void) { return (num_quat_t){1.0f, 0.0f, 0.0f, 0.0f}; }

static inline void orb_k_radius(orb_float_state_t *s, int32_t a_m, num_t e, num_t cm)
{
    s->r_m = (float)a_m * (1.0f - e * cm);
}

static inline num_wide_t orb_k_pos(const orb_float_state_t *s, num_t u) { return s->r_m * u; }

static inline void orb_k_earth(orb_float_state_t *s, num_t se, num_t ce, num_wide_t rx,
                               num_wide_t ry, num_wide_t rz)
{
    s->sin_era = se;
    s->cos_era = ce;
    s->r_e_m[0] = ce * rx + se * ry;
    s->r_e_m[1] = -se * rx + ce * ry;
    s->r_e_m[2] = rz;
}

static inline void orb_k_rate_year(orb_float_state_t *s, const orb_t *o, num_t e, num_t cm,
                                   uint64_t t_us)
{
    /* 2 pi 1e6 / 2^64: turn/us Q64 -> rad/s (2^64 as the exact float product of 2^32 2^32) */
    const float two32 = (float)FX_ONE64(FX_TURN_FRAC);
    const float rad_s_per_q64 = 6.2831853071795864e6f / (two32 * two32);
    s->w_o_rad_s = ((float)o->argp_dot + (float)o->m_dot * (1.0f + 2.0f * e * cm)) * rad_s_per_q64;
    s->year = (float)orb_year_q20(o, t_us) / (float)FX_ONE(FX_YEAR_FRAC);
}

#endif /* ADCS_ADCS_ORB_FLOAT_H */
