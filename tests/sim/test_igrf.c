/*
 * Plant IGRF (sim/igrf, double, degree 13) and the flight routines held against it:
 *   - degree 1 against the closed-form tilted dipole (Wisniewski eq. 5.7 with n = 1), ECEF and NED;
 *   - WGS84 conversions at the equator and the poles, the decimal-year convention;
 *   - the poles and the date line of the plant;
 *   - flight float within 1 nT and flight fixed within 10 nT of the plant (required; held to
 *     0.3 nT, 10x the measured error), every component, NED and ECEF, on 10,000 pseudo-random
 *     points, 2025-2030, 0-2000 km, degrees 13 and 8, and on historical dates with the
 *     full-span tables;
 *   - the fixed routine densely near both geographic poles (within 22 m of the axis, 0-2000 km);
 *   - bad inputs.
 * Agreement of the plant with ppigrf (0.1 nT) is tests/py/test_igrf.py.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/igrf.h"
#include "adcs/igrf.h"
#include "sim/igrf.h"

#define PI 3.14159265358979323846
#define QF ((double)FX_ONE(FX_FIELD_FRAC))

/* Degree-1 field: B = -grad of a (a/r)^2 (g10 cos th + (g11 cos ph + h11 sin ph) sin th). */
static void dipole(double ned[3], double g10, double g11, double h11, double r, double th, double ph)
{
    double k = pow(SIM_IGRF_A_M / r, 3.0);
    double a1 = g11 * cos(ph) + h11 * sin(ph);
    double br = 2.0 * k * (g10 * cos(th) + a1 * sin(th));
    double bt = k * (g10 * sin(th) - a1 * cos(th));
    double bp = k * (g11 * sin(ph) - h11 * cos(ph));
    ned[0] = -bt;
    ned[1] = bp;
    ned[2] = -br;
}

static void test_dipole_closed_form(void **state)
{
    (void)state;
    /* 2027.5: g10 = -29350 + 12.6 * 2.5, g11 = -1410.3 + 10 * 2.5, h11 = 4545.5 - 21.5 * 2.5 */
    const double g10 = -29318.5;
    const double g11 = -1385.3;
    const double h11 = 4491.75;
    for (int i = 0; i <= 12; i++) {
        for (int j = 0; j < 8; j++) {
            double th = PI * i / 12.0;
            double ph = -PI + 2.0 * PI * j / 8.0 + 0.1;
            double r = 6.5e6 + 1.0e5 * j;
            sim_igrf_field_t b;
            double ref[3];
            assert_int_equal(sim_igrf_sph(&b, 2027.5, r, PI / 2.0 - th, ph, 1u), ADCS_OK);
            dipole(ref, g10, g11, h11, r, th, ph);
            for (int k = 0; k < 3; k++) {
                assert_float_equal(b.ned_nT[k], ref[k], 1e-7);
            }
            /* ECEF input at the same point gives the same ECEF field */
            double p[3] = {r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th)};
            sim_igrf_field_t be;
            assert_int_equal(sim_igrf_ecef(&be, 2027.5, p, 1u), ADCS_OK);
            for (int k = 0; k < 3; k++) {
                assert_float_equal(be.e_nT[k], b.e_nT[k], 1e-7);
            }
            double ned[3];
            sim_igrf_e_to_ned(ned, b.e_nT, cos(th), sin(th), cos(ph), sin(ph));
            for (int k = 0; k < 3; k++) {
                assert_float_equal(ned[k], b.ned_nT[k], 1e-7);
            }
        }
    }
}

static void test_wgs84_and_dates(void **state)
{
    (void)state;
    double r;
    double lat;
    sim_wgs84_to_geocentric(&r, &lat, 0.0, 1000.0);
    assert_float_equal(r, 6378137.0 + 1000.0, 1e-6);
    assert_float_equal(lat, 0.0, 1e-15);
    sim_wgs84_to_geocentric(&r, &lat, PI / 2.0, 0.0);
    assert_float_equal(r, 6356752.314245, 1e-5); /* WGS84 polar radius b */
    assert_float_equal(lat, PI / 2.0, 1e-12);
    /* 45 deg geodetic: geocentric latitude 44.8076 deg (standard WGS84 figure) */
    sim_wgs84_to_geocentric(&r, &lat, PI / 4.0, 0.0);
    assert_float_equal(lat * 180.0 / PI, 44.80757, 1e-4);
    double p[3];
    sim_wgs84_to_ecef(p, PI / 4.0, PI / 2.0, 0.0);
    assert_float_equal(hypot(hypot(p[0], p[1]), p[2]), r, 1e-6);
    assert_float_equal(p[0], 0.0, 1e-6);

    double t;
    assert_int_equal(sim_igrf_decimal_year(&t, 2025, 1, 1, 0.0), ADCS_OK);
    assert_float_equal(t, 2025.0, 1e-12);
    assert_int_equal(sim_igrf_decimal_year(&t, 2028, 12, 31, 43200.0), ADCS_OK);
    assert_float_equal(t, 2028.0 + 365.5 / 366.0, 1e-12); /* leap year */
    assert_int_equal(sim_igrf_decimal_year(&t, 2026, 7, 2, 43200.0), ADCS_OK);
    assert_float_equal(t, 2026.5, 1e-12);
    assert_int_equal(sim_igrf_decimal_year(&t, 2026, 2, 29, 0.0), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_decimal_year(&t, 2026, 13, 1, 0.0), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_decimal_year(NULL, 2026, 1, 1, 0.0), ADCS_E_NULL);
    assert_float_equal(sim_igrf_year_min(), 1900.0, 0.0);
    assert_float_equal(sim_igrf_year_max(), 2030.0, 0.0);
}

