/*
 * The harness in real time (hil/realtime.h).
 */
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "engine.h"
#include "hil/realtime.h"

#define RX_BATCH 64u

/* Model time now [us]. */
static uint64_t now_model(const hil_rt_t *rt)
{
    const uint64_t w = adcs_port_time_us();
    return w > rt->wall0_us ? w - rt->wall0_us : 0u;
}

/* A board's answer to SYNC (ICD: the measurements of the boards that SYNC samples). */
static bool is_sync_reply(uint32_t id)
{
    return id == ADCS_ICD_MAG_MEAS_FRAME_ID || id == ADCS_ICD_ASB_GYRO_FRAME_ID ||
           id == ADCS_ICD_CSS_MEAS_FRAME_ID || id == ADCS_ICD_ASB_QUAT_FRAME_ID;
}

/* A board frame answering the open SYNC, at wall time w_us (CLOCK_MONOTONIC). */
static void note_reply(hil_rt_t *rt, uint64_t w_us)
{
    if (!rt->in_cycles || rt->n_sync == 0u || rt->n_sync > HIL_RT_STATS_MAX) {
        return;
    }
    const uint32_t i = rt->n_sync - 1u;
    const uint64_t d = w_us > rt->last_sync_rx_us ? w_us - rt->last_sync_rx_us : 0u;
    const uint32_t d32 = d > UINT32_MAX ? UINT32_MAX : (uint32_t)d;
    if (rt->sync_replies[i] < UINT16_MAX) {
        rt->sync_replies[i]++;
    }
    if (d32 > rt->sync_reply_max_us[i]) {
        rt->sync_reply_max_us[i] = d32;
    }
}

/* The model delivers f to the flight node: on the bus now, its time has come. */
static void to_node(void *ctx, hil_harness_t *h, const adcs_can_frame_t *f)
{
    hil_rt_t *rt = ctx;
    (void)h;
    uint32_t sent = 0u;
    (void)adcs_port_can_send_burst(rt->link->ifc, f, 1u, 20000u, &sent);
    if (sent == 1u && is_sync_reply(f->id)) {
        note_reply(rt, adcs_port_time_us());
    }
    rt->link->send_calls++;
    rt->link->sent += sent;
    if (sent != 1u) {
        rt->tx_failed++;
        rt->link->send_failures++;
    }
}

/* Frames from the bus into the model at their receive time (never before the model's
 * present); waits at most timeout_us for the first. Returns how many came. */
static uint32_t take(hil_rt_t *rt, hil_harness_t *h, uint32_t timeout_us)
{
    adcs_can_frame_t f[RX_BATCH];
    uint32_t n = 0u;
    if (adcs_port_can_recv_burst(rt->link->ifc, f, RX_BATCH, &n, timeout_us) != ADCS_OK) {
        return 0u;
    }
    rt->link->recv_calls++;
    rt->link->received += n;
    for (uint32_t k = 0u; k < n; k++) {
        adcs_can_frame_t g = f[k];
        uint64_t t = g.t_us > rt->wall0_us ? g.t_us - rt->wall0_us : 0u;
        if (g.id == ADCS_ICD_SYNC_FRAME_ID) {
            /* the SYNC period against the cycle, from the kernel's stamps */
            if (rt->have_sync_rx && rt->n_sync_dev < HIL_RT_STATS_MAX && h->started) {
                const uint64_t d = g.t_us - rt->last_sync_rx_us;
                const uint64_t dev = d > h->cycle_us ? d - h->cycle_us : h->cycle_us - d;
                rt->sync_dev_us[rt->n_sync_dev++] = dev > UINT32_MAX ? UINT32_MAX : (uint32_t)dev;
            }
            rt->last_sync_rx_us = g.t_us;
            rt->have_sync_rx = true;
            if (rt->in_cycles && h->started) {
                if (rt->n_sync < HIL_RT_STATS_MAX) {
                    rt->sync_at_us[rt->n_sync] = t;
                    rt->sync_replies[rt->n_sync] = 0u;
                    rt->sync_reply_max_us[rt->n_sync] = 0u;
                    rt->sync_cmd_us[rt->n_sync] = -1;
                }
                rt->n_sync++;
            }
        } else if (is_sync_reply(g.id) && !hil_is_flight_id(g.id)) {
            note_reply(rt, g.t_us); /* a real board's answer, at its receive stamp */
        }
        if (t < h->bus.free_us) {
            t = h->bus.free_us;
        }
        g.t_us = t;
        if (!hil_is_flight_id(g.id)) {
            /* another node's frame (a ground tool, a real board): already on the bus, logged */
            hil_h_other_frame(h, &g);
            if (h->cfg.bus_log != 0) {
                hil_candump_write(h->cfg.bus_log, h->bus.ifname, &g);
            }
            continue;
        }
        if (g.id == ADCS_ICD_SYNC_FRAME_ID && h->started) {
            /* the node's own cycle: a SYNC whose command never came is a deadline miss */
            if (rt->sync_open) {
                rt->deadline_misses++;
            }
            rt->sync_open = true;
            rt->sync_t_us = t;
        } else if (g.id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
            h->cmd_seen = true;
            if (rt->sync_open) {
                rt->sync_open = false;
                const uint64_t lat = t - rt->sync_t_us;
                rt->cmd_late += lat > (uint64_t)h->cmd_phase_us + 10000u ? 1u : 0u;
                if (rt->n_cmd_lat < HIL_RT_STATS_MAX) {
                    rt->cmd_lat_us[rt->n_cmd_lat++] = lat > UINT32_MAX ? UINT32_MAX : (uint32_t)lat;
                }
                if (rt->in_cycles && rt->n_sync > 0u && rt->n_sync <= HIL_RT_STATS_MAX) {
                    rt->sync_cmd_us[rt->n_sync - 1u] = lat > INT32_MAX ? INT32_MAX : (int32_t)lat;
                }
            }
        }
        h->cnt.flight_frames++;
        hil_h_model_send(h, h->node_obc, &g);
    }
    return n;
}

