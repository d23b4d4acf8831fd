/*
 * The single-precision side of the bench sets adcs_* and adcs_mekf_* (adcs_num.c,
 * adcs_mekf_num.c; its twin is adcs_fixed.h): the build's application names, the 3U law
 * tables, and the synthetic measurements computed from the flight's own float models (set-up
 * only).
 */
#ifndef BENCH_ADCS_FLOAT_H
#define BENCH_ADCS_FLOAT_H

#include <math.h>
#include <stdbool.h>

#include "adcs/adcs_app.h"
#include "adcs/igrf.h"
#include "adcs/quat.h"
#include "adcs/sun.h"
#include "adcs/triad.h"

#define APP_T adcs_app_float_t
#define APP_PARAMS_T adcs_app_float_params_t
#define APP_INIT adcs_app_float_init
#define APP_FN adcs_app_float

static inline void bench_law_params(APP_PARAMS_T *p)
{
    const float lim = 0.2f;
    p->bdot = (bdot_float_params_t){.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE,
                                    .k_Nms = 9.631e-6f, .m_max_Am2 = {lim, lim, lim},
                                    .b_min_nT = 1000.0f, .dt_max_us = 300000u};
    p->point = (pointing_float_params_t){.inertia_kgm2 = {0.0415f, 0.0425f, 0.0068f},
                                         .k_Am2_per_radsnT = 5e-5f, .sat = CTRL_SAT_SCALE,
                                         .m_max_Am2 = {lim, lim, lim}};
}

/* As adcs_fixed.h, from the float models. */
static inline void bench_synth(const adcs_app_common_params_t *c, uint64_t t_us, int32_t b_counts[3], int32_t raw[6])
{
    static bool have_q;
    static quat_fl_t q_bi;
    orb_float_t o;
    orb_float_state_t os;
    igrf_field_float_t bf;
    vec3_fl_t s_i, b_u, s_b, b_b;
    float dist;
    (void)orb_float_init(&o, &c->uplink);
    (void)orb_float_at(&o, t_us, &os);
    (void)igrf_ecef_float(&bf, &IGRF_TAB_FLOAT_FLIGHT, IGRF_TAB_FLOAT_FLIGHT.nmax, os.year, os.r_e_m);
    const float ce = os.cos_era, se = os.sin_era;
    const vec3_fl_t b_i = {ce * bf.e_nT[0] - se * bf.e_nT[1], se * bf.e_nT[0] + ce * bf.e_nT[1], bf.e_nT[2]};
    (void)sun_float_eci(&s_i, &dist, &c->est.sun, t_us);
    if (!have_q) {
        const vec3_fl_t s_des = {0.57735027f, 0.57735027f, 0.57735027f}, z = {0.0f, 0.0f, 1.0f};
        (void)fl_vec3_normalize(&b_u, &b_i);
        (void)fl_triad(&q_bi, &s_des, &z, &s_i, &b_u);
        have_q = true;
    }
    (void)fl_quat_rotate(&b_b, &q_bi, &b_i);
    (void)fl_quat_rotate(&s_b, &q_bi, &s_i);
    b_counts[0] = (int32_t)lrintf(b_b.x * 0.5f);
    b_counts[1] = (int32_t)lrintf(b_b.y * 0.5f);
    b_counts[2] = (int32_t)lrintf(b_b.z * 0.5f);
    for (uint32_t k = 0u; k < 6u; k++) {
        const int32_t *nk = c->est.css.normal_b_q30[k];
        const float cosa = ((float)nk[0] * s_b.x + (float)nk[1] * s_b.y + (float)nk[2] * s_b.z) / 1073741824.0f;
        const float i_uA = (cosa > 0.0f ? cosa * (float)c->est.css.gain_uA[k] : 0.0f) + (float)c->est.css.dark_uA;
        raw[k] = (int32_t)lrintf(i_uA / 4.0f);
    }
}

#endif /* BENCH_ADCS_FLOAT_H */
