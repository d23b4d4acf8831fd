/* Fault detection, isolation and recovery (integer only). Behaviour: adcs/fdir.h. */
#include "adcs/fdir.h"
#include "adcs/counter.h"
#include "adcs/isqrt.h"
#include "adcs/od_gen.h"

#include <stddef.h>
#include <string.h>

#define NO_AXIS 3u

const fdir_params_t fdir_params_default = {OD_INIT_FDIR};

static bool in_range(uint32_t v, uint32_t lo, uint32_t hi)
{
    return v >= lo && v <= hi;
}

/* a field against its object's range in the dictionary (0x2900, adcs_od.toml) */
#define IN(v, NAME) in_range((v), OD_MIN_##NAME, OD_MAX_##NAME)

adcs_status_t fdir_params_validate(const fdir_params_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (!(IN(p->silent_n, FDIR_SILENT_N) &&
          IN(p->stuck_n, FDIR_STUCK_N) &&
          IN(p->mag_norm_pct, FDIR_MAG_NORM_PCT) &&
          IN(p->mag_norm_n, FDIR_MAG_NORM_N) &&
          IN(p->nis_q16, FDIR_NIS_Q16) &&
          IN(p->nis_n, FDIR_NIS_N) &&
          IN(p->star_urad, FDIR_STAR_URAD) &&
          IN(p->star_n, FDIR_STAR_N) &&
          IN(p->coil_na_cm2, FDIR_COIL_NA_CM2) &&
          IN(p->coil_tol_uA, FDIR_COIL_TOL_UA) &&
          IN(p->coil_pct, FDIR_COIL_PCT) &&
          IN(p->coil_n, FDIR_COIL_N) &&
          IN(p->recover_cycles, FDIR_RECOVER_CYCLES) &&
          IN(p->xchk_urad_s, FDIR_XCHK_URAD_S) &&
          IN(p->xchk_n, FDIR_XCHK_N) &&
          IN(p->xchk_q0_pm, FDIR_XCHK_Q0_PM))) {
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
static void judge_p(fdir_state_t *s, const fdir_params_t *p, fdir_test_t t, uint32_t n,
                    evidence_t ev, uint8_t unit, uint8_t axis, bool probation)
{
    const uint16_t bit = (uint16_t)(1u << (unsigned)t);
    const bool active = (s->active & bit) != 0u;
    if (!active && ev != EV_FAIL && s->count[t] == 0u) {
        return; /* the healthy cycle: nothing moves (ok_run is only read while active) */
    }
    if (ev == EV_FAIL) {
        s->count[t] = (uint16_t)(s->count[t] == UINT16_MAX ? UINT16_MAX : s->count[t] + 1u);
        s->ok_run[t] = 0u;
    } else if (ev == EV_PASS ||
               (probation && active && fdir_excluded(s, (fdir_unit_t)s->unit[t]))) {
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

/* A test whose unit, once excluded, gives no evidence: probation after recover_cycles. */
static void judge(fdir_state_t *s, const fdir_params_t *p, fdir_test_t t, uint32_t n,
                  evidence_t ev, uint8_t unit, uint8_t axis)
{
    judge_p(s, p, t, n, ev, unit, axis, true);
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

#define XCHK_T_MAX_US 2000000u /* longest pair judged [us] (the tracker's fixes come at 2 Hz) */
#define XCHK_ANGLE_MAX_PRAD 2000000000000 /* a gyro angle above 2 rad a pair: not judged [prad] */

/* GYRO_XCHK's evidence this cycle (adcs/fdir.h): the gyro's angle integrated since the last fix
 * against the rotation between that fix and this one. */
/* not inlined: its 64-bit temporaries would widen the frame of fdir_step, the deepest path of
 * the control step (its stack budget) */
__attribute__((noinline)) static evidence_t gyro_xchk(fdir_state_t *s, const fdir_params_t *p,
                                                      const fdir_input_t *in)
{
    if (in->w_urad_s == NULL || p->xchk_urad_s == 0u) {
        s->xq_have = false; /* a cycle without a rate breaks the chain */
        return EV_NONE;
    }
    if (s->xq_have) {
        /* the rate of the last sample held to this cycle [urad/s x us] */
        const int64_t dt = (int64_t)(in->t_us - s->xg_t_us);
        for (int i = 0; i < 3; i++) {
            s->xg_acc[i] += (int64_t)s->xg_w[i] * dt;
        }
    }
    s->xg_t_us = in->t_us;
    memcpy(s->xg_w, in->w_urad_s, sizeof s->xg_w);
    const int32_t *q2 = in->q_q30;
    if (q2 == NULL) {
        return EV_NONE;
    }
    const int64_t q0_min = (int64_t)p->xchk_q0_pm * 1073742; /* per mille -> Q1.30 */
    const int32_t *q1 = s->xq_last;
    const uint64_t t_pair = in->t_us - s->xq_t_us;
    evidence_t ev = EV_NONE;
    if (s->xq_have && t_pair > 0u && t_pair <= XCHK_T_MAX_US && q1[0] >= q0_min && q2[0] >= q0_min) {
        /* dq = q_1^* q_2 (eq. 3.12): the rotation from fix 1 to fix 2 [Q2.60] */
        const int64_t d0 = (int64_t)q1[0] * q2[0] + (int64_t)q1[1] * q2[1] + (int64_t)q1[2] * q2[2] +
                           (int64_t)q1[3] * q2[3];
        const int64_t sg = d0 < 0 ? -1 : 1; /* the representative with dq0 >= 0 */
        /* both angles in units of 2^10 prad (urad x us / s = 10^-12 rad): below 2 rad a
         * component, their squares' sum stays below 1.2e19 < 2^64 */
        uint64_t s2 = 0u, g2 = 0u;
        bool big = false;
        for (int i = 0; i < 3; i++) {
            big = big || abs64(s->xg_acc[i]) > XCHK_ANGLE_MAX_PRAD;
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            const int64_t v = (int64_t)q1[0] * q2[i + 1] - (int64_t)q2[0] * q1[i + 1] +
                              (int64_t)q2[j + 1] * q1[k + 1] - (int64_t)q2[k + 1] * q1[j + 1];
            /* 2 v [rad] = 2 (v >> 30) 2^-30 -> urad; |v >> 30| <= 2^32, x 2e6 < 2^53 */
            const int64_t ang_urad = (sg * (v >> 30) * 2000000) >> 30;
            const int64_t sk = (ang_urad * 15625) >> 4; /* x 10^6 / 2^10 */
            const int64_t gk = s->xg_acc[i] >> 10;
            s2 += (uint64_t)(sk * sk);
            g2 += (uint64_t)(gk * gk);
        }
        /* the norms: a tracker frame rotated (a wrong quaternion of any size) keeps the
         * rotation's angle and only turns its axis; a gyro bias changes the angle */
        const int64_t sn = (int64_t)adcs_isqrt64(s2), gn = (int64_t)adcs_isqrt64(g2);
        const int64_t tol = (((int64_t)p->xchk_urad_s * (int64_t)t_pair) >> 10) + gn / 32;
        ev = big ? EV_NONE : abs64(sn - gn) > tol ? EV_FAIL : EV_PASS;
    }
    memcpy(s->xq_last, q2, sizeof s->xq_last);
    s->xq_t_us = in->t_us;
    memset(s->xg_acc, 0, sizeof s->xg_acc);
    s->xq_have = true;
    return ev;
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
        /* on probation only while the filter judges innovations: a unit re-admitted while it
         * cannot (the filter no longer converged) would return unjudged */
        judge_p(s, p, t, nis_n, ev,
                (uint8_t)(both ? FDIR_U_GYRO : (k == 0u ? FDIR_U_MAG : FDIR_U_CSS)), NO_AXIS,
                in->nis_ready);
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
    /* the raw samples keep judging an excluded gyro: recovery on recover_cycles passing pairs */
    judge_p(s, p, FDIR_T_GYRO_XCHK, p->xchk_urad_s != 0u ? p->xchk_n : 0u, gyro_xchk(s, p, in),
            FDIR_U_GYRO, NO_AXIS, false);
    ev = !in->star_used || !in->star_innov ? EV_NONE
         : in->star_innov_urad > p->star_urad ? EV_FAIL
                                              : EV_PASS;
    judge(s, p, FDIR_T_STAR_WRONG, p->star_urad != 0u ? p->star_n : 0u, ev, FDIR_U_STAR, NO_AXIS);
    /* torquers: the current reported for the command of two cycles before */
    for (uint8_t i = 0u; i < 3u; i++) {
        ev = EV_NONE;
        if (in->i_uA != NULL && !in->i_limited && p->coil_tol_uA != 0u && p->coil_na_cm2 != 0u) {
            /* |i - want| > tol + |want| pct / 100 with want = m 10^4 / na [uA], multiplied
             * through by 100 na (> 0): no 64-bit division in the cycle, and within int64 over
             * every field's range (|i|, |m| < 2^31, na <= 10^7, pct <= 1000, tol <= 10^7) */
            const int64_t na = (int64_t)p->coil_na_cm2;
            const int64_t m4 = (s->cmd_on[1] ? (int64_t)s->m_cmd_uAm2[1][i] : 0) * 10000; /* [uA cm^2] */
            const int64_t err = abs64(100 * ((int64_t)in->i_uA[i] * na - m4));
            const int64_t tol = 100 * (int64_t)p->coil_tol_uA * na + abs64(m4) * (int64_t)p->coil_pct;
            ev = err > tol ? EV_FAIL : EV_PASS;
        }
        judge(s, p, (fdir_test_t)(FDIR_T_COIL_X + i), p->coil_tol_uA != 0u ? p->coil_n : 0u, ev,
              (uint8_t)(FDIR_U_COIL_X + i), i);
    }
    /* isolation and recovery per unit (nothing active and nothing excluded: nothing to do, the
     * fault-free cycle) */
    if ((s->active | s->excluded) == 0u) {
        return;
    }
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
