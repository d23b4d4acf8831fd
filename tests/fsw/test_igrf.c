/*
 * Flight IGRF (fsw/igrf), float and fixed: the Legendre recursion against the closed-form
 * Schmidt semi-normalised functions up to degree 4, the poles, the date line, the time
 * interpolation (secular variation) against the table's own numbers, the bad-input paths, and
 * float against fixed on random points. Agreement with the plant double and with ppigrf is in
 * tests/sim/test_igrf.c and tests/py/test_igrf.py.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/igrf.h"
#include "adcs/igrf.h"

#define PI 3.14159265358979323846
#define QF ((double)FX_ONE(FX_FIELD_FRAC))
#define QY ((double)FX_ONE(IGRF_YEAR_FRAC))
#define QA ((double)FX_ONE(FX_ANGLE_FRAC))

static int32_t year_q(double t)
{
    return (int32_t)lround(t * QY);
}

static int32_t ang_q(double a)
{
    return (int32_t)lround(a * QA);
}

/* Closed-form Schmidt semi-normalised P_n^m(cos theta), n <= 4 (checked against ppigrf's
 * get_legendre when written); s_over: P / sin(theta) for m >= 1 (the analytic quotient). */
static double leg_closed(unsigned n, unsigned m, double th, int s_over)
{
    double c = cos(th);
    double s = sin(th);
    double q; /* P / sin for m >= 1 */
    if (m == 0u) {
        switch (n) {
        case 1u: return c;
        case 2u: return (3.0 * c * c - 1.0) / 2.0;
        case 3u: return (5.0 * c * c * c - 3.0 * c) / 2.0;
        default: return (35.0 * c * c * c * c - 30.0 * c * c + 3.0) / 8.0;
        }
    }
    switch (n * 10u + m) {
    case 11u: q = 1.0; break;
    case 21u: q = sqrt(3.0) * c; break;
    case 22u: q = sqrt(3.0) / 2.0 * s; break;
    case 31u: q = sqrt(3.0 / 8.0) * (5.0 * c * c - 1.0); break;
    case 32u: q = sqrt(15.0) / 2.0 * c * s; break;
    case 33u: q = sqrt(10.0) / 4.0 * s * s; break;
    case 41u: q = sqrt(10.0) / 4.0 * (7.0 * c * c * c - 3.0 * c); break;
    case 42u: q = sqrt(5.0) / 4.0 * s * (7.0 * c * c - 1.0); break;
    case 43u: q = sqrt(70.0) / 4.0 * c * s * s; break;
    default: q = sqrt(35.0) / 8.0 * s * s * s; break;
    }
    return s_over ? q : q * s;
}

/* dP/dtheta of the closed form by a central difference (h = 1e-6: error ~1e-12). */
static double dleg_closed(unsigned n, unsigned m, double th)
{
    const double h = 1e-6;
    return (leg_closed(n, m, th + h, 0) - leg_closed(n, m, th - h, 0)) / (2.0 * h);
}

/* A two-node table with one coefficient (index i) = v nT at both nodes, degree 4, with the
 * generated recursion constants. */
static int32_t one_coef_x[2][IGRF_NCOEF(4u)];
static float one_coef_f[2][IGRF_NCOEF(4u)];

static void make_one(igrf_tab_fixed_t *tx, igrf_tab_float_t *tf, unsigned i, double v)
{
    memset(one_coef_x, 0, sizeof one_coef_x);
    memset(one_coef_f, 0, sizeof one_coef_f);
    for (unsigned k = 0u; k < 2u; k++) {
        one_coef_x[k][i] = (int32_t)lround(v * (double)FX_ONE(IGRF_COEF_FRAC));
        one_coef_f[k][i] = (float)v;
    }
    *tx = igrf_tab_fixed_n04;
    tx->coef = &one_coef_x[0][0];
    *tf = igrf_tab_float_n04;
    tf->coef = &one_coef_f[0][0];
}

/* With a single g_n^m = G at r = a, longitude 0: north = G dP, east = 0, down = -(n+1) G P.
 * With g_n^m = G at longitude pi/(2m): east = m G P/sin(theta). */
