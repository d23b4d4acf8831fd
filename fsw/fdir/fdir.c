/* Fault detection, isolation and recovery (integer only). Behaviour: adcs/fdir.h. */
#include "adcs/fdir.h"
#include "adcs/counter.h"
#include "adcs/od_gen.h"

#include <stddef.h>
#include <string.h>

#define NO_AXIS 3u

const fdir_params_t fdir_params_default = {OD_INIT_FDIR};

adcs_status_t fdir_params_validate(const fdir_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (p->silent_n > 10000u || p->stuck_n > 10000u || p->mag_norm_pct > 100u ||
        p->mag_norm_n > 10000u || p->nis_q16 > 65536000u || p->nis_n > 10000u ||
        p->star_n > 10000u || p->star_urad > 1000000u || p->coil_na_cm2 < 1u || p->coil_na_cm2 > 10000000u ||
        p->coil_tol_uA > 10000000u || p->coil_pct > 1000u || p->coil_n > 10000u ||
        p->recover_cycles < 1u || p->recover_cycles > 1000000u) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void fdir_init(fdir_state_t *s)
{
    if (s != NULL) {
        memset(s, 0, sizeof(*s));
    }
}

static void push(fdir_state_t *s, uint8_t kind, uint8_t unit, uint8_t test, uint8_t axis)
{
    uint32_t *c = kind == FDIR_EV_DETECT    ? &s->cnt.detections
                  : kind == FDIR_EV_ISOLATE ? &s->cnt.isolations
                                            : &s->cnt.recoveries;
    adcs_count(c);
    if (s->q_n >= FDIR_QUEUE) {
        adcs_count(&s->cnt.lost);
        return;
    }
    s->q[(s->q_head + s->q_n) % FDIR_QUEUE] = (fdir_event_t){kind, unit, test, axis};
    s->q_n++;
}

bool fdir_pop(fdir_state_t *s, fdir_event_t *e)
{
    if (s == NULL || e == NULL || s->q_n == 0u) {
        if (e != NULL) {
            *e = (fdir_event_t){0u, 0u, 0u, 0u};
        }
        return false;
    }
    *e = s->q[s->q_head];
    s->q_head = (uint8_t)((s->q_head + 1u) % FDIR_QUEUE);
    s->q_n--;
    return true;
}

typedef enum { EV_NONE, EV_PASS, EV_FAIL } evidence_t;

/* One test's persistence, trip and recovery (adcs/fdir.h "Persistence"). n = 0: off. */
static void judge(fdir_state_t *s, const fdir_params_t *p, fdir_test_t t, uint32_t n,
                  evidence_t ev, uint8_t unit, uint8_t axis)
{
    const uint16_t bit = (uint16_t)(1u << (unsigned)t);
    const bool active = (s->active & bit) != 0u;
    if (ev == EV_FAIL) {
        s->count[t] = (uint16_t)(s->count[t] == UINT16_MAX ? UINT16_MAX : s->count[t] + 1u);
        s->ok_run[t] = 0u;
    } else if (ev == EV_PASS || (active && fdir_excluded(s, (fdir_unit_t)s->unit[t]))) {
        /* a pass, or no evidence from an excluded unit: probation */
        if (ev == EV_PASS && s->count[t] > 0u) {
            s->count[t]--;
        }
        s->ok_run[t] = adcs_sat_inc_u32(s->ok_run[t]);
    }
    if (!active && n != 0u && s->count[t] >= n) {
        s->active |= bit;
        s->unit[t] = unit;
        s->axis[t] = axis;
        s->ok_run[t] = 0u;
        push(s, FDIR_EV_DETECT, unit, (uint8_t)t, axis);
    } else if (active && s->ok_run[t] >= p->recover_cycles) {
        s->active &= (uint16_t)~bit;
        s->count[t] = 0u;
    }
}

/* A sample's axes against the last one: the longest run of an identical axis, and which. */
static uint32_t stuck_run(int32_t last[3], uint16_t same[3], const int32_t *v, bool have,
                          uint8_t *axis)
{
    uint32_t run = 0u;
    *axis = NO_AXIS;
    for (uint8_t i = 0u; i < 3u; i++) {
        same[i] = (uint16_t)(have && v[i] == last[i] ? (same[i] == UINT16_MAX ? UINT16_MAX : same[i] + 1u)
                                                     : 0u);
        last[i] = v[i];
        if (same[i] > run) {
            run = same[i];
            *axis = i;
        }
    }
    return run;
}

static int64_t abs64(int64_t v)
{
    return v < 0 ? -v : v;
}

void fdir_step(fdir_state_t *s, const fdir_params_t *p, const fdir_input_t *in)
{
    if (s == NULL || p == NULL || in == NULL) {
        return;
    }
    uint8_t ax = NO_AXIS;
    /* magnetometer */
    s->mag_miss = in->b_s_nT != NULL ? 0u : adcs_sat_inc_u32(s->mag_miss);
    judge(s, p, FDIR_T_MAG_SILENT, p->silent_n != 0u ? 1u : 0u,
          in->b_s_nT != NULL ? EV_PASS : (s->mag_miss >= p->silent_n ? EV_FAIL : EV_NONE),
          FDIR_U_MAG, NO_AXIS);
    evidence_t ev = EV_NONE;
    if (in->b_s_nT != NULL) {
        /* +1: the first repeat is the second identical sample */
        const uint32_t run = stuck_run(s->mag_last, s->mag_same, in->b_s_nT, s->have_mag, &ax) + 1u;
        s->have_mag = true;
        ev = p->stuck_n != 0u && run >= p->stuck_n ? EV_FAIL : EV_PASS;
    }
    judge(s, p, FDIR_T_MAG_STUCK, p->stuck_n != 0u ? 1u : 0u, ev, FDIR_U_MAG, ax);
    ev = EV_NONE;
    if (in->b_s_nT != NULL && in->mag_judged && in->b_exp_nT > 0) {
        const int64_t d = abs64((int64_t)in->b_meas_nT - in->b_exp_nT);
        ev = d * 100 > (int64_t)p->mag_norm_pct * in->b_exp_nT ? EV_FAIL : EV_PASS;
    }
    judge(s, p, FDIR_T_MAG_NORM, p->mag_norm_pct != 0u ? p->mag_norm_n : 0u, ev, FDIR_U_MAG,
          NO_AXIS);
    /* the MEKF's innovations: the unit that disagrees, or the gyro when both vectors do */
    const uint32_t nis_n = p->nis_q16 != 0u ? p->nis_n : 0u;
    for (uint8_t k = 0u; k < 2u; k++) {
        const fdir_test_t t = k == 0u ? FDIR_T_MAG_NIS : FDIR_T_SUN_NIS;
        const fdir_test_t o = k == 0u ? FDIR_T_SUN_NIS : FDIR_T_MAG_NIS;
        ev = in->nis_kind != k + 1u ? EV_NONE : (in->nis_q16 > p->nis_q16 ? EV_FAIL : EV_PASS);
        const bool both = 2u * (uint32_t)s->count[o] >= nis_n;
        judge(s, p, t, nis_n, ev,
              (uint8_t)(both ? FDIR_U_GYRO : (k == 0u ? FDIR_U_MAG : FDIR_U_CSS)), NO_AXIS);
    }
    /* attitude sensor board: outage, a gyro axis stuck, fixes the knowledge rejects */
    s->gyro_miss = in->w_urad_s != NULL ? 0u : adcs_sat_inc_u32(s->gyro_miss);
    judge(s, p, FDIR_T_ASB_SILENT, p->silent_n != 0u ? 1u : 0u,
          in->w_urad_s != NULL ? EV_PASS : (s->gyro_miss >= p->silent_n ? EV_FAIL : EV_NONE),
          FDIR_U_ASB, NO_AXIS);
    ev = EV_NONE;
    if (in->w_urad_s != NULL) {
        const uint32_t run = stuck_run(s->gyro_last, s->gyro_same, in->w_urad_s, s->have_gyro, &ax) + 1u;
        s->have_gyro = true;
        ev = p->stuck_n != 0u && run >= p->stuck_n ? EV_FAIL : EV_PASS;
    }
    judge(s, p, FDIR_T_GYRO_STUCK, p->stuck_n != 0u ? 1u : 0u, ev, FDIR_U_GYRO, ax);
    ev = !in->star_used || !in->star_innov ? EV_NONE
         : in->star_innov_urad > p->star_urad ? EV_FAIL
                                              : EV_PASS;
    judge(s, p, FDIR_T_STAR_WRONG, p->star_urad != 0u ? p->star_n : 0u, ev, FDIR_U_STAR, NO_AXIS);
    /* torquers: the current reported for the command of two cycles before */
    for (uint8_t i = 0u; i < 3u; i++) {
        ev = EV_NONE;
        if (in->i_uA != NULL && !in->i_limited && p->coil_tol_uA != 0u && p->coil_na_cm2 != 0u) {
            const int64_t m = s->cmd_on[1] ? s->m_cmd_uAm2[1][i] : 0;
            const int64_t want = m * 10000 / (int64_t)p->coil_na_cm2; /* [uA] */
            const int64_t tol = (int64_t)p->coil_tol_uA + abs64(want) * p->coil_pct / 100;
            ev = abs64((int64_t)in->i_uA[i] - want) > tol ? EV_FAIL : EV_PASS;
        }
        judge(s, p, (fdir_test_t)(FDIR_T_COIL_X + i), p->coil_tol_uA != 0u ? p->coil_n : 0u, ev,
              (uint8_t)(FDIR_U_COIL_X + i), i);
    }
    /* isolation and recovery per unit */
    uint16_t ex = 0u;
    uint8_t why[FDIR_U_N];
    for (uint8_t t = 0u; t < FDIR_T_N; t++) {
        if ((s->active & (1u << t)) != 0u) {
            if ((ex & (1u << s->unit[t])) == 0u) {
                why[s->unit[t]] = t;
            }
            ex |= (uint16_t)(1u << s->unit[t]);
        }
    }
    for (uint8_t u = 0u; u < FDIR_U_N; u++) {
        const uint16_t bit = (uint16_t)(1u << u);
        if ((ex & bit) != 0u && (s->excluded & bit) == 0u) {
            s->iso_test[u] = why[u];
            push(s, FDIR_EV_ISOLATE, u, why[u], s->axis[why[u]]);
        } else if ((ex & bit) == 0u && (s->excluded & bit) != 0u) {
            push(s, FDIR_EV_RECOVER, u, s->iso_test[u], NO_AXIS);
        }
    }
    s->excluded = ex;
}

void fdir_command(fdir_state_t *s, const int32_t m_uAm2[3], bool on)
{
    if (s == NULL || m_uAm2 == NULL) {
        return;
    }
    for (int i = 0; i < 3; i++) {
        s->m_cmd_uAm2[1][i] = s->m_cmd_uAm2[0][i];
        s->m_cmd_uAm2[0][i] = m_uAm2[i];
    }
    s->cmd_on[1] = s->cmd_on[0];
    s->cmd_on[0] = on;
}
