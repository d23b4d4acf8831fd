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
 * Arguments are the strict numbers of sim/cli.h (decimal, finite, nothing after them), each in
 * its range: DAYS_TT |.| <= 1e6; H_KM -10 .. 100000; LAT_DEG -90 .. 90; LON_DEG -360 .. 360;
 * MJD_UTC 0 .. 1e6; F107, F107A 0 .. 1000; KP 0 .. 9; MODEL 0 | 1 | 2; positions |.| <= 1e13 m;
 * bench N 1 .. 1e8. A query that fails (a bad argument, the wrong count, an unknown query, or
 * a model's refusal) prints "error <status>" on stdout, so answer k belongs to query k, and
 * the reason, naming the argument and its value, on stderr; the exit status is 1 if any query
 * failed. Write errors on stdout are errors (exit status 1).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "sim/cli.h"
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

#define MAX_ARGS 8

/* Splits line into blank-separated words (at most MAX_ARGS + 2; more is an error). */
static int split(char *line, char **w, int cap)
{
    int n = 0;
    char *p = line;
    while (*p != '\0') {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        if (n == cap) {
            return -1;
        }
        w[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') {
            p++;
        }
    }
    return n;
}

/* The arguments of a query, each a strict number in its range. Returns 0 or -1 (message on
 * stderr). */
static int numbers(char **w, int n, const char *const *names, const double *lo, const double *hi,
                   double *v)
{
    char err[256];
    for (int i = 0; i < n; i++) {
        if (sim_cli_double(&v[i], names[i], w[i], lo[i], hi[i], err, sizeof err) != ADCS_OK) {
            fprintf(stderr, "adcs-env: %s\n", err);
            return -1;
        }
    }
    return 0;
}

static int fail(adcs_status_t st)
{
    printf("error %d\n", (int)st);
    return 1;
}

static int query(const char *text)
{
    char line[512];
    (void)snprintf(line, sizeof line, "%s", text);
    char *w[MAX_ARGS + 2];
    const int nw = split(line, w, MAX_ARGS + 2);
    if (nw == 0) {
        return 0; /* blank line */
    }
    if (nw < 0) {
        fprintf(stderr, "adcs-env: too many arguments\n");
        return fail(ADCS_E_PARAM);
    }
    const char *cmd = w[0];
    char **args = w + 1;
    const int na = nw - 1;
    double v[MAX_ARGS];
    adcs_status_t st = ADCS_E_RANGE;
    static const struct {
        const char *name;
        int n;
    } forms[] = {{"bench", 1}, {"sun", 1}, {"rho", 7}, {"shadow", 7}};
    int form = -1;
    for (int k = 0; k < 4; k++) {
        if (strcmp(cmd, forms[k].name) == 0) {
            form = k;
        }
    }
    if (form < 0) {
        char q[4 * SIM_CLI_QUOTE_MAX + 8];
        fprintf(stderr, "adcs-env: unknown query `%s` (sun, rho, shadow or bench)\n",
                sim_cli_quote(q, sizeof q, cmd));
        return fail(ADCS_E_PARAM);
    }
    if (na != forms[form].n) {
        fprintf(stderr, "adcs-env: %s takes %d argument(s), got %d\n", cmd, forms[form].n, na);
        return fail(ADCS_E_PARAM);
    }
    if (form == 0) {
        uint64_t n = 0u;
        char err[256];
        if (sim_cli_u64(&n, "N", args[0], 1u, 100000000u, err, sizeof err) != ADCS_OK) {
            fprintf(stderr, "adcs-env: bench: %s\n", err);
            return fail(ADCS_E_PARAM);
        }
        return bench((long)n);
    }
    if (form == 1) {
        static const char *const nm[] = {"DAYS_TT"};
        static const double lo[] = {-1e6}, hi[] = {1e6};
        double sv[3];
        if (numbers(args, 1, nm, lo, hi, v) != 0) {
            return fail(ADCS_E_PARAM);
        }
        if ((st = env_sun_pos_i(sv, v[0])) == ADCS_OK) {
            printf("%.10e %.10e %.10e\n", sv[0], sv[1], sv[2]);
            return 0;
        }
        return fail(st);
    }
    if (form == 2) {
        static const char *const nm[] = {"H_KM", "LAT_DEG", "LON_DEG", "MJD_UTC", "F107", "F107A",
                                         "KP"};
        static const double lo[] = {-10.0, -90.0, -360.0, 0.0, 0.0, 0.0, 0.0};
        static const double hi[] = {100000.0, 90.0, 360.0, 1e6, 1000.0, 1000.0, 9.0};
        if (numbers(args, 7, nm, lo, hi, v) != 0) {
            return fail(ADCS_E_PARAM);
        }
        const double h_km = v[0], lat = v[1], lon = v[2], mjd = v[3];
        env_space_weather_t sw = {v[4], v[5], v[6]};
        const double days = mjd - 51544.5;
        double sv[3];
        st = env_sun_pos_i(sv, days + 69.184 / 86400.0);
        if (st == ADCS_OK) {
            const double t = days / 36525.0;
            const double gmst_deg = 280.46061837 + 360.98564736629 * days +
                                    0.000387933 * t * t - t * t * t / 38710000.0;
            env_atmos_point_t pt = {
                .h_m = h_km * 1000.0,
                .lat_rad = lat * DEG,
                .sun_hour_rad = (gmst_deg + lon) * DEG - atan2(sv[1], sv[0]),
                .sun_dec_rad = atan2(sv[2], hypot(sv[0], sv[1])),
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
        return fail(st);
    }
    {
        uint64_t model = 0u;
        char err[256];
        if (sim_cli_u64(&model, "MODEL", args[0], 0u, 2u, err, sizeof err) != ADCS_OK) {
            fprintf(stderr, "adcs-env: shadow: %s\n", err);
            return fail(ADCS_E_PARAM);
        }
        static const char *const nm[] = {"RX", "RY", "RZ", "SX", "SY", "SZ"};
        static const double lo[] = {-1e13, -1e13, -1e13, -1e13, -1e13, -1e13};
        static const double hi[] = {1e13, 1e13, 1e13, 1e13, 1e13, 1e13};
        if (numbers(args + 1, 6, nm, lo, hi, v) != 0) {
            return fail(ADCS_E_PARAM);
        }
        double nu;
        if ((st = env_shadow_fraction(&nu, v, v + 3, (env_shadow_model_t)model)) == ADCS_OK) {
            printf("%.17g\n", nu);
            return 0;
        }
        return fail(st);
    }
}

/* Flushes stdout; a failure is a write error. */
static int flushed(void)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "adcs-env: write error on standard output\n");
        return -1;
    }
    return 0;
}

