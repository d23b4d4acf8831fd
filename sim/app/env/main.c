/*
 * adcs-env: evaluates the plant's environment models at given points, one query per line on
 * stdin (or one query given as the arguments), one answer line per query on stdout. For
 * inspection and for the pytest suites that hold the models against independent references.
 *
 *   sun DAYS_TT                     -> x y z [m]  Sun in ECI (J2000), DAYS_TT = JD_TT - 2451545
 *   rho H_KM LAT_DEG LON_DEG MJD_UTC F107 F107A KP
 *                                   -> rho[kg/m^3] Tinf[K] T[K] nN2 nO2 nO nAr nHe nH [m^-3]
 *       geodetic point; the Sun from env_sun_pos_i, its hour angle from the GMST of Meeus,
 *       "Astronomical Algorithms" (1998) eq. 12.4 with UT1 = UTC
 *   shadow MODEL RX RY RZ SX SY SZ  -> nu   MODEL 0 none, 1 cylindrical, 2 conical; metres
 * A query that fails prints "error <status>"; the exit status is 1 if any query failed.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/env_atmos.h"
#include "sim/env_sun.h"

#define DEG (M_PI / 180.0)

static int query(const char *line)
{
    char cmd[16];
    if (sscanf(line, "%15s", cmd) != 1) {
        return 0; /* blank line */
    }
    const char *args = line + strspn(line, " \t");
    args += strlen(cmd);
    adcs_status_t st = ADCS_E_RANGE;
    if (strcmp(cmd, "sun") == 0) {
        double d;
        double s[3];
        if (sscanf(args, "%lf", &d) == 1 && (st = env_sun_pos_i(s, d)) == ADCS_OK) {
            printf("%.10e %.10e %.10e\n", s[0], s[1], s[2]);
            return 0;
        }
    } else if (strcmp(cmd, "rho") == 0) {
        double h_km, lat, lon, mjd;
        env_space_weather_t sw;
        if (sscanf(args, "%lf %lf %lf %lf %lf %lf %lf", &h_km, &lat, &lon, &mjd, &sw.f107_sfu,
                   &sw.f107a_sfu, &sw.kp) == 7) {
            const double days = mjd - 51544.5;
            double s[3];
            st = env_sun_pos_i(s, days + 69.184 / 86400.0);
            if (st == ADCS_OK) {
                const double t = days / 36525.0;
                const double gmst_deg = 280.46061837 + 360.98564736629 * days +
                                        0.000387933 * t * t - t * t * t / 38710000.0;
                env_atmos_point_t pt = {
                    .h_m = h_km * 1000.0,
                    .lat_rad = lat * DEG,
                    .sun_hour_rad = (gmst_deg + lon) * DEG - atan2(s[1], s[0]),
                    .sun_dec_rad = atan2(s[2], hypot(s[0], s[1])),
                    .mjd_utc = mjd,
                };
                env_atmos_out_t out;
                st = env_atmos_j71(&out, &pt, &sw);
                if (st == ADCS_OK) {
                    printf("%.6e %.3f %.3f", out.rho_kg_m3, out.t_exo_K, out.t_K);
                    for (int i = 0; i < ENV_N_SPECIES; i++) {
                        printf(" %.6e", out.n_m3[i]);
                    }
                    printf("\n");
                    return 0;
                }
            }
        }
    } else if (strcmp(cmd, "shadow") == 0) {
        int model;
        double r[3], s[3];
        double nu;
        if (sscanf(args, "%d %lf %lf %lf %lf %lf %lf", &model, &r[0], &r[1], &r[2], &s[0], &s[1],
                   &s[2]) == 7 &&
            (st = env_shadow_fraction(&nu, r, s, (env_shadow_model_t)model)) == ADCS_OK) {
            printf("%.17g\n", nu);
            return 0;
        }
    }
    printf("error %d\n", (int)st);
    return 1;
}

int main(int argc, char **argv)
{
    int failed = 0;
    char line[512];
    if (argc > 1) {
        size_t used = 0;
        line[0] = '\0';
        for (int k = 1; k < argc; k++) {
            int w = snprintf(line + used, sizeof(line) - used, "%s%s", k > 1 ? " " : "", argv[k]);
            if (w < 0 || (size_t)w >= sizeof(line) - used) {
                fprintf(stderr, "adcs-env: query too long\n");
                return 2;
            }
            used += (size_t)w;
        }
        return query(line);
    }
    while (fgets(line, sizeof(line), stdin) != NULL) {
        failed |= query(line);
        fflush(stdout);
    }
    return failed;
}
