/*
 * Shadow models against independent geometry: the cylindrical shadow's entry/exit against the
 * closed-form angle of a circular orbit, the conical model's umbra and penumbra entry/exit
 * (computed from apparent discs) against the umbral and penumbral cones tangent to the Sun and
 * the Earth; and basic properties of the Sun ephemeris (its accuracy against ERFA is in
 * tests/py/test_env_sun.py).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/consts.h"
#include "sim/env_sun.h"

#define RE ENV_R_EARTH_SHADOW_M
#define MU ADCS_MU_EARTH_M3_S2

/* Circular orbit of radius a in the x-y plane, phase n t; Sun at 1 AU in the x-z plane at
 * angle beta above the orbit plane, on the -x side: s = d (-cos beta, 0, sin beta). */
typedef struct {
    double a_m;
    double beta_rad;
    double d_m;
} geo_t;

static void orbit_pos(double r[3], const geo_t *g, double t)
{
    const double n = sqrt(MU / (g->a_m * g->a_m * g->a_m));
    r[0] = g->a_m * cos(n * t);
    r[1] = g->a_m * sin(n * t);
    r[2] = 0.0;
}

static void sun_pos(double s[3], const geo_t *g)
{
    s[0] = -g->d_m * cos(g->beta_rad);
    s[1] = 0.0;
    s[2] = g->d_m * sin(g->beta_rad);
}

static double nu_at(const geo_t *g, double t, env_shadow_model_t model)
{
    double r[3], s[3], nu;
    orbit_pos(r, g, t);
    sun_pos(s, g);
    assert_int_equal(env_shadow_fraction(&nu, r, s, model), ADCS_OK);
    return nu;
}

/* Independent cone geometry: is the point r inside the umbral (umbra != 0) or penumbral cone? */
static int in_cone(const double r[3], const double s[3], int umbra)
{
    const double d = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const double u[3] = {-s[0] / d, -s[1] / d, -s[2] / d}; /* anti-Sun axis */
    const double x = r[0] * u[0] + r[1] * u[1] + r[2] * u[2];
    const double rho2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - x * x;
    if (x <= 0.0) {
        return 0;
    }
    if (umbra) {
        /* apex L behind the Earth, tangent to both spheres: L = Re d / (Rs - Re),
         * sin(alpha) = Re / L; cone radius at x: (L - x) tan(alpha) */
        const double l = RE * d / (ENV_R_SUN_M - RE);
        const double sa = RE / l;
        const double rad = (l - x) * sa / sqrt(1.0 - sa * sa);
        return x < l && rho2 < rad * rad;
    }
    const double l = RE * d / (ENV_R_SUN_M + RE); /* apex on the sunward side */
    const double sa = RE / l;
    const double rad = (l + x) * sa / sqrt(1.0 - sa * sa);
    return rho2 < rad * rad;
}

typedef int (*pred_t)(const geo_t *g, double t);

static int pred_cyl(const geo_t *g, double t) { return nu_at(g, t, ENV_SHADOW_CYLINDRICAL) < 0.5; }
static int pred_umbra(const geo_t *g, double t) { return nu_at(g, t, ENV_SHADOW_CONICAL) == 0.0; }
static int pred_pen(const geo_t *g, double t) { return nu_at(g, t, ENV_SHADOW_CONICAL) < 1.0; }
static int pred_cone_umbra(const geo_t *g, double t)
{
    double r[3], s[3];
    orbit_pos(r, g, t);
    sun_pos(s, g);
    return in_cone(r, s, 1);
}
static int pred_cone_pen(const geo_t *g, double t)
{
    double r[3], s[3];
    orbit_pos(r, g, t);
    sun_pos(s, g);
    return in_cone(r, s, 0);
}

/* Time in [t_out, t_in] where the predicate switches (false at t_out, true at t_in), to 1 us. */
static double bisect(pred_t p, const geo_t *g, double t_out, double t_in)
{
    assert_false(p(g, t_out));
    assert_true(p(g, t_in));
    for (int k = 0; k < 80 && fabs(t_in - t_out) > 1e-6; k++) {
        const double m = 0.5 * (t_out + t_in);
        if (p(g, m)) {
            t_in = m;
        } else {
            t_out = m;
        }
    }
    return 0.5 * (t_out + t_in);
}

