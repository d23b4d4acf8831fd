/*
 * Jacchia 1971 density against the report's own tables: Table 7 (static log10 density in
 * g/cm^3 by height and exospheric temperature) and Table 1 (1000 T_l / T_c, the diurnal
 * variation, at solar declination -20 deg), from L. G. Jacchia, SAO Special Report 332 (1971).
 * The table values are as transcribed in a public re-implementation; they were not re-checked
 * against the printed report here. Measured agreement: Table 7 within 0.0005 in log10 (0.1 %),
 * Table 1 within 0.5 printed units. Also internal consistency that follows from the model's definition (the
 * 100 km composition has the mean molecular mass of the J71 polynomial, M(100 km) = 27.6397
 * worked out by hand from its coefficients; the exospheric temperature of the formulas evaluated
 * by hand), monotonic responses to height, flux and Kp, the day/night bulge, the Kp/ap table,
 * and argument checks. The comparison with NRLMSIS 2.1 is tests/py/test_env_density.py.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/consts.h"
#include "sim/env_atmos.h"
#include "sim/env_sun.h"

static const double k_mass[ENV_N_SPECIES] = {28.0134, 31.9988, 15.9994, 39.948, 4.0026, 1.00797};

static env_atmos_point_t point(double h_km, double hour_rad)
{
    env_atmos_point_t pt = {
        .h_m = h_km * 1e3, .lat_rad = 0.0, .sun_hour_rad = hour_rad, .sun_dec_rad = 0.0,
        .mjd_utc = 60941.5,
    };
    return pt;
}

static void test_static_profile_table7(void **state)
{
    (void)state;
    /* height km, Tinf K, log10 rho [g/cm^3] */
    static const double table7[][3] = {
        {100.0, 500.0, -9.254},   {150.0, 500.0, -11.903},  {150.0, 950.0, -11.697},
        {200.0, 500.0, -13.090},  {200.0, 900.0, -12.613},  {300.0, 700.0, -14.108},
        {400.0, 500.0, -16.092},  {400.0, 900.0, -14.627},  {460.0, 1000.0, -14.877},
        {500.0, 500.0, -16.712},  {500.0, 1400.0, -14.491}, {600.0, 1000.0, -15.837},
        {800.0, 1200.0, -16.388}, {120.0, 1500.0, -10.599},
    };
    double worst = 0.0;
    for (size_t i = 0; i < sizeof(table7) / sizeof(table7[0]); i++) {
        env_atmos_out_t o;
        assert_int_equal(env_atmos_j71_static(&o, table7[i][0] * 1e3, table7[i][1]), ADCS_OK);
        const double d = log10(o.rho_kg_m3 * 1e-3) - table7[i][2];
        worst = fmax(worst, fabs(d));
    }
    print_message("J71 Table 7: worst |d log10 rho| = %.5f over 14 points\n", worst);
    assert_true(worst < 0.002);
}

static void test_diurnal_variation_table1(void **state)
{
    (void)state;
    /* latitude deg, local solar time h, 1000 T_l / T_c at declination -20 deg */
    static const double table1[][3] = {
        {0.0, 0.0, 1019.0},   {0.0, 3.0, 1006.0},    {0.0, 14.0, 1290.0}, {-15.0, 14.0, 1299.0},
        {45.0, 14.0, 1206.0}, {30.0, 8.0, 1068.0},   {-60.0, 20.0, 1173.0},
        {90.0, 12.0, 1088.0}, {-90.0, 5.0, 1193.0},  {60.0, 23.0, 1042.0},
    };
    /* Kp = 0 adds 0.03 K far above 350 km; Tc = 379 + 3.24 * 100 = 703 K */
    const env_space_weather_t sw = {100.0, 100.0, 0.0};
    for (size_t i = 0; i < sizeof(table1) / sizeof(table1[0]); i++) {
        const env_atmos_point_t pt = {.h_m = 2000e3, .lat_rad = table1[i][0] * M_PI / 180.0,
                                      .sun_hour_rad = (table1[i][1] - 12.0) * M_PI / 12.0,
                                      .sun_dec_rad = -20.0 * M_PI / 180.0, .mjd_utc = 60000.0};
        env_atmos_out_t o;
        assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_OK);
        const double ratio = 1000.0 * (o.t_exo_K - 0.03) / 703.0;
        if (fabs(ratio - table1[i][2]) > 1.0) {
            fail_msg("lat %g LST %g: %.1f, table %.0f", table1[i][0], table1[i][1], ratio,
                     table1[i][2]);
        }
    }
}

