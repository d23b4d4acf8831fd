/*
 * The onboard orbit's fixed-point arithmetic (private to fsw/adcs/orb_num.c; twin:
 * orb_float.h): sin/cos and unit vectors Q1.30 (fx_sincos on the Q3.28 angle of a phase),
 * products of two Q1.30 values truncated toward -inf, positions in metres.
 */
#ifndef ADCS_ADCS_ORB_FIXED_H
#define ADCS_ADCS_ORB_FIXED_H

#include "adcs/fxmath.h"
#include "adcs/num.h"
#include "adcs/orb.h"
#include "adcs/qformat.h"

/* num_t: sin, cos, e, unit components [Q1.30]; num_wide_t: a position component [m] before it
 * is stored. */
typedef orb_fixed_t orb_num_orb_t;
typedef orb_fixed_state_t orb_num_state_t;

/* sin i, cos i into o; cos i and sqrt(1 - e^2) [Q1.30] for orb_init_common. */
static inline adcs_status_t orb_k_inclination(orb_fixed_t *o, const orb_uplink_t *u, int32_t *ci_q30,
                                              int32_t *sq_q30)
{
    int32_t si = 0, ci = FX_ONE(FX_UNIT_FRAC);
    const adcs_status_t st = fx_sincos(&si, &ci, u->i_q28);
    if (st != ADCS_OK) {
        return st;
    }
    /* sqrt(1 - e^2) [Q30] from e^2 [Q60] */
    const int64_t e2_q60 = (int64_t)u->e_q30 * u->e_q30;
    *sq_q30 = (int32_t)fx_isqrt64((uint64_t)(((int64_t)1 << (2 * FX_UNIT_FRAC)) - e2_q60));
    o->sin_i_q30 = si;
    o->cos_i_q30 = ci;
    *ci_q30 = ci;
    return ADCS_OK;
}

static inline num_t orb_k_e(const orb_fixed_t *o) { return o->o.up.e_q30; }

static inline void orb_k_inc(const orb_fixed_t *o, num_t *si, num_t *ci)
{
    *si = o->sin_i_q30;
    *ci = o->cos_i_q30;
}

/* A phase [turn, Q64] as an angle [rad, Q3.28], and its sine and cosine [Q1.30]. */
#define orb_k_angle orb_phase_rad_q28
#define orb_k_sincos fx_sincos

/* The argument of latitude u = argp + M + (nu - M) [rad, Q3.28], nu - M = 2 e sin M [rad,
 * Q28]: e [Q30] sin M [Q30] >> 31 (the 2 folded into the shift), added as a phase. */
static inline int32_t orb_k_angle_u(uint64_t argp_m, num_t e, num_t sm)
{
    const int32_t dnu_q28 = (int32_t)(((int64_t)e * sm) >> (FX_UNIT_FRAC + FX_UNIT_FRAC - FX_ANGLE_FRAC - 1));
    return orb_phase_rad_q28(argp_m + orb_rad_q28_phase(dnu_q28));
}

/* a b for Q1.30 a [Q1.30] b, truncated toward -inf (b of any format f: result Qf). */
static inline num_t orb_k_mul(num_t a, num_t b)
{
    return (int32_t)(((int64_t)a * b) >> FX_UNIT_FRAC);
}

/* a (b c) */
static inline num_t orb_k_mul3(num_t a, num_t b, num_t c) { return orb_k_mul(a, orb_k_mul(b, c)); }

static inline num_quat_t orb_k_quat_identity(void)
{
    return (num_quat_t){FX_ONE(FX_QUAT_FRAC), 0, 0, 0};
}

/* r = a (1 - e cos M) [m]. */
static inline void orb_k_radius(orb_fixed_state_t *s, int32_t a_m, num_t e, num_t cm)
{
    const int64_t a = a_m;
    s->r_m = (int32_t)(a - ((a * orb_k_mul(e, cm)) >> FX_UNIT_FRAC));
}

/* The position component r u_k [m], u unit [Q1.30]. */
static inline num_wide_t orb_k_pos(const orb_fixed_state_t *s, num_t u)
{
    return ((int64_t)s->r_m * u) >> FX_UNIT_FRAC;
}

/* theta and r_e = R3(theta) r_i. */
static inline void orb_k_earth(orb_fixed_state_t *s, num_t se, num_t ce, num_wide_t rx,
                               num_wide_t ry, num_wide_t rz)
{
    s->sin_era_q30 = se;
    s->cos_era_q30 = ce;
    s->r_e_m[0] = (int32_t)((ce * rx + se * ry) >> FX_UNIT_FRAC);
    s->r_e_m[1] = (int32_t)((-(int64_t)se * rx + (int64_t)ce * ry) >> FX_UNIT_FRAC);
    s->r_e_m[2] = (int32_t)rz;
}

/* The orbit rate du/dt = dargp/dt + dM/dt (1 + 2 e cos M) [Q3.28] and the decimal year. */
static inline void orb_k_rate_year(orb_fixed_state_t *s, const orb_t *o, num_t e, num_t cm,
                                   uint64_t t_us)
{
    const int64_t ecm2 = 2 * (int64_t)orb_k_mul(e, cm); /* Q30 */
    const int64_t udot = o->argp_dot + o->m_dot + ((o->m_dot * ecm2) >> FX_UNIT_FRAC);
    s->w_o_q28 = orb_rate_rad_s_q28(udot);
    s->year_q20 = orb_year_q20(o, t_us);
}

#endif /* ADCS_ADCS_ORB_FIXED_H */
