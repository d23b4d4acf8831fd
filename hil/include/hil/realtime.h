/*
 * The harness in real time (adcs-plant --real-time; ARCHITECTURE.md "Time in a session", real
 * time): the plant is paced against absolute monotonic deadlines (cycle k starts at
 * wall0 + t_k, never "sleep dt after the work"), the flight node runs on its own clock and is
 * coupled to the plant only through the flight ICD, as it would be with real boards. The bus
 * model keeps simulated time equal to the wall clock less wall0: a frame the model delivers to
 * the flight node goes on the bus when its time comes, a frame from the bus enters the model at
 * its kernel receive time. No time frame is sent (the node's clock is its own).
 *
 * The start-up is the lock-step one in wall time: the plant waits, bounded, for the node's
 * boot-up frame or heartbeat, writes the parameters over SDO (each reply waited for, bounded),
 * commits and starts the node; model time 0 is then.
 *
 * Measured: cycle-start lateness (p50, p99, max, and every cycle's in rt-cycles.csv), the
 * SYNC period's deviation from the cycle (kernel receive stamps), the boards' reply latency to
 * each SYNC and the time from each SYNC to its torquer command (every SYNC's in rt-syncs.csv),
 * deadline misses (a SYNC whose command never came), commands later than the command phase +
 * 10 ms, cycles started a whole period late. The budgets these are held to are the session
 * runner's (hil/py/hil_session.py rt_deadlines).
 */
#ifndef HIL_REALTIME_H
#define HIL_REALTIME_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "hil/harness.h"
#include "hil/link.h"

#define HIL_RT_STATS_MAX 131072u

typedef struct hil_rt {
    hil_link_socket_t *link;    /* its interface, receive stamps on */
    uint32_t node_wait_ms;      /* how long to wait for the node's first frame */
    uint32_t reply_wait_ms;     /* ... for each SDO reply */
    uint64_t wall0_us;          /* model time 0 on CLOCK_MONOTONIC */
    uint64_t late_cycles;       /* cycles started a whole period late */
    uint32_t late_us[HIL_RT_STATS_MAX];
    uint32_t n_late;
    uint32_t sync_dev_us[HIL_RT_STATS_MAX];
    uint32_t n_sync_dev;
    uint64_t last_sync_rx_us;
    bool have_sync_rx;
    uint64_t tx_failed;
    /* the node's cycles, SYNC to MTQ_CMD (model time) */
    bool sync_open;
    uint64_t sync_t_us;
    uint64_t deadline_misses;   /* a SYNC followed by the next SYNC without a command */
    uint64_t cmd_late;          /* a command later than the command phase + 10 ms */
    uint32_t cmd_lat_us[HIL_RT_STATS_MAX];
    uint32_t n_cmd_lat;
    uint64_t cycles_without_cmd; /* plant cycles with no command in them */
    /* per SYNC of the node's cycles (rt-syncs.csv): its model time, how many board frames
     * answered it and the latest of them (wall time from the SYNC's kernel receive stamp to
     * the board frame's send, or to a real board's frame's receive stamp), the command's
     * latency (model time, -1 when none came) */
    uint32_t n_sync;
    uint64_t sync_at_us[HIL_RT_STATS_MAX];
    uint16_t sync_replies[HIL_RT_STATS_MAX];
    uint32_t sync_reply_max_us[HIL_RT_STATS_MAX];
    int32_t sync_cmd_us[HIL_RT_STATS_MAX];
    bool in_cycles;             /* between the start-up and the last cycle's end */
    uint64_t start_model_us;    /* model time at the start-up's end */
    uint64_t catchup_cycles;    /* cycles before it: run at once, not paced, not late */
} hil_rt_t;

/* The real-time clock (hil/harness.h hil_clock_t) on link (its receive stamps on), its state
 * in rt (initialised here; the waits may be set before the start). */
hil_clock_t hil_rt_clock(hil_rt_t *rt, hil_link_socket_t *link);

/* After the last cycle: the flight node runs on its own clock and goes on sending; the plant
 * keeps taking the bus's frames into its log until *stop is set (the runner stops the node,
 * then the plant), at most max_ms. */
void hil_rt_linger(hil_rt_t *rt, hil_harness_t *h, volatile const sig_atomic_t *stop, uint32_t max_ms);

/* The percentiles and counts, "name value" lines (sorts the recorded figures: write the
 * records first). */
void hil_rt_print(const hil_harness_t *h, hil_rt_t *rt, FILE *out);

/* The records, CSV with a header: per cycle "k,t_s,start_late_us" (cycles), per SYNC
 * "n,t_s,replies,reply_max_us,cmd_us" (syncs). */
void hil_rt_write_cycles(const hil_harness_t *h, const hil_rt_t *rt, FILE *out);
void hil_rt_write_syncs(const hil_rt_t *rt, FILE *out);

#endif /* HIL_REALTIME_H */
