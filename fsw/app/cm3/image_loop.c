/*
 * The flight image's lock-step main loop (image_loop.h).
 */
#include <stddef.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "image_loop.h"

volatile image_loop_stats_t image_loop_stats;
volatile uint32_t image_node_map[2u * IMAGE_NODE_MAP_N];

/* hil/py/pil.py reads the account by its layout, generated from this struct's debug information
 * (tools/gen-cm3-layout.py -> hil/py/cm3_layout.py). */
_Static_assert(offsetof(image_loop_stats_t, step_ticks_sum) == 40u, "image_loop_stats_t layout");
_Static_assert(offsetof(image_loop_stats_t, opens_announced) == 72u, "image_loop_stats_t layout");
/* ... and the node's counter records as words in their header's order (NODE_MAP). */
_Static_assert(sizeof(fsw_node_counters_t) == 16u * 4u, "fsw_node_counters_t: pil.py NODE_MAP");
_Static_assert(sizeof(sdo_counters_t) == 7u * 4u, "sdo_counters_t: pil.py NODE_MAP");
_Static_assert(sizeof(drv_counters_t) == (8u + DRV_REJ_N) * 4u && DRV_REJ_N == 6,
               "drv_counters_t: pil.py NODE_MAP");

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

adcs_status_t image_node_init(fsw_node_t *node)
{
    /* Serial number 0x1018:4: 0, as adcs-fsw without --serial (a board would give its
     * part's unique ID). */
    const fsw_node_config_t nc = {FSW_NODE_LOCKSTEP, fsw_node_binding_build, 0, 0u, 0, 0};
    return fsw_node_init(node, &nc);
}

/* The CANopen boot-up message: OBC_HEARTBEAT with NMT state 0. */
static void send_bootup(image_loop_t *l)
{
    adcs_can_frame_t boot;
    drv_heartbeat_encode(&boot, DRV_NODE_OBC, 0u);
    l->opens = adcs_port_mcu_channel_opens();
    uint32_t sent = 0u;
    if (adcs_port_can_send_burst(IMAGE_IFC, &boot, 1u, IMAGE_SEND_TIMEOUT_US, &sent) != ADCS_OK) {
        count(&image_loop_stats.tx_failed);
    }
    count(&image_loop_stats.bootups);
    image_loop_stats.opens_announced = l->opens;
}

static adcs_status_t node_rx(fsw_node_t *n, const adcs_can_frame_t *in, adcs_can_frame_t *out,
                             uint32_t cap, uint32_t *n_out)
{
    return fsw_node_rx(n, 0u, in, 1u, out, cap, n_out);
}

static void map(uint32_t k, const volatile void *addr, uint32_t bytes)
{
    image_node_map[2u * k] = (uint32_t)(uintptr_t)addr;
    image_node_map[2u * k + 1u] = bytes;
}

