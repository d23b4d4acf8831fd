/*
 * The onboard Sun model's fixed-point arithmetic (private to fsw/ephem/sun_num.c; twin:
 * sun_float.h). Phases Q32 turns -> angles Q3.28 rad (a Q32 phase read as int32 is
 * [-1/2, 1/2) turn; times 2 pi [Q3.28] and >> 32); sin/cos Q1.30 (fx_sincos, <= 2 LSB); the
 * ecliptic terms 1.915 and 0.020 deg as Q32 turns times sin [Q1.30] >> 30, added to the Q32
 * phase (wrapping, exact modulo a turn); s_i, the distance and the visible fraction Q1.30.
 */
#ifndef ADCS_EPHEM_SUN_FIXED_H
#define ADCS_EPHEM_SUN_FIXED_H

#include "adcs/fxmath.h"
#include "adcs/num.h"
#include "adcs/qformat.h"
#include "adcs/sun.h"
#include "adcs/vec3.h"

/* num_t: sin, cos, s_i, distance, fraction [Q1.30]; angles [Q3.28]. */
typedef int32_t sun_pos_t;    /* a position component [m] */

#define SUN_TWO_PI_Q28 1686629713LL  /* 2 pi [Q3.28] */
#define SUN_A1_Q32 22846840LL        /* 1.915 deg [turn, Q32] */
#define SUN_A2_Q32 238609LL          /* 0.020 deg [turn, Q32] */
#define SUN_COS_EPS_Q30 985138953LL  /* cos 23.439279 deg */
#define SUN_SIN_EPS_Q30 427109761LL
#define SUN_RADIUS_Q28 1248762       /* 0.004652 rad [Q3.28] */

static inline int32_t sun_k_phase_q28(uint32_t ph)
{
    return (int32_t)(((int64_t)(int32_t)ph * SUN_TWO_PI_Q28) >> 32);
}

/* sin, cos of the phase g [Q32 turn]. */
static inline void sun_k_sincos_phase(num_t *s, num_t *c, uint32_t ph)
{
    (void)fx_sincos(s, c, sun_k_phase_q28(ph));
}

/* sin 2g, cos 2g from the double-angle formulas. */
static inline void sun_k_double(num_t *s2, num_t *c2, num_t s, num_t c)
{
    *s2 = (int32_t)fx_rshift_round(2 * (int64_t)s * c, 30u);
    *c2 = (int32_t)fx_rshift_round((int64_t)c * c - (int64_t)s * s, 30u);
}

/* sin, cos of the ecliptic longitude lambda = L + 1.915 deg sin g + 0.020 deg sin 2g. */
static inline void sun_k_sincos_lambda(num_t *s, num_t *c, uint32_t l, num_t sg,
                                       num_t s2g)
{
    const int64_t dl = fx_rshift_round(SUN_A1_Q32 * sg + SUN_A2_Q32 * s2g, 30u);
    sun_k_sincos_phase(s, c, l + (uint32_t)(int32_t)dl);
}

/* The ecliptic unit vector (cos lambda, sin lambda, 0) in ECI. */
static inline void sun_k_equatorial(num_vec3_t *s_i, num_t sl, num_t cl)
{
    s_i->x = cl;
    s_i->y = (int32_t)fx_rshift_round(SUN_COS_EPS_Q30 * sl, 30u);
    s_i->z = (int32_t)fx_rshift_round(SUN_SIN_EPS_Q30 * sl, 30u);
}

/* R = 1.00014 - 0.01671 cos g - 0.00014 cos 2g [AU]. */
static inline num_t sun_k_dist(num_t cg, num_t c2g)
{
    return 1073892148 - (int32_t)fx_rshift_round(17942226LL * cg, 30u) -
           (int32_t)fx_rshift_round(150324LL * c2g, 30u);
}

/* Every input is a number (always, in integers). */
static inline bool sun_k_finite(const sun_pos_t r_i_m[3], const num_vec3_t *s_i)
{
    (void)r_i_m;
    (void)s_i;
    return true;
}

/* |v| in the format of v. */
static inline adcs_status_t sun_k_norm(num_t *n, const num_vec3_t *v) { return fx_vec3_norm(n, v); }

/* |r| [m] above the Earth's radius. */
static inline bool sun_k_above_earth(num_t r_m) { return r_m > SUN_R_EARTH_M; }

/* The unit vector towards the Earth's centre, -r / |r| [Q1.30]. */
static inline adcs_status_t sun_k_down(num_vec3_t *e, const num_vec3_t *r, num_t r_m)
{
    (void)r_m;
    const adcs_status_t st = fx_vec3_normalize(e, r);
    e->x = -e->x;
    e->y = -e->y;
    e->z = -e->z;
    return st;
}

static inline void sun_k_cross(num_vec3_t *x, const num_vec3_t *a, const num_vec3_t *b)
{
    (void)fx_vec3_cross(x, a, b, 30u);
}

/* *d = a . b of two unit vectors [Q1.30]: num_unit_dot's product, written through d. */
static inline void sun_k_dot(num_t *d, const num_vec3_t *a, const num_vec3_t *b)
{
    (void)fx_vec3_dot(d, a, b, 30u);
}

/* The angle of (x, y) [Q3.28]. */
static inline num_t sun_k_atan2(num_t y, num_t x)
{
    num_t a;
    (void)fx_atan2(&a, y, x);
    return a;
}

/* The Earth's angular radius asin(R / r) [Q3.28]: R / r [Q1.30], R < r < 2^31. */
static inline num_t sun_k_earth_angle(num_t r_m)
{
    const int32_t ratio = (int32_t)(((int64_t)SUN_R_EARTH_M << 30) / r_m);
    num_t b;
    (void)fx_asin(&b, ratio);
    return b;
}

/* (c - (b - a)) / 2a clipped to [0, 1] [Q1.30], a the Sun's radius. */
static inline num_t sun_k_frac(num_t c, num_t b)
{
    const int64_t num = (int64_t)c - (b - SUN_RADIUS_Q28);
    int64_t f = (num * ((int64_t)1 << 30)) / (2 * SUN_RADIUS_Q28);
    f = f < 0 ? 0 : (f > (1LL << 30) ? (1LL << 30) : f);
    return (int32_t)f;
}

#endif /* ADCS_EPHEM_SUN_FIXED_H */