static void test_recursion_closed_form(void **state)
{
    (void)state;
    const double G = 1000.0;
    const double tol = 0.01; /* nT on fields up to 5000 nT (1e-5 relative) */
    for (unsigned n = 1u; n <= 4u; n++) {
        for (unsigned m = 0u; m <= n; m++) {
            igrf_tab_fixed_t tx;
            igrf_tab_float_t tf;
            make_one(&tx, &tf, IGRF_IG(n, m), G);
            for (unsigned j = 0u; j <= 24u; j++) {
                double th = PI * (double)j / 24.0; /* includes both poles */
                double lat = PI / 2.0 - th;
                double lon0 = 0.0;
                double lon1 = (m > 0u) ? PI / (2.0 * (double)m) : 0.0;
                double p = leg_closed(n, m, th, 0);
                double dp = dleg_closed(n, m, th);
                if (j == 0u || j == 24u) {
                    /* one-sided at the poles: d/dtheta of the even/odd extension */
                    dp = (j == 0u) ? (leg_closed(n, m, 1e-6, 0) - leg_closed(n, m, -1e-6, 0)) / 2e-6
                                   : (leg_closed(n, m, PI + 1e-6, 0) - leg_closed(n, m, PI - 1e-6, 0)) / 2e-6;
                }
                igrf_field_float_t bf;
                igrf_field_fixed_t bx;
                assert_int_equal(igrf_sph_float(&bf, &tf, n, 2026.0f, (float)IGRF_A_M, (float)lat,
                                                (float)lon0),
                                 ADCS_OK);
                assert_int_equal(igrf_sph_fixed(&bx, &tx, n, year_q(2026.0), IGRF_A_M, ang_q(lat),
                                                ang_q(lon0)),
                                 ADCS_OK);
                assert_float_equal(bf.ned_nT[0], G * dp, tol);
                assert_float_equal(bf.ned_nT[1], 0.0, tol);
                assert_float_equal(bf.ned_nT[2], -(double)(n + 1u) * G * p, tol);
                assert_float_equal(bx.ned_nT[0] / QF, G * dp, tol);
                assert_float_equal(bx.ned_nT[1] / QF, 0.0, tol);
                assert_float_equal(bx.ned_nT[2] / QF, -(double)(n + 1u) * G * p, tol);
                if (m == 0u) {
                    continue;
                }
                double q = leg_closed(n, m, th, 1);
                assert_int_equal(igrf_sph_float(&bf, &tf, n, 2026.0f, (float)IGRF_A_M, (float)lat,
                                                (float)lon1),
                                 ADCS_OK);
                assert_int_equal(igrf_sph_fixed(&bx, &tx, n, year_q(2026.0), IGRF_A_M, ang_q(lat),
                                                ang_q(lon1)),
                                 ADCS_OK);
                assert_float_equal(bf.ned_nT[1], (double)m * G * q, tol);
                assert_float_equal(bx.ned_nT[1] / QF, (double)m * G * q, tol);
                /* h_n^m = G at longitude pi/(2m) acts like g at 0: down = -(n+1) G P. */
                make_one(&tx, &tf, IGRF_IG(n, m) + 1u, G);
                assert_int_equal(igrf_sph_fixed(&bx, &tx, n, year_q(2026.0), IGRF_A_M, ang_q(lat),
                                                ang_q(lon1)),
                                 ADCS_OK);
                assert_float_equal(bx.ned_nT[2] / QF, -(double)(n + 1u) * G * p, tol);
                assert_float_equal(bx.ned_nT[0] / QF, G * dp, tol);
                make_one(&tx, &tf, IGRF_IG(n, m), G);
            }
        }
    }
}

static double vdiff(const double a[3], const double b[3])
{
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        double e = fabs(a[i] - b[i]);
        d = (e > d) ? e : d;
    }
    return d;
}

/* Earth-fixed field at the poles: the same from ECEF input (0, 0, +-r), from spherical input at
 * lat = +-pi/2 with any longitude, and the limit of points 1e-7 rad off the pole. */
