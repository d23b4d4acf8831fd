/*
 * What every emulated board shares: heartbeat, status, emergency, configuration by
 * request/reply. Frames are packed with the generated ICD code; the common frames have the
 * same layout for every node, so the magnetometer's packers serve all three (the pytest
 * holds every message of the DBC against the C code).
 */
#include <math.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "board_internal.h"
#include "sim/quat.h"

double sim_board_temp_degC(const sim_board_t *b, uint64_t t_us)
{
    if (b->temp_period_s <= 0.0) {
        return b->temp_mean_degC;
    }
    return b->temp_mean_degC +
           b->temp_amp_degC * sin(2.0 * M_PI * ((double)t_us * 1e-6) / b->temp_period_s);
}

void sim_board_init(sim_board_t *b, uint8_t node, sim_tx_t tx)
{
    memset(b, 0, sizeof(*b));
    b->node = node;
    b->tx = tx;
    b->status_period_us = 1000000u;
    b->temp_mean_degC = 20.0;
    b->temp_amp_degC = 10.0;
    b->temp_period_s = 5677.0;
}

void sim_board_add_param(sim_board_t *b, uint16_t index, int32_t min, int32_t max, int32_t *v)
{
    if (b->n_params < SIM_BOARD_MAX_PARAMS) {
        b->params[b->n_params++] = (sim_board_param_t){index, min, max, v};
    }
}

void sim_board_send(sim_board_t *b, adcs_can_frame_t *f, uint64_t t_us)
{
    f->t_us = t_us;
    b->tx_frames++;
    if (b->tx.fn != 0) {
        (void)b->tx.fn(b->tx.ctx, f);
    }
}

static void frame_init(adcs_can_frame_t *f, uint16_t id, uint8_t dlc)
{
    memset(f, 0, sizeof(*f));
    f->id = id;
    f->dlc = dlc;
}

void sim_board_reject(sim_board_t *b)
{
    b->rx_rejected++;
    b->rx_rejected_total++;
}

void sim_board_emcy(sim_board_t *b, uint64_t t_us, uint16_t code, uint32_t info)
{
    adcs_can_frame_t f;
    struct adcs_icd_mag_emcy_t e = {
        .mag_emcy_code = code,
        .mag_emcy_register = (uint8_t)(code == 0u ? 0u : 0x01u), /* generic error bit */
        .mag_emcy_counter = (uint8_t)(b->emcy_counter & 0x0Fu),
        .mag_emcy_info = info,
    };
    frame_init(&f, (uint16_t)(0x080u + b->node), 8u);
    (void)adcs_icd_mag_emcy_pack(f.data, &e, 8u);
    b->emcy_counter = (uint8_t)((b->emcy_counter + 1u) & 0x0Fu);
    if (code != 0u) {
        b->emergencies++;
    }
    sim_board_send(b, &f, t_us);
}

void sim_board_tick(sim_board_t *b, uint64_t now_us)
{
    adcs_can_frame_t f;
    if (!b->booted) {
        /* CANopen boot-up message, then straight to OPERATIONAL. */
        frame_init(&f, (uint16_t)(0x700u + b->node), 1u);
        f.data[0] = 0u;
        sim_board_send(b, &f, now_us);
        b->booted = true;
        b->nmt_state = 5u;
        b->state = 1u;
        b->next_status_us = now_us;
    }
    if (now_us < b->next_status_us) {
        return;
    }
    b->next_status_us += b->status_period_us * (1u + (now_us - b->next_status_us) / b->status_period_us);
    frame_init(&f, (uint16_t)(0x700u + b->node), 1u);
    f.data[0] = b->nmt_state;
    sim_board_send(b, &f, now_us);

    double t = sim_board_temp_degC(b, now_us) * 2.0;
    t = t > 127.0 ? 127.0 : (t < -128.0 ? -128.0 : t);
    struct adcs_icd_mag_status_t s = {
        .mag_status_state = b->state,
        .mag_status_counter = (uint8_t)(b->status_counter & 0x0Fu),
        .mag_status_errors = b->errors,
        .mag_status_temp = (int8_t)lround(t),
        .mag_status_rx_rejected = (uint8_t)(b->rx_rejected > 255u ? 255u : b->rx_rejected),
        .mag_status_uptime = (uint32_t)(now_us / 1000000u),
    };
    frame_init(&f, (uint16_t)(0x280u + b->node), 8u);
    (void)adcs_icd_mag_status_pack(f.data, &s, 8u);
    b->status_counter = (uint8_t)((b->status_counter + 1u) & 0x0Fu);
    b->rx_rejected = 0u;
    sim_board_send(b, &f, now_us + 50u);
}

