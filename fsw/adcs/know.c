/*
 * Attitude knowledge: the integer part shared by both builds (adcs/know.h).
 */
#include "adcs/counter.h"
#include "adcs/know.h"
#include "adcs/od_gen.h"

/* The dictionary's defaults (0x2400, adcs_od.toml; adcs/know.h says why these). */
const know_params_t know_params_default = {OD_INIT_KNOW};


adcs_status_t know_params_validate(const know_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    /* each field in its object's range (0x2400, adcs_od.toml); the uncertainty limit not below
     * one fix's sigma */
    if (p->st_sigma_urad < OD_MIN_KNOW_ST_SIGMA_URAD ||
        p->st_sigma_urad > OD_MAX_KNOW_ST_SIGMA_URAD ||
        p->gyro_bias_urad_s > OD_MAX_KNOW_GYRO_BIAS_URAD_S || p->unc_max_urad < p->st_sigma_urad ||
        p->unc_max_urad > OD_MAX_KNOW_UNC_MAX_URAD ||
        p->gyro_max_age_us < OD_MIN_KNOW_GYRO_MAX_AGE_US ||
        p->gyro_max_age_us > OD_MAX_KNOW_GYRO_MAX_AGE_US ||
        p->bias_shift < OD_MIN_KNOW_BIAS_SHIFT ||
        p->bias_shift > OD_MAX_KNOW_BIAS_SHIFT || p->gate_urad < OD_MIN_KNOW_GATE_URAD ||
        p->gate_urad > OD_MAX_KNOW_GATE_URAD || p->rate_shift > OD_MAX_KNOW_RATE_SHIFT) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

uint32_t know_common_unc(const know_common_t *c, const know_params_t *p, uint64_t t_us)
{
    if (!c->have_q) {
        return UINT32_MAX;
    }
    /* sigma + bias x age, saturating (age below 2^64 us: (age / 1000) x 10^5 < 2^64). */
    const uint64_t age_us = t_us - c->fix_t_us;
    const uint64_t grow = (age_us / 1000u) * p->gyro_bias_urad_s / 1000u;
    const uint64_t unc = (uint64_t)p->st_sigma_urad + (grow > UINT32_MAX ? UINT32_MAX : grow);
    return unc > UINT32_MAX ? UINT32_MAX : (uint32_t)unc;
}

void know_common_flag(know_common_t *c, const know_params_t *p, uint64_t t_us, bool fix_now)
{
    c->unc_urad = know_common_unc(c, p, t_us);
    if (!c->have_q) {
        c->flag = KNOW_NONE;
        return;
    }
    const bool gyro_ok = c->have_w && t_us - c->gyro_t_us <= p->gyro_max_age_us;
    if (fix_now) {
        c->flag = KNOW_FIX;
        adcs_count(&c->cnt.fixes);
    } else if (gyro_ok && c->unc_urad <= p->unc_max_urad) {
        c->flag = KNOW_PROPAGATED;
        adcs_count(&c->cnt.propagated);
    } else {
        c->flag = KNOW_UNCERTAIN;
        adcs_count(&c->cnt.uncertain);
    }
}

uint32_t know_gyro_norm_urad_s(const drv_gyro_sample_t *g)
{
    if (g == 0) {
        return 0u;
    }
    uint64_t s = 0u;
    for (int i = 0; i < 3; i++) {
        const int64_t v = g->w_bi_g_urad_s[i];
        s += (uint64_t)(v * v);
    }
    return drv_isqrt64(s);
}