static void test_poles(void **state)
{
    (void)state;
    const double r = 6871000.0;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        double ref[3];
        double lat_off = sgn * (PI / 2.0 - 1e-7);
        igrf_field_float_t bf;
        igrf_field_fixed_t bx;
        /* reference: float, 1e-7 rad off the pole (|grad B| * 0.7 m < 0.03 nT) */
        assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n13, 13u, 2027.0f, (float)r,
                                        (float)lat_off, 0.3f),
                         ADCS_OK);
        for (int i = 0; i < 3; i++) {
            ref[i] = bf.e_nT[i];
        }
        float rf[3] = {0.0f, 0.0f, (float)(sgn * r)};
        int32_t rx[3] = {0, 0, (int32_t)(sgn * r)};
        assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n13, 13u, 2027.0f, rf), ADCS_OK);
        double v[3] = {bf.e_nT[0], bf.e_nT[1], bf.e_nT[2]};
        assert_true(vdiff(v, ref) < 0.2);
        assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(2027.0), rx), ADCS_OK);
        double vx[3] = {bx.e_nT[0] / QF, bx.e_nT[1] / QF, bx.e_nT[2] / QF};
        assert_true(vdiff(vx, ref) < 1.0);
        /* at the pole, down is -+z and the horizontal field is non-zero but finite */
        assert_float_equal(bf.ned_nT[2], -sgn * bf.e_nT[2], 0.01);
        for (int k = 0; k < 8; k++) {
            double lon = -PI + 2.0 * PI * k / 8.0;
            assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n13, 13u, 2027.0f, (float)r,
                                            (float)(sgn * PI / 2.0), (float)lon),
                             ADCS_OK);
            double w[3] = {bf.e_nT[0], bf.e_nT[1], bf.e_nT[2]};
            assert_true(vdiff(w, ref) < 0.2);
            /* north/east follow the longitude: |horizontal| is the same for every longitude */
            double hz = hypot(bf.ned_nT[0], bf.ned_nT[1]);
            assert_float_equal(hz, hypot(ref[0], ref[1]), 0.2);
            assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(2027.0),
                                            (int32_t)r, ang_q(sgn * PI / 2.0), ang_q(lon)),
                             ADCS_OK);
            double wx[3] = {bx.e_nT[0] / QF, bx.e_nT[1] / QF, bx.e_nT[2] / QF};
            assert_true(vdiff(wx, ref) < 1.0);
        }
    }
}

/* The date line: longitude +pi and -pi give the same field; +-1 m across it at x = -r barely
 * differ; continuity 1e-7 rad either side. */
static void test_date_line(void **state)
{
    (void)state;
    const double r = 6900000.0;
    for (int j = -4; j <= 4; j++) {
        double lat = j * 0.35;
        igrf_field_float_t a;
        igrf_field_float_t b;
        igrf_field_fixed_t ax;
        igrf_field_fixed_t bx;
        assert_int_equal(igrf_sph_float(&a, &igrf_tab_float_n13, 13u, 2028.5f, (float)r, (float)lat,
                                        (float)PI),
                         ADCS_OK);
        assert_int_equal(igrf_sph_float(&b, &igrf_tab_float_n13, 13u, 2028.5f, (float)r, (float)lat,
                                        (float)-PI),
                         ADCS_OK);
        for (int i = 0; i < 3; i++) {
            assert_float_equal(a.ned_nT[i], b.ned_nT[i], 0.05);
            assert_float_equal(a.e_nT[i], b.e_nT[i], 0.05);
        }
        assert_int_equal(igrf_sph_fixed(&ax, &igrf_tab_fixed_n13, 13u, year_q(2028.5), (int32_t)r,
                                        ang_q(lat), ang_q(PI - 1e-7)),
                         ADCS_OK);
        assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(2028.5), (int32_t)r,
                                        ang_q(lat), ang_q(-PI + 1e-7)),
                         ADCS_OK);
        for (int i = 0; i < 3; i++) {
            assert_float_equal(ax.ned_nT[i] / QF, bx.ned_nT[i] / QF, 0.1);
            assert_float_equal(ax.ned_nT[i] / QF, a.ned_nT[i], 1.0);
        }
        /* ECEF across the date line */
        int32_t p1[3] = {(int32_t)(-r * cos(lat)), 1, (int32_t)(r * sin(lat))};
        int32_t p2[3] = {(int32_t)(-r * cos(lat)), -1, (int32_t)(r * sin(lat))};
        assert_int_equal(igrf_ecef_fixed(&ax, &igrf_tab_fixed_n13, 13u, year_q(2028.5), p1), ADCS_OK);
        assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(2028.5), p2), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            assert_float_equal(ax.e_nT[i] / QF, bx.e_nT[i] / QF, 0.2);
            assert_float_equal(ax.e_nT[i] / QF, a.e_nT[i], 1.0);
        }
    }
}

