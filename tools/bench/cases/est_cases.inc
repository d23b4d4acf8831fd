/*
 * Bench cases of the attitude-determination units of fsw/est, fsw/ephem and fsw/drv (CSS),
 * one call each as the 10 Hz control cycle makes it (adcs/mekf.h, adcs/triad.h, adcs/sun.h,
 * adcs/drv_css.h, adcs/rdip.h), included by est_fixed.c and est_float.c: those define
 * EST_BENCH_FIXED or not and the inputs in their build's numbers (EST_* below). The filter
 * runs on its own evolving state:
 *   mekf_propagate        one 0.1 s step (S <- Phi S), no process-noise fold
 *   mekf_propagate_fold   the same step when it folds the accumulated noise (Householder)
 *   mekf_update_mag/_sun  one vector measurement (two Potter scalar updates, NIS, reset)
 */
#include <stdint.h>

#include "adcs/drv_css.h"
#include "adcs/mekf.h"
#include "adcs/rdip.h"
#include "adcs/sun.h"
#include "adcs/triad.h"
#include "bench.h"

#ifdef EST_BENCH_FIXED
typedef mekf_fixed_t est_mekf_t;
typedef rdip_fixed_t est_rdip_t;
typedef rdip_fixed_out_t est_rdip_out_t;
typedef css_sun_fixed_t est_css_t;
typedef vec3_fx_t est_vec3_t;
typedef quat_fx_t est_quat_t;
typedef int32_t est_num_t;
#define est_mekf_init mekf_fixed_init
#define est_mekf_init_attitude mekf_fixed_init_attitude
#define est_mekf_propagate mekf_fixed_propagate
#define est_mekf_update mekf_fixed_update
#define est_triad fx_triad
#define est_sun_eci sun_fixed_eci
#define est_sun_visible sun_fixed_visible
#define est_css_sun css_fixed_sun
#define est_rdip_init rdip_fixed_init
#define est_rdip_step rdip_fixed_step
#define est_rdip_estimate rdip_fixed_estimate
#else
typedef mekf_float_t est_mekf_t;
typedef rdip_float_t est_rdip_t;
typedef rdip_float_out_t est_rdip_out_t;
typedef css_sun_float_t est_css_t;
typedef vec3_fl_t est_vec3_t;
typedef quat_fl_t est_quat_t;
typedef float est_num_t;
#define est_mekf_init mekf_float_init
#define est_mekf_init_attitude mekf_float_init_attitude
#define est_mekf_propagate mekf_float_propagate
#define est_mekf_update mekf_float_update
#define est_triad fl_triad
#define est_sun_eci sun_float_eci
#define est_sun_visible sun_float_visible
#define est_css_sun css_float_sun
#define est_rdip_init rdip_float_init
#define est_rdip_step rdip_float_step
#define est_rdip_estimate rdip_float_estimate
#endif

#define STEP_US 100000u

static est_mekf_t k;
static mekf_params_t p_nofold, p_fold;
static est_rdip_t rd;
static volatile adcs_status_t sink;
/* 0.01, -0.005, 0.008 rad/s */
static const est_vec3_t w = EST_W;
/* unit vectors: the measured and reference magnetic (identity attitude, 0.2 deg off) and sun
 * directions */
static const est_vec3_t mag_b = EST_MAG_B;
static const est_vec3_t mag_i = EST_MAG_I;
static const est_vec3_t sun_b = EST_SUN_B;
static const est_vec3_t sun_i = EST_SUN_I;

static void setup_filter(void)
{
    p_nofold = mekf_params_default;
    p_nofold.q_period_us = 4000000u;
    p_fold = mekf_params_default;
    p_fold.q_period_us = 100000u;
    const est_quat_t q = EST_Q_IDENTITY;
    const est_vec3_t b = {0, 0, 0};
    est_mekf_init(&k);
    sink = est_mekf_init_attitude(&k, &mekf_params_default, &q, &b);
}

static void case_propagate(void)
{
    k.c.fold_us = 0u;
    sink = est_mekf_propagate(&k, &p_nofold, &w, STEP_US);
}

static void case_propagate_fold(void)
{
    sink = est_mekf_propagate(&k, &p_fold, &w, STEP_US);
}

static void case_update_mag(void)
{
    sink = est_mekf_update(&k, &mekf_params_default, MEKF_MEAS_MAG, &mag_b, &mag_i, 8700u);
}

static void case_update_sun(void)
{
    sink = est_mekf_update(&k, &mekf_params_default, MEKF_MEAS_SUN, &sun_b, &sun_i, 26000u);
}

static est_quat_t q_triad;

static void case_triad(void)
{
    sink = est_triad(&q_triad, &mag_b, &sun_b, &mag_i, &sun_i);
}

static const sun_params_t sunp = {.tt_j2000_us_at_t0 = 9500LL * 86400000000LL};
static uint64_t t_sun;
static est_vec3_t s_i;

static void case_sun_eci(void)
{
    est_num_t d;
    t_sun += STEP_US;
    sink = est_sun_eci(&s_i, &d, &sunp, t_sun);
}

static void case_sun_visible(void)
{
    static const est_num_t r[3] = EST_SUN_R_M;
    est_num_t f;
    sink = est_sun_visible(&f, r, &sun_i);
}

static drv_css_sample_t css = {.i_uA = {480, 0, 384, 0, 512, 0}};

static void case_css_sun(void)
{
    est_css_t o;
    sink = est_css_sun(&o, &css, &css_params_default);
}

static void setup_rdip(void)
{
    est_rdip_init(&rd);
}

static void case_rdip_step(void)
{
    static const EST_RDIP_B_DECL;
    static const est_vec3_t m = {0, 0, 0};
    static const est_vec3_t nadir = EST_NADIR;
    sink = est_rdip_step(&rd, &rdip_params_default, &w, EST_RDIP_B_ARG, &m, &nadir, EST_W_O, STEP_US, true);
}

static void case_rdip_estimate(void)
{
    est_rdip_out_t o;
    sink = est_rdip_estimate(&o, &rd, &rdip_params_default);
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
