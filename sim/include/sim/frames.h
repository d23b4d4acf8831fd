/*
 * Reference frames of the plant (ARCHITECTURE.md, CONTRIBUTING.md point 1):
 *   i  ECI: the Geocentric Celestial Reference System (GCRS, equal to J2000 mean equator and
 *      equinox within 0.02 arcsec);
 *   e  ECEF: the Terrestrial Intermediate Reference System (TIRS), i.e. ITRS without polar
 *      motion (polar motion is below 0.5 arcsec, ~15 m at the surface);
 *   o  LVLH as Wisniewski section 2 defines it: z to the Earth's centre (-r/|r|), y along the negative
 *      orbit normal (-(r x v)/|r x v|), x = y x z (along the velocity for a circular orbit).
 *
 * A_ei = R3(ERA(t)) C(t_epoch): the Earth rotation angle from ERFA (eraEra00, IAU 2000, UT1
 * taken as UTC) and the GCRS->CIRS matrix (eraC2i06a, IAU 2006/2000A, X, Y, s) evaluated once
 * at the session epoch and held: precession moves it by ~0.14 arcsec a day, nutation by less,
 * so a session of a few days stays within an arcsecond of the full model. R3 is the frame
 * rotation of Wisniewski eq. (3.35).
 */
#ifndef SIM_FRAMES_H
#define SIM_FRAMES_H

#include <stdint.h>

#include "adcs/consts.h"
#include "adcs/status.h"
#include "sim/time.h"

#define SIM_EARTH_RATE_RAD_S 7.292115146706979e-5 /* ERA rate, 2 pi 1.00273781191135448 / day */
#ifndef SIM_WGS84_A_M /* also in sim/igrf.h, same values */
#define SIM_WGS84_A_M ADCS_R_EARTH_M
#define SIM_WGS84_F (1.0 / 298.257223563)
#endif

typedef struct {
    sim_epoch_t epoch;
    double c2i[3][3]; /* GCRS -> CIRS at the epoch */
} sim_frames_t;

/* Evaluates the held precession-nutation matrix. Returns ADCS_OK or ADCS_E_NULL. */
adcs_status_t sim_frames_init(sim_frames_t *fr, const sim_epoch_t *ep);

/* Earth rotation angle [rad] in [0, 2 pi) at epoch + t_us (eraEra00, UT1 = UTC). */
double sim_frames_era(const sim_frames_t *fr, int64_t t_us);

/* A_ei: r_e = A_ei r_i at epoch + t_us. */
void sim_frames_ecef_from_eci(const sim_frames_t *fr, int64_t t_us, double a_ei[3][3]);

/* Geodetic latitude [rad], east longitude [rad] and height [m] on WGS84 of an ECEF position
 * (eraGc2gd). Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (closer than 1 m to the centre of the Earth). */
adcs_status_t sim_geodetic_from_ecef(const double r_e_m[3], double *lat_rad, double *lon_rad,
                                     double *h_m);

/* ECEF position of a geodetic point on WGS84 (eraGd2gc). Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_RANGE (latitude outside [-pi/2, pi/2]). */
adcs_status_t sim_ecef_from_geodetic(double r_e_m[3], double lat_rad, double lon_rad, double h_m);

/* A_oi of LVLH: rows are x_o, y_o, z_o resolved in ECI. Returns ADCS_OK, ADCS_E_NULL,
 * ADCS_E_ZERO_NORM (r = 0 or r parallel to v: no orbit plane). */
adcs_status_t sim_lvlh_from_eci(double a_oi[3][3], const double r_i_m[3], const double v_i_m_s[3]);

#endif /* SIM_FRAMES_H */