/* Secular variation: at the north pole, r = a, longitude 0, degree 1: down = -2 g10,
 * north = g11, east = -h11. IGRF-14: g10 = -29350.0 + 12.6 (t - 2025), g11 = -1410.3 +
 * 10.0 (t - 2025), h11 = 4545.5 - 21.5 (t - 2025) [nT]. Historical: 1987.5 is halfway between
 * the 1985 and 1990 DGRF (g10 = -29873 and -29775). */
static void test_secular_variation(void **state)
{
    (void)state;
    const double ts[] = {2025.0, 2026.0, 2027.3, 2029.99, 2030.0};
    for (unsigned i = 0u; i < sizeof ts / sizeof ts[0]; i++) {
        double dt = ts[i] - 2025.0;
        double g10 = -29350.0 + 12.6 * dt;
        double g11 = -1410.3 + 10.0 * dt;
        double h11 = 4545.5 - 21.5 * dt;
        igrf_field_float_t bf;
        igrf_field_fixed_t bx;
        assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n08, 1u, (float)ts[i], (float)IGRF_A_M,
                                        (float)(PI / 2.0), 0.0f),
                         ADCS_OK);
        assert_float_equal(bf.ned_nT[2], -2.0 * g10, 0.02);
        assert_float_equal(bf.ned_nT[0], g11, 0.02);
        assert_float_equal(bf.ned_nT[1], -h11, 0.02);
        assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 1u, year_q(ts[i]),
                                         (const int32_t[3]){0, 0, IGRF_A_M}),
                         ADCS_OK);
        assert_float_equal(bx.ned_nT[2] / QF, -2.0 * g10, 0.02);
        assert_float_equal(bx.ned_nT[0] / QF, g11, 0.02);
        assert_float_equal(bx.ned_nT[1] / QF, -h11, 0.02);
    }
    igrf_field_fixed_t bx;
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_full, 1u, year_q(1987.5),
                                     (const int32_t[3]){0, 0, IGRF_A_M}),
                     ADCS_OK);
    assert_float_equal(bx.ned_nT[2] / QF, -2.0 * (-29873.0 - 29775.0) / 2.0, 0.02);
    /* linearity in time at a general point, degree 13: B(t) = (1 - w) B(2025) + w B(2030) */
    const int32_t p[3] = {4100000, -3300000, 4200000};
    igrf_field_fixed_t b0;
    igrf_field_fixed_t b1;
    assert_int_equal(igrf_ecef_fixed(&b0, &igrf_tab_fixed_n13, 13u, year_q(2025.0), p), ADCS_OK);
    assert_int_equal(igrf_ecef_fixed(&b1, &igrf_tab_fixed_n13, 13u, year_q(2030.0), p), ADCS_OK);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(2027.3), p), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        double lin = 0.54 * b0.e_nT[i] / QF + 0.46 * b1.e_nT[i] / QF;
        assert_float_equal(bx.e_nT[i] / QF, lin, 0.05);
    }
    /* the flight table of degree 8 is the full table truncated at 8, bit for bit */
    assert_int_equal(igrf_ecef_fixed(&b0, &igrf_tab_fixed_n08, 8u, year_q(2027.3), p), ADCS_OK);
    assert_int_equal(igrf_ecef_fixed(&b1, &igrf_tab_fixed_full, 8u, year_q(2027.3), p), ADCS_OK);
    assert_memory_equal(&b0, &b1, sizeof b0);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    igrf_field_fixed_t bx;
    igrf_field_float_t bf;
    const int32_t p[3] = {7000000, 0, 0};
    const float pf[3] = {7.0e6f, 0.0f, 0.0f};
    const int32_t t = year_q(2026.0);
    memset(&bx, 0x5a, sizeof bx);
    igrf_field_fixed_t untouched = bx;

    assert_int_equal(igrf_ecef_fixed(NULL, &igrf_tab_fixed_n08, 8u, t, p), ADCS_E_NULL);
    assert_int_equal(igrf_ecef_fixed(&bx, NULL, 8u, t, p), ADCS_E_NULL);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, t, NULL), ADCS_E_NULL);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 0u, t, p), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 9u, t, p), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, year_q(2024.999), p), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, year_q(2030.001), p), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_full, 13u, year_q(1899.99), p), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, t, (const int32_t[3]){6000000, 0, 0}),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, t, (const int32_t[3]){0, 0, 0}),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, t,
                                     (const int32_t[3]){INT32_MAX, INT32_MAX, INT32_MIN}),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n08, 8u, t,
                                     (const int32_t[3]){80000000, 80000000, 0}),
                     ADCS_E_RANGE); /* 113,000 km */
    assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n08, 8u, t, 7000000, ang_q(1.5708), 0),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n08, 8u, t, 6100000, 0, 0), ADCS_E_RANGE);
    igrf_tab_fixed_t bad = igrf_tab_fixed_n08;
    bad.n_epochs = 1u;
    assert_int_equal(igrf_ecef_fixed(&bx, &bad, 8u, t, p), ADCS_E_PARAM);
    bad = igrf_tab_fixed_n08;
    bad.nmax = 14u;
    assert_int_equal(igrf_ecef_fixed(&bx, &bad, 8u, t, p), ADCS_E_PARAM);
    bad = igrf_tab_fixed_n08;
    bad.coef = NULL;
    assert_int_equal(igrf_tab_check_fixed(&bad), ADCS_E_PARAM);
    bad = igrf_tab_fixed_n08;
    bad.step_yr = 0;
    assert_int_equal(igrf_tab_check_fixed(&bad), ADCS_E_PARAM);
    assert_memory_equal(&bx, &untouched, sizeof bx);

    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 8u, NAN, pf), ADCS_E_NAN);
    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f,
                                     (const float[3]){NAN, 0.0f, 0.0f}),
                     ADCS_E_NAN);
    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f,
                                     (const float[3]){INFINITY, 0.0f, 0.0f}),
                     ADCS_E_NAN);
    assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f, 7.0e6f, NAN, 0.0f),
                     ADCS_E_NAN);
    assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f, 7.0e6f, 0.0f, NAN),
                     ADCS_E_NAN);
    assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f, 7.0e6f, 1.6f, 0.0f),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n08, 8u, 2031.0f, 7.0e6f, 0.0f, 0.0f),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f,
                                     (const float[3]){1.0e6f, 0.0f, 0.0f}),
                     ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_float(&bf, NULL, 8u, 2026.0f, pf), ADCS_E_NULL);
    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 0u, 2026.0f, pf), ADCS_E_RANGE);
    assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n08, 8u, 2026.0f, pf), ADCS_OK);
}

