/*
 * Bench set: the attitude-determination units of fsw/est, fsw/ephem and fsw/drv (CSS), fixed
 * point, one call each as the 10 Hz control cycle makes it (adcs/mekf.h, adcs/triad.h,
 * adcs/sun.h, adcs/drv_css.h, adcs/rdip.h). The filter runs on its own evolving state:
 *   mekf_propagate        one 0.1 s step (S <- Phi S), no process-noise fold
 *   mekf_propagate_fold   the same step when it folds the accumulated noise (Householder)
 *   mekf_update_mag/_sun  one vector measurement (two Potter scalar updates, NIS, reset)
 * Compare est_fixed.c (the same calls in fixed point).
 */
#include <stdint.h>

#include "adcs/drv_css.h"
#include "adcs/mekf.h"
#include "adcs/rdip.h"
#include "adcs/sun.h"
#include "adcs/triad.h"
#include "bench.h"

#define STEP_US 100000u

static mekf_float_t k;
static mekf_params_t p_nofold, p_fold;
static rdip_float_t rd;
static volatile adcs_status_t sink;
static const vec3_fl_t w = {0.01f, -0.005f, 0.008f};
/* unit vectors [Q1.30]: the measured and reference magnetic (identity attitude, 0.2 deg off)
 * and sun directions */
static const vec3_fl_t mag_b = {0.599430f, 0.399620f, 0.700000f};
static const vec3_fl_t mag_i = {0.6f, 0.4f, 0.699995f};
static const vec3_fl_t sun_b = {-0.3f, 0.8f, 0.5f};
static const vec3_fl_t sun_i = {-0.300781f, 0.799609f, 0.500426f};

static void setup_filter(void)
{
    p_nofold = mekf_params_default;
    p_nofold.q_period_us = 4000000u;
    p_fold = mekf_params_default;
    p_fold.q_period_us = 100000u;
    const quat_fl_t q = {1.0f, 0.0f, 0.0f, 0.0f};
    const vec3_fl_t b = {0, 0, 0};
    mekf_float_init(&k);
    sink = mekf_float_init_attitude(&k, &mekf_params_default, &q, &b);
}

static void case_propagate(void)
{
    k.c.fold_us = 0u;
    sink = mekf_float_propagate(&k, &p_nofold, &w, STEP_US);
}

static void case_propagate_fold(void)
{
    sink = mekf_float_propagate(&k, &p_fold, &w, STEP_US);
}

static void case_update_mag(void)
{
    sink = mekf_float_update(&k, &mekf_params_default, MEKF_MEAS_MAG, &mag_b, &mag_i, 8700u);
}

static void case_update_sun(void)
{
    sink = mekf_float_update(&k, &mekf_params_default, MEKF_MEAS_SUN, &sun_b, &sun_i, 26000u);
}

static quat_fl_t q_triad;

static void case_triad(void)
{
    sink = fl_triad(&q_triad, &mag_b, &sun_b, &mag_i, &sun_i);
}

static const sun_params_t sunp = {.tt_j2000_us_at_t0 = 9500LL * 86400000000LL};
static uint64_t t_sun;
static vec3_fl_t s_i;

static void case_sun_eci(void)
{
    float d;
    t_sun += STEP_US;
    sink = sun_float_eci(&s_i, &d, &sunp, t_sun);
}

static void case_sun_visible(void)
{
    static const float r[3] = {6000000.0f, 2500000.0f, 1800000.0f};
    float f;
    sink = sun_float_visible(&f, r, &sun_i);
}

static drv_css_sample_t css = {.i_uA = {480, 0, 384, 0, 512, 0}};

static void case_css_sun(void)
{
    css_sun_float_t o;
    sink = css_float_sun(&o, &css, &css_params_default);
}

static void setup_rdip(void)
{
    rdip_float_init(&rd);
}

static void case_rdip_step(void)
{
    static const vec3_fl_t b = {21000.0f, -8000.0f, 30000.0f};
    static const vec3_fl_t m = {0, 0, 0};
    static const vec3_fl_t nadir = {0, 0, 1.0f};
    sink = rdip_float_step(&rd, &rdip_params_default, &w, &b, &m, &nadir, 0.0011f, STEP_US, true);
}

static void case_rdip_estimate(void)
{
    rdip_float_out_t o;
    sink = rdip_float_estimate(&o, &rd, &rdip_params_default);
}

const bench_case_t bench_cases[] = {
    {"mekf_propagate", setup_filter, case_propagate, 0u},
    {"mekf_propagate_fold", setup_filter, case_propagate_fold, 0u},
    {"mekf_update_mag", setup_filter, case_update_mag, 0u},
    {"mekf_update_sun", setup_filter, case_update_sun, 0u},
    {"triad", 0, case_triad, 0u},
    {"sun_eci", 0, case_sun_eci, 0u},
    {"sun_visible", 0, case_sun_visible, 0u},
    {"css_sun", 0, case_css_sun, 0u},
    {"rdip_step", setup_rdip, case_rdip_step, 0u},
    {"rdip_estimate", 0, case_rdip_estimate, 0u},
};
const uint32_t bench_case_count = BENCH_COUNT(bench_cases);
