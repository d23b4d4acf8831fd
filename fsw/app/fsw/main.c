/*
 * adcs-fsw: the flight application of the Linux onboard computer. The flight node
 * (adcs/fsw_node.h: object dictionary with its SDO server, NMT, the flight core and the law
 * the dictionary selects, of the number system this program was linked with) on the
 * SocketCAN port (adcs/port.h, fsw/port/linux), with one of two clocks:
 *
 *   --clock lockstep   (default) time comes from the bus: HARNESS_TIME frames are the node's
 *                      clock ticks (a lock-step harness, hil/harness.h). The loop is one
 *                      batched receive and one batched send per burst, no clock read.
 *   --clock monotonic  CLOCK_MONOTONIC since start-up; frames carry their kernel receive time,
 *                      the node is polled at its next wake-up, as against real boards. The
 *                      lateness of every SYNC against its schedule is recorded.
 *
 * Parameters arrive over SDO (0x601/0x581, fsw/od/adcs_obc.eds) and take effect on a commit;
 * the node boots pre-operational and runs once NMT-started. --params FILE is the node's
 * persistence: a set stored with 0x1010:1 ("save") is written there and is the boot set next
 * time (a stored set that fails its CRC or the node's checks is ignored, counted).
 *
 * Usage: adcs-fsw [--can IF] [--clock lockstep|monotonic] [--grants on|off] [--stats FILE] [--rcvbuf BYTES]
 *                 [--params FILE] [--serial N]
 * Runs until SIGINT/SIGTERM/SIGHUP, then writes its counters as "name value" lines to --stats
 * (a temporary file renamed) and exits 0.
 */
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"
#include "adcs/port.h"
#include "adcs/port_linux.h"

#define IFC 0u
#define BATCH 64u
#define OUT_CAP (BATCH + FSW_NODE_MIN_OUT + 8u)
#define SEND_TIMEOUT_US 20000u
#define MAX_LATE 131072u /* SYNC lateness samples kept (3.6 h at 10 Hz) */
#define PARAMS_MAGIC 0x50534441u /* "ADSP" */

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct {
    fsw_node_t node;
    const char *params_path;
    uint64_t bursts_in, frames_in, frames_out, tx_failed, node_errors;
    uint64_t stored_rejected;
    uint32_t late_us[MAX_LATE];
    uint32_t n_late;
    uint64_t late_over_cycle;
    bool no_grants;             /* --grants off */
} fsw_app_t;

static fsw_app_t g_app; /* large: static storage */

/* ---- persistence: the stored parameter set ------------------------------------------------- */

typedef struct {
    uint32_t magic, size, crc;
    fsw_params_t p;
} stored_t;

static adcs_status_t store(void *ctx, const fsw_params_t *p)
{
    const fsw_app_t *a = ctx;
    if (a->params_path == 0) {
        return ADCS_E_STATE;
    }
    stored_t s = {PARAMS_MAGIC, (uint32_t)sizeof(*p), od_crc32(0u, (const uint8_t *)p, sizeof(*p)), *p};
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", a->params_path);
    FILE *f = fopen(tmp, "wb");
    if (f == 0) {
        return ADCS_E_IO;
    }
    const bool ok = fwrite(&s, sizeof s, 1u, f) == 1u;
    if (fclose(f) != 0 || !ok || rename(tmp, a->params_path) != 0) {
        (void)remove(tmp);
        return ADCS_E_IO;
    }
    return ADCS_OK;
}

/* The stored set, if one is there and whole. */
static bool load(fsw_app_t *a, fsw_params_t *p)
{
    if (a->params_path == 0) {
        return false;
    }
    FILE *f = fopen(a->params_path, "rb");
    if (f == 0) {
        return false;
    }
    stored_t s;
    const bool got = fread(&s, sizeof s, 1u, f) == 1u && fgetc(f) == EOF;
    fclose(f);
    if (!got || s.magic != PARAMS_MAGIC || s.size != sizeof(s.p) ||
        s.crc != od_crc32(0u, (const uint8_t *)&s.p, sizeof(s.p))) {
        a->stored_rejected++;
        return false;
    }
    *p = s.p;
    return true;
}

/* ---- the loops ----------------------------------------------------------------------------- */