/* Delivers the model's frames whose time has come. */
static void deliver_due(hil_rt_t *rt, hil_harness_t *h, uint64_t t_end_us)
{
    const uint64_t now = now_model(rt);
    for (uint32_t guard = 0u; guard < 100000u; guard++) {
        hil_h_babble(h, t_end_us);
        uint64_t t_frame;
        if (!hil_bus_peek_us(&h->bus, &t_frame) || t_frame > now || t_frame >= t_end_us) {
            return;
        }
        (void)hil_bus_deliver_one(&h->bus);
    }
}

/* Takes the bus's frames into the model until *flag is set or the wait bound expires. */
static void await(void *ctx, hil_harness_t *h, const bool *flag)
{
    hil_rt_t *rt = ctx;
    const uint32_t wait_ms = h->booted ? rt->reply_wait_ms : rt->node_wait_ms;
    const uint64_t deadline = adcs_port_time_us() + (uint64_t)wait_ms * 1000u;
    for (uint32_t guard = 0u; guard < 100000u && !*flag; guard++) {
        const uint64_t w = adcs_port_time_us();
        if (w >= deadline) {
            h->cnt.link_timeouts++;
            return;
        }
        (void)take(rt, h, (uint32_t)(deadline - w));
        /* the start-up runs at model time of the bus (no wall pacing yet) */
        hil_h_drain(h);
    }
}

/* The node's boot-up frame or heartbeat says it is there (a bounded wait): it runs on its own
 * clock. */
static void boot(void *ctx, hil_harness_t *h)
{
    await(ctx, h, &h->node_seen);
    h->booted = h->node_seen;
}

/* The node was started: model time runs on the wall clock from here. */
static void started(void *ctx, hil_harness_t *h)
{
    hil_rt_t *rt = ctx;
    /* Model time continues from where the start-up's frames left the bus, or from just before
     * t_1 if that is later: the node's first SYNC follows its start at once, so its cycles then
     * begin with the plant's (the two clocks are free-running from here; the pairing of SYNC
     * and command, below, does not depend on their phase). */
    const uint64_t lead = h->cycle_us - 2000u;
    const uint64_t t = h->bus.free_us > lead ? h->bus.free_us : lead;
    rt->wall0_us = adcs_port_time_us() - t;
    rt->start_model_us = t;
    rt->in_cycles = true;
}

static adcs_status_t cycle(void *ctx, hil_harness_t *h, uint32_t k)
{
    hil_rt_t *rt = ctx;
    const uint64_t t_k = (uint64_t)k * h->cycle_us, t_next = t_k + h->cycle_us;
    /* cycle k starts at the absolute deadline wall0 + t_k; meanwhile the bus is served */
    for (uint32_t guard = 0u; guard < 100000u; guard++) {
        const uint64_t m = now_model(rt);
        if (m >= t_k) {
            break;
        }
        (void)take(rt, h, (uint32_t)(t_k - m));
        deliver_due(rt, h, t_k);
    }
    const uint64_t late = now_model(rt) - t_k;
    if (t_k < rt->start_model_us) {
        /* a cycle whose time the start-up's frames had already passed (the SDO upload runs at
         * the bus model's time): run at once to catch up, before the node's first SYNC; not a
         * paced cycle, so not a late one (counted) */
        rt->catchup_cycles++;
    } else {
        if (late >= h->cycle_us) {
            rt->late_cycles++;
        }
        if (rt->n_late < HIL_RT_STATS_MAX) {
            rt->late_us[rt->n_late++] = late > UINT32_MAX ? UINT32_MAX : (uint32_t)late;
        }
    }
    adcs_status_t st = hil_h_begin_cycle(h, k);
    if (st != ADCS_OK) {
        return st;
    }
    /* the cycle: model frames when their time comes, the bus's frames as they come */
    for (uint32_t guard = 0u; guard < 1000000u; guard++) {
        deliver_due(rt, h, t_next);
        const uint64_t m = now_model(rt);
        if (m >= t_next) {
            break;
        }
        uint64_t t_frame = t_next;
        if (hil_bus_peek_us(&h->bus, &t_frame) && t_frame > t_next) {
            t_frame = t_next;
        }
        const uint64_t wait = t_frame > m ? t_frame - m : 0u;
        (void)take(rt, h, (uint32_t)(wait > 50000u ? 50000u : wait));
    }
    if (!h->cmd_seen) {
        rt->cycles_without_cmd++; /* the two clocks' phase: counted, not a miss */
    }
    return hil_h_end_cycle(h);
}

