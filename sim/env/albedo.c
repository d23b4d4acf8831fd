/* The reflectivity map's cell lookup (sim/env_albedo.h). */
#include <math.h>

#include "sim/env_albedo.h"

double env_albedo_at(const double u_e[3])
{
    const double lat = atan2(u_e[2], hypot(u_e[0], u_e[1]));
    const double lon = atan2(u_e[1], u_e[0]);
    int i = (int)floor((lat + M_PI / 2.0) * (ENV_ALBEDO_NLAT / M_PI));
    int j = (int)floor((lon + M_PI) * (ENV_ALBEDO_NLON / (2.0 * M_PI)));
    i = i < 0 ? 0 : (i >= ENV_ALBEDO_NLAT ? ENV_ALBEDO_NLAT - 1 : i);
    j = j < 0 ? 0 : (j >= ENV_ALBEDO_NLON ? ENV_ALBEDO_NLON - 1 : j);
    return env_albedo_map[i][j];
}
