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
 *   bench N                         -> wall-clock cost per call of each model over N calls
 * A query that fails prints "error <status>"; the exit status is 1 if any query failed.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "sim/env_atmos.h"
#include "sim/env_sun.h"
#include "sim/env_torque.h"

#define DEG (M_PI / 180.0)

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Cost per call [us] of each model, over n calls on points that move so nothing is cached. */
static int bench(long n)
{
    const env_space_weather_t sw = {150.0, 150.0, 3.0};
    const env_plate_t plates[6] = {
        {0.034, {1, 0, 0}, {0.07, 0, 0}, 2.2, 0.1, 0.2},  {0.034, {-1, 0, 0}, {-0.03, 0, 0}, 2.2, 0.1, 0.2},
        {0.034, {0, 1, 0}, {0.02, 0.05, 0}, 2.2, 0.1, 0.2}, {0.034, {0, -1, 0}, {0.02, -0.05, 0}, 2.2, 0.1, 0.2},
        {0.01, {0, 0, 1}, {0.02, 0, 0.17}, 2.2, 0.1, 0.2}, {0.01, {0, 0, -1}, {0.02, 0, -0.17}, 2.2, 0.1, 0.2},
    };
    volatile double sink = 0.0; /* keeps the loops */
    const char *names[5] = {"sun", "shadow (conical)", "density J71 400 km", "density J71 800 km",
                            "aero + srp torque, 6 plates"};
    for (int m = 0; m < 5; m++) {
        const double t0 = now_s();
        for (long k = 0; k < n; k++) {
            const double ph = 1e-3 * (double)k;
            double s[3] = {-1.4e11, 2e10 * sin(ph), 5e10};
            double r[3] = {6.9e6 * cos(ph), 6.9e6 * sin(ph), 1e5};
            double out = 0.0;
            adcs_status_t st = ADCS_OK;
            if (m == 0) {
                st = env_sun_pos_i(s, 9000.0 + ph);
                out = s[0];
            } else if (m == 1) {
                st = env_shadow_fraction(&out, r, s, ENV_SHADOW_CONICAL);
            } else if (m == 2 || m == 3) {
                const double scale = (6378137.0 + (m == 2 ? 400e3 : 800e3)) / 6.9e6;
                for (int i = 0; i < 3; i++) {
                    r[i] *= scale;
                }
                st = env_atmos_density_eci(&out, r, s, 61000.0 + ph, &sw);
            } else {
                double v[3] = {7500.0 * cos(ph), 0.0, 7500.0 * sin(ph)};
                double nt[3], ns[3];
                st = env_aero_torque(nt, NULL, plates, 6, v, 1e-12);
                if (st == ADCS_OK) {
                    st = env_srp_torque(ns, NULL, plates, 6, s, 4.5e-6);
                }
                out = nt[0] + ns[1];
            }
            if (st != ADCS_OK) {
                printf("error %d\n", (int)st);
                return 1;
            }
            sink += out;
        }
        const double dt = now_s() - t0;
        printf("%-28s %8.3f us/call (%ld calls)\n", names[m], 1e6 * dt / (double)n, n);
    }
    return 0;
}

static int query(const char *line)
{
    char cmd[16];
    if (sscanf(line, "%15s", cmd) != 1) {
        return 0; /* blank line */
    }
    const char *args = line + strspn(line, " \t");
    args += strlen(cmd);
    adcs_status_t st = ADCS_E_RANGE;
    if (strcmp(cmd, "bench") == 0) {
        long n;
        if (sscanf(args, "%ld", &n) == 1 && n > 0 && n <= 100000000L) {
            return bench(n);
        }
    } else if (strcmp(cmd, "sun") == 0) {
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
