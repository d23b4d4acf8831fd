/*
 * Onboard orbit (adcs/orb.h): uplink check, phases and J2 rates. Integer only, both builds.
 */
#include <string.h>

#include "adcs/consts.h"
#include "adcs/fxmath.h"
#include "adcs/orb.h"
#include "adcs/qformat.h"

#define ORB_TWO_PI_Q28 ((int64_t)1686629713)     /* 2 pi [Q28 FX_ANGLE_FRAC] */
#define ORB_J2_Q40 ((int64_t)1190364274)         /* J2 = 1.08263e-3 (EGM96) [Q40 FX_ORB_FRAC] */
#define ORB_RE_M ((int64_t)ADCS_R_EARTH_WHOLE_M)  /* equatorial radius [m] */
#define ORB_MU_KM3_Q40 ((int64_t)ADCS_MU_EARTH_KM3_S2_Q40) /* 398600.4418 km^3/s^2 [Q40 FX_ORB_FRAC] */
#define ORB_US_PER_DAY ((uint64_t)86400000000u)
#define ORB_WE_Q64 ((int64_t)214088516)          /* 7.292115146706979e-5 rad/s [turn/us Q64 FX_PHASE_FRAC] */
#define ORB_TWO_PI_E6 ((int64_t)6283185)         /* 2 pi 1e6, turn/us -> rad/s */
#define ORB_A_MIN_M 6500000
#define ORB_A_MAX_M 43000000
#define ORB_YEAR_MIN_Q20 ((int32_t)1900 << FX_YEAR_FRAC)
#define ORB_YEAR_MAX_Q20 ((int32_t)2047 << FX_YEAR_FRAC) /* Q11.20 holds [-2048, 2048) */
/* One LSB of IGRF_YEAR_FRAC (2^-20 yr of 365.25 d) in microseconds, rounded. */
#define ORB_US_PER_YEAR_LSB ((uint64_t)30095964u)

int32_t orb_phase_rad_q28(uint64_t phase)
{
    const int32_t s = (int32_t)(uint32_t)(phase >> (FX_PHASE_FRAC - FX_TURN_FRAC)); /* Q32 */
    return (int32_t)(((int64_t)s * ORB_TWO_PI_Q28) >> FX_TURN_FRAC);
}

uint64_t orb_rad_q28_phase(int32_t rad_q28)
{
    const int64_t turns_q32 = ((int64_t)rad_q28 * FX_ONE64(FX_TURN_FRAC)) / ORB_TWO_PI_Q28;
    return (uint64_t)turns_q32 << (FX_PHASE_FRAC - FX_TURN_FRAC);
}

/* turn/us Q64 -> rad/s Q28: x 2 pi 1e6 / 2^36 (|x| < 2^40 for any orbit rate). */
int32_t orb_rate_rad_s_q28(int64_t rate_q64)
{
    return (int32_t)((rate_q64 * ORB_TWO_PI_E6) >> (FX_PHASE_FRAC - FX_RATE_FRAC));
}

int32_t orb_year_q20(const orb_t *o, uint64_t t_us)
{
    return o->up.year0_q20 + (int32_t)(t_us / ORB_US_PER_YEAR_LSB);
}

/* Mean motion rev/day Q32 -> turn/us Q64: n 2^32 / 86400e6, in two exact divisions: the
 * 2^32 as 2^27 (n < 2^37 rev/day Q32, so n 2^27 < 2^64) times 2^5 (the remainder below 2^37
 * times 2^5 stays below 2^64). */
#define ORB_N_SHIFT_HI 27
#define ORB_N_SHIFT_LO (FX_PHASE_FRAC - FX_REVDAY_FRAC - ORB_N_SHIFT_HI)
static int64_t n_turn_us(uint64_t n_q32)
{
    const uint64_t hi = n_q32 << ORB_N_SHIFT_HI;
    const uint64_t q = hi / ORB_US_PER_DAY, r = hi % ORB_US_PER_DAY;
    return (int64_t)((q << ORB_N_SHIFT_LO) + (r << ORB_N_SHIFT_LO) / ORB_US_PER_DAY);
}

static int32_t abs32(int32_t v)
{
    return v < 0 ? -v : v;
}

