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
 * Accepted input (the strict numbers of sim/cli.h: decimal, finite, no hexadecimal, nothing
 * after them; blanks or tabs between the four, a CR before the newline is taken):
 *   decimal_year  1900.0 .. 2030.0 (the model's span)
 *   lat_deg       -90 .. 90
 *   lon_deg       -360 .. 360
 *   alt_km        -1 .. 90000 (the routines take geocentric radii up to 100,000 km)
 * A bad line (not four such numbers, a NUL byte, longer than 1023 characters, a radius the
 * routine rejects) prints "nan nan nan" so that output line k still belongs to input line k
 * whatever the line holds, a message naming the line and the reason on standard error, and
 * makes the exit status 1 once every line is read. A line of any length is one line. A write
 * error on standard output (a full disk, a closed pipe) stops the program with a message and
 * exit status 1. Usage errors (unknown options are named) exit with 2.
 *
 * --bench COUNT makes 1024 pseudo-random geodetic points (2025-2030, 0-2000 km), then times COUNT
 * evaluations cycling over them (CLOCK_MONOTONIC over the whole loop, the geodetic conversion
 * included, as ppigrf.igrf includes it) and prints "ns_per_eval <value>".
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adcs/igrf.h"
#include "adcs/igrf.h"
#include "sim/cli.h"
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

/* Parses one line (NUL-terminated, newline removed) into v; returns NULL on success or writes
 * the reason it is bad into why and returns it. */
static const char *parse_line(char *line, double v[4], char *why, size_t why_len)
{
    static const char *const names[4] = {"decimal_year", "lat_deg", "lon_deg", "alt_km"};
    const double lo[4] = {sim_igrf_year_min(), -90.0, -360.0, -1.0};
    const double hi[4] = {sim_igrf_year_max(), 90.0, 360.0, 90000.0};
    size_t n = strlen(line);
    if (n > 0u && line[n - 1u] == '\r') {
        line[--n] = '\0';
    }
    char *p = line;
    for (int i = 0; i < 4; i++) {
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        char *tok = p;
        while (*p != '\0' && *p != ' ' && *p != '\t') {
            p++;
        }
        if (tok == p) {
            (void)snprintf(why, why_len,
                           "expected four numbers: decimal_year lat_deg lon_deg alt_km");
            return why;
        }
        const char save = *p;
        *p = '\0';
        adcs_status_t st = sim_cli_double(&v[i], names[i], tok, lo[i], hi[i], why, why_len);
        *p = save;
        if (st != ADCS_OK) {
            return why;
        }
    }
    while (*p == ' ' || *p == '\t') {
        p++;
    }
    if (*p != '\0') {
        (void)snprintf(why, why_len, "trailing text after four numbers");
        return why;
    }
    return NULL;
}

/* Reads one line of any length from f: up to cap - 1 characters are kept in line; *too_long
 * and *has_nul say whether the line held more or a NUL byte. Returns false at the end of the
 * input (no characters read). */
static bool read_line(FILE *f, char *line, size_t cap, bool *too_long, bool *has_nul)
{
    size_t n = 0u;
    bool any = false;
    *too_long = false;
    *has_nul = false;
    for (;;) { /* bounded by the input: every pass consumes a character */
        const int ch = getc(f);
        if (ch == EOF) {
            break;
        }
        any = true;
        if (ch == '\n') {
            break;
        }
        if (ch == '\0') {
            *has_nul = true;
        }
        if (n + 1u < cap) {
            line[n++] = (char)ch;
        } else {
            *too_long = true;
        }
    }
    line[n] = '\0';
    return any;
}

static int write_failed(void)
{
    fprintf(stderr, "adcs-igrf: write error on standard output: %s\n", strerror(errno));
    return 1;
}

/* Flushes and closes standard output; a failure is a write error. */
static int close_stdout(void)
{
    if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
        return write_failed();
    }
    return 0;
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
    if (printf("ns_per_eval %.1f (checksum %.3f)\n", ns, sum / (double)count) < 0) {
        return write_failed();
    }
    return close_stdout();
}

int main(int argc, char **argv)
{
    enum impl impl = IMPL_DOUBLE;
    unsigned nmax = 13u;
    uint64_t bench = 0u;
    char err[256];
    for (int i = 1; i < argc; i++) {
        const char *v = NULL;
        if (strcmp(argv[i], "--impl") == 0) {
            static const char *const impls[] = {"double", "float", "fixed"};
            size_t k = 0u;
            if ((v = sim_cli_value(argc, argv, &i, err, sizeof err)) == NULL ||
                sim_cli_choice(&k, "--impl", v, impls, 3u, err, sizeof err) != ADCS_OK) {
                fprintf(stderr, "adcs-igrf: %s\n", err);
                return 2;
            }
            impl = k == 0u ? IMPL_DOUBLE : k == 1u ? IMPL_FLOAT : IMPL_FIXED;
        } else if (strcmp(argv[i], "--degree") == 0) {
            uint64_t n = 0u;
            if ((v = sim_cli_value(argc, argv, &i, err, sizeof err)) == NULL ||
                sim_cli_u64(&n, "--degree", v, 1u, 13u, err, sizeof err) != ADCS_OK) {
                fprintf(stderr, "adcs-igrf: %s\n", err);
                return 2;
            }
            nmax = (unsigned)n;
        } else if (strcmp(argv[i], "--bench") == 0) {
            if ((v = sim_cli_value(argc, argv, &i, err, sizeof err)) == NULL ||
                sim_cli_u64(&bench, "--bench", v, 1u, 1000000000u, err, sizeof err) != ADCS_OK) {
                fprintf(stderr, "adcs-igrf: %s\n", err);
                return 2;
            }
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return close_stdout();
        } else {
            (void)sim_cli_unknown(argv[i], err, sizeof err);
            fprintf(stderr, "adcs-igrf: %s\n", err);
            usage(stderr);
            return 2;
        }
    }
    if (bench > 0u) {
        return run_bench(impl, nmax, (long)bench);
    }

    static char line[LINE_MAX_CHARS];
    unsigned long lineno = 0;
    unsigned long bad = 0;
    bool too_long = false;
    bool has_nul = false;
    while (read_line(stdin, line, sizeof line, &too_long, &has_nul)) {
        lineno++;
        char whybuf[256];
        const char *why = NULL;
        if (has_nul) {
            why = "contains a NUL byte";
        } else if (too_long) {
            why = "line longer than 1023 characters";
        }
        double v[4];
        if (why == NULL) {
            why = parse_line(line, v, whybuf, sizeof whybuf);
        }
        double ned[3];
        if (why == NULL) {
            adcs_status_t st = eval(ned, impl, nmax, v[0], v[1] * DEG, v[2] * DEG, v[3] * 1000.0);
            if (st != ADCS_OK) {
                why = status_text(st);
            }
        }
        int w;
        if (why != NULL) {
            bad++;
            fprintf(stderr, "adcs-igrf: line %lu: %s\n", lineno, why);
            w = printf("nan nan nan\n");
        } else {
            w = printf("%.4f %.4f %.4f\n", ned[0], ned[1], ned[2]);
        }
        if (w < 0) {
            return write_failed();
        }
    }
    if (ferror(stdin)) {
        fprintf(stderr, "adcs-igrf: error reading standard input\n");
        return 1;
    }
    if (close_stdout() != 0) {
        return 1;
    }
    if (bad > 0u) {
        fprintf(stderr, "adcs-igrf: %lu bad line(s) of %lu\n", bad, lineno);
        return 1;
    }
    return 0;
}