static void test_composition_at_100km(void **state)
{
    (void)state;
    /* M(100) = 28.82678 - 0.740066 - 1.19407 + 0.451103 - 0.0821895 + 1.07561 - 0.697444
     *        = 27.6397 (J71 mean molecular mass polynomial at z - 90 = 10 km) */
    const env_space_weather_t sw = {150.0, 150.0, 2.0};
    const env_atmos_point_t pt = point(100.0, 0.0);
    env_atmos_out_t o;
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_OK);
    double n_tot = 0.0, m_tot = 0.0;
    for (int i = 0; i < ENV_N_SPECIES; i++) {
        n_tot += o.n_m3[i];
        m_tot += o.n_m3[i] * k_mass[i];
    }
    assert_true(fabs(m_tot / n_tot - 27.6397) < 1e-3);
    /* N2 : Ar : He keep their sea-level ratios */
    assert_true(fabs(o.n_m3[ENV_AR] / o.n_m3[ENV_N2] - 0.0093432 / 0.78110) < 1e-12);
    /* the density near 90 km is the J71 boundary value 3.46e-9 g/cm^3 within its corrections
     * (semiannual, geomagnetic: here well under 10 %) */
    const env_atmos_point_t p90 = point(90.0, 0.0);
    assert_int_equal(env_atmos_j71(&o, &p90, &sw), ADCS_OK);
    assert_true(o.rho_kg_m3 > 3.46e-6 * 0.9 && o.rho_kg_m3 < 3.46e-6 * 1.1);
    assert_true(fabs(o.t_K - 183.0) < 1e-9);
}

static void test_exospheric_temperature_by_hand(void **state)
{
    (void)state;
    /* Night-side minimum at the equator, equinox, Kp = 0, far above 350 km:
     * Tc = 379 + 3.24 * 100 + 1.3 * (120 - 100) = 729 K; theta = eta = 0, so
     * T_l = Tc (1 + 0.3 cos^3(tau/2)) with tau = H - 37 deg + 6 deg sin(H + 43 deg).
     * At H = pi: tau = 143 deg + 6 sin(223 deg) deg
     * = 143 - 4.0920 = 138.908 deg, cos^3(69.454 deg) = 0.35092^3 = 0.043215, T_l = 738.451 K;
     * plus 0.03 e^0 = 0.03 K above 350 km: Tinf = 738.48 K. */
    const env_space_weather_t sw = {120.0, 100.0, 0.0};
    const env_atmos_point_t pt = point(1500.0, M_PI);
    env_atmos_out_t o;
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_OK);
    assert_true(fabs(o.t_exo_K - 738.48) < 0.02);
    /* at 1500 km the arctangent profile is within a/X = 247 K / 1.6e4 = 0.015 K of Tinf */
    assert_true(o.t_exo_K - o.t_K > 0.0 && o.t_exo_K - o.t_K < 0.03);
}

static void test_monotonic_responses(void **state)
{
    (void)state;
    const env_space_weather_t sw = {150.0, 150.0, 2.0};
    env_atmos_out_t o;
    double prev = INFINITY;
    for (int h = 90; h <= 2500; h += 10) {
        const env_atmos_point_t pt = point(h, 0.0);
        assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_OK);
        assert_true(o.rho_kg_m3 < prev);
        prev = o.rho_kg_m3;
    }
    /* more flux, more Kp: denser at 400 km; day (14 h) denser than night (4 h) */
    const env_atmos_point_t p400 = point(400.0, 0.0);
    env_atmos_out_t lo, hi;
    const env_space_weather_t f70 = {70.0, 70.0, 2.0}, f250 = {250.0, 250.0, 2.0};
    assert_int_equal(env_atmos_j71(&lo, &p400, &f70), ADCS_OK);
    assert_int_equal(env_atmos_j71(&hi, &p400, &f250), ADCS_OK);
    assert_true(hi.rho_kg_m3 > 5.0 * lo.rho_kg_m3);
    const env_space_weather_t k0 = {150.0, 150.0, 0.0}, k8 = {150.0, 150.0, 8.0};
    assert_int_equal(env_atmos_j71(&lo, &p400, &k0), ADCS_OK);
    assert_int_equal(env_atmos_j71(&hi, &p400, &k8), ADCS_OK);
    assert_true(hi.rho_kg_m3 > 2.0 * lo.rho_kg_m3);
    const env_atmos_point_t day = point(400.0, 2.0 * M_PI / 24.0 * 2.0);
    const env_atmos_point_t night = point(400.0, -2.0 * M_PI / 24.0 * 8.0);
    assert_int_equal(env_atmos_j71(&hi, &day, &sw), ADCS_OK);
    assert_int_equal(env_atmos_j71(&lo, &night, &sw), ADCS_OK);
    assert_true(hi.rho_kg_m3 > 1.5 * lo.rho_kg_m3);
    assert_true(hi.t_exo_K > 1.25 * lo.t_exo_K);
}

