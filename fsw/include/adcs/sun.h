/*
 * Onboard Sun model, float (sun_float_*) and fixed point (sun_fixed_*) with one API shape.
 *
 * Ephemeris: the Astronomical Almanac's low-precision formula for the Sun (section C, valid
 * 1950-2050, 0.01 deg), with n the days since J2000.0 (TT):
 *   L = 280.460 deg + 0.9856474 deg n      mean longitude, aberration included
 *   g = 357.528 deg + 0.9856003 deg n      mean anomaly
 *   lambda = L + 1.915 deg sin g + 0.020 deg sin 2g,   R = 1.00014 - 0.01671 cos g
 *            - 0.00014 cos 2g [AU]
 * The longitude is of the equinox of date: it is carried to the mean equinox of J2000 by the
 * general precession in longitude, 5029.0966 arcsec per Julian century (IAU 2006), folded into
 * L's rate, and rotated to the equator with the J2000 obliquity 23.439279 deg:
 *   s_i = (cos lambda, cos eps sin lambda, sin eps sin lambda)
 * (the frame of the onboard orbit and of the plant's ECI, GCRS axes; 0.02 arcsec apart).
 * This is the apparent direction (the formula's L includes the annual aberration), the one a
 * sun sensor sees. Accuracy against ERFA 2000-2050 (tests/py/test_sun_model.py): max 0.011 deg,
 * rms 0.0045 deg in float and in fixed point (the formula's own error: the numbers add
 * below 3e-5 deg, tests/sim/test_sun_model.c); a coarse sun sensor is good to about 1 deg.
 *
 * The phases L and g are computed in integers shared by both builds (sun_phases): Q32 turns, a
 * rate [Q48 turn/day] times the time [Q16 day] whose product's bits 32..63 are the phase
 * modulo one turn exactly (unsigned 64-bit arithmetic wraps there), so there is no large
 * floating-point angle and no range reduction error (rate LSB 3.6e-15 turn/day: 1.3e-10 turn
 * over a century; time LSB 1.3 s: 1.5e-5 deg).
 *
 * Time: flight clock t_us [us] plus the uplinked TT of the flight clock's zero,
 * tt_j2000_us_at_t0 [us since J2000.0 TT]; the model is accepted over 1950-2100 (ADCS_E_RANGE
 * outside).
 *
 * Shadow: the visible fraction of the solar disc from the spacecraft at r_i (geocentric),
 * with the Earth a sphere of radius SUN_R_EARTH_M and the Sun's apparent radius held at
 * SUN_RADIUS_RAD: with c the angle between the Sun and the Earth's centre seen from the
 * spacecraft and b = asin(R/r) the Earth's apparent radius, fraction = 0 for c <= b - a,
 * 1 for c >= b + a, linear in between (the exact area ratio of sim/env is an S-curve through the
 * same contacts; the linear ramp is within 0.1 of it, which is all the filter's sun-update
 * switch needs).
 */
#ifndef ADCS_SUN_H
#define ADCS_SUN_H

#include <stdint.h>

#include "adcs/consts.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

#define SUN_R_EARTH_M ADCS_R_EARTH_WHOLE_M /* Earth radius of the shadow test [m] (WGS84 a) */
#define SUN_RADIUS_RAD 0.004652f       /* apparent solar radius at 1 AU [rad] (959.6 arcsec) */
#define SUN_US_PER_DAY 86400000000LL

typedef struct {
    int64_t tt_j2000_us_at_t0;  /* TT of flight clock 0 [us since J2000.0], 1950 .. 2100 */
} sun_params_t;

adcs_status_t sun_params_validate(const sun_params_t *p);

/* Phases at flight time t_us [turn, Q32]: L (precessed to J2000) and g. ADCS_OK, ADCS_E_NULL,
 * ADCS_E_RANGE. */
adcs_status_t sun_phases(uint32_t *l_q32, uint32_t *g_q32, const sun_params_t *p, uint64_t t_us);

/* Unit sun vector in ECI and the distance [AU]. ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE. */
adcs_status_t sun_float_eci(vec3_fl_t *s_i, float *dist_au, const sun_params_t *p, uint64_t t_us);
/* s_i [Q1.30], dist [AU, Q1.30]. */
adcs_status_t sun_fixed_eci(vec3_fx_t *s_i, int32_t *dist_au_q30, const sun_params_t *p,
                            uint64_t t_us);

/* Visible fraction of the solar disc at r_i_m [m] for the unit sun vector s_i: 0 .. 1.
 * ADCS_OK, ADCS_E_NULL, ADCS_E_NAN (float), ADCS_E_RANGE (|r| below the Earth radius). */
adcs_status_t sun_float_visible(float *frac, const float r_i_m[3], const vec3_fl_t *s_i);
/* r_i_m [m, int32], s_i [Q1.30], frac [Q1.30]. */
adcs_status_t sun_fixed_visible(int32_t *frac_q30, const int32_t r_i_m[3], const vec3_fx_t *s_i);

#endif /* ADCS_SUN_H */