static void test_plant_poles_date_line(void **state)
{
    (void)state;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        sim_igrf_field_t ref;
        sim_igrf_field_t b;
        assert_int_equal(sim_igrf_sph(&ref, 2026.0, 6.9e6, sgn * (PI / 2.0 - 1e-9), 1.0, 13u), ADCS_OK);
        double p[3] = {0.0, 0.0, sgn * 6.9e6};
        assert_int_equal(sim_igrf_ecef(&b, 2026.0, p, 13u), ADCS_OK);
        for (int k = 0; k < 3; k++) {
            assert_float_equal(b.e_nT[k], ref.e_nT[k], 1e-3);
        }
        for (int j = 0; j < 6; j++) {
            assert_int_equal(sim_igrf_sph(&b, 2026.0, 6.9e6, sgn * PI / 2.0, j * 1.1 - 3.0, 13u), ADCS_OK);
            for (int k = 0; k < 3; k++) {
                assert_float_equal(b.e_nT[k], ref.e_nT[k], 1e-3);
            }
        }
    }
    sim_igrf_field_t a;
    sim_igrf_field_t b;
    assert_int_equal(sim_igrf_geodetic(&a, 2026.0, 0.3, PI, 5e5, 13u), ADCS_OK);
    assert_int_equal(sim_igrf_geodetic(&b, 2026.0, 0.3, -PI, 5e5, 13u), ADCS_OK);
    for (int k = 0; k < 3; k++) {
        assert_float_equal(a.ned_nT[k], b.ned_nT[k], 1e-8);
    }
}

typedef struct {
    double max_float, max_fixed;
} err_t;

static double fmax3(double m, const double a[3], const double b[3], double scale_b)
{
    for (int k = 0; k < 3; k++) {
        m = fmax(m, fabs(a[k] - b[k] / scale_b));
    }
    return m;
}

static void fmax3f(double *m, const double a[3], const float b[3])
{
    for (int k = 0; k < 3; k++) {
        *m = fmax(*m, fabs(a[k] - (double)b[k]));
    }
}

