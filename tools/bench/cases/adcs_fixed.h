/*
 * The fixed-point side of the bench sets adcs_* and adcs_mekf_* (adcs_num.c, adcs_mekf_num.c;
 * its twin is adcs_float.h): the build's application names, the 3U law tables in Q formats, and
 * the synthetic measurements computed from the flight's own fixed-point models (set-up only).
 */
#ifndef BENCH_ADCS_FIXED_H
#define BENCH_ADCS_FIXED_H

#include <stdbool.h>

#include "adcs/adcs_app.h"
#include "adcs/igrf.h"
#include "adcs/qformat.h"
#include "adcs/quat.h"
#include "adcs/sun.h"
#include "adcs/triad.h"

#define APP_T adcs_app_fixed_t
#define APP_PARAMS_T adcs_app_fixed_params_t
#define APP_INIT adcs_app_fixed_init
#define APP_FN adcs_app_fixed

/* 3U: B-dot at the A-G gain, pointing k = 5e-5 A m^2/(rad/s nT), 0.2 A m^2 */
static inline void bench_law_params(APP_PARAMS_T *p)
{
    const int32_t lim = FX_CONST(0.2, FX_DIPOLE_FRAC);
    p->bdot = (bdot_fixed_params_t){.law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 9631u,
                                    .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000,
                                    .dt_max_us = 300000u};
    p->point = (pointing_fixed_params_t){
        .inertia_kgm2 = {FX_CONST(0.0415, FX_INERTIA_FRAC), FX_CONST(0.0425, FX_INERTIA_FRAC),
                         FX_CONST(0.0068, FX_INERTIA_FRAC)},
        .k_Am2_per_radsnT = FX_CONST(5e-5, FX_PGAIN_FRAC), .sat = CTRL_SAT_SCALE,
        .m_max_Am2 = {lim, lim, lim}};
}

/* The magnetometer counts (2 nT) and photocurrents (4 uA) of an inertially fixed body at t_us:
 * the attitude (chosen once) puts the Sun at (1, 1, 1)/sqrt(3) in the body frame. */
static inline void bench_synth(const adcs_app_common_params_t *c, uint64_t t_us, int32_t b_counts[3], int32_t raw[6])
{
    static bool have_q;
    static quat_fx_t q_bi;
    orb_fixed_t o;
    orb_fixed_state_t os;
    igrf_field_fixed_t bf;
    vec3_fx_t s_i, b_u, s_b, b_b;
    int32_t dist;
    (void)orb_fixed_init(&o, &c->uplink);
    (void)orb_fixed_at(&o, t_us, &os);
    (void)igrf_ecef_fixed(&bf, &IGRF_TAB_FIXED_FLIGHT, IGRF_TAB_FIXED_FLIGHT.nmax, os.year_q20, os.r_e_m);
    const int64_t ce = os.cos_era_q30, se = os.sin_era_q30;
    const vec3_fx_t b_i = {(int32_t)((ce * bf.e_nT[0] - se * bf.e_nT[1]) >> 30),
                           (int32_t)((se * bf.e_nT[0] + ce * bf.e_nT[1]) >> 30), bf.e_nT[2]};
    (void)sun_fixed_eci(&s_i, &dist, &c->est.sun, t_us);
    if (!have_q) {
        const vec3_fx_t s_des = {619925131, 619925131, 619925131}, z = {0, 0, FX_ONE(30)};
        (void)fx_vec3_normalize(&b_u, &b_i);
        (void)fx_triad(&q_bi, &s_des, &z, &s_i, &b_u);
        have_q = true;
    }
    (void)fx_quat_rotate(&b_b, &q_bi, &b_i);
    (void)fx_quat_rotate(&s_b, &q_bi, &s_i);
    b_counts[0] = (int32_t)fx_rshift_round(b_b.x, FX_FIELD_FRAC + 1);
    b_counts[1] = (int32_t)fx_rshift_round(b_b.y, FX_FIELD_FRAC + 1);
    b_counts[2] = (int32_t)fx_rshift_round(b_b.z, FX_FIELD_FRAC + 1);
    for (uint32_t k = 0u; k < 6u; k++) {
        const int32_t *nk = c->est.css.normal_b_q30[k];
        const int64_t cosa = ((int64_t)nk[0] * s_b.x + (int64_t)nk[1] * s_b.y + (int64_t)nk[2] * s_b.z) >> 30;
        const int64_t i_uA = (cosa > 0 ? (cosa * c->est.css.gain_uA[k]) >> 30 : 0) + c->est.css.dark_uA;
        raw[k] = (int32_t)((i_uA + 2) / 4);
    }
}

#endif /* BENCH_ADCS_FIXED_H */
