/*
 * The flight image's lock-step main loop (image_loop.h).
 */
#include <stddef.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "image_loop.h"

volatile image_loop_stats_t image_loop_stats;

/* hil/py/pil.py reads the account as words in this order (STATS_FIELDS). */
_Static_assert(offsetof(image_loop_stats_t, step_ticks_sum) == 40u, "image_loop_stats_t layout");
_Static_assert(offsetof(image_loop_stats_t, last_cause) == 56u, "image_loop_stats_t layout");

static void count(volatile uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

bool image_emcy_hook(const adcs_mcu_fault_record_t *rec, adcs_can_frame_t *frame)
{
    const struct adcs_icd_obc_emcy_t e = {
        .obc_emcy_code = ADCS_ICD_OBC_EMCY_OBC_EMCY_CODE_SOFTWARE_CHOICE,
        .obc_emcy_register = rec->cause == (uint32_t)ADCS_MCU_CAUSE_WATCHDOG ? 0x81u : 0x01u,
        .obc_emcy_counter = (uint8_t)(rec->faults & 0x0Fu),
        .obc_emcy_info = rec->pc,
    };
    memset(frame, 0, sizeof *frame);
    frame->id = ADCS_ICD_OBC_EMCY_FRAME_ID;
    frame->dlc = ADCS_ICD_OBC_EMCY_LENGTH;
    return adcs_icd_obc_emcy_pack(frame->data, &e, sizeof frame->data) == (int)ADCS_ICD_OBC_EMCY_LENGTH;
}

/* The CANopen boot-up message: OBC_HEARTBEAT with NMT state 0. */
static void send_bootup(image_loop_t *l)
{
    adcs_can_frame_t boot;
    drv_heartbeat_encode(&boot, DRV_NODE_OBC, 0u);
    l->opens = adcs_port_mcu_channel_opens();
    if (adcs_port_can_send(IMAGE_IFC, &boot, IMAGE_SEND_TIMEOUT_US) != ADCS_OK) {
        count(&image_loop_stats.tx_failed);
    }
}

adcs_status_t image_loop_init(image_loop_t *l, fsw_core_t *core)
{
    memset(l, 0, sizeof *l);
    l->core = core;
    image_loop_stats.starts = adcs_port_mcu_starts();
    image_loop_stats.last_cause = adcs_port_mcu_last_fault().cause;
    adcs_status_t st = adcs_port_can_open(IMAGE_IFC, IMAGE_DEVICE, 0, 0u);
    if (st != ADCS_OK) {
        return st;
    }
    adcs_port_mcu_set_fault_hook(image_emcy_hook);
    send_bootup(l);
    return ADCS_OK;
}

/* One HARNESS_TIME(t): the core at t with the buffered frames. */
static void step(image_loop_t *l)
{
    adcs_can_frame_t out[IMAGE_OUT_CAP];
    uint32_t n_out = 0u;
    for (uint32_t k = 0u; k < l->n_in; k++) {
        l->in[k].t_us = l->now_us;
    }
    const uint64_t t0 = adcs_port_mcu_ticks();
    const adcs_status_t st = fsw_core_step(l->core, l->now_us, l->in, l->n_in, out, IMAGE_OUT_CAP, &n_out);
    const uint64_t dt = adcs_port_mcu_ticks() - t0;
    volatile image_loop_stats_t *s = &image_loop_stats;
    s->step_ticks_last = dt > UINT32_MAX ? UINT32_MAX : (uint32_t)dt;
    if (s->step_ticks_last > s->step_ticks_max) {
        s->step_ticks_max = s->step_ticks_last;
    }
    s->step_ticks_sum += dt;
    count(&s->steps);
    if (st != ADCS_OK) {
        count(&s->step_errors);
    }
    for (uint32_t k = 0u; k < l->n_in; k++) {
        count(&s->frames_in);
    }
    l->n_in = 0u;
    for (uint32_t k = 0u; k < n_out; k++) {
        if (adcs_port_can_send(IMAGE_IFC, &out[k], IMAGE_SEND_TIMEOUT_US) == ADCS_OK) {
            count(&s->frames_out);
        } else {
            count(&s->tx_failed);
        }
    }
    if ((s->steps & 63u) == 1u) { /* the first step, then every 64th */
        s->stack_high_water_B = adcs_port_mcu_stack_scan();
    }
}

void image_loop_run(image_loop_t *l)
{
    bool wdog_on = false;
    for (;;) {
        adcs_can_frame_t f;
        const adcs_status_t st = adcs_port_can_recv(IMAGE_IFC, &f, IMAGE_WAIT_US);
        if (wdog_on) {
            adcs_port_mcu_wdog_kick();
        }
        if (adcs_port_mcu_channel_opens() != l->opens && adcs_port_mcu_channel_open()) {
            send_bootup(l);
        }
        if (st != ADCS_OK) {
            continue; /* timeout, or counted by the port */
        }
        if (f.id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
            struct adcs_icd_harness_time_t ht;
            if (adcs_icd_harness_time_unpack(&ht, f.data, f.dlc) != 0 ||
                (l->have_time && ht.harness_time_t < l->now_us)) {
                count(&image_loop_stats.early);
                continue;
            }
            l->now_us = ht.harness_time_t;
            l->have_time = true;
            step(l);
            if (!wdog_on) {
                wdog_on = adcs_port_mcu_wdog_start(IMAGE_WDOG_US) == ADCS_OK;
            }
            adcs_port_mcu_wdog_kick();
        } else if (!l->have_time) {
            count(&image_loop_stats.early);
        } else if (l->n_in < IMAGE_IN_CAP) {
            l->in[l->n_in++] = f;
        } else {
            count(&image_loop_stats.in_dropped);
        }
    }
}