static void finish(void *ctx, hil_harness_t *h)
{
    (void)ctx;
    hil_h_drain(h); /* what is still on the bus model goes on the bus */
}

hil_clock_t hil_rt_clock(hil_rt_t *rt, hil_link_socket_t *link)
{
    memset(rt, 0, sizeof(*rt));
    rt->link = link;
    rt->node_wait_ms = 5000u;
    rt->reply_wait_ms = 1000u;
    rt->wall0_us = adcs_port_time_us();
    adcs_port_linux_set_stamps(link->ifc, 1);
    return (hil_clock_t){.paced = true, .ctx = rt, .to_node = to_node, .boot = boot,
                         .await = await, .started = started, .cycle = cycle, .finish = finish};
}

void hil_rt_linger(hil_rt_t *rt, hil_harness_t *h, volatile const sig_atomic_t *stop, uint32_t max_ms)
{
    rt->in_cycles = false; /* what the node sends from here is not a cycle of the session */
    const uint64_t end = adcs_port_time_us() + (uint64_t)max_ms * 1000u;
    for (uint32_t guard = 0u; guard < 1000000u && !*stop; guard++) {
        const uint64_t w = adcs_port_time_us();
        if (w >= end) {
            break;
        }
        (void)take(rt, h, 50000u);
        deliver_due(rt, h, UINT64_MAX);
    }
    /* what came in the last instant */
    while (take(rt, h, 0u) > 0u) {
    }
}

static int cmp_u32(const void *x, const void *y)
{
    const uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

static void pct(FILE *o, const char *name, uint32_t *v, uint32_t n)
{
    if (n == 0u) {
        return;
    }
    qsort(v, n, sizeof v[0], cmp_u32);
    fprintf(o, "%s_n %" PRIu32 "\n%s_p50_us %" PRIu32 "\n%s_p99_us %" PRIu32 "\n%s_max_us %" PRIu32 "\n",
            name, n, name, v[n / 2u], name, v[(n * 99u) / 100u], name, v[n - 1u]);
}

void hil_rt_write_cycles(const hil_harness_t *h, const hil_rt_t *rt, FILE *o)
{
    fprintf(o, "k,t_s,start_late_us\n");
    for (uint32_t i = 0u; i < rt->n_late; i++) {
        /* the paced cycles follow the catch-up ones: cycle k = catch-up + i + 1 */
        const uint64_t k = rt->catchup_cycles + i + 1u;
        fprintf(o, "%" PRIu64 ",%.6f,%" PRIu32 "\n", k, (double)(k * h->cycle_us) * 1e-6, rt->late_us[i]);
    }
}

void hil_rt_write_syncs(const hil_rt_t *rt, FILE *o)
{
    fprintf(o, "n,t_s,replies,reply_max_us,cmd_us\n");
    const uint32_t n = rt->n_sync < HIL_RT_STATS_MAX ? rt->n_sync : HIL_RT_STATS_MAX;
    for (uint32_t i = 0u; i < n; i++) {
        fprintf(o, "%" PRIu32 ",%.6f,%u,%" PRIu32 ",%" PRId32 "\n", i, (double)rt->sync_at_us[i] * 1e-6,
                (unsigned)rt->sync_replies[i], rt->sync_reply_max_us[i], rt->sync_cmd_us[i]);
    }
}

void hil_rt_print(const hil_harness_t *h, hil_rt_t *rt, FILE *o)
{
    fprintf(o, "rt_cycle_us %" PRIu64 "\nrt_cmd_phase_us %" PRIu64 "\n", h->cycle_us, h->cmd_phase_us);
    fprintf(o, "rt_start_model_us %" PRIu64 "\nrt_catchup_cycles %" PRIu64 "\n", rt->start_model_us,
            rt->catchup_cycles);
    fprintf(o, "rt_syncs %" PRIu32 "\nrt_records_full %d\n", rt->n_sync,
            rt->n_sync > HIL_RT_STATS_MAX || rt->n_late >= HIL_RT_STATS_MAX ? 1 : 0);
    fprintf(o, "deadline_misses %" PRIu64 "\n", rt->deadline_misses);
    fprintf(o, "commands_late %" PRIu64 "\n", rt->cmd_late);
    fprintf(o, "plant_cycles_without_cmd %" PRIu64 "\n", rt->cycles_without_cmd);
    fprintf(o, "late_cycles %" PRIu64 "\n", rt->late_cycles);
    fprintf(o, "rt_tx_failed %" PRIu64 "\n", rt->tx_failed);
    pct(o, "cycle_late", rt->late_us, rt->n_late);
    pct(o, "sync_period_dev", rt->sync_dev_us, rt->n_sync_dev);
    pct(o, "cmd_after_sync", rt->cmd_lat_us, rt->n_cmd_lat);
}