/* Flight against plant on n pseudo-random points with dates in [t0, t1]. */
static err_t flight_vs_plant(int n, double t0, double t1, unsigned nmax, const igrf_tab_fixed_t *tx,
                             const igrf_tab_float_t *tf)
{
    uint64_t x = 0x2545F4914F6CDD1Dull;
    err_t e = {0.0, 0.0};
    for (int i = 0; i < n; i++) {
        double u[4];
        for (int j = 0; j < 4; j++) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            u[j] = (double)(x >> 11) / 9007199254740992.0;
        }
        double t = t0 + (t1 - t0) * u[0];
        double lat = asin(2.0 * u[1] - 1.0);
        double lon = PI * (2.0 * u[2] - 1.0);
        double h = 2.0e6 * u[3];
        if (i < 8) { /* poles and the date line, exactly */
            lat = (i & 1) ? PI / 2.0 : -PI / 2.0;
            lon = (i & 2) ? PI : -PI;
            if (i >= 4) {
                lat *= 0.3;
            }
        }
        double r_e[3];
        sim_wgs84_to_ecef(r_e, lat, lon, h);
        if (i < 4) {
            r_e[0] = 0.0; /* on the axis */
            r_e[1] = 0.0;
        }
        sim_igrf_field_t bd;
        assert_int_equal(sim_igrf_ecef(&bd, t, r_e, nmax), ADCS_OK);
        igrf_field_float_t bf;
        float rf[3] = {(float)r_e[0], (float)r_e[1], (float)r_e[2]};
        assert_int_equal(igrf_ecef_float(&bf, tf, nmax, (float)t, rf), ADCS_OK);
        fmax3f(&e.max_float, bd.e_nT, bf.e_nT);
        fmax3f(&e.max_float, bd.ned_nT, bf.ned_nT);
        igrf_field_fixed_t bx;
        int32_t rx[3] = {(int32_t)lround(r_e[0]), (int32_t)lround(r_e[1]), (int32_t)lround(r_e[2])};
        int32_t tq = (int32_t)lround(t * (double)FX_ONE(IGRF_YEAR_FRAC));
        assert_int_equal(igrf_ecef_fixed(&bx, tx, nmax, tq, rx), ADCS_OK);
        double ve[3] = {bx.e_nT[0], bx.e_nT[1], bx.e_nT[2]};
        double vn[3] = {bx.ned_nT[0], bx.ned_nT[1], bx.ned_nT[2]};
        e.max_fixed = fmax3(e.max_fixed, bd.e_nT, ve, QF);
        e.max_fixed = fmax3(e.max_fixed, bd.ned_nT, vn, QF);
        /* the spherical entry of the flight routine, same point */
        double rr = hypot(hypot(r_e[0], r_e[1]), r_e[2]);
        double latc = atan2(r_e[2], hypot(r_e[0], r_e[1]));
        double lonc = (i < 4) ? 0.0 : atan2(r_e[1], r_e[0]);
        assert_int_equal(igrf_sph_float(&bf, tf, nmax, (float)t, (float)rr, (float)latc, (float)lonc),
                         ADCS_OK);
        fmax3f(&e.max_float, bd.e_nT, bf.e_nT);
        assert_int_equal(igrf_sph_fixed(&bx, tx, nmax, tq, (int32_t)lround(rr),
                                        (int32_t)lround(latc * FX_ONE(FX_ANGLE_FRAC)),
                                        (int32_t)lround(lonc * FX_ONE(FX_ANGLE_FRAC))),
                         ADCS_OK);
        double vs[3] = {bx.e_nT[0], bx.e_nT[1], bx.e_nT[2]};
        e.max_fixed = fmax3(e.max_fixed, bd.e_nT, vs, QF);
    }
    return e;
}

/* Required: float within 1 nT, fixed within 10 nT; held to 10x of the largest measured error
 * (0.031 nT, README). */
#define FLIGHT_TOL_NT 0.3
static void test_flight_vs_plant(void **state)
{
    (void)state;
    err_t e = flight_vs_plant(10000, 2025.0, 2030.0, 13u, &igrf_tab_fixed_n13, &igrf_tab_float_n13);
    printf("degree 13, 2025-2030: max |float - double| %.4f nT, max |fixed - double| %.4f nT\n",
           e.max_float, e.max_fixed);
    assert_true(e.max_float < FLIGHT_TOL_NT);
    assert_true(e.max_fixed < FLIGHT_TOL_NT);
    e = flight_vs_plant(2000, 2025.0, 2030.0, 8u, &igrf_tab_fixed_n08, &igrf_tab_float_n08);
    printf("degree 8, 2025-2030: max |float - double| %.4f nT, max |fixed - double| %.4f nT\n",
           e.max_float, e.max_fixed);
    assert_true(e.max_float < FLIGHT_TOL_NT);
    assert_true(e.max_fixed < FLIGHT_TOL_NT);
    e = flight_vs_plant(2000, 1900.0, 2030.0, 13u, &igrf_tab_fixed_full, &igrf_tab_float_full);
    printf("degree 13, 1900-2030: max |float - double| %.4f nT, max |fixed - double| %.4f nT\n",
           e.max_float, e.max_fixed);
    assert_true(e.max_float < FLIGHT_TOL_NT);
    assert_true(e.max_fixed < FLIGHT_TOL_NT);
}

/*
 * The fixed routine near the geographic poles: a dense set of points from the axis
 * out to 22 m from it (2e-4 deg of latitude at 6,357 km, 1.5e-4 deg at 8,357 km) at both poles,
 * at 0, 300, 700, 1200 and 2000 km, every 15 deg of longitude, degree 13, on the two node dates
 * and between them: fixed within FIXED_POLE_TOL_NT of the plant at the same (integer-metre)
 * position, every component, Earth-fixed and NED (the NED frame follows the position's own
 * longitude in both), from the Earth-fixed and from the spherical entry. Before the fix the
 * fixed routine took cos/sin of the longitude from a rho rounded to 1/16 m, and its horizontal
 * components were off by tens of nT here.
 */
