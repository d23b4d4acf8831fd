/*
 * Sun ephemeris (Astronomical Almanac low-precision formula), shadow models and solar
 * radiation pressure. See sim/include/sim/env_sun.h.
 */
#include "sim/env_sun.h"

#include <math.h>
#include <stddef.h>

#include "env_vec.h"

#define DEG (M_PI / 180.0)

adcs_status_t env_sun_pos_i(double sun_i_m[3], double days_tt)
{
    if (sun_i_m == NULL) {
        return ADCS_E_NULL;
    }
    if (!isfinite(days_tt)) {
        return ADCS_E_NAN;
    }
    /* 1900 .. 2100 */
    if (days_tt < -36525.0 || days_tt > 36525.0) {
        return ADCS_E_RANGE;
    }
    const double n = days_tt;
    /* Astronomical Almanac, section C, "Low precision formulas for the Sun": mean longitude
     * (corrected for aberration) L, mean anomaly g, ecliptic longitude lambda, distance R. */
    const double l_deg = fmod(280.460 + 0.9856474 * n, 360.0);
    const double g = fmod(357.528 + 0.9856003 * n, 360.0) * DEG;
    const double lambda_date = (l_deg + 1.915 * sin(g) + 0.020 * sin(2.0 * g)) * DEG;
    const double r_au = 1.00014 - 0.01671 * cos(g) - 0.00014 * cos(2.0 * g);
    /* Longitude of date -> mean equinox of J2000: subtract the general precession in
     * longitude, 5029.0966 arcsec per Julian century (IAU 2006, Capitaine et al. 2003);
     * with the J2000 obliquity 23.439279 deg. The ecliptic's own motion (47 arcsec/century)
     * is neglected. */
    const double t_cy = n / 36525.0;
    const double lambda = lambda_date - (5029.0966 / 3600.0) * t_cy * DEG;
    const double eps = 23.439279 * DEG;
    const double r_m = r_au * ENV_AU_M;
    sun_i_m[0] = r_m * cos(lambda);
    sun_i_m[1] = r_m * cos(eps) * sin(lambda);
    sun_i_m[2] = r_m * sin(eps) * sin(lambda);
    return ADCS_OK;
}

/* Visible fraction of a disc of apparent radius a (the Sun) whose centre is c from the centre
 * of an occulting disc of apparent radius b (the Earth); all angles [rad], planar geometry of
 * the two discs (Montenbruck & Gill 2000, sec. 3.4.2). The contacts (c = a + b, c = b - a,
 * c = a - b) are exact for spheres; the fraction in between is the planar approximation. */
static double visible_fraction(double a, double b, double c)
{
    if (c >= a + b) {
        return 1.0;                       /* no overlap */
    }
    if (c <= b - a) {
        return 0.0;                       /* umbra: the Sun wholly behind the Earth */
    }
    if (c <= a - b) {
        return 1.0 - (b * b) / (a * a);   /* annular: the Earth wholly inside the solar disc */
    }
    /* Partial overlap: area of the lens between the two circles, the chord at distance x from
     * the Sun's centre, half-length y. Near the contacts x -> +-a and acos(x/a) loses half its
     * digits, so y comes from the factored form (a - x)(a + x) =
     * (a + b - c)(b - a + c)(a - b + c)(a + b + c) / (4 c^2), each factor positive here, and the
     * angles from atan2: the contact times stay exact to well under a millisecond. */
    const double x = (c * c + a * a - b * b) / (2.0 * c);
    const double y2 = (a + b - c) * (b - a + c) * (a - b + c) * (a + b + c) / (4.0 * c * c);
    const double y = y2 > 0.0 ? sqrt(y2) : 0.0;
    const double area = a * a * atan2(y, x) + b * b * atan2(y, c - x) - c * y;
    double nu = 1.0 - area / (M_PI * a * a);
    return nu < 0.0 ? 0.0 : (nu > 1.0 ? 1.0 : nu);
}

adcs_status_t env_shadow_fraction(double *nu, const double r_i_m[3], const double sun_i_m[3],
                                  env_shadow_model_t model)
{
    if (nu == NULL || r_i_m == NULL || sun_i_m == NULL) {
        return ADCS_E_NULL;
    }
    *nu = 1.0;
    if (!ev_finite(r_i_m) || !ev_finite(sun_i_m)) {
        return ADCS_E_NAN;
    }
    const double r = ev_norm(r_i_m);
    const double d = ev_norm(sun_i_m);
    if (r <= ENV_R_EARTH_SHADOW_M || d <= r) {
        return ADCS_E_RANGE;
    }
    switch (model) {
    case ENV_SHADOW_NONE:
        return ADCS_OK;
    case ENV_SHADOW_CYLINDRICAL: {
        /* Behind the Earth (r . s < 0) and within R of the shadow axis. */
        const double rs = ev_dot(r_i_m, sun_i_m) / d;
        if (rs < 0.0 && r * r - rs * rs < ENV_R_EARTH_SHADOW_M * ENV_R_EARTH_SHADOW_M) {
            *nu = 0.0;
        }
        return ADCS_OK;
    }
    case ENV_SHADOW_CONICAL: {
        /* Apparent radii of the Sun (a) and the Earth (b) seen from the spacecraft, and the
         * angle c between their centres. */
        double s_rel[3] = {sun_i_m[0] - r_i_m[0], sun_i_m[1] - r_i_m[1], sun_i_m[2] - r_i_m[2]};
        const double ds = ev_norm(s_rel);
        const double a = asin(ENV_R_SUN_M / ds);
        const double b = asin(ENV_R_EARTH_SHADOW_M / r);
        double cc = -ev_dot(r_i_m, s_rel) / (r * ds);
        cc = cc > 1.0 ? 1.0 : (cc < -1.0 ? -1.0 : cc);
        *nu = visible_fraction(a, b, acos(cc));
        return ADCS_OK;
    }
    default:
        return ADCS_E_RANGE;
    }
}

double env_srp_pressure_N_m2(double d_sun_m)
{
    if (!(d_sun_m > 0.0)) {
        return 0.0;
    }
    const double q = ENV_AU_M / d_sun_m;
    return ENV_SOLAR_FLUX_W_M2 / ENV_C_LIGHT_M_S * q * q;
}