static void send_out(fsw_app_t *a, const adcs_can_frame_t *out, uint32_t n)
{
    if (n == 0u) {
        return;
    }
    uint32_t sent = 0u;
    (void)adcs_port_can_send_burst(IFC, out, n, SEND_TIMEOUT_US, &sent);
    a->frames_out += sent;
    a->tx_failed += n - sent;
}

static int run_lockstep(fsw_app_t *a)
{
    static adcs_can_frame_t in[BATCH], out[OUT_CAP];
    while (!g_stop) {
        uint32_t n = 0u;
        const adcs_status_t st = adcs_port_can_recv_burst(IFC, in, BATCH, &n, 200000u);
        if (st != ADCS_OK) {
            continue; /* a timeout, or an error the port counted */
        }
        a->bursts_in++;
        a->frames_in += n;
        for (uint32_t k = 0u; k < n && a->no_grants; k++) {
            if (in[k].id == ADCS_ICD_HARNESS_TIME_FRAME_ID && in[k].dlc == ADCS_ICD_HARNESS_TIME_LENGTH) {
                /* a node that does not take time grants: the bit is not read */
                struct adcs_icd_harness_time_t ht;
                (void)adcs_icd_harness_time_unpack(&ht, in[k].data, in[k].dlc);
                ht.harness_time_grant = 0u;
                (void)adcs_icd_harness_time_pack(in[k].data, &ht, sizeof(in[k].data));
            }
        }
        uint32_t m = 0u;
        if (fsw_node_rx(&a->node, 0u, in, n, out, OUT_CAP, &m) != ADCS_OK) {
            a->node_errors++;
        }
        send_out(a, out, m);
    }
    return 0;
}