/* Float and fixed on pseudo-random points (2025-2030, 0-2000 km, degree 13): within 10 nT per
 * component (the plant comparison in tests/sim is the acceptance test). */
static void test_float_vs_fixed(void **state)
{
    (void)state;
    uint32_t x = 12345u;
    double worst = 0.0;
    for (int i = 0; i < 500; i++) {
        double u[4];
        for (int j = 0; j < 4; j++) {
            x = x * 1664525u + 1013904223u;
            u[j] = (double)(x >> 8) / 16777216.0;
        }
        double t = 2025.0 + 5.0 * u[0];
        double lat = asin(2.0 * u[1] - 1.0);
        double lon = PI * (2.0 * u[2] - 1.0);
        double r = 6371200.0 + 2.0e6 * u[3];
        igrf_field_float_t bf;
        igrf_field_fixed_t bx;
        assert_int_equal(igrf_sph_float(&bf, &igrf_tab_float_n13, 13u, (float)t, (float)r,
                                        (float)lat, (float)lon),
                         ADCS_OK);
        assert_int_equal(igrf_sph_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(t), (int32_t)lround(r),
                                        ang_q(lat), ang_q(lon)),
                         ADCS_OK);
        for (int k = 0; k < 3; k++) {
            double d1 = fabs(bf.ned_nT[k] - bx.ned_nT[k] / QF);
            double d2 = fabs(bf.e_nT[k] - bx.e_nT[k] / QF);
            worst = fmax(worst, fmax(d1, d2));
        }
    }
    print_message("float vs fixed, 500 points, degree 13: max %.4f nT\n", worst);
    /* each is within 0.04 nT of the double (tests/sim/test_igrf.c): held to 10x of that */
    assert_true(worst < 0.4);
    assert_true(worst > 0.0); /* they are different number systems */
}

