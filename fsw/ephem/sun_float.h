/*
 * The onboard Sun model's single-precision arithmetic (private to fsw/ephem/sun_num.c; twin:
 * sun_fixed.h): the trigonometry of the formula on the integer phases.
 */
#ifndef ADCS_EPHEM_SUN_FLOAT_H
#define ADCS_EPHEM_SUN_FLOAT_H

#include <math.h>

#include "adcs/num.h"
#include "adcs/sun.h"
#include "adcs/vec3.h"

typedef float sun_pos_t;

#define SUN_TWO_PI_F 6.28318530718f
#define SUN_DEG_F (SUN_TWO_PI_F / 360.0f)
/* J2000 obliquity 23.439279 deg */
#define SUN_COS_EPS 0.91748213f
#define SUN_SIN_EPS 0.39777699f

/* A Q32 phase as an angle in [-pi, pi) [rad]. */
static inline float sun_k_phase_rad(uint32_t ph)
{
    return (float)(int32_t)ph * (SUN_TWO_PI_F / 4294967296.0f);
}

static inline void sun_k_sincos_phase(num_t *s, num_t *c, uint32_t ph)
{
    const float a = sun_k_phase_rad(ph);
    *s = sinf(a);
    *c = cosf(a);
}

static inline void sun_k_double(num_t *s2, num_t *c2, num_t s, num_t c)
{
    *s2 = 2.0f * s * c;
    *c2 = c * c - s * s;
}

static inline void sun_k_sincos_lambda(num_t *s, num_t *c, uint32_t l, num_t sg,
                                       num_t s2g)
{
    const float lam = sun_k_phase_rad(l) + (1.915f * sg + 0.020f * s2g) * SUN_DEG_F;
    *s = sinf(lam);
    *c = cosf(lam);
}

static inline void sun_k_equatorial(num_vec3_t *s_i, num_t sl, num_t cl)
{
    s_i->x = cl;
    s_i->y = SUN_COS_EPS * sl;
    s_i->z = SUN_SIN_EPS * sl;
}

static inline num_t sun_k_dist(num_t cg, num_t c2g)
{
    return 1.00014f - 0.01671f * cg - 0.00014f * c2g;
}

static inline bool sun_k_finite(const sun_pos_t r_i_m[3], const num_vec3_t *s_i)
{
    return isfinite(r_i_m[0]) && isfinite(r_i_m[1]) && isfinite(r_i_m[2]) && isfinite(s_i->x) &&
           isfinite(s_i->y) && isfinite(s_i->z);
}

/* |v|, written out (no check of v: the inputs are finite). */
static inline adcs_status_t sun_k_norm(num_t *n, const num_vec3_t *v)
{
    *n = sqrtf(v->x * v->x + v->y * v->y + v->z * v->z);
    return ADCS_OK;
}

static inline bool sun_k_above_earth(num_t r_m) { return r_m > (float)SUN_R_EARTH_M; }

/* -r / |r|, divided (not multiplied by 1 / |r|). */
static inline adcs_status_t sun_k_down(num_vec3_t *e, const num_vec3_t *r, num_t r_m)
{
    *e = (num_vec3_t){-r->x / r_m, -r->y / r_m, -r->z / r_m};
    return ADCS_OK;
}

/* a x b and a . b written out (the inputs are finite: no checks). */
static inline void sun_k_cross(num_vec3_t *x, const num_vec3_t *a, const num_vec3_t *b)
{
    *x = (num_vec3_t){a->y * b->z - a->z * b->y, a->z * b->x - a->x * b->z, a->x * b->y - a->y * b->x};
}

static inline void sun_k_dot(num_t *d, const num_vec3_t *a, const num_vec3_t *b) { *d = num_unit_dot(a, b); }

static inline num_t sun_k_atan2(num_t y, num_t x) { return atan2f(y, x); }

static inline num_t sun_k_earth_angle(num_t r_m) { return asinf((float)SUN_R_EARTH_M / r_m); }

static inline num_t sun_k_frac(num_t c, num_t b)
{
    const float a = SUN_RADIUS_RAD;
    const float f = (c - (b - a)) / (2.0f * a);
    return f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
}

#endif /* ADCS_EPHEM_SUN_FLOAT_H */