static int cmp_u32(const void *x, const void *y)
{
    const uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

static void note_sync(fsw_app_t *a, uint32_t before_cycles, uint64_t due, uint64_t now)
{
    if (a->node.core.cycles == before_cycles || a->node.nmt != (uint8_t)FSW_NMT_OPERATIONAL ||
        before_cycles == 0u) {
        return;
    }
    const uint64_t late = now > due ? now - due : 0u;
    if (late >= a->node.core.cfg.cycle_us) {
        a->late_over_cycle++;
    }
    if (a->n_late < MAX_LATE) {
        a->late_us[a->n_late++] = late > UINT32_MAX ? UINT32_MAX : (uint32_t)late;
    }
}

static int run_monotonic(fsw_app_t *a)
{
    static adcs_can_frame_t in[BATCH], out[OUT_CAP];
    const uint64_t t0 = adcs_port_time_us();
    uint32_t m = 0u;
    if (fsw_node_poll(&a->node, 0u, out, OUT_CAP, &m) != ADCS_OK) {
        a->node_errors++;
    }
    send_out(a, out, m);
    while (!g_stop) {
        const uint64_t wake = fsw_node_next_wake_us(&a->node);
        uint64_t t = adcs_port_time_us() - t0;
        const uint64_t wait = wake > t ? wake - t : 0u;
        uint32_t n = 0u;
        const adcs_status_t st =
            adcs_port_can_recv_burst(IFC, in, BATCH, &n, (uint32_t)(wait > 50000u ? 50000u : wait));
        t = adcs_port_time_us() - t0;
        const uint64_t due = a->node.core.next_sync_us;
        const uint32_t before = a->node.core.cycles;
        if (st == ADCS_OK && n > 0u) {
            for (uint32_t k = 0u; k < n; k++) {
                in[k].t_us = in[k].t_us > t0 ? in[k].t_us - t0 : 0u;
            }
            a->bursts_in++;
            a->frames_in += n;
            if (fsw_node_rx(&a->node, t, in, n, out, OUT_CAP, &m) != ADCS_OK) {
                a->node_errors++;
            }
            send_out(a, out, m);
        }
        if (t >= fsw_node_next_wake_us(&a->node)) {
            if (fsw_node_poll(&a->node, t, out, OUT_CAP, &m) != ADCS_OK) {
                a->node_errors++;
            }
            send_out(a, out, m);
        }
        note_sync(a, before, due, t);
    }
    return 0;
}

/* ---- statistics ---------------------------------------------------------------------------- */

static void stat_line(void *ctx, const char *name, int64_t v)
{
    fprintf((FILE *)ctx, "%s %" PRId64 "\n", name, v);
}

static int write_stats(fsw_app_t *a, const char *path, const char *num)
{
    if (path == 0) {
        return 0;
    }
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *o = fopen(tmp, "w");
    if (o == 0) {
        fprintf(stderr, "adcs-fsw: cannot write %s\n", tmp);
        return 1;
    }
    adcs_can_counters_t pc;
    memset(&pc, 0, sizeof pc);
    (void)adcs_port_can_counters(IFC, &pc);
    fprintf(o, "num %s\n", num);
    fprintf(o, "bursts_in %" PRIu64 "\nframes_in %" PRIu64 "\nframes_out %" PRIu64
               "\ntx_failed %" PRIu64 "\nnode_errors %" PRIu64 "\nstored_rejected %" PRIu64 "\n",
            a->bursts_in, a->frames_in, a->frames_out, a->tx_failed, a->node_errors, a->stored_rejected);
    fsw_node_report(&a->node, stat_line, o);
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0) {
        fprintf(o, "ctx_voluntary %ld\nctx_involuntary %ld\ncpu_user_s %.3f\ncpu_sys_s %.3f\n",
                ru.ru_nvcsw, ru.ru_nivcsw, (double)ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6,
                (double)ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6);
    }
    fprintf(o, "port_tx_frames %" PRIu32 "\nport_rx_frames %" PRIu32 "\nport_tx_drops %" PRIu32
               "\nport_rx_drops %" PRIu32 "\nport_tx_errors %" PRIu32 "\nport_rx_errors %" PRIu32
               "\nport_err_frames %" PRIu32 "\nport_bus_off %" PRIu32 "\n",
            pc.tx_frames, pc.rx_frames, pc.tx_drops, pc.rx_drops, pc.tx_errors, pc.rx_errors,
            pc.err_frames, pc.bus_off);
    if (a->n_late > 0u) {
        static uint32_t sorted[MAX_LATE];
        memcpy(sorted, a->late_us, a->n_late * sizeof sorted[0]);
        qsort(sorted, a->n_late, sizeof sorted[0], cmp_u32);
        fprintf(o, "sync_late_n %" PRIu32 "\n", a->n_late);
        fprintf(o, "sync_late_p50_us %" PRIu32 "\n", sorted[a->n_late / 2u]);
        fprintf(o, "sync_late_p99_us %" PRIu32 "\n", sorted[(a->n_late * 99u) / 100u]);
        fprintf(o, "sync_late_max_us %" PRIu32 "\n", sorted[a->n_late - 1u]);
        fprintf(o, "sync_late_over_cycle %" PRIu64 "\n", a->late_over_cycle);
    }
    if (fclose(o) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "adcs-fsw: cannot write %s\n", path);
        return 1;
    }
    return 0;
}

static const char usage_text[] =
    "usage: adcs-fsw [--can IF] [--clock lockstep|monotonic] [--grants on|off] [--stats FILE] "
    "[--rcvbuf BYTES] [--params FILE] [--serial N]\n";
static const char help_text[] =
    "The flight node of the Linux onboard computer on a SocketCAN interface; parameters arrive\n"
    "over SDO and take effect on a commit; runs until SIGINT, SIGTERM or SIGHUP.\n"
    "  --can IF        the CAN interface (default vcan0)\n"
    "  --clock lockstep|monotonic\n"
    "                  lockstep (default): time from the harness's time frames;\n"
    "                  monotonic: CLOCK_MONOTONIC, as against real boards\n"
    "  --grants on|off off: the harness's time grants are not taken (default on)\n"
    "  --stats FILE    the counters as \"name value\" lines, written at the end\n"
    "  --rcvbuf BYTES  the socket's receive buffer (default 8388608, at most 2^30)\n"
    "  --params FILE   the stored parameter set (0x1010:1 \"save\" writes it; the boot set)\n"
    "  --serial N      the identity object's serial number (0x1018:4)\n"
    "  --help          this text\n"
    "Exit status: 0 when stopped by a signal, 1 on a run error, 2 on a usage error.\n";

static void usage(void)
{
    fputs(usage_text, stderr);
}

/* A whole decimal string in [0, max]. */
static int parse_u32(const char *s, uint32_t max, uint32_t *v)
{
    if (s == 0 || *s < '0' || *s > '9') {
        return -1;
    }
    char *end = 0;
    errno = 0;
    const unsigned long long x = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || x > max) {
        return -1;
    }
    *v = (uint32_t)x;
    return 0;
}

