/*
 * adcs-canlog: a bus logger that stays off the critical path of a lock-step session. It
 * sleeps, then takes everything the socket queued in batched receives (recvmmsg, through the
 * Linux port), and writes candump -L lines ("(s.us) IF ID#DATA", kernel receive time on
 * CLOCK_MONOTONIC) from a large buffer: a few system calls per period instead of two per frame,
 * so that on a uniprocessor guest (User-Mode Linux) it takes no turn between the nodes' frames.
 * The socket's receive buffer holds what comes in between (SO_RCVBUFFORCE as root); a frame
 * the kernel could not queue is counted (the port's rx_drops), never silent.
 *
 * Usage: adcs-canlog [--can IF] [--out FILE] [--rcvbuf BYTES] [--period-ms N]
 * Prints "ready" on stderr once listening; on SIGINT/SIGTERM/SIGHUP it takes what is still
 * queued, writes "frames N rx_drops D" on stderr and exits 0 (1 if a write failed).
 */
#include <errno.h>
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "hil/bus.h"
#include "hil/rtprep.h"
#include "hil/stop.h"

#define IFC 0u
#define BATCH 64u

static int parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *v)
{
    if (s == 0 || *s < '0' || *s > '9') {
        return -1;
    }
    char *end = 0;
    errno = 0;
    const unsigned long long x = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || x < lo || x > hi) {
        return -1;
    }
    *v = (uint32_t)x;
    return 0;
}

/* Takes every queued frame; returns how many. */
static uint64_t drain(FILE *out, const char *ifname)
{
    uint64_t n_all = 0u;
    for (uint32_t guard = 0u; guard < 1000000u; guard++) {
        adcs_can_frame_t f[BATCH];
        uint32_t n = 0u;
        if (adcs_port_can_recv_burst(IFC, f, BATCH, &n, 0u) != ADCS_OK) {
            break;
        }
        for (uint32_t k = 0u; k < n; k++) {
            hil_candump_write(out, ifname, &f[k]);
        }
        n_all += n;
        if (n < BATCH) {
            break;
        }
    }
    return n_all;
}

int main(int argc, char **argv)
{
    const char *dev = "vcan0", *path = 0;
    uint32_t rcvbuf = 64u << 20, period_ms = 100u;
    for (int i = 1; i < argc; i++) {
        const bool more = i + 1 < argc;
        if (strcmp(argv[i], "--can") == 0 && more) {
            dev = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && more) {
            path = argv[++i];
        } else if (strcmp(argv[i], "--rcvbuf") == 0 && more) {
            if (parse_u32(argv[++i], 0u, 1u << 30, &rcvbuf) != 0) {
                fprintf(stderr, "adcs-canlog: --rcvbuf %s: bytes, up to 2^30\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--period-ms") == 0 && more) {
            if (parse_u32(argv[++i], 1u, 1000u, &period_ms) != 0) {
                fprintf(stderr, "adcs-canlog: --period-ms %s: 1..1000\n", argv[i]);
                return 2;
            }
        } else {
            fprintf(stderr, "adcs-canlog: unknown or incomplete option %s\n"
                            "usage: adcs-canlog [--can IF] [--out FILE] [--rcvbuf BYTES] [--period-ms N]\n",
                    argv[i]);
            return 2;
        }
    }
    FILE *out = path != 0 ? fopen(path, "w") : stdout;
    if (out == 0) {
        fprintf(stderr, "adcs-canlog: cannot write %s\n", path);
        return 1;
    }
    static char buf[8 << 20];
    (void)setvbuf(out, buf, _IOFBF, sizeof buf);
    if (adcs_port_can_open(IFC, dev, 0, 0u) != ADCS_OK) {
        fprintf(stderr, "adcs-canlog: cannot open %s\n", dev);
        return 1;
    }
    if (rcvbuf > 0u && adcs_port_linux_set_rcvbuf(IFC, rcvbuf) != ADCS_OK) {
        fprintf(stderr, "adcs-canlog: cannot set the receive buffer\n");
    }
    hil_stop_on_signals();
    volatile const sig_atomic_t *stop = hil_stop_flag();
    fprintf(stderr, "ready\n");
    /* after "ready" (the runner's first line): the class, locking and CPUs asked for */
    hil_rtprep_t prep;
    hil_rtprep_apply(&prep, "adcs-canlog");
    uint64_t frames = 0u;
    while (!*stop) {
        adcs_port_sleep_until_us(adcs_port_time_us() + (uint64_t)period_ms * 1000u);
        frames += drain(out, dev);
    }
    frames += drain(out, dev);
    adcs_can_counters_t c;
    memset(&c, 0, sizeof c);
    (void)adcs_port_can_counters(IFC, &c);
    const bool bad = fflush(out) != 0 || ferror(out) || (path != 0 && fclose(out) != 0);
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    (void)getrusage(RUSAGE_SELF, &ru);
    fprintf(stderr, "frames %" PRIu64 " rx_drops %" PRIu32 " rx_errors %" PRIu32
                    " ctx_voluntary %ld ctx_involuntary %ld",
            frames, c.rx_drops, c.rx_errors, ru.ru_nvcsw, ru.ru_nivcsw);
    hil_rtprep_print_inline(&prep, stderr);
    fputc('\n', stderr);
    (void)adcs_port_can_close(IFC);
    return bad ? 1 : 0;
}
