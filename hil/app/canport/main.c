/*
 * adcs-canport: the Linux port (fsw/port/linux) as a command-line bus node, for the python-can
 * harness tests and the bus benchmarks. Every frame it sends or receives is printed in candump
 * log format (candump -L), stamped with the port's monotonic clock, so a test can compare it
 * with what python-can, candump and canplayer saw.
 *
 *   adcs-canport send DEV N [SEED [GAP_US]]  send N frames of a pseudo-random pattern (ids over
 *                                       0..0x7FF, every dlc), GAP_US apart (0: back to back)
 *   adcs-canport recv DEV N TIMEOUT_MS  receive N frames (each within TIMEOUT_MS)
 *   adcs-canport echo DEV N TIMEOUT_MS  answer N configuration requests 0x600+node with the
 *                                       reply 0x580+node carrying the same data (CANopen SDO
 *                                       identifiers, ARCHITECTURE.md "The CAN bus"); receives only
 *                                       0x600..0x67F (kernel filter)
 *   adcs-canport ping DEV N TIMEOUT_MS  send N configuration requests 0x601 and wait for each
 *                                       reply 0x581 (the other side runs echo)
 *   adcs-canport flood DEV N            send N frames as fast as the bus takes them, print none
 *   adcs-canport count DEV N TIMEOUT_MS receive N frames, print none
 *
 * Options before the command: -q prints no frames; -r BYTES sets the socket's receive buffer
 * (adcs_port_linux_set_rcvbuf: adcs/port_linux.h). After opening the bus it writes "ready" to
 * standard error; at the end one summary line with the port's counters. Exit status 0 when all N frames
 * went through, 1 otherwise (also when the frames printed on stdout could not be written), 2
 * for a usage error. Numbers are decimal (sim/cli.h): N 0 .. 2^32 - 1, SEED, GAP_US and
 * TIMEOUT_MS the same, BYTES 1 .. 2^30; an unknown option or command is named.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "sim/cli.h"

enum { IFC = 0 };

/* Back-pressure bound of one send [us]. */
#define SEND_TIMEOUT_US 200000u

static int quiet;

static void print_frame(const char *dev, const adcs_can_frame_t *f)
{
    if (quiet) {
        return;
    }
    printf("(%010" PRIu64 ".%06" PRIu64 ") %s %03X#", f->t_us / 1000000u, f->t_us % 1000000u, dev,
           (unsigned)f->id);
    for (uint8_t b = 0u; b < f->dlc; b++) {
        printf("%02X", (unsigned)f->data[b]);
    }
    printf("\n");
}

static uint32_t xorshift32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

static adcs_can_frame_t pattern(uint32_t *s)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof f);
    uint32_t r = xorshift32(s);
    f.id = (uint16_t)(r & ADCS_CAN_ID_MAX);
    f.dlc = (uint8_t)((r >> 11) % 9u);
    uint32_t d0 = xorshift32(s);
    uint32_t d1 = xorshift32(s);
    for (uint32_t b = 0u; b < f.dlc; b++) {
        f.data[b] = (uint8_t)((b < 4u ? d0 : d1) >> (8u * (b % 4u)));
    }
    return f;
}

static int summary(const char *what, uint32_t done, uint32_t n, uint64_t t0_us)
{
    adcs_can_counters_t c;
    (void)adcs_port_can_counters(IFC, &c);
    double dt_s = (double)(adcs_port_time_us() - t0_us) * 1e-6;
    fprintf(stderr,
            "adcs-canport: %s %" PRIu32 "/%" PRIu32 " frames in %.3f s; tx %" PRIu32 " rx %" PRIu32
            " tx_retries %" PRIu32 " tx_drops %" PRIu32 " rx_drops %" PRIu32 " tx_errors %" PRIu32
            " rx_errors %" PRIu32 " err_frames %" PRIu32 "\n",
            what, done, n, dt_s, c.tx_frames, c.rx_frames, c.tx_retries, c.tx_drops, c.rx_drops,
            c.tx_errors, c.rx_errors, c.err_frames);
    return done == n ? 0 : 1;
}