int main(int argc, char **argv)
{
    fsw_app_t *a = &g_app;
    const char *dev = "vcan0", *clock_name = "lockstep", *stats = 0;
    uint32_t rcvbuf = 8388608u, serial = 0u;
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        return fputs(usage_text, stdout) < 0 || fputs(help_text, stdout) < 0 || fflush(stdout) != 0;
    }
    for (int i = 1; i < argc; i++) {
        const bool more = i + 1 < argc;
        if (strcmp(argv[i], "--can") == 0 && more) {
            dev = argv[++i];
        } else if (strcmp(argv[i], "--clock") == 0 && more) {
            clock_name = argv[++i];
        } else if (strcmp(argv[i], "--grants") == 0 && more) {
            /* off: the node does not take the harness's time grants (one tick a phase, as a
             * flight computer that does not implement them) */
            const char *g = argv[++i];
            if (strcmp(g, "on") != 0 && strcmp(g, "off") != 0) {
                fprintf(stderr, "adcs-fsw: --grants %s: on or off\n", g);
                return 2;
            }
            a->no_grants = strcmp(g, "off") == 0;
        } else if (strcmp(argv[i], "--stats") == 0 && more) {
            stats = argv[++i];
        } else if (strcmp(argv[i], "--params") == 0 && more) {
            a->params_path = argv[++i];
        } else if (strcmp(argv[i], "--rcvbuf") == 0 && more) {
            if (parse_u32(argv[++i], 1u << 30, &rcvbuf) != 0) {
                fprintf(stderr, "adcs-fsw: --rcvbuf %s: not a number of bytes up to 2^30\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--serial") == 0 && more) {
            if (parse_u32(argv[++i], UINT32_MAX, &serial) != 0) {
                fprintf(stderr, "adcs-fsw: --serial %s: not a 32-bit number\n", argv[i]);
                return 2;
            }
        } else {
            fprintf(stderr, "adcs-fsw: unknown or incomplete option %s\n", argv[i]);
            usage();
            return 2;
        }
    }
    const bool lockstep = strcmp(clock_name, "lockstep") == 0;
    if (!lockstep && strcmp(clock_name, "monotonic") != 0) {
        fprintf(stderr, "adcs-fsw: --clock %s: lockstep or monotonic\n", clock_name);
        return 2;
    }
    const fsw_node_binding_t *b = fsw_node_binding_build; /* the library this program links */
    static fsw_params_t boot;
    const bool have_boot = load(a, &boot);
    const fsw_node_config_t nc = {lockstep ? FSW_NODE_LOCKSTEP : FSW_NODE_OWN_CLOCK, b,
                                  have_boot ? &boot : 0, serial, store, a};
    if (fsw_node_init(&a->node, &nc) != ADCS_OK) {
        fprintf(stderr, "adcs-fsw: the flight node refused to start (refusal 0x%06" PRIX32 ")\n",
                a->node.refusal);
        return 1;
    }
    if (adcs_port_can_open(IFC, dev, 0, 0u) != ADCS_OK) {
        fprintf(stderr, "adcs-fsw: cannot open %s\n", dev);
        return 1;
    }
    if (lockstep) {
        adcs_port_linux_set_stamps(IFC, 0); /* the clock is the bus's */
        (void)adcs_port_linux_sched_batch(); /* one wake-up a burst (adcs/port_linux.h) */
    }
    if (rcvbuf > 0u && adcs_port_linux_set_rcvbuf(IFC, rcvbuf) != ADCS_OK) {
        fprintf(stderr, "adcs-fsw: cannot set the receive buffer\n");
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, 0);
    (void)sigaction(SIGTERM, &sa, 0);
    (void)sigaction(SIGHUP, &sa, 0);
    signal(SIGPIPE, SIG_IGN);
    fprintf(stderr, "adcs-fsw: ready on %s, clock %s, %s, boot set %s\n", dev, clock_name, b->name,
            have_boot ? "stored" : "defaults");
    const int rc = lockstep ? run_lockstep(a) : run_monotonic(a);
    const int ws = write_stats(a, stats, b->name);
    (void)adcs_port_can_close(IFC);
    return rc != 0 ? rc : ws;
}
