/*
 * Full IGRF-14 for the plant: degree 13, double precision, every epoch 1900.0-2030.0 with the
 * 2025-2030 secular variation, and the WGS84 geodetic <-> geocentric conversions.
 *
 * Decimal year convention (the official synthesis programs'): the coefficients at decimal year t
 * are c(E_k) + (t - E_k) / 5 * (c(E_k+1) - c(E_k)) between the five-year epochs E_k, i.e. after
 * 2025.0 c(2025) + (t - 2025) SV. A calendar date maps to t = year + (day_of_year - 1 +
 * fraction_of_day) / days_in_year (sim_igrf_decimal_year). Same recursion and table layout as the
 * flight routine (fsw/igrf/README.md), written here in double.
 */
#ifndef SIM_IGRF_H
#define SIM_IGRF_H

#include "adcs/consts.h"
#include "adcs/status.h"

#define SIM_IGRF_NMAX 13u
#define SIM_IGRF_A_M 6371200.0          /* reference radius a of eq. (5.7) [m] */
#define SIM_WGS84_A_M ADCS_R_EARTH_M    /* WGS84 semi-major axis [m] */
#define SIM_WGS84_F (1.0 / 298.257223563) /* WGS84 flattening */
#define SIM_IGRF_R_MIN_M 6200000.0      /* accepted geocentric radius [m] */
#define SIM_IGRF_R_MAX_M 100000000.0

typedef struct {
    unsigned nmax, n_epochs;
    int epoch0_yr, step_yr;
    const double *coef; /* [K][nmax (nmax + 2)] [nT], order g10 g11 h11 g20 ... */
    const double *rc;   /* [nmax (nmax + 3) / 2][3] recursion constants */
} sim_igrf_tab_t;

extern const sim_igrf_tab_t sim_igrf_tab; /* generated, degree 13, 1900-2030 */

typedef struct {
    double ned_nT[3]; /* north, east, down (local geocentric, or geodetic where stated) [nT] */
    double e_nT[3];   /* Earth-fixed components [nT] */
} sim_igrf_field_t;

/* First and last decimal year of the model (1900.0, 2030.0). */
double sim_igrf_year_min(void);
double sim_igrf_year_max(void);

/* Decimal year of a calendar date (UTC), the convention above. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_RANGE (month/day/time out of range). */
adcs_status_t sim_igrf_decimal_year(double *t, int year, int month, int day, double sec_of_day);

/* Field at Earth-fixed r_e_m [m], degree nmax (1..13), decimal year t. Returns ADCS_OK,
 * ADCS_E_NULL, ADCS_E_NAN, ADCS_E_RANGE (nmax, date outside [year_min, year_max], |r| outside
 * [SIM_IGRF_R_MIN_M, SIM_IGRF_R_MAX_M]). */
adcs_status_t sim_igrf_ecef(sim_igrf_field_t *b, double t, const double r_e_m[3], unsigned nmax);

/* Field at geocentric radius r_m, latitude lat_rad, east longitude lon_rad; ned_nT is local
 * geocentric. Returns as sim_igrf_ecef, ADCS_E_RANGE also for |lat| > pi/2. */
adcs_status_t sim_igrf_sph(sim_igrf_field_t *b, double t, double r_m, double lat_rad,
                           double lon_rad, unsigned nmax);

/* Field at a WGS84 geodetic point (latitude, east longitude [rad], height above the ellipsoid
 * [m]); ned_nT is geodetic north, east, down (the frame of the tool adcs-igrf). */
adcs_status_t sim_igrf_geodetic(sim_igrf_field_t *b, double t, double lat_gd_rad, double lon_rad,
                                double h_m, unsigned nmax);

/* WGS84 geodetic -> Earth-fixed position [m]. */
void sim_wgs84_to_ecef(double r_e_m[3], double lat_gd_rad, double lon_rad, double h_m);

/* WGS84 geodetic -> geocentric radius [m] and geocentric latitude [rad]. */
void sim_wgs84_to_geocentric(double *r_m, double *lat_gc_rad, double lat_gd_rad, double h_m);

/* Rotates local geocentric north/down into geodetic north/down (east unchanged) for a point of
 * geodetic latitude lat_gd and geocentric latitude lat_gc: psi = lat_gd - lat_gc,
 * X_gd = X cos psi + Z sin psi, Z_gd = Z cos psi - X sin psi. In place. */
void sim_igrf_ned_gc_to_gd(double ned_nT[3], double lat_gd_rad, double lat_gc_rad);

/* Local geocentric north/east/down of an Earth-fixed vector at geocentric colatitude and
 * longitude given by their sines and cosines. */
void sim_igrf_e_to_ned(double ned[3], const double v_e[3], double c_th, double s_th, double c_ph,
                       double s_ph);

#endif /* SIM_IGRF_H */
