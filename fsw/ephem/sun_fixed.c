/*
 * Onboard Sun model, fixed point (adcs/sun.h). Phases Q32 turns -> angles Q3.28 rad (a Q32
 * phase read as int32 is [-1/2, 1/2) turn; times 2 pi [Q3.28] and >> 32); sin/cos Q1.30
 * (fx_sincos, <= 2 LSB); the ecliptic terms 1.915 and 0.020 deg as Q32 turns times sin [Q1.30]
 * >> 30, added to the Q32 phase (wrapping, exact modulo a turn); s_i and the distance Q1.30.
 */
#include "adcs/fxmath.h"
#include "adcs/qformat.h"
#include "adcs/sun.h"

#define TWO_PI_Q28 1686629713LL     /* 2 pi [Q3.28] */
#define A1_Q32 22846840LL           /* 1.915 deg [turn, Q32] */
#define A2_Q32 238609LL             /* 0.020 deg [turn, Q32] */
#define COS_EPS_Q30 985138953LL     /* cos 23.439279 deg */
#define SIN_EPS_Q30 427109761LL
#define SUN_RADIUS_Q28 1248762      /* 0.004652 rad [Q3.28] */

static int32_t phase_q28(uint32_t ph)
{
    return (int32_t)(((int64_t)(int32_t)ph * TWO_PI_Q28) >> 32);
}

adcs_status_t sun_fixed_eci(vec3_fx_t *s_i, int32_t *dist_au_q30, const sun_params_t *p,
                            uint64_t t_us)
{
    uint32_t l, g;
    if (s_i == 0 || dist_au_q30 == 0) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = sun_phases(&l, &g, p, t_us);
    if (st != ADCS_OK) {
        return st;
    }
    int32_t sg, cg, sl, cl;
    (void)fx_sincos(&sg, &cg, phase_q28(g));
    /* sin 2g, cos 2g from the double-angle formulas [Q1.30] */
    const int32_t s2g = (int32_t)fx_rshift_round(2 * (int64_t)sg * cg, 30u);
    const int32_t c2g = (int32_t)fx_rshift_round((int64_t)cg * cg - (int64_t)sg * sg, 30u);
    const int64_t dl = fx_rshift_round(A1_Q32 * sg + A2_Q32 * s2g, 30u);
    const uint32_t lam = l + (uint32_t)(int32_t)dl;
    (void)fx_sincos(&sl, &cl, phase_q28(lam));
    s_i->x = cl;
    s_i->y = (int32_t)fx_rshift_round(COS_EPS_Q30 * sl, 30u);
    s_i->z = (int32_t)fx_rshift_round(SIN_EPS_Q30 * sl, 30u);
    /* R = 1.00014 - 0.01671 cos g - 0.00014 cos 2g [AU, Q1.30] */
    *dist_au_q30 = 1073892148 - (int32_t)fx_rshift_round(17942226LL * cg, 30u) -
                   (int32_t)fx_rshift_round(150324LL * c2g, 30u);
    return ADCS_OK;
}

adcs_status_t sun_fixed_visible(int32_t *frac_q30, const int32_t r_i_m[3], const vec3_fx_t *s_i)
{
    if (frac_q30 == 0 || r_i_m == 0 || s_i == 0) {
        return ADCS_E_NULL;
    }
    const vec3_fx_t r = {r_i_m[0], r_i_m[1], r_i_m[2]};
    int32_t rn;
    vec3_fx_t e;
    if (fx_vec3_norm(&rn, &r) != ADCS_OK || rn <= SUN_R_EARTH_M ||
        fx_vec3_normalize(&e, &r) != ADCS_OK) {
        return ADCS_E_RANGE;
    }
    /* e: towards the Earth's centre [Q1.30] */
    e.x = -e.x;
    e.y = -e.y;
    e.z = -e.z;
    vec3_fx_t x;
    int32_t d;
    (void)fx_vec3_cross(&x, &e, s_i, 30u);
    (void)fx_vec3_dot(&d, &e, s_i, 30u);
    int32_t xn, c, b;
    (void)fx_vec3_norm(&xn, &x);
    (void)fx_atan2(&c, xn, d);
    /* R / r [Q1.30]: R < r < 2^31 */
    const int32_t ratio = (int32_t)(((int64_t)SUN_R_EARTH_M << 30) / rn);
    (void)fx_asin(&b, ratio);
    const int64_t num = (int64_t)c - (b - SUN_RADIUS_Q28);
    int64_t f = (num * ((int64_t)1 << 30)) / (2 * SUN_RADIUS_Q28);
    f = f < 0 ? 0 : (f > (1LL << 30) ? (1LL << 30) : f);
    *frac_q30 = (int32_t)f;
    return ADCS_OK;
}