static void test_cylindrical_entry_exit_closed_form(void **state)
{
    (void)state;
    const double betas_deg[3] = {0.0, 20.0, 45.0};
    for (int i = 0; i < 3; i++) {
        const geo_t g = {.a_m = RE + 550e3, .beta_rad = betas_deg[i] * M_PI / 180.0,
                         .d_m = ENV_AU_M};
        const double n = sqrt(MU / (g.a_m * g.a_m * g.a_m));
        /* shadow while cos(n t) > sqrt(1 - (Re/a)^2) / cos(beta) */
        const double th = acos(sqrt(1.0 - (RE / g.a_m) * (RE / g.a_m)) / cos(g.beta_rad));
        const double t_exit = bisect(pred_cyl, &g, 2.0 * th / n, 0.0);
        const double t_entry = bisect(pred_cyl, &g, -2.0 * th / n, 0.0);
        if (fabs(t_exit - th / n) > 1e-5 || fabs(t_entry + th / n) > 1e-5) {
            fail_msg("beta %g: entry %.6f exit %.6f, closed form -+%.6f s", betas_deg[i],
                     t_entry, t_exit, th / n);
        }
    }
    /* beta beyond the shadow: never eclipsed (sample a full orbit) */
    const geo_t g = {.a_m = RE + 550e3, .beta_rad = 75.0 * M_PI / 180.0, .d_m = ENV_AU_M};
    for (int k = 0; k < 600; k++) {
        assert_false(pred_cyl(&g, k * 10.0));
    }
}

static void test_conical_against_cones(void **state)
{
    (void)state;
    const double betas_deg[2] = {0.0, 30.0};
    for (int i = 0; i < 2; i++) {
        const geo_t g = {.a_m = RE + 700e3, .beta_rad = betas_deg[i] * M_PI / 180.0,
                         .d_m = 1.0 * ENV_AU_M};
        const double n = sqrt(MU / (g.a_m * g.a_m * g.a_m));
        const double t_far = 1.2 * M_PI / 2.0 / n; /* lit, a quarter orbit and more away */
        const double te_u = bisect(pred_umbra, &g, -t_far, 0.0);
        const double te_uc = bisect(pred_cone_umbra, &g, -t_far, 0.0);
        const double tx_u = bisect(pred_umbra, &g, t_far, 0.0);
        const double tx_uc = bisect(pred_cone_umbra, &g, t_far, 0.0);
        const double te_p = bisect(pred_pen, &g, -t_far, 0.0);
        const double te_pc = bisect(pred_cone_pen, &g, -t_far, 0.0);
        const double tx_p = bisect(pred_pen, &g, t_far, 0.0);
        const double tx_pc = bisect(pred_cone_pen, &g, t_far, 0.0);
        print_message("beta %2.0f deg: penumbra %.6f..%.6f s, umbra %.6f..%.6f s "
                      "(cones: %.6f..%.6f, %.6f..%.6f)\n",
                      betas_deg[i], te_p, tx_p, te_u, tx_u, te_pc, tx_pc, te_uc, tx_uc);
        assert_true(fabs(te_u - te_uc) < 1e-5);
        assert_true(fabs(tx_u - tx_uc) < 1e-5);
        assert_true(fabs(te_p - te_pc) < 1e-5);
        assert_true(fabs(tx_p - tx_pc) < 1e-5);
        /* penumbra lasts of the order of the Sun's apparent diameter over the Earth's limb
         * angular speed: between 5 and 30 s in this LEO */
        assert_true(te_u - te_p > 5.0 && te_u - te_p < 30.0);
        /* nu falls monotonically through the penumbra */
        double prev = 1.0;
        for (int k = 0; k <= 20; k++) {
            const double nu = nu_at(&g, te_p + (te_u - te_p) * k / 20.0, ENV_SHADOW_CONICAL);
            assert_true(nu <= prev + 1e-12);
            prev = nu;
        }
        assert_true(nu_at(&g, 0.5 * (te_p + te_u), ENV_SHADOW_CONICAL) > 0.05);
        assert_true(nu_at(&g, 0.5 * (te_p + te_u), ENV_SHADOW_CONICAL) < 0.95);
        /* the cylinder's edge lies between the penumbra's and the umbra's */
        const double te_c = bisect(pred_cyl, &g, -t_far, 0.0);
        assert_true(te_c > te_p && te_c < te_u);
    }
}

