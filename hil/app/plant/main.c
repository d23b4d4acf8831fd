/*
 * adcs-plant: the plant node of a HIL session. The harness (hil/harness.h: plant, emulated
 * boards, bus model, ground node, faults) facing the flight node adcs-fsw, or any CANopen
 * node 1 that speaks the ICD, across a SocketCAN bus (hil/link.h: the socket link). Same
 * engine, parameters, command line and session loop (hil/session.h) as adcs-sil, so that the
 * session reproduces adcs-sil's bus log and plant trajectory byte for byte.
 *
 * Real time (--real-time, hil/realtime.h): paced against absolute monotonic deadlines, the
 * flight node on its own clock, coupled only through the flight ICD.
 *
 * Lock-step (default, hil/lockstep.h): the barrier is made of bus frames only. Each tick the harness sends
 * (HARNESS_TIME, with the frames the model delivered to the flight node before it) goes out
 * in one batched send, and the plant waits for the frame that closes the node's answer (SYNC,
 * OBC_ATT, an SDO reply) at most --link-timeout-ms of wall time: a wait that expires is a
 * counted timeout, and a cycle without MTQ_CMD a lock-step miss.
 *
 * Writes DIR/bus.log, DIR/plant.csv and DIR/plant-stats.txt (in real time also
 * DIR/rt-cycles.csv and DIR/rt-syncs.csv, hil/realtime.h), each under a temporary name
 * (".part") renamed when complete. SIGINT, SIGTERM and SIGHUP end the run at the next cycle:
 * the files are completed, the statistics say "interrupted 1", the exit status is 130.
 * Progress on stderr every --progress-s simulated seconds (0: none).
 */
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "hil/harness.h"
#include "hil/link.h"
#include "hil/lockstep.h"
#include "hil/realtime.h"
#include "hil/rtprep.h"
#include "hil/score.h"
#include "hil/session.h"
#include "hil/stop.h"

#define IFC 0u
/* Waits for the flight node that expire in a row before the session is given up. */
#define NODE_LOST_TIMEOUTS 3u

typedef struct {
    const hil_session_t *s;
    uint64_t w_start;           /* the loop's start [us, wall] */
    double dur;                 /* the session [s, simulated] */
    uint64_t prog_every;        /* progress every this many cycles (0: none) */
    bool node_lost;
} loop_t;

/* At most --pace x real time: a ground tool on the bus can follow. */
static void pace(void *ctx, const hil_harness_t *h, uint32_t k)
{
    const loop_t *l = ctx;
    if (l->s->o.pace > 0.0 && !l->s->o.real_time) {
        adcs_port_sleep_until_us(l->w_start +
                                 (uint64_t)((double)k * (double)h->cfg.sc.control_period_us / l->s->o.pace));
    }
}

/* The node lost ends the session; progress every --progress-s. */
static bool after(void *ctx, const hil_harness_t *h, uint32_t k)
{
    loop_t *l = ctx;
    if (h->cnt.timeouts_in_row >= NODE_LOST_TIMEOUTS) {
        fprintf(stderr, "adcs-plant: the flight node stopped answering (%u waits of %u ms in a "
                        "row at t = %.1f s): the session ends here\n",
                (unsigned)h->cnt.timeouts_in_row, (unsigned)l->s->o.link_timeout_ms,
                (double)k * (double)h->cfg.sc.control_period_us * 1e-6);
        l->node_lost = true;
        return false;
    }
    if (l->prog_every != 0u && k % l->prog_every == 0u) {
        const double wall = (double)(adcs_port_time_us() - l->w_start) * 1e-6;
        const double sim = (double)k * (double)h->cfg.sc.control_period_us * 1e-6;
        fprintf(stderr, "adcs-plant: t = %.0f / %.0f s simulated, %.1f s wall, %.1fx real time, "
                        "%" PRIu64 " frames, %" PRIu64 " misses\n",
                sim, l->dur, wall, wall > 0.0 ? sim / wall : 0.0, h->bus.delivered, h->cnt.misses);
    }
    return true;
}

