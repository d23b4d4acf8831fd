/*
 * The lock-step clock (hil/lockstep.h).
 */
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_core.h"
#include "adcs/fsw_node.h"
#include "engine.h"
#include "hil/lockstep.h"

/* A tick for the flight node's clock: HARNESS_TIME (k, t, grant), closing its answer with
 * `closing` (a granted tick: the cycle start's SYNC, after the command phase's OBC_ATT). */
static void send_tick(hil_lockstep_t *ls, hil_harness_t *h, uint64_t t_us, uint16_t closing, bool grant)
{
    for (int i = 0; i < h->cfg.n_faults; i++) {
        hil_fault_t *x = &h->cfg.faults[i];
        if (x->kind == HIL_FAULT_TIME_DROP && hil_fault_active(x, t_us) && h->started) {
            x->frames++;
            return;
        }
    }
    const struct adcs_icd_harness_time_t ht = {.harness_time_tick = h->k & 0x7FFFFFu,
                                               .harness_time_grant = grant ? 1u : 0u,
                                               .harness_time_t = t_us};
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    f.t_us = t_us;
    (void)adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data));
    ls->closing = closing;
    ls->answer_t_us = t_us;
    ls->tick_pending = true;
    ls->tick_grant = grant;
    hil_h_model_send(h, h->node_harness, &f);
}

/* ---- the link ------------------------------------------------------------------------------ */

/* Where a flight frame answering at t goes in the model (the delays the node stamps with). */
static uint64_t flight_stamp(uint16_t id, uint64_t t_us)
{
    if (id == ADCS_ICD_OBC_TLM_FRAME_ID) {
        return t_us + FSW_CORE_TLM_DELAY_US;
    }
    if (id == ADCS_ICD_OBC_EST_FRAME_ID) {
        return t_us + FSW_CORE_EST_DELAY_US;
    }
    if (id == ADCS_ICD_OBC_FDIR_FRAME_ID) {
        return t_us + FSW_CORE_FDIR_DELAY_US;
    }
    if (id == ADCS_ICD_OBC_ATT_FRAME_ID) {
        return t_us + FSW_NODE_ATT_DELAY_US;
    }
    return t_us;
}

/* What the node may send in answer to a burst closed by `closing`: each listed identifier at
 * most its count. Anything else of the node's identifiers is unexpected, but for its
 * emergencies, its configuration requests to the boards, and SDO replies to requests another
 * node made (a ground tool). */
static bool expected(hil_harness_t *h, uint16_t closing, uint16_t id, uint32_t seen[4])
{
    static const uint16_t start[] = {ADCS_ICD_OBC_HEARTBEAT_FRAME_ID, ADCS_ICD_SYNC_FRAME_ID};
    static const uint16_t cmd[] = {ADCS_ICD_MTQ_CMD_FRAME_ID, ADCS_ICD_OBC_TLM_FRAME_ID,
                                   ADCS_ICD_OBC_ATT_FRAME_ID, ADCS_ICD_OBC_EST_FRAME_ID};
    const uint16_t *ids = 0;
    uint32_t n = 0u;
    if (closing == ADCS_ICD_SYNC_FRAME_ID) {
        ids = start;
        n = 2u;
    } else if (closing == ADCS_ICD_OBC_ATT_FRAME_ID) {
        ids = cmd;
        n = 4u;
    } else if (closing == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID || closing == ADCS_ICD_OBC_SDO_TX_FRAME_ID) {
        ids = &closing;
        n = 1u;
    }
    for (uint32_t k = 0u; k < n; k++) {
        if (ids[k] == id && seen[k] == 0u) {
            seen[k] = 1u;
            return true;
        }
    }
    if (id == ADCS_ICD_OBC_EMCY_FRAME_ID || id == ADCS_ICD_OBC_FDIR_FRAME_ID ||
        (id >= ADCS_ICD_MAG_CFG_REQ_FRAME_ID && id <= ADCS_ICD_CSS_CFG_REQ_FRAME_ID)) {
        return true; /* events: an emergency, a fault-management event (fsw/fdir) */
    }
    if (id == ADCS_ICD_OBC_SDO_TX_FRAME_ID && h->foreign_sdo > 0u) {
        h->foreign_sdo--;
        return true;
    }
    return false;
}

/* The burst goes to the flight node; its answer comes back into the model at answer_t_us.
 * Returns the link's status. */
