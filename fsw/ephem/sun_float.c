/*
 * Onboard Sun model, single precision (adcs/sun.h): the trigonometry of the formula on the
 * integer phases.
 */
#include <math.h>

#include "adcs/sun.h"

#define TWO_PI_F 6.28318530718f
#define DEG_F (TWO_PI_F / 360.0f)
/* J2000 obliquity 23.439279 deg */
#define COS_EPS 0.91748213f
#define SIN_EPS 0.39777699f

/* A Q32 phase as an angle in [-pi, pi) [rad]. */
static float phase_rad(uint32_t ph)
{
    return (float)(int32_t)ph * (TWO_PI_F / 4294967296.0f);
}

adcs_status_t sun_float_eci(vec3_fl_t *s_i, float *dist_au, const sun_params_t *p, uint64_t t_us)
{
    uint32_t l, g;
    if (s_i == 0 || dist_au == 0) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = sun_phases(&l, &g, p, t_us);
    if (st != ADCS_OK) {
        return st;
    }
    const float gr = phase_rad(g);
    const float sg = sinf(gr), cg = cosf(gr);
    const float s2g = 2.0f * sg * cg, c2g = cg * cg - sg * sg;
    const float lam = phase_rad(l) + (1.915f * sg + 0.020f * s2g) * DEG_F;
    const float sl = sinf(lam), cl = cosf(lam);
    s_i->x = cl;
    s_i->y = COS_EPS * sl;
    s_i->z = SIN_EPS * sl;
    *dist_au = 1.00014f - 0.01671f * cg - 0.00014f * c2g;
    return ADCS_OK;
}

adcs_status_t sun_float_visible(float *frac, const float r_i_m[3], const vec3_fl_t *s_i)
{
    if (frac == 0 || r_i_m == 0 || s_i == 0) {
        return ADCS_E_NULL;
    }
    if (!isfinite(r_i_m[0]) || !isfinite(r_i_m[1]) || !isfinite(r_i_m[2]) || !isfinite(s_i->x) ||
        !isfinite(s_i->y) || !isfinite(s_i->z)) {
        return ADCS_E_NAN;
    }
    const float r = sqrtf(r_i_m[0] * r_i_m[0] + r_i_m[1] * r_i_m[1] + r_i_m[2] * r_i_m[2]);
    if (!(r > (float)SUN_R_EARTH_M)) {
        return ADCS_E_RANGE;
    }
    /* c: angle between the Sun and the Earth's centre (direction -r) seen from the spacecraft */
    const float ex = -r_i_m[0] / r, ey = -r_i_m[1] / r, ez = -r_i_m[2] / r;
    const float cx = ey * s_i->z - ez * s_i->y, cy = ez * s_i->x - ex * s_i->z,
                cz = ex * s_i->y - ey * s_i->x;
    const float c = atan2f(sqrtf(cx * cx + cy * cy + cz * cz), ex * s_i->x + ey * s_i->y + ez * s_i->z);
    const float b = asinf((float)SUN_R_EARTH_M / r);
    const float a = SUN_RADIUS_RAD;
    const float f = (c - (b - a)) / (2.0f * a);
    *frac = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
    return ADCS_OK;
}
