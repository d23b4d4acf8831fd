/* Mode manager (integer only). Behaviour: adcs/mode.h. */
#include "adcs/mode.h"
#include "adcs/counter.h"
#include "adcs/qformat.h"

#include <stddef.h>

static bool in_range(uint32_t v, uint32_t lo, uint32_t hi)
{
    return v >= lo && v <= hi;
}

adcs_status_t mode_params_validate(const mode_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (p->rate_src != MODE_RATE_SRC_GYRO && p->rate_src != MODE_RATE_SRC_BDOT) {
        return ADCS_E_PARAM;
    }
    if (!in_range(p->filter_shift, 0u, 10u) || !in_range(p->rate_enter, 1u, 10000000u) ||
        !in_range(p->rate_exit, p->rate_enter + 1u, 100000000u) ||
        !in_range(p->enter_dwell_cycles, 1u, 1000000u) ||
        !in_range(p->exit_dwell_cycles, 1u, 1000000u) ||
        !in_range(p->safe_min_cycles, 0u, 1000000u) || !in_range(p->mag_ok_cycles, 1u, 10000u) ||
        !in_range(p->mag_loss_cycles, 1u, 10000u) || !in_range(p->att_ok_cycles, 1u, 10000u) ||
        !in_range(p->att_loss_cycles, 1u, 10000u)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void mode_init(mode_state_t *s)
{
    if (s == NULL) {
        return;
    }
    *s = (mode_state_t){0};
    s->mode = ADCS_MODE_SAFE;
}

bool mode_coils_allowed(adcs_mode_t m)
{
    return m == ADCS_MODE_DETUMBLE || m == ADCS_MODE_POINTING;
}

uint32_t mode_indicator(const mode_state_t *s)
{
    if (s == NULL || !s->ind_valid) {
        return 0u;
    }
    uint64_t v = (s->ind_q8 + ((uint64_t)1 << (FX_MODE_IND_FRAC - 1))) >> FX_MODE_IND_FRAC;
    return v > UINT32_MAX ? UINT32_MAX : (uint32_t)v;
}

static void go(mode_state_t *s, adcs_mode_t to)
{
    s->transitions[s->mode][to] = adcs_sat_inc_u32(s->transitions[s->mode][to]);
    s->mode = to;
    s->cycles_in_mode = 0u;
    s->below_run = 0u;
    s->above_run = 0u;
}

adcs_status_t mode_step(mode_state_t *s, const mode_params_t *p, const mode_input_t *in)
{
    if (s == NULL || p == NULL || in == NULL) {
        return ADCS_E_NULL;
    }
    if (mode_params_validate(p) != ADCS_OK) {
        return ADCS_E_PARAM;
    }
    adcs_status_t st = ADCS_OK;

    if (in->mag_fresh) {
        s->mag_ok_run = adcs_sat_inc_u32(s->mag_ok_run);
        s->mag_miss_run = 0u;
    } else {
        s->mag_miss_run = adcs_sat_inc_u32(s->mag_miss_run);
        s->mag_ok_run = 0u;
    }
    if (in->att_fresh) {
        s->att_ok_run = adcs_sat_inc_u32(s->att_ok_run);
        s->att_miss_run = 0u;
    } else {
        s->att_miss_run = adcs_sat_inc_u32(s->att_miss_run);
        s->att_ok_run = 0u;
    }
    s->cycles_in_mode = adcs_sat_inc_u32(s->cycles_in_mode);

    /* Indicator low-pass, in Q8 so that small shifts keep resolution. */
    bool src_fresh = (p->rate_src == MODE_RATE_SRC_GYRO) ? in->att_fresh : in->mag_fresh;
    if (src_fresh) {
        uint64_t x = (uint64_t)((p->rate_src == MODE_RATE_SRC_GYRO) ? in->rate_urad_s
                                                                   : in->dbdt_nT_s) << FX_MODE_IND_FRAC;
        if (!s->ind_valid) {
            s->ind_q8 = x;
            s->ind_valid = true;
        } else if (x >= s->ind_q8) {
            s->ind_q8 += (x - s->ind_q8) >> p->filter_shift;
        } else {
            s->ind_q8 -= (s->ind_q8 - x) >> p->filter_shift;
        }
    }
    uint32_t ind = mode_indicator(s);

    /* 1. Ground command. */
    adcs_mode_t before = s->mode;
    switch (in->cmd) {
    case MODE_CMD_NONE:
        break;
    case MODE_CMD_SAFE:
        if (s->mode != ADCS_MODE_SAFE) {
            go(s, ADCS_MODE_SAFE);
        }
        s->hold = true;
        s->cmd_accepted = adcs_sat_inc_u32(s->cmd_accepted);
        break;
    case MODE_CMD_DETUMBLE:
        if (in->mag_fresh) {
            if (s->mode != ADCS_MODE_DETUMBLE) {
                go(s, ADCS_MODE_DETUMBLE);
            }
            s->hold = true;
            s->cmd_accepted = adcs_sat_inc_u32(s->cmd_accepted);
        } else {
            s->cmd_rejected = adcs_sat_inc_u32(s->cmd_rejected);
            st = ADCS_E_STATE;
        }
        break;
    case MODE_CMD_POINTING:
        if (in->mag_fresh && in->att_fresh) {
            if (s->mode != ADCS_MODE_POINTING) {
                go(s, ADCS_MODE_POINTING);
            }
            s->hold = true;
            s->cmd_accepted = adcs_sat_inc_u32(s->cmd_accepted);
        } else {
            s->cmd_rejected = adcs_sat_inc_u32(s->cmd_rejected);
            st = ADCS_E_STATE;
        }
        break;
    case MODE_CMD_AUTO:
        s->hold = false;
        s->cmd_accepted = adcs_sat_inc_u32(s->cmd_accepted);
        break;
    default:
        s->cmd_rejected = adcs_sat_inc_u32(s->cmd_rejected);
        st = ADCS_E_STATE;
        break;
    }
    if (s->mode != before) {
        return st;
    }

    /* 2., 3. Fallbacks (also in held modes). */
    if (s->mode != ADCS_MODE_SAFE && s->mag_miss_run >= p->mag_loss_cycles) {
        go(s, ADCS_MODE_SAFE);
        s->hold = false;
        s->fallbacks = adcs_sat_inc_u32(s->fallbacks);
        return st;
    }
    if (s->mode == ADCS_MODE_POINTING && s->att_miss_run >= p->att_loss_cycles) {
        go(s, ADCS_MODE_DETUMBLE);
        s->hold = false;
        s->fallbacks = adcs_sat_inc_u32(s->fallbacks);
        return st;
    }

    /* Dwell counters run in every mode that uses them, held or not. */
    if (s->ind_valid && src_fresh && ind < p->rate_enter) {
        s->below_run = adcs_sat_inc_u32(s->below_run);
    } else if (!src_fresh) {
        /* A missing indicator sample neither confirms nor breaks a dwell. */
    } else {
        s->below_run = 0u;
    }
    if (s->ind_valid && src_fresh && ind > p->rate_exit) {
        s->above_run = adcs_sat_inc_u32(s->above_run);
    } else if (src_fresh) {
        s->above_run = 0u;
    }
    if (s->hold) {
        return st;
    }

    /* 4. Automatic transitions. */
    switch (s->mode) {
    case ADCS_MODE_SAFE:
        if (s->cycles_in_mode >= p->safe_min_cycles && s->mag_ok_run >= p->mag_ok_cycles) {
            go(s, ADCS_MODE_DETUMBLE);
        }
        break;
    case ADCS_MODE_DETUMBLE:
        if (s->below_run >= p->enter_dwell_cycles && s->att_ok_run >= p->att_ok_cycles) {
            go(s, ADCS_MODE_POINTING);
        }
        break;
    case ADCS_MODE_POINTING:
    default:
        if (s->above_run >= p->exit_dwell_cycles) {
            go(s, ADCS_MODE_DETUMBLE);
        }
        break;
    }
    return st;
}