adcs_status_t orb_uplink_validate(const orb_uplink_t *u)
{
    if (u == 0) {
        return ADCS_E_NULL;
    }
    if (u->a_m < ORB_A_MIN_M || u->a_m > ORB_A_MAX_M || u->e_q30 < 0 ||
        u->e_q30 > FX_ONE(FX_UNIT_FRAC) / 10 || u->i_q28 < 0 || u->i_q28 > FX_PI_Q28 ||
        abs32(u->raan_q28) > FX_PI_Q28 || abs32(u->argp_q28) > FX_PI_Q28 ||
        abs32(u->m_q28) > FX_PI_Q28 || abs32(u->era0_q28) > FX_PI_Q28 ||
        u->year0_q20 < ORB_YEAR_MIN_Q20 || u->year0_q20 > ORB_YEAR_MAX_Q20 ||
        u->n_rev_day_q32 == 0u || u->j2 > 1u || u->n_rev_day_q32 >= ((uint64_t)32u << FX_REVDAY_FRAC)) {
        return ADCS_E_PARAM;
    }
    /* Kepler's third law: n^2 a^3 = mu within 1 % (n [rad/s, Q40], a [km]). */
    const int64_t n_q40 = (n_turn_us(u->n_rev_day_q32) * ORB_TWO_PI_E6) >> (FX_PHASE_FRAC - FX_ORB_FRAC);
    const int64_t n2_q40 = (n_q40 * n_q40) >> FX_ORB_FRAC;
    const int64_t a_km = ((int64_t)u->a_m + 500) / 1000;
    const int64_t lhs = n2_q40 * a_km * a_km * a_km;
    const int64_t tol = ORB_MU_KM3_Q40 / 100;
    if (lhs < ORB_MU_KM3_Q40 - tol || lhs > ORB_MU_KM3_Q40 + tol) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t orb_init_common(orb_t *o, const orb_uplink_t *u, int32_t cos_i_q30,
                              int32_t sqrt_1_e2_q30)
{
    if (o == 0 || u == 0) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = orb_uplink_validate(u);
    if (st != ADCS_OK) {
        return st;
    }
    memset(o, 0, sizeof(*o));
    o->up = *u;
    const int64_t n = n_turn_us(u->n_rev_day_q32);
    /* p = a (1 - e^2) [m]; (R_e/p)^2 [Q30]; K = 3/2 J2 (R_e/p)^2 n [turn/us Q64]. */
    const unsigned q30 = FX_UNIT_FRAC; /* e, (R_e/p)^2, cos i, sqrt(1 - e^2): Q1.30 */
    const int64_t e2_q30 = ((int64_t)u->e_q30 * u->e_q30) >> q30;
    const int64_t p_m = (int64_t)u->a_m - (((int64_t)u->a_m * e2_q30) >> q30);
    const int64_t rp_q30 = (ORB_RE_M << q30) / p_m;
    const int64_t rp2_q30 = (rp_q30 * rp_q30) >> q30;
    /* 3/2 J2 (Re/p)^2 [Q40]: the 1/2 folded into the shift */
    const int64_t f_q40 = (3 * ORB_J2_Q40 * rp2_q30) >> (q30 + 1u);
    const int64_t k = u->j2 != 0u ? (n * f_q40) >> FX_ORB_FRAC : 0;
    const int64_t c = cos_i_q30, c2 = (c * c) >> q30;
    const int64_t one = FX_ONE64(q30);
    o->raan_dot = -((k * c) >> q30);
    o->argp_dot = (k * (5 * c2 - one)) >> (q30 + 1u); /* K/2 (5 c^2 - 1) */
    o->m_dot = n + ((((k * sqrt_1_e2_q30) >> q30) * (3 * c2 - one)) >> (q30 + 1u));
    o->era_dot = ORB_WE_Q64;
    o->m0 = orb_rad_q28_phase(u->m_q28);
    o->argp0 = orb_rad_q28_phase(u->argp_q28);
    o->raan0 = orb_rad_q28_phase(u->raan_q28);
    o->era0 = orb_rad_q28_phase(u->era0_q28);
    return ADCS_OK;
}

void orb_phases(const orb_t *o, uint64_t t_us, orb_phases_t *ph)
{
    const uint64_t dt = t_us - (uint64_t)o->up.t_epoch_us; /* modulo 2^64: signed too */
    ph->m = o->m0 + (uint64_t)o->m_dot * dt;
    ph->argp = o->argp0 + (uint64_t)o->argp_dot * dt;
    ph->raan = o->raan0 + (uint64_t)o->raan_dot * dt;
    ph->era = o->era0 + (uint64_t)o->era_dot * t_us;
}
