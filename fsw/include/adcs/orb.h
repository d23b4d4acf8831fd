/*
 * Onboard orbit: mean elements uplinked from the ground, propagated on board with the J2
 * secular rates, giving LVLH (A_oi, q_oi), the orbit rate w_o and the Earth-fixed position the
 * truncated IGRF needs. Integer only: one implementation serves the float and the fixed image
 * (as the mode manager does); the float application reads its Q1.30 outputs as floats.
 *
 * Uplink (what the ground sends at start, like a TLE): mean semi-major axis a, mean motion n
 * (rev/day, the TLE unit), e, i, RAAN, argument of perigee, mean anomaly at the flight clock's
 * t_epoch_us, the Earth rotation angle at flight clock 0 and the decimal year there.
 *
 * Propagation (Vallado, Fundamentals of Astrodynamics, eqs. 9-41 for the secular J2 rates),
 * p = a (1 - e^2), K = 3/2 J2 (R_e/p)^2 n:
 *   dRAAN/dt = -K cos i,   dargp/dt = K/2 (5 cos^2 i - 1),
 *   dM/dt    = n + K/2 sqrt(1 - e^2) (3 cos^2 i - 1).
 * Angles are phases in turns, uint64 Q64, rates in turns/us (int64 Q64): phase(t) = phase0 +
 * rate t wraps modulo one turn exactly by two's-complement arithmetic, so there is no state,
 * no accumulated rounding and no bound on t (rate LSB 5.4e-20 turn/us: 3e-8 rad per day).
 * Position to first order in e: true anomaly nu = M + 2 e sin M, u = argp + nu,
 * r = a (1 - e cos M); orbit rate du/dt = dargp/dt + dM/dt (1 + 2 e cos M).
 * LVLH of the Wisniewski's lecture notes (section 2): z_o = -r_hat (to the Earth's centre), y_o = -h_hat
 * (negative orbit normal), x_o = y_o x z_o = h_hat x r_hat (along track for a circular orbit).
 * Earth-fixed: r_e = R3(theta) r_i with theta = ERA0 + w_E t (precession and nutation since
 * J2000 are ignored: about 0.36 deg of longitude in 2026, well inside the truncated IGRF's own
 * error for a plausibility check).
 */
#ifndef ADCS_ORB_H
#define ADCS_ORB_H

#include <stdint.h>

#include "adcs/mat3.h"
#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

typedef struct {
    int32_t a_m;              /* mean semi-major axis [m], 6.5e6 .. 4.3e7 */
    uint64_t n_rev_day_q32;   /* mean motion [rev/day, Q32]; n^2 a^3 = mu within 1 % */
    int32_t e_q30;            /* eccentricity [Q1.30], 0 .. 0.1 */
    int32_t i_q28;            /* inclination [rad, Q3.28], 0 .. pi */
    int32_t raan_q28;         /* [rad, Q3.28], -pi .. pi */
    int32_t argp_q28;         /* [rad, Q3.28], -pi .. pi */
    int32_t m_q28;            /* mean anomaly [rad, Q3.28], -pi .. pi */
    int64_t t_epoch_us;       /* epoch of the elements on the flight clock [us] */
    int32_t era0_q28;         /* Earth rotation angle at flight clock 0 [rad, Q3.28], -pi .. pi */
    uint8_t j2;               /* 1: J2 secular rates (every real orbit); 0: two-body, for a
                                 test universe without J2 */
    int32_t year0_q20;        /* decimal year at flight clock 0 [Q IGRF_YEAR_FRAC], 1900 .. 2047 */
} orb_uplink_t;

/* Phases and rates, integer, shared by both builds. */
typedef struct {
    orb_uplink_t up;
    uint64_t m0, argp0, raan0, era0;   /* phases at t_epoch (era0: at 0) [turn, Q64] */
    int64_t m_dot, argp_dot, raan_dot, era_dot; /* [turn/us, Q64] */
} orb_t;

/* Phases at flight time t_us [turn, Q64]. */
typedef struct {
    uint64_t m, argp, raan, era;
} orb_phases_t;

/* Range-checks every field (n against a by Kepler's third law). ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t orb_uplink_validate(const orb_uplink_t *u);
/* Validates the uplink and computes the phases and J2 rates, given cos i and sqrt(1 - e^2)
 * [Q1.30] from the build's own trigonometry. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t orb_init_common(orb_t *o, const orb_uplink_t *u, int32_t cos_i_q30,
                              int32_t sqrt_1_e2_q30);
void orb_phases(const orb_t *o, uint64_t t_us, orb_phases_t *ph);
/* A phase [turn, Q64] as an angle in [-pi, pi) [rad, Q3.28]. */
int32_t orb_phase_rad_q28(uint64_t phase);
/* An angle [rad, Q3.28] as a phase [turn, Q64]. */
uint64_t orb_rad_q28_phase(int32_t rad_q28);
/* A rate [turn/us, Q64] in [rad/s, Q3.28]. */
int32_t orb_rate_rad_s_q28(int64_t rate_q64);
/* Decimal year at t_us [Q IGRF_YEAR_FRAC]. */
int32_t orb_year_q20(const orb_t *o, uint64_t t_us);