/* CANopen SDO abort codes. */
#define ABORT_COMMAND 0x05040001
#define ABORT_NO_OBJECT 0x06020000
#define ABORT_RANGE 0x06090030

bool sim_board_cfg_rx(sim_board_t *b, const adcs_can_frame_t *f, double processing_us)
{
    if (f->id != 0x600u + b->node) {
        return false;
    }
    if (f->dlc != 8u) {
        sim_board_reject(b);
        return true;
    }
    struct adcs_icd_mag_cfg_req_t r;
    (void)adcs_icd_mag_cfg_req_unpack(&r, f->data, 8u);
    struct adcs_icd_mag_cfg_rep_t a = {
        .mag_cfg_rep_cmd = 0x80u,
        .mag_cfg_rep_index = r.mag_cfg_req_index,
        .mag_cfg_rep_subindex = r.mag_cfg_req_subindex,
        .mag_cfg_rep_value = ABORT_NO_OBJECT,
    };
    sim_board_param_t *p = 0;
    for (uint32_t k = 0u; k < b->n_params; k++) {
        if (b->params[k].index == r.mag_cfg_req_index && r.mag_cfg_req_subindex == 0u) {
            p = &b->params[k];
        }
    }
    if (r.mag_cfg_req_cmd != 0x40u && r.mag_cfg_req_cmd != 0x23u) {
        a.mag_cfg_rep_value = ABORT_COMMAND;
        sim_board_reject(b);
    } else if (p == 0) {
        sim_board_reject(b);
    } else if (r.mag_cfg_req_cmd == 0x40u) {
        a.mag_cfg_rep_cmd = 0x43u;
        a.mag_cfg_rep_value = *p->value;
    } else if (r.mag_cfg_req_value < p->min || r.mag_cfg_req_value > p->max) {
        a.mag_cfg_rep_value = ABORT_RANGE;
        sim_board_reject(b);
    } else {
        *p->value = r.mag_cfg_req_value;
        a.mag_cfg_rep_cmd = 0x60u;
        a.mag_cfg_rep_value = 0;
    }
    adcs_can_frame_t o;
    frame_init(&o, (uint16_t)(0x580u + b->node), 8u);
    (void)adcs_icd_mag_cfg_rep_pack(o.data, &a, 8u);
    sim_board_send(b, &o, f->t_us + (uint64_t)processing_us);
    return true;
}

bool sim_finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

void sim_board_misalign_dcm(double c[3][3], const double rv_rad[3])
{
    const double angle = sqrt(rv_rad[0] * rv_rad[0] + rv_rad[1] * rv_rad[1] + rv_rad[2] * rv_rad[2]);
    double q[4] = {1.0, 0.0, 0.0, 0.0};
    if (angle > 0.0) {
        const double axis[3] = {rv_rad[0] / angle, rv_rad[1] / angle, rv_rad[2] / angle};
        sim_quat_from_axis_angle(q, axis, angle);
    }
    sim_quat_to_dcm(c, q);
}

bool sim_board_misalign_ok(const double rv_rad[3])
{
    return sim_finite3(rv_rad) &&
           sqrt(rv_rad[0] * rv_rad[0] + rv_rad[1] * rv_rad[1] + rv_rad[2] * rv_rad[2]) <= 0.5 * M_PI;
}

void sim_board_stuck_axes(int16_t raw[3], const bool fail[3], int16_t held[3], bool have[3])
{
    for (int i = 0; i < 3; i++) {
        if (!fail[i]) {
            have[i] = false;
        } else if (!have[i]) {
            held[i] = raw[i];
            have[i] = true;
        } else {
            raw[i] = held[i];
        }
    }
}