static int usage(void)
{
    fprintf(stderr, "usage: adcs-canport [-q] [-r BYTES] send DEV N [SEED [GAP_US]] | recv DEV N TIMEOUT_MS |"
                    " echo DEV N TIMEOUT_MS | ping DEV N TIMEOUT_MS | flood DEV N |"
                    " count DEV N TIMEOUT_MS\n");
    return 2;
}

/* A decimal number of the command line in [lo, hi]; 1 on success, else 0 with the message. */
static int parse_u32(const char *name, const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    uint64_t v = 0u;
    char err[256];
    if (sim_cli_u64(&v, name, s, lo, hi, err, sizeof err) != ADCS_OK) {
        fprintf(stderr, "adcs-canport: %s\n", err);
        return 0;
    }
    *out = (uint32_t)v;
    return 1;
}

/* The summary's status, unless what was printed on stdout could not be written. */
static int finish(int rc)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "adcs-canport: write error on standard output\n");
        return 1;
    }
    return rc;
}

int main(int argc, char **argv)
{
    int a = 1;
    uint32_t rcvbuf = 0u;
    for (; a < argc && argv[a][0] == '-'; a++) {
        if (strcmp(argv[a], "-q") == 0) {
            quiet = 1;
        } else if (strcmp(argv[a], "-r") == 0 && a + 1 < argc) {
            if (!parse_u32("-r", argv[a + 1], 1u, 1u << 30, &rcvbuf)) {
                return usage();
            }
            a++;
        } else {
            char err[128];
            (void)sim_cli_unknown(argv[a], err, sizeof err);
            fprintf(stderr, "adcs-canport: %s\n", err);
            return usage();
        }
    }
    if (argc - a < 3) {
        return usage();
    }
    const char *cmd = argv[a];
    const char *dev = argv[a + 1];
    uint32_t n = 0u;
    uint32_t arg3 = 0u;
    uint32_t arg4 = 0u;
    static const char *const cmds[] = {"send", "recv", "echo", "ping", "flood", "count"};
    size_t cmd_k = 0u;
    {
        char err[256];
        if (sim_cli_choice(&cmd_k, "command", cmd, cmds, 6u, err, sizeof err) != ADCS_OK) {
            fprintf(stderr, "adcs-canport: %s\n", err);
            return usage();
        }
    }
    /* send takes N [SEED [GAP_US]], flood N, the others N TIMEOUT_MS. */
    const int max_args = cmd_k == 0u ? 5 : cmd_k == 4u ? 3 : 4;
    if (argc - a > max_args) {
        fprintf(stderr, "adcs-canport: %s: too many arguments\n", cmd);
        return usage();
    }
    const char *const third = cmd_k == 0u ? "SEED" : "TIMEOUT_MS";
    if (!parse_u32("N", argv[a + 2], 0u, 0xFFFFFFFFu, &n) ||
        (argc - a > 3 && !parse_u32(third, argv[a + 3], 0u,
                                    cmd_k == 0u ? 0xFFFFFFFFu : UINT32_MAX / 1000u, &arg3)) ||
        (argc - a > 4 && !parse_u32("GAP_US", argv[a + 4], 0u, 0xFFFFFFFFu, &arg4))) {
        return usage();
    }
    /* echo is a configuration server: it takes only requests 0x600..0x67F from the bus (a
     * kernel filter), so nothing else on the bus can fill its queue or use up its tries. */
    const adcs_can_filter_t sdo_requests = {0x600u, 0x780u};
    const int is_echo = (strcmp(cmd, "echo") == 0);
    adcs_status_t st = adcs_port_can_open(IFC, dev, is_echo ? &sdo_requests : NULL, is_echo ? 1u : 0u);
    if (st != ADCS_OK) {
        fprintf(stderr, "adcs-canport: cannot open %s (status %d)\n", dev, (int)st);
        return 1;
    }
    if (rcvbuf != 0u && adcs_port_linux_set_rcvbuf(IFC, rcvbuf) != ADCS_OK) {
        fprintf(stderr, "adcs-canport: cannot set the receive buffer\n");
        return 1;
    }
    fprintf(stderr, "ready\n");
    const uint64_t t0 = adcs_port_time_us();
    uint32_t done = 0u;

    if (strcmp(cmd, "send") == 0 || strcmp(cmd, "flood") == 0) {
        uint32_t seed = (argc - a > 3 && arg3 != 0u) ? arg3 : 1u;
        const uint32_t gap_us = arg4;
        if (strcmp(cmd, "flood") == 0) {
            quiet = 1;
        }
        uint64_t next = adcs_port_time_us();
        for (uint32_t k = 0u; k < n; k++) {
            adcs_can_frame_t f = pattern(&seed);
            if (gap_us != 0u) {
                adcs_port_sleep_until_us(next);
                next += gap_us;
            }
            f.t_us = adcs_port_time_us();
            if (adcs_port_can_send(IFC, &f, SEND_TIMEOUT_US) != ADCS_OK) {
                break;
            }
            print_frame(dev, &f);
            done++;
        }
        return finish(summary("sent", done, n, t0));
    }
    if (argc - a < 4) {
        return usage();
    }
    const uint32_t timeout_us = arg3 * 1000u;
    if (strcmp(cmd, "recv") == 0 || strcmp(cmd, "count") == 0) {
        if (strcmp(cmd, "count") == 0) {
            quiet = 1;
        }
        for (; done < n; done++) {
            adcs_can_frame_t f;
            if (adcs_port_can_recv(IFC, &f, timeout_us) != ADCS_OK) {
                break;
            }
            print_frame(dev, &f);
        }
        return finish(summary("received", done, n, t0));
    }
    if (strcmp(cmd, "ping") == 0) {
        for (; done < n; done++) {
            adcs_can_frame_t q;
            memset(&q, 0, sizeof q);
            q.id = 0x601u;
            q.dlc = 8u;
            for (uint32_t b = 0u; b < 4u; b++) {
                q.data[b] = (uint8_t)(done >> (8u * b));
            }
            if (adcs_port_can_send(IFC, &q, SEND_TIMEOUT_US) != ADCS_OK) {
                break;
            }
            adcs_can_frame_t r;
            st = ADCS_E_TIMEOUT;
            for (uint32_t k = 0u; k < 16u; k++) { /* skip what is not our reply, boundedly */
                st = adcs_port_can_recv(IFC, &r, timeout_us);
                if (st != ADCS_OK || r.id == 0x581u) {
                    break;
                }
            }
            if (st != ADCS_OK || r.id != 0x581u || memcmp(r.data, q.data, 8u) != 0) {
                break;
            }
        }
        return finish(summary("round trips", done, n, t0));
    }
    if (strcmp(cmd, "echo") == 0) {
        for (uint32_t k = 0u; k < n && done < n; k++) {
            adcs_can_frame_t f;
            if (adcs_port_can_recv(IFC, &f, timeout_us) != ADCS_OK) {
                break;
            }
            if (f.id == 0x600u) {
                continue; /* node 0 is no node: not for us (counts as a try) */
            }
            print_frame(dev, &f);
            f.id = (uint16_t)(f.id - 0x080u); /* 0x600+node -> 0x580+node */
            if (adcs_port_can_send(IFC, &f, SEND_TIMEOUT_US) != ADCS_OK) {
                break;
            }
            f.t_us = adcs_port_time_us();
            print_frame(dev, &f);
            done++;
        }
        return finish(summary("answered", done, n, t0));
    }
    return usage();
}