static const char help_text[] =
    "usage: adcs-env [QUERY...]\n"
    "Evaluates the plant's environment models: one query per line on standard input, or one\n"
    "query given as the arguments; one answer line per query on standard output.\n"
    "  sun DAYS_TT                       Sun in ECI (J2000) [m]; DAYS_TT = JD_TT - 2451545\n"
    "  rho H_KM LAT_DEG LON_DEG MJD_UTC F107 F107A KP\n"
    "                                    density [kg/m^3], temperatures [K], densities [m^-3]\n"
    "  shadow MODEL RX RY RZ SX SY SZ    shadow factor; MODEL 0 none, 1 cylindrical, 2 conical\n"
    "  bench N                           wall-clock cost per call of each model over N calls\n"
    "  --help                            this text\n"
    "A query that fails prints \"error STATUS\" (the reason on standard error); the exit status\n"
    "is 1 if any query failed.\n";

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        return fputs(help_text, stdout) < 0 || fflush(stdout) != 0;
    }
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
        failed = query(line);
        return (flushed() != 0 || fclose(stdout) != 0) ? 1 : failed;
    }
    while (fgets(line, sizeof(line), stdin) != NULL) {
        const size_t n = strlen(line);
        if (n == sizeof(line) - 1u && line[n - 1u] != '\n') {
            int ch;
            do { /* the rest of an over-long line belongs to it */
                ch = getchar();
            } while (ch != '\n' && ch != EOF);
            fprintf(stderr, "adcs-env: query longer than %zu characters\n", sizeof(line) - 2u);
            failed |= fail(ADCS_E_PARAM);
        } else {
            failed |= query(line);
        }
        if (flushed() != 0) {
            return 1;
        }
    }
    if (fclose(stdout) != 0) {
        fprintf(stderr, "adcs-env: write error on standard output\n");
        return 1;
    }
    return failed;
}
