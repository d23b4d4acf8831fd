/* Measurement/actuation schedule of one control period (integer only: both images). */
#include "adcs/ctrl.h"

#include "adcs/qformat.h"

const ctrl_sched_t ctrl_sched_default = {
    .period_us = 1000000u,
    .settle_us = 20000u,
    .sample_us = 10000u,
    .act_start_us = 50000u,
    .act_len_us = 900000u,
};

adcs_status_t ctrl_sched_validate(const ctrl_sched_t *s)
{
    if (s == 0) {
        return ADCS_E_NULL;
    }
    if (s->period_us < 10000u || s->period_us > 60000000u) {
        return ADCS_E_PARAM;
    }
    if (s->sample_us == 0u || s->settle_us >= s->period_us || s->sample_us >= s->period_us) {
        return ADCS_E_PARAM;
    }
    /* Sums in 64 bits: no field can make them wrap. */
    if ((uint64_t)s->settle_us + s->sample_us > s->act_start_us) {
        return ADCS_E_PARAM;
    }
    if (s->act_len_us == 0u || (uint64_t)s->act_start_us + s->act_len_us > s->period_us) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

int32_t ctrl_sched_duty_q30(const ctrl_sched_t *s)
{
    return (int32_t)(((uint64_t)s->act_len_us << FX_UNIT_FRAC) / s->period_us);
}

bool ctrl_sched_coils_on(const ctrl_sched_t *s, uint32_t t_us)
{
    uint32_t t = t_us % s->period_us;
    return t >= s->act_start_us && t - s->act_start_us < s->act_len_us;
}