#define FIXED_POLE_TOL_NT 0.3
static void test_fixed_near_poles(void **state)
{
    (void)state;
    static const double alt_m[] = {0.0, 3.0e5, 7.0e5, 1.2e6, 2.0e6};
    /* distance from the axis [m]: on it, then every integer-metre ring that rounding allows */
    static const double off_m[] = {0.0, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 11.0, 15.0, 22.0};
    static const double dates[] = {2025.0, 2027.37, 2030.0};
    double worst = 0.0;
    double worst_h = 0.0; /* the horizontal part alone */
    int points = 0;
    for (int pole = -1; pole <= 1; pole += 2) {
        for (unsigned ia = 0u; ia < sizeof alt_m / sizeof alt_m[0]; ia++) {
            for (unsigned io = 0u; io < sizeof off_m / sizeof off_m[0]; io++) {
                for (int il = 0; il < 24; il++) {
                    const double t = dates[(ia + io + (unsigned)il) % 3u];
                    const double lat = pole * (PI / 2.0 - off_m[io] / (6356752.0 + alt_m[ia]));
                    const double lon = -PI + (double)il * PI / 12.0;
                    double r_e[3];
                    sim_wgs84_to_ecef(r_e, lat, lon, alt_m[ia]);
                    /* the position the fixed routine sees, and the plant at the same point */
                    const int32_t rx[3] = {(int32_t)lround(r_e[0]), (int32_t)lround(r_e[1]),
                                           (int32_t)lround(r_e[2])};
                    const double rd[3] = {rx[0], rx[1], rx[2]};
                    sim_igrf_field_t bd;
                    assert_int_equal(sim_igrf_ecef(&bd, t, rd, 13u), ADCS_OK);
                    const int32_t tq = (int32_t)lround(t * (double)FX_ONE(IGRF_YEAR_FRAC));
                    igrf_field_fixed_t bx;
                    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n13, 13u, tq, rx), ADCS_OK);
                    for (int k = 0; k < 3; k++) {
                        worst = fmax(worst, fabs(bx.e_nT[k] / QF - bd.e_nT[k]));
                        worst = fmax(worst, fabs(bx.ned_nT[k] / QF - bd.ned_nT[k]));
                    }
                    worst_h = fmax(worst_h, hypot(bx.ned_nT[0] / QF - bd.ned_nT[0],
                                                  bx.ned_nT[1] / QF - bd.ned_nT[1]));
                    /* the spherical entry at the geocentric coordinates of the same point */
                    const double rho = hypot(rd[0], rd[1]);
                    const double rr = hypot(rho, rd[2]);
                    const double latc = atan2(rd[2], rho);
                    const double lonc = (rho > 0.0) ? atan2(rd[1], rd[0]) : 0.0;
                    assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n13, 13u, tq,
                                                    (int32_t)lround(rr),
                                                    (int32_t)lround(latc * FX_ONE(FX_ANGLE_FRAC)),
                                                    (int32_t)lround(lonc * FX_ONE(FX_ANGLE_FRAC))),
                                     ADCS_OK);
                    for (int k = 0; k < 3; k++) {
                        worst = fmax(worst, fabs(bx.e_nT[k] / QF - bd.e_nT[k]));
                    }
                    points++;
                }
            }
        }
    }
    printf("fixed near the poles (%d points within 22 m of the axis, 0-2000 km): max |fixed - double| "
           "%.4f nT, horizontal %.4f nT\n",
           points, worst, worst_h);
    assert_true(worst < FIXED_POLE_TOL_NT);
    assert_true(worst > 0.0); /* different number systems */
}

static void test_plant_bad_inputs(void **state)
{
    (void)state;
    sim_igrf_field_t b;
    double p[3] = {7e6, 0.0, 0.0};
    assert_int_equal(sim_igrf_ecef(NULL, 2026.0, p, 13u), ADCS_E_NULL);
    assert_int_equal(sim_igrf_ecef(&b, 2026.0, NULL, 13u), ADCS_E_NULL);
    assert_int_equal(sim_igrf_ecef(&b, NAN, p, 13u), ADCS_E_NAN);
    assert_int_equal(sim_igrf_ecef(&b, 1899.9, p, 13u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_ecef(&b, 2030.1, p, 13u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_ecef(&b, 2026.0, p, 0u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_ecef(&b, 2026.0, p, 14u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_ecef(&b, 2026.0, (const double[3]){1e6, 0.0, 0.0}, 13u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_ecef(&b, 2026.0, (const double[3]){NAN, 0.0, 0.0}, 13u), ADCS_E_NAN);
    assert_int_equal(sim_igrf_sph(&b, 2026.0, 7e6, 1.6, 0.0, 13u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_geodetic(&b, 2026.0, 0.0, 0.0, -2.0e5, 13u), ADCS_E_RANGE);
    assert_int_equal(sim_igrf_geodetic(&b, 2026.0, INFINITY, 0.0, 0.0, 13u), ADCS_E_NAN);
    assert_int_equal(sim_igrf_geodetic(&b, 2026.0, 0.0, 0.0, 0.0, 13u), ADCS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dipole_closed_form),   cmocka_unit_test(test_wgs84_and_dates),
        cmocka_unit_test(test_plant_poles_date_line), cmocka_unit_test(test_flight_vs_plant),
        cmocka_unit_test(test_fixed_near_poles),     cmocka_unit_test(test_plant_bad_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
