/*
 * Sun ephemeris, eclipse and solar radiation pressure magnitude (plant, double precision).
 *
 * Ephemeris: the low-precision formula of the Astronomical Almanac (section C, "Sun, low
 * precision", valid 1950-2050, quoted accuracy 0.01 deg in direction; measured against
 * ERFA 2000-2050: rms 0.0045 deg, max 0.012 deg, tests/py/test_env_sun.py), with the ecliptic
 * longitude precessed to the mean equinox of J2000 by the general precession in longitude
 * (50.29 arcsec per Julian year) so that the result is in the plant's ECI (GCRS axes; the
 * difference between the mean J2000 frame and GCRS, 0.02 arcsec, is far below this model).
 * The formula's longitude includes the annual aberration (20.5 arcsec): this is the *apparent*
 * direction, which is what radiation pressure and sun sensors see.
 *
 * Shadow: Earth a sphere of radius ENV_R_EARTH_SHADOW_M; cylindrical (umbra only) or conical
 * (umbra, penumbra, annular) models. The conical fraction is the visible part of the solar disc
 * from the apparent radii of the two discs and their separation (Montenbruck & Gill, "Satellite
 * Orbits", 2000, sec. 3.4.2).
 */
#ifndef SIM_ENV_SUN_H
#define SIM_ENV_SUN_H

#include "adcs/consts.h"
#include "adcs/status.h"

#define ENV_AU_M 1.495978707e11           /* astronomical unit [m] (IAU 2012 B2) */
#define ENV_R_SUN_M 6.957e8               /* nominal solar radius [m] (IAU 2015 B3) */
#define ENV_R_EARTH_SHADOW_M ADCS_R_EARTH_M /* Earth radius of the shadow models [m] (WGS84 a) */
#define ENV_SOLAR_FLUX_W_M2 1361.0        /* total solar irradiance at 1 AU [W/m^2] (Kopp & Lean 2011) */
#define ENV_C_LIGHT_M_S 299792458.0       /* speed of light [m/s] */

typedef enum {
    ENV_SHADOW_NONE = 0,        /* always lit */
    ENV_SHADOW_CYLINDRICAL = 1, /* lit unless behind the Earth inside the cylinder of radius R */
    ENV_SHADOW_CONICAL = 2,     /* umbra/penumbra from the apparent discs */
} env_shadow_model_t;

/*
 * Geocentric position of the Sun in ECI (mean equator and equinox of J2000), metres.
 * days_tt: days since J2000.0 (JD 2451545.0), TT (UT1 or UTC do as well at this accuracy).
 * Returns ADCS_E_NULL, ADCS_E_NAN, or ADCS_E_RANGE outside 1900-2100 (the formula is quoted for
 * 1950-2050; its error grows slowly, it is accepted to 2100 and tested over 2000-2050).
 */
adcs_status_t env_sun_pos_i(double sun_i_m[3], double days_tt);

/*
 * Fraction nu of the solar disc visible from the spacecraft at r_i_m, 0 (umbra) .. 1 (lit).
 * r_i_m: spacecraft position, sun_i_m: Sun position, both geocentric, same (any) frame, metres.
 * Returns ADCS_E_NULL, ADCS_E_NAN, ADCS_E_RANGE (spacecraft inside the Earth or unknown model).
 */
adcs_status_t env_shadow_fraction(double *nu, const double r_i_m[3], const double sun_i_m[3],
                                  env_shadow_model_t model);

/*
 * Solar radiation pressure [N/m^2] on an absorbing surface facing the Sun at distance
 * d_sun_m from it: P = (S / c) (AU / d)^2, S = ENV_SOLAR_FLUX_W_M2 (4.54e-6 N/m^2 at 1 AU).
 * Multiply by the shadow fraction. Returns 0 for d_sun_m <= 0.
 */
double env_srp_pressure_N_m2(double d_sun_m);

#endif /* SIM_ENV_SUN_H */
