/*
 * adcs-igrf: the geomagnetic field at geodetic points read from standard input.
 *
 *   adcs-igrf [--impl double|float|fixed] [--degree N] < points
 *   adcs-igrf --bench COUNT [--impl ...] [--degree N]
 *
 * Input lines: "decimal_year lat_deg lon_deg alt_km" (WGS84 geodetic latitude, east longitude,
 * height above the ellipsoid). Output lines: "X_nT Y_nT Z_nT" (geodetic north, east, down), one
 * per input line. --impl double is the plant (sim/igrf, degree <= 13); float and fixed are the
 * flight routines (fsw/igrf) on the full-span table, fed with the Earth-fixed position computed
 * in double and their Earth-fixed output rotated into geodetic north/east/down in double.
 *
 * A bad line (not four numbers, NaN/infinite, |lat| > 90, date outside the model, altitude below
 * -1 km, a radius the routine rejects) prints "nan nan nan" so that output line k still belongs
 * to input line k, a message naming the line on standard error, and makes the exit status 1
 * once every line is read. Usage errors exit with 2.
 *
 * --bench COUNT makes 1024 pseudo-random geodetic points (2025-2030, 0-2000 km), then times COUNT
 * evaluations cycling over them (CLOCK_MONOTONIC over the whole loop, the geodetic conversion
 * included, as ppigrf.igrf includes it) and prints "ns_per_eval <value>".
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adcs/igrf.h"
#include "adcs/igrf_float.h"
#include "sim/igrf.h"

enum impl { IMPL_DOUBLE, IMPL_FLOAT, IMPL_FIXED };

#define DEG (M_PI / 180.0)
#define LINE_MAX_CHARS 1024

static void usage(FILE *f)
{
    fprintf(f, "usage: adcs-igrf [--impl double|float|fixed] [--degree N] [--bench COUNT]\n"
               "  stdin: decimal_year lat_deg lon_deg alt_km (WGS84 geodetic), one point a line\n"
               "  stdout: X_nT Y_nT Z_nT (geodetic north, east, down)\n");
}

/* Field in geodetic NED at a geodetic point with the chosen implementation. Returns the
 * routine's status. */
static adcs_status_t eval(double ned[3], enum impl impl, unsigned nmax, double t, double lat,
                          double lon, double h_m)
{
    if (impl == IMPL_DOUBLE) {
        sim_igrf_field_t b;
        adcs_status_t st = sim_igrf_geodetic(&b, t, lat, lon, h_m, nmax);
        memcpy(ned, b.ned_nT, sizeof b.ned_nT);
        return st;
    }
    double r_e[3];
    double v_e[3];
    sim_wgs84_to_ecef(r_e, lat, lon, h_m);
    adcs_status_t st;
    if (impl == IMPL_FLOAT) {
        igrf_field_float_t b;
        float rf[3] = {(float)r_e[0], (float)r_e[1], (float)r_e[2]};
        st = igrf_ecef_float(&b, &igrf_tab_float_full, nmax, (float)t, rf);
        for (int i = 0; i < 3; i++) {
            v_e[i] = b.e_nT[i];
        }
    } else {
        igrf_field_fixed_t b;
        int32_t rx[3];
        for (int i = 0; i < 3; i++) {
            rx[i] = (int32_t)lround(r_e[i]);
        }
        int32_t tq = (int32_t)lround(t * (double)FX_ONE(IGRF_YEAR_FRAC));
        st = igrf_ecef_fixed(&b, &igrf_tab_fixed_full, nmax, tq, rx);
        for (int i = 0; i < 3; i++) {
            v_e[i] = (double)b.e_nT[i] / (double)FX_ONE(FX_FIELD_FRAC);
        }
    }
    if (st != ADCS_OK) {
        return st;
    }
    /* Earth-fixed -> geodetic NED: the geocentric frame of the same point, then the tilt. */
    double r_m;
    double lat_gc;
    sim_wgs84_to_geocentric(&r_m, &lat_gc, lat, h_m);
    sim_igrf_e_to_ned(ned, v_e, sin(lat_gc), cos(lat_gc), cos(lon), sin(lon));
    sim_igrf_ned_gc_to_gd(ned, lat, lat_gc);
    return ADCS_OK;
}

static const char *status_text(adcs_status_t st)
{
    switch (st) {
    case ADCS_E_RANGE: return "outside the model's range";
    case ADCS_E_NAN: return "not a finite number";
    case ADCS_E_SATURATED: return "fixed-point saturation";
    default: return "rejected by the field routine";
    }
}

