/*
 * Magnetorquer board emulator: three coils driven by PWM from a supply V. Averaged over the
 * PWM period each coil is an R-L circuit driven by duty * V:
 *   L di/dt = duty V - R i,   i(t) = i_ss + (i0 - i_ss) e^(-t/tau),  tau = L / R,
 * and its dipole is m = NA i. A command (MTQ_CMD) is clipped to the dipole limit and to the
 * current limit (TLM LIMITED), turned into a duty quantised to 2^pwm_bits - 1 steps, and held
 * for its duration, after which the coil decays freely to zero; a new command replaces the
 * running pulse. The remanent dipole of the cores adds to every coil at all times.
 * The coils may be stronger or weaker than the board's calibration (scale) and the triad
 * misaligned from the body axes (misalign_rad): the dipole is scaled and turned.
 * MTQ_TLM goes out processing_us after a command: the coil currents at the end of the last
 * completed pulse, and the flags.
 */
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/adcs_icd_scale.h"
#include "board_internal.h"

void sim_mtq_params_default(sim_mtq_params_t *p)
{
    memset(p, 0, sizeof(*p));
    for (int i = 0; i < 3; i++) {
        p->na_m2[i] = 1.2;      /* 0.2 A m^2 at 167 mA */
        p->r_ohm[i] = 30.0;
        p->l_H[i] = 0.06;       /* tau = 2 ms */
    }
    p->v_supply = 5.0;
    p->i_max_A = 0.16;
    p->m_max_Am2 = 0.2;
    p->pwm_bits = 8;
    p->residual_Am2[0] = 0.001;
    p->residual_Am2[1] = -0.0005;
    p->residual_Am2[2] = 0.0008;
    p->processing_us = 200.0;
    p->timeout_us = 150000.0;
}

