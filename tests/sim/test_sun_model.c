/*
 * The onboard Sun model (fsw/ephem, adcs/sun.h) against the plant's (sim/env, double precision,
 * itself held against ERFA in tests/py/test_env_sun.py; the flight model against ERFA directly:
 * tests/py/test_sun_model.py): direction over 2000-2050 in float and fixed point, the integer
 * phase constants against the formula's decimals, and the onboard shadow fraction against the
 * plant's conical model through an eclipse.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/sun.h"
#include "sim/env_sun.h"

#define DAY_US 86400000000LL

static double ang_deg(const double a[3], const double b[3])
{
    const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2],
                 cz = a[0] * b[1] - a[1] * b[0];
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) *
           180.0 / M_PI;
}

static void test_phase_constants(void **state)
{
    (void)state;
    /* L and g at J2000.0 + n days against the formula in double, n across the range */
    const sun_params_t p = {.tt_j2000_us_at_t0 = -18000LL * DAY_US};
    for (int k = 0; k <= 100; k++) {
        const uint64_t t = (uint64_t)k * 540LL * DAY_US + 12345678u;
        uint32_t l, g;
        assert_int_equal(sun_phases(&l, &g, &p, t), ADCS_OK);
        const double n = ((double)p.tt_j2000_us_at_t0 + (double)t) / (double)DAY_US;
        const double l_ref = fmod(280.460 + (0.9856474 - 5029.0966 / 3600.0 / 36525.0) * n, 360.0);
        const double g_ref = fmod(357.528 + 0.9856003 * n, 360.0);
        double dl = fmod((double)l / 4294967296.0 * 360.0 - l_ref + 720.0, 360.0);
        double dg = fmod((double)g / 4294967296.0 * 360.0 - g_ref + 720.0, 360.0);
        dl = dl > 180.0 ? dl - 360.0 : dl;
        dg = dg > 180.0 ? dg - 360.0 : dg;
        assert_true(fabs(dl) < 2e-5 && fabs(dg) < 2e-5); /* the Q16-day time step: 1.3 s */
    }
}

static void test_direction_against_the_plant_2000_2050(void **state)
{
    (void)state;
    const sun_params_t p = {.tt_j2000_us_at_t0 = 0};
    double max_fl = 0.0, max_fx = 0.0, max_dist = 0.0;
    for (int k = 0; k < 4000; k++) {
        const double days = 0.123 + k * (50.0 * 365.25 / 4000.0);
        const uint64_t t = (uint64_t)llround(days * (double)DAY_US);
        double ref[3];
        assert_int_equal(env_sun_pos_i(ref, (double)t / (double)DAY_US), ADCS_OK);
        vec3_fl_t sf;
        vec3_fx_t sx;
        float df;
        int32_t dx;
        assert_int_equal(sun_float_eci(&sf, &df, &p, t), ADCS_OK);
        assert_int_equal(sun_fixed_eci(&sx, &dx, &p, t), ADCS_OK);
        const double a[3] = {sf.x, sf.y, sf.z};
        const double b[3] = {sx.x / 1073741824.0, sx.y / 1073741824.0, sx.z / 1073741824.0};
        max_fl = fmax(max_fl, ang_deg(a, ref));
        max_fx = fmax(max_fx, ang_deg(b, ref));
        const double r = sqrt(ref[0] * ref[0] + ref[1] * ref[1] + ref[2] * ref[2]) / ENV_AU_M;
        max_dist = fmax(max_dist, fmax(fabs(df - r), fabs(dx / 1073741824.0 - r)));
    }
    print_message("onboard Sun vs plant, 2000-2050, 4000 dates: float max %.5f deg, fixed max "
                  "%.6f deg, distance max %.1e AU\n", max_fl, max_fx, max_dist);
    /* the same formula: what is left is the numbers' rounding */
    assert_true(max_fl < 0.0003);
    assert_true(max_fx < 0.0002);
    assert_true(max_dist < 2e-6);
}

static void test_range_and_errors(void **state)
{
    (void)state;
    const sun_params_t bad = {.tt_j2000_us_at_t0 = -20000LL * DAY_US};
    const sun_params_t p = {.tt_j2000_us_at_t0 = 36000LL * DAY_US};
    vec3_fl_t s;
    float d;
    assert_int_equal(sun_params_validate(&bad), ADCS_E_PARAM);
    assert_int_equal(sun_params_validate(&p), ADCS_OK);
    assert_int_equal(sun_float_eci(&s, &d, &bad, 0u), ADCS_E_RANGE);
    assert_int_equal(sun_float_eci(&s, &d, &p, 1000ULL * DAY_US), ADCS_E_RANGE);
    assert_int_equal(sun_float_eci(0, &d, &p, 0u), ADCS_E_NULL);
}

/* Circular 500 km orbit in the x-y plane, Sun along -x at 1 AU: eclipse around phase 0. */
static void test_shadow_fraction_against_the_plant(void **state)
{
    (void)state;
    const double a = 6878137.0;
    const double sun[3] = {-ENV_AU_M, 0.0, 0.0};
    const vec3_fl_t sf = {-1.0f, 0.0f, 0.0f};
    const vec3_fx_t sx = {-(1 << 30), 0, 0};
    double max_fl = 0.0, max_fx = 0.0;
    int n_umbra = 0, n_pen = 0;
    /* scan the orbit phase across the shadow boundary: the Earth's shadow half-width seen from
     * 500 km is about 68 deg from the anti-Sun point */
    for (int k = 0; k < 36000; k++) {
        const double ph = k * (2.0 * M_PI / 36000.0);
        const double r[3] = {a * cos(ph), a * sin(ph), 0.0};
        double nu;
        assert_int_equal(env_shadow_fraction(&nu, r, sun, ENV_SHADOW_CONICAL), ADCS_OK);
        const float rf[3] = {(float)r[0], (float)r[1], (float)r[2]};
        const int32_t rx[3] = {(int32_t)lround(r[0]), (int32_t)lround(r[1]), (int32_t)lround(r[2])};
        float ff;
        int32_t fx;
        assert_int_equal(sun_float_visible(&ff, rf, &sf), ADCS_OK);
        assert_int_equal(sun_fixed_visible(&fx, rx, &sx), ADCS_OK);
        max_fl = fmax(max_fl, fabs(ff - nu));
        max_fx = fmax(max_fx, fabs(fx / 1073741824.0 - nu));
        n_umbra += nu == 0.0;
        n_pen += nu > 0.0 && nu < 1.0;
        /* never lit where the plant says umbra, never dark where it says lit */
        if (nu == 0.0) {
            assert_true(ff < 0.02f && fx < (1 << 30) / 50);
        }
        if (nu == 1.0) {
            assert_true(ff > 0.98f && fx > (1 << 30) / 50 * 49);
        }
    }
    print_message("onboard shadow fraction vs plant conical: float max %.3f, fixed max %.3f "
                  "(%d umbra, %d penumbra samples of 36000)\n", max_fl, max_fx, n_umbra, n_pen);
    assert_true(n_umbra > 3000 && n_pen > 10);
    assert_true(max_fl < 0.1 && max_fx < 0.1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phase_constants),
        cmocka_unit_test(test_direction_against_the_plant_2000_2050),
        cmocka_unit_test(test_range_and_errors),
        cmocka_unit_test(test_shadow_fraction_against_the_plant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