static adcs_status_t exchange(hil_lockstep_t *ls, hil_harness_t *h, uint16_t closing, uint64_t answer_t_us)
{
    /* A granted tick: the answer is the command phase's, closed by OBC_ATT, then the next
     * cycle start's, closed by SYNC, which the model takes when it reaches that tick. */
    const bool granted = ls->granting;
    ls->granting = false;
    uint32_t n_rx = 0u;
    adcs_status_t st = ls->link.exchange(ls->link.ctx, ls->burst, ls->n_burst, closing, ls->rx,
                                        HIL_BUS_QUEUE, &n_rx);
    h->cnt.exchanges++;
    ls->n_burst = 0u;
    if (st == ADCS_E_TIMEOUT) {
        h->cnt.link_timeouts++;
        h->cnt.timeouts_in_row++;
    } else if (st != ADCS_OK) {
        h->cnt.link_errors++;
    } else {
        h->cnt.timeouts_in_row = 0u;
    }
    uint32_t seen[4] = {0u, 0u, 0u, 0u}, seen_ahead[4] = {0u, 0u, 0u, 0u};
    bool after = false; /* past the command phase's OBC_ATT */
    ls->n_ahead = 0u;
    ls->have_ahead = false;
    for (uint32_t k = 0u; k < n_rx; k++) {
        adcs_can_frame_t f = ls->rx[k].f;
        if (ls->rx[k].other || !hil_is_flight_id(f.id)) {
            /* another node's frame, already on the real bus: logged at the model's time */
            hil_h_other_frame(h, &f);
            f.t_us = h->bus.free_us;
            if (h->cfg.bus_log != 0) {
                hil_candump_write(h->cfg.bus_log, h->bus.ifname, &f);
            }
            continue;
        }
        if (granted && after && ls->n_ahead < 8u &&
            (f.id == ADCS_ICD_SYNC_FRAME_ID || f.id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID)) {
            /* the next cycle start's frames; anything else (an SDO reply to a ground tool, an
             * emergency) goes into the model now, as with two ticks */
            if (!expected(h, ADCS_ICD_SYNC_FRAME_ID, f.id, seen_ahead)) {
                h->cnt.unexpected++;
            }
            ls->ahead[ls->n_ahead++] = f; /* into the model at the granted tick */
            continue;
        }
        if (!expected(h, granted ? ADCS_ICD_OBC_ATT_FRAME_ID : closing, f.id, seen)) {
            h->cnt.unexpected++;
        }
        f.t_us = flight_stamp(f.id, answer_t_us);
        if (f.id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
            h->cmd_seen = true;
        }
        h->cnt.flight_frames++;
        hil_h_model_send(h, h->node_obc, &f);
        after = after || (granted && f.id == ADCS_ICD_OBC_ATT_FRAME_ID);
    }
    if (granted) {
        if (seen_ahead[1] != 0u) {
            ls->have_ahead = true;
            ls->ahead_t_us = h->t_k_us + h->cycle_us;
            h->cnt.grants++;
        } else {
            if (st == ADCS_E_TIMEOUT && after && h->cnt.grants == 0u) {
                /* the command phase complete, no cycle start after it: this node does not
                 * take grants; not a lost answer, and the two ticks from now on */
                h->cnt.link_timeouts--;
                h->cnt.timeouts_in_row--;
                h->cnt.grants_refused = 1u;
                ls->grants_off = true;
                st = ADCS_OK;
            }
            for (uint32_t k = 0u; k < ls->n_ahead; k++) {
                /* a cycle start without its SYNC: into the model now, as any answer */
                adcs_can_frame_t f = ls->ahead[k];
                f.t_us = flight_stamp(f.id, answer_t_us);
                h->cnt.flight_frames++;
                hil_h_model_send(h, h->node_obc, &f);
            }
            ls->n_ahead = 0u;
        }
    }
    return st;
}

/* What the node sent ahead for the cycle start at answer_t_us goes into the model now, as
 * the answer to that tick would have. */
static void take_ahead(hil_lockstep_t *ls, hil_harness_t *h)
{
    for (uint32_t k = 0u; k < ls->n_ahead; k++) {
        adcs_can_frame_t f = ls->ahead[k];
        f.t_us = flight_stamp(f.id, ls->answer_t_us);
        h->cnt.flight_frames++;
        hil_h_model_send(h, h->node_obc, &f);
    }
    ls->n_ahead = 0u;
    ls->have_ahead = false;
}

/* The model delivers a frame to the flight node: into the burst; a tick or a request ends it. */
static void to_node(void *ctx, hil_harness_t *h, const adcs_can_frame_t *f)
{
    hil_lockstep_t *ls = ctx;
    if (ls->n_burst >= HIL_BUS_QUEUE) {
        (void)exchange(ls, h, HIL_NO_CLOSING, h->bus.free_us); /* a flood: no answer is due */
    }
    ls->burst[ls->n_burst++] = *f;
    if (f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID && ls->tick_pending) {
        ls->tick_pending = false;
        if (ls->have_ahead && ls->closing == ADCS_ICD_SYNC_FRAME_ID &&
            ls->answer_t_us == ls->ahead_t_us) {
            /* granted: the node has answered this tick; the tick goes with the next burst */
            take_ahead(ls, h);
            return;
        }
        ls->have_ahead = false;
        ls->n_ahead = 0u;
        ls->granting = ls->tick_grant;
        (void)exchange(ls, h, ls->closing, ls->answer_t_us);
    } else if (f->id == ADCS_ICD_OBC_SDO_RX_FRAME_ID) {
        (void)exchange(ls, h, ADCS_ICD_OBC_SDO_TX_FRAME_ID, f->t_us);
    }
}