static void test_annular_beyond_umbra_apex(void **state)
{
    (void)state;
    /* Far behind the Earth, beyond the umbra's apex (about 1.38e9 m), on the axis: the Earth
     * is a disc inside the Sun's: nu = 1 - (b/a)^2 with a, b the apparent radii. */
    const double s[3] = {-ENV_AU_M, 0.0, 0.0};
    const double r[3] = {3.0e9, 0.0, 0.0};
    double nu;
    assert_int_equal(env_shadow_fraction(&nu, r, s, ENV_SHADOW_CONICAL), ADCS_OK);
    const double a = asin(ENV_R_SUN_M / (ENV_AU_M + 3.0e9));
    const double b = asin(RE / 3.0e9);
    assert_true(fabs(nu - (1.0 - (b * b) / (a * a))) < 1e-12);
    assert_true(nu > 0.0 && nu < 1.0);
    /* sunward side: lit in every model */
    const double r_day[3] = {-7.0e6, 0.0, 0.0};
    for (int m = 0; m < 3; m++) {
        assert_int_equal(env_shadow_fraction(&nu, r_day, s, (env_shadow_model_t)m), ADCS_OK);
        assert_true(nu == 1.0);
    }
}

static void test_shadow_errors(void **state)
{
    (void)state;
    const double s[3] = {-ENV_AU_M, 0.0, 0.0};
    const double inside[3] = {6.0e6, 0.0, 0.0};
    const double r[3] = {7.0e6, 0.0, 0.0};
    double nu;
    assert_int_equal(env_shadow_fraction(&nu, inside, s, ENV_SHADOW_CONICAL), ADCS_E_RANGE);
    assert_int_equal(env_shadow_fraction(&nu, r, s, (env_shadow_model_t)7), ADCS_E_RANGE);
    assert_int_equal(env_shadow_fraction(NULL, r, s, ENV_SHADOW_CONICAL), ADCS_E_NULL);
    const double rn[3] = {NAN, 0.0, 0.0};
    assert_int_equal(env_shadow_fraction(&nu, rn, s, ENV_SHADOW_CONICAL), ADCS_E_NAN);
}

static void test_sun_basic_geometry(void **state)
{
    (void)state;
    double s[3];
    /* Distance within perihelion/aphelion 0.98329..1.01671 AU over 2000-2050, declination
     * within the obliquity. */
    for (int k = 0; k < 2000; k++) {
        const double days = k * 9.13;
        assert_int_equal(env_sun_pos_i(s, days), ADCS_OK);
        const double d = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / ENV_AU_M;
        assert_true(d > 0.9832 && d < 1.0168);
        const double dec = asin(s[2] / (d * ENV_AU_M)) * 180.0 / M_PI;
        assert_true(fabs(dec) < 23.45);
    }
    /* 2024 June 20 20:51 UTC (solstice): declination at its maximum, 23.44 deg; 2024 March 20
     * 03:06 UTC (equinox): right ascension 0 (apparent, of date; J2000 axes differ by the
     * precession since 2000, 0.34 deg in longitude, i.e. 0.31 deg in right ascension).
     * Days since J2000: MJD - 51544.5 (MJD 60481 and 60389 at 0 h). */
    assert_int_equal(env_sun_pos_i(s, 8936.5 + 20.0 / 24.0 + 51.0 / 1440.0), ADCS_OK);
    const double dec = asin(s[2] / sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])) * 180 / M_PI;
    assert_true(fabs(dec - 23.44) < 0.01);
    assert_int_equal(env_sun_pos_i(s, 8844.5 + 3.0 / 24.0 + 6.0 / 1440.0), ADCS_OK);
    const double ra = atan2(s[1], s[0]) * 180.0 / M_PI;
    assert_true(fabs(ra + 0.31) < 0.02);
    assert_int_equal(env_sun_pos_i(s, 40000.0), ADCS_E_RANGE);
    assert_int_equal(env_sun_pos_i(s, NAN), ADCS_E_NAN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cylindrical_entry_exit_closed_form),
        cmocka_unit_test(test_conical_against_cones),
        cmocka_unit_test(test_annular_beyond_umbra_apex),
        cmocka_unit_test(test_shadow_errors),
        cmocka_unit_test(test_sun_basic_geometry),
    };
    return cmocka_run_group_tests_name("env_sun", tests, NULL, NULL);
}