adcs_status_t image_loop_init(image_loop_t *l, fsw_node_t *node, image_rx_fn rx)
{
    if (l == 0 || node == 0) {
        return ADCS_E_NULL;
    }
    memset(l, 0, sizeof *l);
    l->node = node;
    l->rx = rx != 0 ? rx : node_rx;
    const fsw_core_t *c = &node->core;
    map(0u, &node->cnt, sizeof node->cnt);
    map(1u, &node->sdo.cnt, sizeof node->sdo.cnt);
    map(2u, &node->nmt, sizeof node->nmt);
    map(3u, &node->refusal, sizeof node->refusal);
    map(4u, &node->active_crc, sizeof node->active_crc);
    map(5u, &c->cycles, sizeof c->cycles);
    map(6u, &c->mode, sizeof c->mode);
    map(7u, &c->transitions, sizeof c->transitions);
    map(8u, &c->law_errors, sizeof c->law_errors);
    map(9u, &c->cmd_saturated, sizeof c->cmd_saturated);
    map(10u, &c->mag.board.cnt, sizeof c->mag.board.cnt);
    map(11u, &c->mtq.board.cnt, sizeof c->mtq.board.cnt);
    map(12u, &c->asb.board.cnt, sizeof c->asb.board.cnt);
    map(13u, &c->mode_cmd.cnt, sizeof c->mode_cmd.cnt);
    map(14u, &c->other, sizeof c->other);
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

/* The cost of one tick in SysTick ticks, kept per tick and per control cycle (a cycle is
 * the ticks from one SYNC to the next: its start and its command phase). */
static void account_tick(uint64_t dt, bool stepped, bool cycle_start)
{
    static uint64_t cycle_sum;
    volatile image_loop_stats_t *s = &image_loop_stats;
    count(&s->ticks);
    if (!stepped) {
        return;
    }
    s->step_ticks_last = dt > UINT32_MAX ? UINT32_MAX : (uint32_t)dt;
    if (s->step_ticks_last > s->step_ticks_max) {
        s->step_ticks_max = s->step_ticks_last;
    }
    s->step_ticks_sum += dt;
    count(&s->steps);
    if (cycle_start) {
        if (s->cycles > 0u && cycle_sum > s->cycle_ticks_max) {
            s->cycle_ticks_max = cycle_sum > UINT32_MAX ? UINT32_MAX : (uint32_t)cycle_sum;
        }
        cycle_sum = 0u;
        count(&s->cycles);
    }
    cycle_sum += dt;
    if ((s->steps & 63u) == 1u) { /* the first step, then every 64th */
        s->stack_high_water_B = adcs_port_mcu_stack_scan();
    }
}

/* A receive burst, and the node's answers to it (static: 1 KiB off the 4 KiB stack). */
static adcs_can_frame_t g_in[IMAGE_BURST_IN];
static adcs_can_frame_t g_out[IMAGE_BURST_OUT];
static uint32_t g_n_out;

/* The answers held so far, out in one send burst. */
static void send_held(void)
{
    if (g_n_out == 0u) {
        return;
    }
    uint32_t sent = 0u;
    (void)adcs_port_can_send_burst(IMAGE_IFC, g_out, g_n_out, IMAGE_SEND_TIMEOUT_US, &sent);
    volatile image_loop_stats_t *s = &image_loop_stats;
    for (uint32_t k = 0u; k < g_n_out; k++) {
        count(k < sent ? &s->frames_out : &s->tx_failed);
    }
    count(&s->bursts_out);
    g_n_out = 0u;
}

/* One frame into the node, its answers held for the burst's send. */
static void take(image_loop_t *l, const adcs_can_frame_t *f)
{
    if (IMAGE_BURST_OUT - g_n_out < IMAGE_OUT_CAP) {
        send_held();
    }
    adcs_can_frame_t *out = &g_out[g_n_out];
    uint32_t n_out = 0u;
    const bool is_tick = f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID;
    const bool was_operational = l->node->nmt == (uint8_t)FSW_NMT_OPERATIONAL;
    const uint64_t t0 = adcs_port_mcu_ticks();
    const adcs_status_t st = l->rx(l->node, f, out, IMAGE_OUT_CAP, &n_out);
    const uint64_t dt = adcs_port_mcu_ticks() - t0;
    volatile image_loop_stats_t *s = &image_loop_stats;
    count(&s->frames_in);
    if (st != ADCS_OK) {
        count(&s->node_errors);
    }
    if (is_tick) {
        bool sync = false;
        for (uint32_t k = 0u; k < n_out; k++) {
            sync = sync || out[k].id == ADCS_ICD_SYNC_FRAME_ID;
        }
        account_tick(dt, was_operational, sync);
    }
    g_n_out += n_out;
    if (is_tick && !l->wdog_on) {
        l->wdog_on = adcs_port_mcu_wdog_start(IMAGE_WDOG_US) == ADCS_OK;
    }
}

static void kick(image_loop_t *l)
{
    if (l->wdog_on) {
        adcs_port_mcu_wdog_kick();
        count(&image_loop_stats.wdog_kicks);
    }
}

void image_loop_run(image_loop_t *l)
{
    for (;;) {
        uint32_t n = 0u;
        const adcs_status_t st = adcs_port_can_recv_burst(IMAGE_IFC, g_in, IMAGE_BURST_IN, &n,
                                                          IMAGE_WAIT_US);
        kick(l);
        image_loop_stats.channel_opens = adcs_port_mcu_channel_opens();
        if (adcs_port_mcu_channel_opens() != l->opens && adcs_port_mcu_channel_open()) {
            send_bootup(l);
        }
        if (st != ADCS_OK) {
            continue; /* timeout, or counted by the port */
        }
        volatile image_loop_stats_t *s = &image_loop_stats;
        count(&s->bursts_in);
        s->burst_in_max = n > s->burst_in_max ? n : s->burst_in_max;
        for (uint32_t k = 0u; k < n; k++) {
            take(l, &g_in[k]);
            kick(l);
        }
        send_held();
    }
}