int main(int argc, char **argv)
{
    static hil_session_t s; /* large: static storage */
    static hil_harness_t h;
    static hil_link_socket_t lsock;
    static hil_lockstep_t ls;
    static hil_rt_t rt;
    int rc = hil_session_setup(&s, argc, argv, "adcs-plant", true);
    if (rc >= 0) {
        return rc;
    }
    const hil_runopts_t *o = &s.o;
    static char logbuf[1 << 20], csvbuf[1 << 20]; /* few writes through hostfs */
    (void)setvbuf(s.hc.bus_log, logbuf, _IOFBF, sizeof logbuf);
    (void)setvbuf(s.hc.csv, csvbuf, _IOFBF, sizeof csvbuf);
    if (adcs_port_can_open(IFC, o->can, 0, 0u) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: cannot open %s\n", o->can);
        return 1;
    }
    (void)adcs_port_linux_set_rcvbuf(IFC, 8388608u); /* 8 MiB; best effort (adcs/port_linux.h) */
    adcs_port_linux_set_stamps(IFC, 0); /* lock-step: time is the harness's */
    lsock.ifc = IFC;
    lsock.timeout_us = o->link_timeout_ms * 1000u;
    /* real time: paced by the wall clock, receive stamps on (hil/realtime.h) */
    const hil_clock_t clock = o->real_time ? hil_rt_clock(&rt, &lsock)
                                           : hil_lockstep_clock(&ls, hil_link_socket(&lsock));
    char err[300];
    if (hil_harness_init(&h, &s.hc, clock, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: %s\n", err);
        return 1;
    }
    if (!o->real_time) {
        (void)adcs_port_linux_sched_batch(); /* one wake-up a burst (adcs/port_linux.h) */
    }
    hil_rtprep_t prep; /* the class, locking and CPUs the runner asked for (hil/rtprep.h) */
    hil_rtprep_apply(&prep, "adcs-plant");
    if (o->real_time) {
        rt.node_wait_ms = (uint32_t)(o->node_wait_s * 1000.0);
        /* the runner starts the flight node on this line: its boot-up frame comes after */
        fprintf(stderr, "adcs-plant: listening on %s\n", o->can);
    }
    hil_stop_on_signals();
    signal(SIGPIPE, SIG_IGN);
    volatile const sig_atomic_t *stop = hil_stop_flag();

    const double period_us = (double)s.hc.sc.control_period_us;
    loop_t l = {&s, adcs_port_time_us(), (double)s.hc.n_cycles * period_us * 1e-6,
                o->progress_s > 0.0 ? (uint64_t)llround(o->progress_s * 1e6 / period_us) : 0u, false};
    const hil_session_hooks_t hooks = {pace, after, &l};
    uint32_t k = 1u;
    rc = hil_session_run(&s, &h, &hooks, &k);
    if (rc == 0 && o->real_time && !*stop) {
        /* the runner stops the flight node, then this process (hil/realtime.h) */
        fprintf(stderr, "adcs-plant: cycles done, listening until stopped\n");
        hil_rt_linger(&rt, &h, stop, 60000u);
    }
    if (rc == 0) {
        hil_harness_finish(&h);
    }
    const bool interrupted = *stop != 0 && k < s.hc.n_cycles;
    const double wall_s = (double)(adcs_port_time_us() - l.w_start) * 1e-6;
    hil_out_t stats;
    FILE *st = hil_out_open(&stats, o->out_dir, "plant-stats.txt");
    if (st != 0) {
        adcs_can_counters_t pc;
        memset(&pc, 0, sizeof pc);
        (void)adcs_port_can_counters(IFC, &pc);
        fprintf(st, "mode %s\n", o->real_time ? "real-time" : "lock-step");
        fprintf(st, "interrupted %d\n", interrupted ? 1 : 0);
        fprintf(st, "start_failed %d\n", rc != 0 && h.cnt.cycles_run == 0u ? 1 : 0);
        fprintf(st, "node_lost %d\n", l.node_lost ? 1 : 0);
        fprintf(st, "sim_s %.1f\n", (double)k * (double)s.hc.sc.control_period_us * 1e-6);
        fprintf(st, "wall_s %.3f\n", wall_s);
        hil_harness_print(&h, st);
        hil_rtprep_print(&prep, st);
        if (o->real_time) {
            /* every cycle's and every SYNC's figures first (the print sorts them) */
            hil_out_t cyc, syn;
            FILE *fc = hil_out_open(&cyc, o->out_dir, "rt-cycles.csv");
            FILE *fs = hil_out_open(&syn, o->out_dir, "rt-syncs.csv");
            if (fc != 0) {
                hil_rt_write_cycles(&h, &rt, fc);
            }
            if (fs != 0) {
                hil_rt_write_syncs(&rt, fs);
            }
            if (fc == 0 || fs == 0 || hil_out_close(&cyc, true) != 0 || hil_out_close(&syn, true) != 0) {
                fprintf(stderr, "adcs-plant: cannot write the real-time records into %s\n", o->out_dir);
                rc = 1;
            }
            hil_rt_print(&h, &rt, st);
        }
        fprintf(st, "link_sent %" PRIu64 "\nlink_received %" PRIu64 "\nlink_send_failures %" PRIu64
                    "\nlink_send_calls %" PRIu64 "\nlink_recv_calls %" PRIu64 "\n",
                lsock.sent, lsock.received, lsock.send_failures, lsock.send_calls, lsock.recv_calls);
        struct rusage ru;
        if (getrusage(RUSAGE_SELF, &ru) == 0) {
            fprintf(st, "ctx_voluntary %ld\nctx_involuntary %ld\ncpu_user_s %.3f\ncpu_sys_s %.3f\n",
                    ru.ru_nvcsw, ru.ru_nivcsw, (double)ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6,
                    (double)ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6);
        }
        fprintf(st, "port_tx_frames %" PRIu32 "\nport_rx_frames %" PRIu32 "\nport_rx_drops %" PRIu32
                    "\nport_tx_drops %" PRIu32 "\nport_tx_errors %" PRIu32 "\nport_rx_errors %" PRIu32
                    "\nport_err_frames %" PRIu32 "\nport_bus_off %" PRIu32 "\n",
                pc.tx_frames, pc.rx_frames, pc.rx_drops, pc.tx_drops, pc.tx_errors, pc.rx_errors,
                pc.err_frames, pc.bus_off);
        if (hil_out_close(&stats, true) != 0) {
            rc = 1;
        }
    }
    if (hil_out_close(&s.log, true) != 0 || hil_out_close(&s.csv, true) != 0) {
        fprintf(stderr, "adcs-plant: cannot write into %s\n", o->out_dir);
        rc = 1;
    }
    (void)adcs_port_can_close(IFC);
    if (interrupted) {
        return 130;
    }
    return rc;
}
