/*
 * The Earth's reflectivity for the sun sensors' albedo (sim/boards/css_board.c): the
 * top-of-atmosphere shortwave albedo measured by CERES, all sky, 2018 mean, on a 10 x 10 deg
 * grid (data/albedo/ceres2018_allsky_10x10.csv names the source and how the table was made;
 * sim/env/albedo_tab.c is generated from it by tools/albedo_gen.py). Per cell, the ratio of
 * the shortwave flux reflected to the flux received, used as a Lambertian reflectivity (the
 * reflection model of Bhanderi & Bak, "Modeling Earth albedo for satellites in Earth orbit",
 * AIAA GNC 2005-6465, who use TOMS reflectivity in the same way). Annual mean: the table has
 * no season of its own.
 */
#ifndef SIM_ENV_ALBEDO_H
#define SIM_ENV_ALBEDO_H

#define ENV_ALBEDO_NLAT 18 /* rows: latitude -90 deg northwards, 10 deg each */
#define ENV_ALBEDO_NLON 36 /* columns: east longitude -180 deg eastwards, 10 deg each */

/** The reflectivity table [0..1]: row i spans latitude -90 + 10 i .. -80 + 10 i deg, column j
 * east longitude -180 + 10 j .. -170 + 10 j deg (generated, sim/env/albedo_tab.c). */
extern const double env_albedo_map[ENV_ALBEDO_NLAT][ENV_ALBEDO_NLON];

/** The reflectivity of the map cell under a point of the Earth.
 * @param u_e direction of the point from the Earth's centre, ECEF (TIRS), any length > 0
 *            (geocentric latitude and longitude)
 * @return the cell's reflectivity, 0..1 */
double env_albedo_at(const double u_e[3]);

#endif /* SIM_ENV_ALBEDO_H */