/* Parses one line; returns NULL on success or the reason it is bad. */
static const char *parse_line(char *line, double v[4])
{
    char *p = line;
    for (int i = 0; i < 4; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p) {
            return "expected four numbers: decimal_year lat_deg lon_deg alt_km";
        }
        if (errno == ERANGE && isinf(v[i])) {
            return "number out of range";
        }
        p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
        p++;
    }
    if (*p != '\0') {
        return "trailing text after four numbers";
    }
    for (int i = 0; i < 4; i++) {
        if (!isfinite(v[i])) {
            return "NaN or infinite value";
        }
    }
    if (fabs(v[1]) > 90.0) {
        return "latitude outside [-90, 90] deg";
    }
    if (v[0] < sim_igrf_year_min() || v[0] > sim_igrf_year_max()) {
        return "date outside the model's span 1900.0-2030.0";
    }
    if (v[3] < -1.0) {
        return "altitude below -1 km";
    }
    return NULL;
}

#define BENCH_POINTS 1024

/* Times count evaluations cycling over BENCH_POINTS pseudo-random points made beforehand. */
static int run_bench(enum impl impl, unsigned nmax, long count)
{
    static double pts[BENCH_POINTS][4];
    uint64_t x = 0x9E3779B97F4A7C15ull; /* xorshift64 */
    for (int i = 0; i < BENCH_POINTS; i++) {
        double u[4];
        for (int j = 0; j < 4; j++) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            u[j] = (double)(x >> 11) / 9007199254740992.0;
        }
        pts[i][0] = 2025.0 + 5.0 * u[0];
        pts[i][1] = asin(2.0 * u[1] - 1.0);
        pts[i][2] = (360.0 * u[2] - 180.0) * DEG;
        pts[i][3] = 2.0e6 * u[3];
    }
    double sum = 0.0;
    struct timespec t0;
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < count; i++) {
        const double *p = pts[i % BENCH_POINTS];
        double ned[3];
        adcs_status_t st = eval(ned, impl, nmax, p[0], p[1], p[2], p[3]);
        if (st != ADCS_OK) {
            fprintf(stderr, "adcs-igrf: bench point %ld rejected (%d)\n", i, (int)st);
            return 1;
        }
        sum += ned[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) /
                (double)count;
    printf("ns_per_eval %.1f (checksum %.3f)\n", ns, sum / (double)count);
    return 0;
}

int main(int argc, char **argv)
{
    enum impl impl = IMPL_DOUBLE;
    unsigned nmax = 13u;
    long bench = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--impl") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            if (strcmp(v, "double") == 0) {
                impl = IMPL_DOUBLE;
            } else if (strcmp(v, "float") == 0) {
                impl = IMPL_FLOAT;
            } else if (strcmp(v, "fixed") == 0) {
                impl = IMPL_FIXED;
            } else {
                fprintf(stderr, "adcs-igrf: --impl must be double, float or fixed\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--degree") == 0 && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (*end != '\0' || n < 1 || n > 13) {
                fprintf(stderr, "adcs-igrf: --degree must be 1..13\n");
                return 2;
            }
            nmax = (unsigned)n;
        } else if (strcmp(argv[i], "--bench") == 0 && i + 1 < argc) {
            char *end;
            bench = strtol(argv[++i], &end, 10);
            if (*end != '\0' || bench < 1) {
                fprintf(stderr, "adcs-igrf: --bench needs a positive count\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (bench > 0) {
        return run_bench(impl, nmax, bench);
    }

    char line[LINE_MAX_CHARS];
    unsigned long lineno = 0;
    unsigned long bad = 0;
    while (fgets(line, sizeof line, stdin) != NULL) {
        lineno++;
        const char *why = NULL;
        size_t len = strlen(line);
        if (len == sizeof line - 1u && line[len - 1u] != '\n') {
            int ch;
            do {
                ch = getchar();
            } while (ch != '\n' && ch != EOF);
            why = "line too long";
        }
        double v[4];
        if (why == NULL) {
            why = parse_line(line, v);
        }
        double ned[3];
        if (why == NULL) {
            adcs_status_t st = eval(ned, impl, nmax, v[0], v[1] * DEG, v[2] * DEG, v[3] * 1000.0);
            if (st != ADCS_OK) {
                why = status_text(st);
            }
        }
        if (why != NULL) {
            bad++;
            fprintf(stderr, "adcs-igrf: line %lu: %s\n", lineno, why);
            printf("nan nan nan\n");
            continue;
        }
        printf("%.4f %.4f %.4f\n", ned[0], ned[1], ned[2]);
    }
    if (ferror(stdin)) {
        fprintf(stderr, "adcs-igrf: error reading standard input\n");
        return 1;
    }
    if (bad > 0u) {
        fprintf(stderr, "adcs-igrf: %lu bad line(s) of %lu\n", bad, lineno);
        return 1;
    }
    return 0;
}