adcs_status_t sim_mtq_params_check(const sim_mtq_params_t *p)
{
    if (p == 0) {
        return ADCS_E_NULL;
    }
    for (int i = 0; i < 3; i++) {
        if (!(p->na_m2[i] > 0.0 && p->r_ohm[i] > 0.0 && p->l_H[i] > 0.0) ||
            !isfinite(p->na_m2[i]) || !isfinite(p->r_ohm[i]) || !isfinite(p->l_H[i])) {
            return ADCS_E_PARAM;
        }
    }
    if (!(p->v_supply > 0.0 && p->i_max_A > 0.0 && p->m_max_Am2 > 0.0 && p->m_max_Am2 <= 16.0) ||
        p->pwm_bits < 1 || p->pwm_bits > 16 || !sim_finite3(p->residual_Am2) ||
        !(p->processing_us >= 0.0 && p->processing_us < 50000.0) || !(p->timeout_us > 0.0) ||
        !sim_board_misalign_ok(p->misalign_rad) || !sim_finite3(p->scale) ||
        !(fabs(p->scale[0]) < 0.5 && fabs(p->scale[1]) < 0.5 && fabs(p->scale[2]) < 0.5)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

adcs_status_t sim_mtq_init(sim_mtq_board_t *q, const sim_mtq_params_t *p, sim_tx_t tx)
{
    if (q == 0 || p == 0) {
        return ADCS_E_NULL;
    }
    adcs_status_t st = sim_mtq_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    memset(q, 0, sizeof(*q));
    sim_board_init(&q->base, 3u, tx);
    q->p = *p;
    sim_board_misalign_dcm(q->c_cb, p->misalign_rad);
    q->cfg_timeout_ms = (int32_t)(p->timeout_us / 1000.0);
    q->cfg_m_max_mAm2 = (int32_t)(p->m_max_Am2 * 1000.0);
    sim_board_add_param(&q->base, 0x2001u, 1, 10000, &q->cfg_timeout_ms);
    sim_board_add_param(&q->base, 0x2002u, 0, (int32_t)(p->m_max_Am2 * 1000.0), &q->cfg_m_max_mAm2);
    /* One empty segment so that the current is defined from t = 0. */
    q->seg_n = 1u;
    return ADCS_OK;
}

static double tau_us(const sim_mtq_params_t *p, int i)
{
    return p->l_H[i] / p->r_ohm[i] * 1e6;
}

/* Current of coil i in segment s at t >= s->t0_us. */
static double seg_current(const sim_mtq_params_t *p, const sim_mtq_segment_t *s, int i,
                          uint64_t t_us)
{
    const double tau = tau_us(p, i);
    if (t_us <= s->t_end_us) {
        const double dt = (double)(t_us - s->t0_us);
        return s->iss_A[i] + (s->i0_A[i] - s->iss_A[i]) * exp(-dt / tau);
    }
    const double i_end = s->iss_A[i] + (s->i0_A[i] - s->iss_A[i]) *
                                           exp(-(double)(s->t_end_us - s->t0_us) / tau);
    return i_end * exp(-(double)(t_us - s->t_end_us) / tau);
}

/* Integral of coil i's current over [a, b] inside segment s [A us]. */
static double seg_integral(const sim_mtq_params_t *p, const sim_mtq_segment_t *s, int i,
                           uint64_t a, uint64_t b)
{
    const double tau = tau_us(p, i);
    double sum = 0.0;
    if (a < s->t_end_us) {
        const uint64_t e = b < s->t_end_us ? b : s->t_end_us;
        const double ia = seg_current(p, s, i, a);
        const double d = (double)(e - a);
        sum += s->iss_A[i] * d + (ia - s->iss_A[i]) * tau * (1.0 - exp(-d / tau));
        a = e;
    }
    if (b > a) {
        const double ia = seg_current(p, s, i, a);
        sum += ia * tau * (1.0 - exp(-(double)(b - a) / tau));
    }
    return sum;
}

/* The segment in force at t: the newest one that started at or before t. */
static const sim_mtq_segment_t *seg_at(const sim_mtq_board_t *q, uint64_t t_us, uint32_t *age)
{
    for (uint32_t k = 0u; k < q->seg_n; k++) {
        const sim_mtq_segment_t *s = &q->seg[(q->seg_head + SIM_MTQ_HISTORY - k) % SIM_MTQ_HISTORY];
        if (s->t0_us <= t_us || k + 1u == q->seg_n) {
            *age = k;
            return s;
        }
    }
    *age = 0u;
    return &q->seg[q->seg_head];
}

/* m_b = C_cb^T ((1 + scale) m_c) + residual: the coils' dipole on the body axes, with their
 * strength error (unchanged arithmetic when the coils are aligned and calibrated, so that runs
 * without these errors stay bit for bit as they were: x (1 + 0) is x). */
static void coils_to_body(const sim_mtq_board_t *q, const double m_c[3], const double res[3],
                          double m_b[3])
{
    const double *rv = q->p.misalign_rad;
    const bool aligned = rv[0] == 0.0 && rv[1] == 0.0 && rv[2] == 0.0;
    double m[3];
    for (int i = 0; i < 3; i++) {
        m[i] = m_c[i] * (1.0 + q->p.scale[i]);
    }
    for (int i = 0; i < 3; i++) {
        m_b[i] = (aligned ? m[i] : q->c_cb[0][i] * m[0] + q->c_cb[1][i] * m[1] + q->c_cb[2][i] * m[2]) +
                 res[i];
    }
}

void sim_mtq_current_A(const sim_mtq_board_t *q, uint64_t t_us, double i_A[3])
{
    uint32_t age;
    const sim_mtq_segment_t *s = seg_at(q, t_us, &age);
    for (int i = 0; i < 3; i++) {
        i_A[i] = t_us >= s->t0_us ? seg_current(&q->p, s, i, t_us) : s->i0_A[i];
    }
}

void sim_mtq_dipole_mean_Am2(const sim_mtq_board_t *q, uint64_t t0_us, uint64_t t1_us,
                             double m_Am2[3])
{
    double integ[3] = {0.0, 0.0, 0.0};
    if (t1_us <= t0_us) {
        double i_A[3], m_c[3];
        sim_mtq_current_A(q, t0_us, i_A);
        for (int i = 0; i < 3; i++) {
            m_c[i] = q->p.na_m2[i] * i_A[i];
        }
        coils_to_body(q, m_c, q->p.residual_Am2, m_Am2);
        return;
    }
    uint32_t age;
    (void)seg_at(q, t0_us, &age);
    uint64_t a = t0_us;
    /* Walk from the segment in force at t0 to the newest (at most SIM_MTQ_HISTORY). */
    for (uint32_t k = age + 1u; k-- > 0u && a < t1_us;) {
        const sim_mtq_segment_t *s = &q->seg[(q->seg_head + SIM_MTQ_HISTORY - k) % SIM_MTQ_HISTORY];
        uint64_t b = t1_us;
        if (k > 0u) {
            const sim_mtq_segment_t *nx =
                &q->seg[(q->seg_head + SIM_MTQ_HISTORY - k + 1u) % SIM_MTQ_HISTORY];
            if (nx->t0_us < b) {
                b = nx->t0_us;
            }
        }
        if (b > a) {
            const uint64_t aa = a < s->t0_us ? s->t0_us : a;
            for (int i = 0; i < 3; i++) {
                integ[i] += seg_integral(&q->p, s, i, aa, b);
            }
            a = b;
        }
    }
    const double span = (double)(t1_us - t0_us);
    double m_c[3];
    for (int i = 0; i < 3; i++) {
        m_c[i] = q->p.na_m2[i] * integ[i] / span;
    }
    coils_to_body(q, m_c, q->p.residual_Am2, m_Am2);
}

static void send_tlm(sim_mtq_board_t *q, uint64_t t_us, const double i_end_A[3], bool on)
{
    struct adcs_icd_mtq_tlm_t s;
    memset(&s, 0, sizeof(s));
    int16_t raw[3];
    for (int i = 0; i < 3; i++) {
        long r = lround(i_end_A[i] * 1e3 / ADCS_ICD_MTQ_TLM_MTQ_TLM_I_X_SCALE); /* [mA] / LSB */
        r = r > 32000 ? 32000 : (r < -32000 ? -32000 : r);
        raw[i] = (int16_t)r;
    }
    s.mtq_tlm_i_x = raw[0];
    s.mtq_tlm_i_y = raw[1];
    s.mtq_tlm_i_z = raw[2];
    s.mtq_tlm_sync_counter = q->sync_counter == 0u ? 1u : q->sync_counter;
    s.mtq_tlm_counter = (uint8_t)(q->counter & 0x0Fu);
    s.mtq_tlm_on = on ? 1u : 0u;
    s.mtq_tlm_limited = q->limited ? 1u : 0u;
    s.mtq_tlm_timeout = q->timed_out ? 1u : 0u;
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_MTQ_TLM_FRAME_ID;
    f.dlc = ADCS_ICD_MTQ_TLM_LENGTH;
    (void)adcs_icd_mtq_tlm_pack(f.data, &s, sizeof(f.data));
    q->counter = (uint8_t)((q->counter + 1u) & 0x0Fu);
    sim_board_send(&q->base, &f, t_us);
}

static void apply_command(sim_mtq_board_t *q, const struct adcs_icd_mtq_cmd_t *c, uint64_t t_rx)
{
    const uint64_t t_on = t_rx + (uint64_t)q->p.processing_us;
    /* Current at the end of the last completed pulse: what the telemetry reports. */
    const sim_mtq_segment_t *cur = &q->seg[q->seg_head];
    const uint64_t t_end_prev = cur->t_end_us < t_on ? cur->t_end_us : t_on;
    double i_end[3], i_now[3];
    for (int i = 0; i < 3; i++) {
        i_end[i] = t_end_prev >= cur->t0_us ? seg_current(&q->p, cur, i, t_end_prev) : 0.0;
    }
    sim_mtq_current_A(q, t_on, i_now);

    const double m_max = (double)q->cfg_m_max_mAm2 * 1e-3;
    const double steps = (double)((1 << q->p.pwm_bits) - 1);
    const int16_t raw[3] = {c->mtq_cmd_x, c->mtq_cmd_y, c->mtq_cmd_z};
    sim_mtq_segment_t s;
    memset(&s, 0, sizeof(s));
    s.t0_us = t_on;
    s.t_end_us = t_on + (uint64_t)c->mtq_cmd_duration * 1000u;
    bool limited = false, on = false;
    for (int i = 0; i < 3; i++) {
        s.i0_A[i] = i_now[i];
        double m = c->mtq_cmd_enable ? (double)raw[i] * 0.5e-3 : 0.0;
        if (q->p.coil_stuck[i] && c->mtq_cmd_duration > 0u) {
            m = q->p.coil_stuck_Am2[i]; /* fault injection (hil/fault.h coil-stuck) */
        }
        if (fabs(m) > m_max) {
            m = copysign(m_max, m);
            limited = true;
        }
        double i_t = m / q->p.na_m2[i];
        if (fabs(i_t) > q->p.i_max_A) {
            i_t = copysign(q->p.i_max_A, i_t);
            limited = true;
        }
        double duty = i_t * q->p.r_ohm[i] / q->p.v_supply;
        duty = duty > 1.0 ? 1.0 : (duty < -1.0 ? -1.0 : duty);
        duty = round(duty * steps) / steps;
        s.iss_A[i] = q->p.coil_dead[i] ? 0.0 : duty * q->p.v_supply / q->p.r_ohm[i];
        if (q->p.coil_dead[i]) {
            s.i0_A[i] = 0.0;
        }
        if (s.iss_A[i] != 0.0 && c->mtq_cmd_duration > 0u) {
            on = true;
        }
    }
    if (limited && !q->limited) {
        sim_board_emcy(&q->base, t_on + 20u, EMCY_CURRENT, 0u);
    } else if (!limited && q->limited) {
        sim_board_emcy(&q->base, t_on + 20u, EMCY_RESET, 0u);
    }
    q->limited = limited;
    if (limited) {
        q->limited_commands++;
    }
    q->seg_head = (q->seg_head + 1u) % SIM_MTQ_HISTORY;
    q->seg[q->seg_head] = s;
    if (q->seg_n < SIM_MTQ_HISTORY) {
        q->seg_n++;
    }
    q->commands++;
    q->last_cmd_us = t_rx;
    send_tlm(q, t_on + 10u, i_end, on);
    q->timed_out = false;
}

void sim_mtq_rx(sim_mtq_board_t *q, const adcs_can_frame_t *f)
{
    if (f->id == ADCS_ICD_SYNC_FRAME_ID) {
        if (f->dlc == 1u && f->data[0] >= 1u && f->data[0] <= 240u) {
            q->sync_counter = f->data[0];
        } else {
            sim_board_reject(&q->base);
        }
        return;
    }
    if (f->id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
        struct adcs_icd_mtq_cmd_t c;
        if (f->dlc != ADCS_ICD_MTQ_CMD_LENGTH) {
            sim_board_reject(&q->base);
            sim_board_emcy(&q->base, f->t_us + 20u, EMCY_LENGTH, f->dlc);
            return;
        }
        (void)adcs_icd_mtq_cmd_unpack(&c, f->data, f->dlc);
        uint8_t again[8];
        (void)adcs_icd_mtq_cmd_pack(again, &c, sizeof(again));
        if (!adcs_icd_mtq_cmd_mtq_cmd_x_is_in_range(c.mtq_cmd_x) ||
            !adcs_icd_mtq_cmd_mtq_cmd_y_is_in_range(c.mtq_cmd_y) ||
            !adcs_icd_mtq_cmd_mtq_cmd_z_is_in_range(c.mtq_cmd_z) ||
            !adcs_icd_mtq_cmd_mtq_cmd_duration_is_in_range(c.mtq_cmd_duration) ||
            memcmp(again, f->data, sizeof(again)) != 0) {
            sim_board_reject(&q->base);
            sim_board_emcy(&q->base, f->t_us + 20u, EMCY_CMD_RANGE, 0u);
            return;
        }
        if (q->have_cmd_counter && c.mtq_cmd_counter == q->last_cmd_counter) {
            sim_board_reject(&q->base);   /* repeated frame: not applied twice */
            return;
        }
        q->last_cmd_counter = c.mtq_cmd_counter;
        q->have_cmd_counter = true;
        apply_command(q, &c, f->t_us);
        return;
    }
    (void)sim_board_cfg_rx(&q->base, f, q->p.processing_us);
}

void sim_mtq_tick(sim_mtq_board_t *q, uint64_t now_us)
{
    sim_board_tick(&q->base, now_us);
    const uint64_t timeout = (uint64_t)q->cfg_timeout_ms * 1000u;
    if (!q->timed_out && q->base.booted && now_us > q->last_cmd_us + timeout &&
        (q->commands > 0u || now_us > timeout)) {
        /* Every pulse ends by itself; the watchdog reports that the commands stopped. */
        q->timed_out = true;
        sim_board_emcy(&q->base, now_us + 30u, EMCY_TIMEOUT, 0u);
    }
}
