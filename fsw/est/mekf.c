/*
 * MEKF: the parameters, flags, counters and NIS watch shared by both builds (adcs/mekf.h).
 * Integer only.
 */
#include <string.h>

#include "adcs/mekf.h"
#include "adcs/od_gen.h"

#define Q16 65536u

/* The dictionary's defaults (0x2810, adcs_od.toml): ARW 0.15 deg/sqrt(h), RRW 1e-5 rad/s
 * sqrt(2 / 500 s), initial sigmas 10 deg and 5e-4 rad/s, NIS gate 16, converged below 1.5 deg,
 * diverged above 30 deg. */
const mekf_params_t mekf_params_default = {OD_INIT_MEKF};

adcs_status_t mekf_params_validate(const mekf_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    /* each field in its object's range (0x2810, adcs_od.toml; bias0's maximum keeps bias0 T_B
     * <= 1 rad, the square root's format); the NIS and sigma thresholds in their order */
    if (p->arw_nrad_sqrt_s < OD_MIN_MEKF_ARW_NRAD_SQRT_S ||
        p->arw_nrad_sqrt_s > OD_MAX_MEKF_ARW_NRAD_SQRT_S ||
        p->rrw_prad_s_sqrt_s < OD_MIN_MEKF_RRW_PRAD_S_SQRT_S ||
        p->rrw_prad_s_sqrt_s > OD_MAX_MEKF_RRW_PRAD_S_SQRT_S ||
        p->att0_sigma_urad < OD_MIN_MEKF_ATT0_SIGMA_URAD ||
        p->att0_sigma_urad > OD_MAX_MEKF_ATT0_SIGMA_URAD ||
        p->bias0_sigma_nrad_s < OD_MIN_MEKF_BIAS0_SIGMA_NRAD_S ||
        p->bias0_sigma_nrad_s > OD_MAX_MEKF_BIAS0_SIGMA_NRAD_S ||
        p->q_period_us < OD_MIN_MEKF_Q_PERIOD_US || p->q_period_us > OD_MAX_MEKF_Q_PERIOD_US ||
        p->gate_nis_q16 < OD_MIN_MEKF_GATE_NIS_Q16 || p->gate_nis_q16 > OD_MAX_MEKF_GATE_NIS_Q16 ||
        p->nis_shift < OD_MIN_MEKF_NIS_SHIFT || p->nis_shift > OD_MAX_MEKF_NIS_SHIFT ||
        p->nis_max_q16 > p->nis_div_q16 || p->nis_div_q16 > OD_MAX_MEKF_NIS_DIV_Q16 ||
        p->conv_sigma_urad < OD_MIN_MEKF_CONV_SIGMA_URAD ||
        p->conv_sigma_urad >= p->div_sigma_urad || p->div_sigma_urad > OD_MAX_MEKF_DIV_SIGMA_URAD ||
        p->gated_max < OD_MIN_MEKF_GATED_MAX) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

static uint32_t sat_inc(uint32_t v)
{
    return v == UINT32_MAX ? v : v + 1u;
}

void mekf_common_reset(mekf_common_t *c)
{
    const mekf_counters_t cnt = c->cnt;
    memset(c, 0, sizeof(*c));
    c->cnt = cnt;
    c->cnt.inits = sat_inc(c->cnt.inits);
    c->flag = MEKF_CONVERGING;
    c->nis_ewma_q16 = 2u * Q16; /* the expected value of a 2-dof NIS */
}

void mekf_common_flag(mekf_common_t *c, const mekf_params_t *p)
{
    if (c->flag == MEKF_NONE || c->flag == MEKF_DIVERGED) {
        return;
    }
    const uint32_t sig = c->att_sigma_max_urad;
    if (sig > p->div_sigma_urad || c->gated_run >= p->gated_max ||
        c->nis_ewma_q16 > p->nis_div_q16) {
        c->flag = MEKF_DIVERGED;
    } else if (sig <= p->conv_sigma_urad && c->updates >= p->conv_updates &&
               c->nis_ewma_q16 <= p->nis_max_q16) {
        c->flag = MEKF_CONVERGED;
    } else if (c->flag == MEKF_CONVERGED &&
               (sig > p->conv_sigma_urad || c->nis_ewma_q16 > p->nis_max_q16)) {
        /* lost it (a long eclipse, a bad sensor): back to converging, not yet diverged */
        c->flag = MEKF_CONVERGING;
    }
}

void mekf_common_vector(mekf_common_t *c, const mekf_params_t *p, mekf_meas_t kind,
                        uint32_t nis_q16, bool applied)
{
    c->last_nis_q16 = nis_q16;
    if (applied) {
        c->cnt.applied[kind] = sat_inc(c->cnt.applied[kind]);
        c->updates = sat_inc(c->updates);
        c->gated_run = 0u;
    } else {
        c->cnt.gated[kind] = sat_inc(c->cnt.gated[kind]);
        c->gated_run = sat_inc(c->gated_run);
    }
    /* the watch sees every vector, gated or not (a gated one is evidence too), each clipped
     * at twice the divergence level so that one outlier moves it by at most 2 nis_div / 2^shift */
    const uint32_t clip = 2u * p->nis_div_q16;
    const uint32_t v = nis_q16 > clip ? clip : nis_q16;
    const int64_t d = (int64_t)v - (int64_t)c->nis_ewma_q16;
    c->nis_ewma_q16 = (uint32_t)((int64_t)c->nis_ewma_q16 + (d >> p->nis_shift));
    mekf_common_flag(c, p);
}