/* ---- fixed point ---- */
typedef struct {
    orb_t o;
    int32_t sin_i_q30, cos_i_q30;
} orb_fixed_t;

typedef struct {
    mat3_fx_t a_oi;           /* rows x_o, y_o, z_o resolved in ECI [Q1.30] */
    quat_fx_t q_oi;           /* ECI -> LVLH, q0 >= 0 [Q1.30] */
    vec3_fx_t r_hat_i;        /* unit position, ECI [Q1.30] */
    int32_t r_m;              /* radius [m] */
    int32_t r_i_m[3];         /* position, ECI [m] */
    int32_t r_e_m[3];         /* Earth-fixed position [m] */
    int32_t sin_era_q30, cos_era_q30; /* Earth rotation angle theta, r_e = R3(theta) r_i [Q1.30] */
    int32_t w_o_q28;          /* orbit rate du/dt [rad/s, Q3.28] */
    int32_t year_q20;         /* decimal year [Q IGRF_YEAR_FRAC] */
} orb_fixed_state_t;

adcs_status_t orb_fixed_init(orb_fixed_t *o, const orb_uplink_t *u);
/* ADCS_OK, ADCS_E_NULL; ADCS_E_SATURATED or the error of the layer's matrix-to-quaternion
 * (fsw/num) (q_oi clipped, or the identity when it gives none): the state is written in every
 * case but ADCS_E_NULL, and the caller counts the event. */
adcs_status_t orb_fixed_at(const orb_fixed_t *o, uint64_t t_us, orb_fixed_state_t *s);

/* ---- float ---- */
typedef struct {
    orb_t o;
    float sin_i, cos_i, e;
} orb_float_t;

typedef struct {
    mat3_fl_t a_oi;
    quat_fl_t q_oi;           /* q0 >= 0 */
    vec3_fl_t r_hat_i;
    float r_m;
    float r_i_m[3];
    float r_e_m[3];
    float sin_era, cos_era;
    float w_o_rad_s;
    float year;
} orb_float_state_t;

adcs_status_t orb_float_init(orb_float_t *o, const orb_uplink_t *u);
/* As orb_fixed_at (ADCS_E_NAN, ADCS_E_ZERO_NORM from the matrix-to-quaternion step). */
adcs_status_t orb_float_at(const orb_float_t *o, uint64_t t_us, orb_float_state_t *s);

/* ---- the onboard orbit in the number system of a one-source unit ------------------------------
 * (a *_num.c file, compiled with -DADCS_NUM_FIXED or -DADCS_NUM_FLOAT, adcs/num.h): the unit's
 * types and operations under the build's names, here with the orbit rather than in the layer's
 * adcs/num_{fixed,float}.h, which depend on nothing above the layer. */
#if defined(ADCS_NUM_FIXED) || defined(ADCS_NUM_FLOAT)
#include "adcs/igrf.h"
#include "adcs/num.h"
#endif

#if defined(ADCS_NUM_FIXED)
typedef orb_fixed_t num_orb_t;
typedef orb_fixed_state_t num_orb_state_t;

static inline adcs_status_t num_orb_init(num_orb_t *o, const orb_uplink_t *u)
{
    return orb_fixed_init(o, u);
}

static inline adcs_status_t num_orb_at(const num_orb_t *o, uint64_t t_us, num_orb_state_t *s)
{
    return orb_fixed_at(o, t_us, s);
}

/* The orbit rate w_o [rad/s, Q3.28]. */
static inline num_t num_orb_w_o(const num_orb_state_t *s)
{
    return s->w_o_q28;
}

/* The field at the onboard Earth-fixed position and date at the orbit state (adcs/igrf.h). */
static inline adcs_status_t num_igrf_flight(num_igrf_field_t *b, const num_orb_state_t *s)
{
    const igrf_tab_fixed_t *tab = &IGRF_TAB_FIXED_FLIGHT;
    return igrf_ecef_fixed(b, tab, tab->nmax, s->year_q20, s->r_e_m);
}
#elif defined(ADCS_NUM_FLOAT)
typedef orb_float_t num_orb_t;
typedef orb_float_state_t num_orb_state_t;

static inline adcs_status_t num_orb_init(num_orb_t *o, const orb_uplink_t *u)
{
    return orb_float_init(o, u);
}

static inline adcs_status_t num_orb_at(const num_orb_t *o, uint64_t t_us, num_orb_state_t *s)
{
    return orb_float_at(o, t_us, s);
}

/* The orbit rate w_o [rad/s]. */
static inline num_t num_orb_w_o(const num_orb_state_t *s)
{
    return s->w_o_rad_s;
}

/* The field at the onboard Earth-fixed position and date at the orbit state (adcs/igrf.h). */
static inline adcs_status_t num_igrf_flight(num_igrf_field_t *b, const num_orb_state_t *s)
{
    const igrf_tab_float_t *tab = &IGRF_TAB_FLOAT_FLIGHT;
    return igrf_ecef_float(b, tab, tab->nmax, s->year, s->r_e_m);
}
#endif

#endif /* ADCS_ORB_H */