/*
 * Node dates and exact axes: the order weights of the fixed routine are largest on a node date
 * (weight 1 on one node) and its cos/sin(m phi) are +-1 exactly on the x and y axes, the case
 * where rounding once pushed a weight out of Q0.31 (found by the dense pole test). Fixed
 * against float on the axes and next to them, near the poles and at the equator, on both
 * node dates and between them.
 */
static void test_node_dates_and_axes(void **state)
{
    (void)state;
    const double dates[] = {2025.0, 2025.0000001, 2027.5, 2029.9999999, 2030.0};
    const int32_t z_pole = 6656752; /* 300 km above the poles */
    const int32_t r_eq = 6678137;   /* 300 km above the equator */
    const int32_t pos[][3] = {
        {23, 0, z_pole},  {-23, 0, z_pole},  {0, 23, z_pole},  {0, -23, z_pole},  {1, 0, -z_pole},
        {-1, 0, -z_pole}, {0, 1, -z_pole},   {0, -1, -z_pole}, {0, 0, z_pole},    {0, 0, -z_pole},
        {r_eq, 0, 0},     {-r_eq, 0, 0},     {0, r_eq, 0},     {0, -r_eq, 0},     {-r_eq, 1, 0},
        {-r_eq, -1, 0},   {r_eq, 0, 1000},   {-r_eq, 0, -1000},
    };
    double worst = 0.0;
    for (unsigned d = 0u; d < sizeof dates / sizeof dates[0]; d++) {
        for (unsigned i = 0u; i < sizeof pos / sizeof pos[0]; i++) {
            igrf_field_fixed_t bx;
            igrf_field_float_t bf;
            const float pf[3] = {(float)pos[i][0], (float)pos[i][1], (float)pos[i][2]};
            assert_int_equal(igrf_ecef_fixed(&bx, &igrf_tab_fixed_n13, 13u, year_q(dates[d]), pos[i]),
                             ADCS_OK);
            assert_int_equal(igrf_ecef_float(&bf, &igrf_tab_float_n13, 13u, (float)dates[d], pf),
                             ADCS_OK);
            for (int k = 0; k < 3; k++) {
                worst = fmax(worst, fabs(bf.e_nT[k] - bx.e_nT[k] / QF));
                worst = fmax(worst, fabs(bf.ned_nT[k] - bx.ned_nT[k] / QF));
            }
        }
    }
    print_message("node dates and axes: max |float - fixed| %.4f nT\n", worst);
    assert_true(worst < 0.4);
}

/* The float routine's latitude bound is float(pi/2), which lies above pi/2: cosf of it is
 * -4.4e-8, and the routine takes the colatitude's sine as 0 there (not negative). At that
 * latitude the spherical entry therefore evaluates exactly what the Earth-fixed entry does on
 * the axis (sin = z / r = 1, cos = rho / r = 0, longitude 0): the same field, bit for bit. */
static void test_float_pole_bound(void **state)
{
    (void)state;
    const float half_pi = 1.57079637f;
    assert_true(cosf(half_pi) < 0.0f);
    assert_true(sinf(half_pi) == 1.0f);
    for (int k = 0; k < 3; k++) {
        const float r = 6.5e6f + 5.0e5f * (float)k;
        const float pos[3] = {0.0f, 0.0f, r};
        igrf_field_float_t bs, be;
        assert_int_equal(igrf_sph_float(&bs, &igrf_tab_float_n13, 13u, 2027.0f, r, half_pi, 0.0f), ADCS_OK);
        assert_int_equal(igrf_ecef_float(&be, &igrf_tab_float_n13, 13u, 2027.0f, pos), ADCS_OK);
        assert_memory_equal(&bs, &be, sizeof(bs));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recursion_closed_form), cmocka_unit_test(test_poles),
        cmocka_unit_test(test_date_line),             cmocka_unit_test(test_secular_variation),
        cmocka_unit_test(test_bad_inputs),            cmocka_unit_test(test_float_vs_fixed),
        cmocka_unit_test(test_node_dates_and_axes),
        cmocka_unit_test(test_float_pole_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