static void test_eci_wrapper_matches_point(void **state)
{
    (void)state;
    /* A point on the equator at 400 km geodetic height, 30 deg of right ascension east of
     * the Sun (hour angle +30 deg), Sun on the equator. */
    const double r[3] = {(ADCS_R_EARTH_M + 400e3) * cos(M_PI / 6.0), (ADCS_R_EARTH_M + 400e3) * sin(M_PI / 6.0),
                         0.0};
    const double s[3] = {ENV_AU_M, 0.0, 0.0};
    const env_space_weather_t sw = {150.0, 150.0, 3.0};
    double rho;
    assert_int_equal(env_atmos_density_eci(&rho, r, s, 60941.5, &sw), ADCS_OK);
    env_atmos_point_t pt = point(400.0, M_PI / 6.0);
    env_atmos_out_t o;
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_OK);
    assert_true(fabs(rho / o.rho_kg_m3 - 1.0) < 1e-9);
    /* geodetic height at the pole: |z| - b */
    const double rp[3] = {0.0, 0.0, 6356752.314245 + 500e3};
    double h, lat;
    env_geodetic_from_xyz(&h, &lat, rp);
    assert_true(fabs(h - 500e3) < 1e-3 && fabs(lat - M_PI / 2.0) < 1e-12);
}

static void test_kp_ap_table(void **state)
{
    (void)state;
    assert_true(env_ap_from_kp(0.0) == 0.0);
    assert_true(fabs(env_ap_from_kp(1.0 / 3.0) - 2.0) < 1e-12);  /* 0+ */
    assert_true(fabs(env_ap_from_kp(2.0) - 7.0) < 1e-12);        /* 2o */
    assert_true(fabs(env_ap_from_kp(5.0) - 48.0) < 1e-12);       /* 5o */
    assert_true(env_ap_from_kp(9.0) == 400.0);
    for (int k = 0; k <= 27; k++) {
        const double kp = k / 3.0;
        assert_true(fabs(env_kp_from_ap(env_ap_from_kp(kp)) - kp) < 1e-12);
    }
}

static void test_atmos_errors(void **state)
{
    (void)state;
    const env_space_weather_t sw = {150.0, 150.0, 2.0};
    env_atmos_out_t o;
    env_atmos_point_t pt = point(80.0, 0.0);
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_E_RANGE);
    pt = point(2600.0, 0.0);
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_E_RANGE);
    pt = point(400.0, NAN);
    assert_int_equal(env_atmos_j71(&o, &pt, &sw), ADCS_E_NAN);
    pt = point(400.0, 0.0);
    const env_space_weather_t bad = {150.0, 150.0, 9.5};
    assert_int_equal(env_atmos_j71(&o, &pt, &bad), ADCS_E_RANGE);
    assert_true(o.rho_kg_m3 == 0.0);
    assert_int_equal(env_atmos_j71(NULL, &pt, &sw), ADCS_E_NULL);
    assert_int_equal(env_atmos_j71_static(&o, 400e3, 100.0), ADCS_E_RANGE);
    assert_int_equal(env_atmos_j71_static(&o, NAN, 800.0), ADCS_E_NAN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_profile_table7),
        cmocka_unit_test(test_diurnal_variation_table1),
        cmocka_unit_test(test_composition_at_100km),
        cmocka_unit_test(test_exospheric_temperature_by_hand),
        cmocka_unit_test(test_monotonic_responses),
        cmocka_unit_test(test_eci_wrapper_matches_point),
        cmocka_unit_test(test_kp_ap_table),
        cmocka_unit_test(test_atmos_errors),
    };
    return cmocka_run_group_tests_name("env_atmos", tests, NULL, NULL);
}