/* Whether the command-phase tick of this cycle may grant the node time to the next cycle
 * start t_k+1 (conservative synchronisation with lookahead, hil/README.md "Time grants"): only
 * if the model will deliver the node nothing before that tick but the boards' frames. Anything
 * else due in [t_cmd, t_k+1] shortens the grant to t_cmd (no grant): a fault's window (the
 * babbling node's frames, a dropped time frame), a frame of the ground node or of a babbling
 * node already queued, a node outside the model heard in this cycle or the last (a ground
 * tool), an SDO request of one not yet answered, a wait that expired. */
static bool grant_ok(hil_lockstep_t *ls, hil_harness_t *h, uint64_t t_cmd, uint64_t t_next)
{
    if (h->cfg.no_grants || ls->grants_off || !h->started ||
        h->k + 1u >= h->cfg.n_cycles) {
        return false; /* no grants; or no next cycle start in this session */
    }
    bool due = h->foreign_sdo > 0u || h->cnt.timeouts_in_row > 0u ||
               (h->other_k != 0u && h->other_k >= h->k);
    for (int i = 0; i < h->cfg.n_faults && !due; i++) {
        const hil_fault_t *x = &h->cfg.faults[i];
        due = x->t0_us <= t_next && t_cmd < x->t1_us;
    }
    for (uint32_t q = 0u; q < h->bus.n && !due; q++) {
        due = h->bus.q[q].src == (uint32_t)h->node_ground || h->bus.q[q].src == (uint32_t)h->node_babble;
    }
    if (due) {
        h->cnt.grants_shortened++;
    }
    return !due;
}

/* The cycle's events in time order until t_k+1: the command-phase tick goes in when the
 * model reaches t_k + command phase. */
static void run_events(hil_lockstep_t *ls, hil_harness_t *h, bool cmd_tick)
{
    const uint64_t t_next = h->t_k_us + h->cycle_us, t_cmd = h->t_k_us + h->cmd_phase_us;
    bool cmd_sent = !cmd_tick;
    for (uint32_t guard = 0u; guard < 200000u; guard++) {
        hil_h_babble(h, t_next);
        uint64_t t_frame = UINT64_MAX;
        const bool have = hil_bus_peek_us(&h->bus, &t_frame);
        const bool due = !cmd_sent && t_cmd < t_next;
        if (have && t_frame < t_next && (!due || t_frame <= t_cmd)) {
            (void)hil_bus_deliver_one(&h->bus);
        } else if (due) {
            cmd_sent = true;
            const bool grant = grant_ok(ls, h, t_cmd, t_next);
            send_tick(ls, h, t_cmd, grant ? ADCS_ICD_SYNC_FRAME_ID : ADCS_ICD_OBC_ATT_FRAME_ID, grant);
        } else {
            break;
        }
    }
}

static void boot(void *ctx, hil_harness_t *h)
{
    hil_lockstep_t *ls = ctx;
    send_tick(ls, h, 0u, ADCS_ICD_OBC_HEARTBEAT_FRAME_ID, false);
    hil_h_drain(h);
}

static void await(void *ctx, hil_harness_t *h, const bool *flag)
{
    /* the drain before this delivered the node's answer, or none is coming */
    (void)ctx;
    (void)h;
    (void)flag;
}

static void started(void *ctx, hil_harness_t *h)
{
    (void)ctx;
    (void)h;
}

static adcs_status_t cycle(void *ctx, hil_harness_t *h, uint32_t k)
{
    hil_lockstep_t *ls = ctx;
    adcs_status_t st = hil_h_begin_cycle(h, k);
    if (st != ADCS_OK) {
        return st;
    }
    send_tick(ls, h, h->t_k_us, ADCS_ICD_SYNC_FRAME_ID, false);
    run_events(ls, h, true);
    if (!h->cmd_seen) {
        h->cnt.misses++;
    }
    return hil_h_end_cycle(h);
}

static void finish(void *ctx, hil_harness_t *h)
{
    hil_lockstep_t *ls = ctx;
    /* what is still on the bus model: frames of the last cycle, late ones */
    ls->tick_pending = false;
    ls->have_ahead = false;
    hil_h_drain(h);
    if (ls->n_burst > 0u) {
        (void)exchange(ls, h, HIL_NO_CLOSING, h->bus.free_us);
    }
}

hil_clock_t hil_lockstep_clock(hil_lockstep_t *ls, hil_link_t link)
{
    memset(ls, 0, sizeof(*ls));
    ls->link = link;
    return (hil_clock_t){.paced = false, .ctx = ls, .to_node = to_node, .boot = boot,
                         .await = await, .started = started, .cycle = cycle, .finish = finish};
}
