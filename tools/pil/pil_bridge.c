/*
 * adcs-pil-bridge: the bus end of the processor-in-the-loop link's burst way (hil/py/pil.py,
 * link "burst"). It joins a SocketCAN interface (the session's bus, vcan0) and the serial line
 * to the Cortex-M3 image's UART (the guest's /dev/ttyS0, raw), in place of Linux's slcan
 * discipline and can-gw (link "slcan"):
 *
 *   bus -> image: every frame already queued on the bus socket when the bridge wakes is taken
 *   in one recvmmsg and written to the line as its slcan t-lines in one write (a time grant's
 *   burst: the boards' frames and the HARNESS_TIME that grants, together: when the last frame
 *   taken is not the harness's time frame, which ends every burst of the lock-step plant, the
 *   bridge waits up to BURST_REST_MS for more before it writes); Linux's driver
 *   writes one frame and waits for the line's write wake-up before the next (one frame in
 *   flight), a round trip to the line's far end per frame.
 *   image -> bus: what the line holds is read in one read, its t-lines decoded and sent to the
 *   bus in one sendmmsg, in their order.
 *
 * The lines are the slcan (LAWICEL) protocol, encoded and decoded by the flight software's own
 * codec (adcs/slcan.h): the same bytes on the line as with Linux's driver, but for when they
 * are written. The image's answers that are not frames ("z" for a taken frame, CR, BEL) are
 * counted and dropped, as the driver drops them. The bridge's own socket does not receive the
 * frames it sends (CAN_RAW_RECV_OWN_MSGS off), as can-gw never sends a frame back to the
 * interface it came from.
 *
 * Start-up: with --open the bridge first writes "C", "S8", "O" (what Linux's driver writes when
 * its interface comes up at 1 Mbit/s); until the line has delivered --hold-bootups K CANopen
 * boot-up messages (0x701 #00: the image's power-on one and the one for the reopened channel)
 * nothing is forwarded either way (bus frames read are dropped and counted), so that no
 * start-up frame reaches the session's bus; then it prints "pil-bridge: forwarding" on standard
 * output. SIGUSR2 prints the counters ("pil-bridge: name value ...") on standard output;
 * SIGTERM / SIGINT, or the line closing, end it with the counters on standard error. Exit
 * status 0, 1 on an I/O error, 2 on bad usage.
 *
 * Usage: adcs-pil-bridge --line-fd N --iface IFACE [--open] [--hold-bootups K]
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "adcs/adcs_icd.h"
#include "adcs/slcan.h"

#define BATCH 64u          /* frames per recvmmsg / sendmmsg */
#define LINE_BUF 65536u    /* bytes waiting to be written to the line */
#define READ_MAX 4096u     /* bytes read from the line at once */
#define BURST_REST_MS 1    /* the longest wait for the rest of a burst [ms] */

typedef struct {
    uint64_t bus_wakes, bus_frames, bus_held, line_writes, line_out_bytes;
    uint64_t line_reads, line_in_bytes, image_frames, bus_sends, acks, empties, refusals;
    uint64_t malformed, dropped_to_line, send_errors, bootups_held, rest_waits;
} bridge_counters_t;

static volatile sig_atomic_t g_stop, g_report;

static void on_stop(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void on_report(int sig)
{
    (void)sig;
    g_report = 1;
}

static void print_counters(FILE *f, const bridge_counters_t *c)
{
    fprintf(f,
            "pil-bridge: bus_wakes %" PRIu64 " bus_frames %" PRIu64 " bus_held %" PRIu64
            " line_writes %" PRIu64 " line_out_bytes %" PRIu64 " line_reads %" PRIu64
            " line_in_bytes %" PRIu64 " image_frames %" PRIu64 " bus_sends %" PRIu64
            " acks %" PRIu64 " empties %" PRIu64 " refusals %" PRIu64 " malformed %" PRIu64
            " dropped_to_line %" PRIu64 " send_errors %" PRIu64 " bootups_held %" PRIu64
            " rest_waits %" PRIu64 "\n",
            c->bus_wakes, c->bus_frames, c->bus_held, c->line_writes, c->line_out_bytes,
            c->line_reads, c->line_in_bytes, c->image_frames, c->bus_sends, c->acks, c->empties,
            c->refusals, c->malformed, c->dropped_to_line, c->send_errors, c->bootups_held,
            c->rest_waits);
    fflush(f);
}

typedef struct {
    uint8_t b[LINE_BUF];
    uint32_t len;
} buf_t;

static void put(buf_t *o, const char *p, size_t n, uint64_t *dropped)
{
    if (n > LINE_BUF - o->len) {
        (*dropped)++;
        return;
    }
    memcpy(o->b + o->len, p, n);
    o->len += (uint32_t)n;
}

/* Write what o holds (one write when the line takes it whole); keep the rest. */
static bool flush(int fd, buf_t *o, bridge_counters_t *c)
{
    while (o->len > 0u) {
        const ssize_t w = write(fd, o->b, o->len);
        if (w < 0) {
            return errno == EAGAIN || errno == EINTR;
        }
        c->line_writes++;
        c->line_out_bytes += (uint64_t)w;
        memmove(o->b, o->b + w, o->len - (uint32_t)w);
        o->len -= (uint32_t)w;
    }
    return true;
}

static int parse_uint(const char *s, long max)
{
    char *end = 0;
    const long v = s != 0 ? strtol(s, &end, 10) : -1;
    return (s == 0 || *s == '\0' || *end != '\0' || v < 0 || v > max) ? -1 : (int)v;
}

static int open_bus(const char *iface)
{
    const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (s < 0) {
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
        close(s);
        return -1;
    }
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) {
        close(s);
        return -1;
    }
    return s;
}

/* Every frame queued on the bus socket, as t-lines into o, up to the end of a burst (the
 * harness's time frame, or BURST_REST_MS without a frame). Returns false on an error. */
static bool take_bus(int s, buf_t *o, bool forwarding, bridge_counters_t *c)
{
    struct can_frame fr[BATCH];
    struct iovec iov[BATCH];
    struct mmsghdr m[BATCH];
    bool any = false;
    bool at_end = true; /* the last frame taken ended a burst */
    for (;;) {
        memset(m, 0, sizeof m);
        for (uint32_t k = 0u; k < BATCH; k++) {
            iov[k].iov_base = &fr[k];
            iov[k].iov_len = sizeof fr[k];
            m[k].msg_hdr.msg_iov = &iov[k];
            m[k].msg_hdr.msg_iovlen = 1;
        }
        const int n = recvmmsg(s, m, BATCH, MSG_DONTWAIT, 0);
        if (n < 0) {
            if (errno != EAGAIN && errno != EINTR) {
                return false;
            }
            if (!any || at_end || !forwarding) {
                break;
            }
            /* a burst begun: its rest is on its way */
            struct pollfd p = {s, POLLIN, 0};
            c->rest_waits++;
            if (poll(&p, 1, BURST_REST_MS) <= 0) {
                break;
            }
            continue;
        }
        any = any || n > 0;
        if (n > 0) {
            at_end = (fr[n - 1].can_id & CAN_EFF_FLAG) == 0u &&
                     (fr[n - 1].can_id & CAN_SFF_MASK) == ADCS_ICD_HARNESS_TIME_FRAME_ID;
        }
        for (int k = 0; k < n; k++) {
            const struct can_frame *f = &fr[k];
            if ((f->can_id & CAN_ERR_FLAG) != 0u || f->can_dlc > 8u) {
                continue;
            }
            if (!forwarding) {
                c->bus_held++;
                continue;
            }
            slcan_frame_t sf;
            memset(&sf, 0, sizeof sf);
            sf.ext = (f->can_id & CAN_EFF_FLAG) != 0u;
            sf.rtr = (f->can_id & CAN_RTR_FLAG) != 0u;
            sf.id = f->can_id & (sf.ext ? CAN_EFF_MASK : CAN_SFF_MASK);
            sf.dlc = f->can_dlc;
            if (!sf.rtr) {
                memcpy(sf.data, f->data, f->can_dlc);
            }
            char line[SLCAN_FRAME_LINE_MAX];
            size_t len = 0u;
            if (slcan_encode_frame(line, sizeof line, &sf, &len) == ADCS_OK) {
                put(o, line, len, &c->dropped_to_line);
                c->bus_frames++;
            }
        }
        if (n < (int)BATCH && at_end) {
            break;
        }
    }
    if (any) {
        c->bus_wakes++;
    }
    return true;
}

/* Frames fr[0..n-1] to the bus in one sendmmsg (more if the socket takes part). */
static void send_bus(int s, struct can_frame *fr, uint32_t n, bridge_counters_t *c)
{
    struct iovec iov[BATCH];
    struct mmsghdr m[BATCH];
    uint32_t off = 0u;
    while (off < n) {
        const uint32_t k = n - off;
        memset(m, 0, sizeof m);
        for (uint32_t i = 0u; i < k; i++) {
            iov[i].iov_base = &fr[off + i];
            iov[i].iov_len = sizeof fr[off + i];
            m[i].msg_hdr.msg_iov = &iov[i];
            m[i].msg_hdr.msg_iovlen = 1;
        }
        const int w = sendmmsg(s, m, k, 0);
        c->bus_sends++;
        if (w <= 0) {
            if (w < 0 && errno == EINTR) {
                continue;
            }
            if (w < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
                struct pollfd p = {s, POLLOUT, 0};
                (void)poll(&p, 1, 10);
                continue;
            }
            c->send_errors += n - off;
            return;
        }
        off += (uint32_t)w;
    }
}

int main(int argc, char **argv)
{
    int line_fd = -1, hold = 0;
    const char *iface = 0;
    bool open_chan = false, bad = false;
    for (int i = 1; i < argc; i++) {
        const bool more = i + 1 < argc;
        if (strcmp(argv[i], "--line-fd") == 0 && more) {
            line_fd = parse_uint(argv[++i], 65535);
        } else if (strcmp(argv[i], "--iface") == 0 && more) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--open") == 0) {
            open_chan = true;
        } else if (strcmp(argv[i], "--hold-bootups") == 0 && more) {
            hold = parse_uint(argv[++i], 1000);
            bad = bad || hold < 0;
        } else {
            bad = true;
        }
    }
    if (bad || line_fd < 0 || iface == 0 || strlen(iface) >= IFNAMSIZ) {
        fprintf(stderr, "usage: adcs-pil-bridge --line-fd N --iface IFACE [--open] "
                        "[--hold-bootups K]\n");
        return 2;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop;
    (void)sigaction(SIGTERM, &sa, 0);
    (void)sigaction(SIGINT, &sa, 0);
    sa.sa_handler = on_report;
    (void)sigaction(SIGUSR2, &sa, 0);
    signal(SIGPIPE, SIG_IGN);

    const int bus = open_bus(iface);
    if (bus < 0) {
        fprintf(stderr, "pil-bridge: %s: %s\n", iface, strerror(errno));
        return 1;
    }
    (void)fcntl(line_fd, F_SETFL, fcntl(line_fd, F_GETFL) | O_NONBLOCK);

    static buf_t to_line;
    bridge_counters_t c;
    memset(&c, 0, sizeof c);
    if (open_chan) {
        static const char cmds[] = "C\rS8\rO\r";
        put(&to_line, cmds, sizeof cmds - 1u, &c.dropped_to_line);
    }
    bool forwarding = hold == 0;
    if (forwarding) {
        printf("pil-bridge: forwarding\n");
        fflush(stdout);
    }
    slcan_rx_t rx;
    (void)slcan_rx_init(&rx);
    uint8_t first = 0u;  /* the current line's first byte (0: none yet) */
    int rc = 0;
    while (!g_stop) {
        if (g_report) {
            g_report = 0;
            print_counters(stdout, &c);
        }
        if (!flush(line_fd, &to_line, &c)) {
            rc = 1;
            break;
        }
        struct pollfd p[2] = {{bus, POLLIN, 0}, {line_fd, POLLIN, 0}};
        if (to_line.len > 0u) {
            p[1].events |= POLLOUT;
        }
        if (poll(p, 2, 1000) < 0) {
            if (errno == EINTR) {
                continue;
            }
            rc = 1;
            break;
        }
        if ((p[0].revents & POLLIN) != 0 && !take_bus(bus, &to_line, forwarding, &c)) {
            rc = 1;
            break;
        }
        if ((p[1].revents & POLLIN) != 0) {
            uint8_t b[READ_MAX];
            const ssize_t n = read(line_fd, b, sizeof b);
            if (n == 0) {
                break; /* the line is gone */
            }
            if (n < 0) {
                if (errno != EAGAIN && errno != EINTR) {
                    rc = 1;
                    break;
                }
                continue;
            }
            c.line_reads++;
            c.line_in_bytes += (uint64_t)n;
            static struct can_frame out[READ_MAX / 5u]; /* a t-line is 5 bytes at least */
            uint32_t n_out = 0u;
            for (ssize_t k = 0; k < n; k++) {
                if (first == 0u) {
                    first = b[k];
                }
                slcan_line_t l;
                if (b[k] == (uint8_t)SLCAN_BEL && first == b[k]) {
                    c.refusals++; /* a refused command's answer: a BEL alone, not a line */
                    first = 0u;
                    (void)slcan_rx_push(&rx, b[k], &l);
                    continue;
                }
                if (!slcan_rx_push(&rx, b[k], &l)) {
                    continue;
                }
                const uint8_t f0 = first;
                first = 0u;
                if (l.kind == SLCAN_LINE_FRAME) {
                    const bool bootup = !l.frame.ext && !l.frame.rtr &&
                                        l.frame.id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID &&
                                        l.frame.dlc == 1u && l.frame.data[0] == 0u;
                    if (!forwarding) {
                        if (bootup) {
                            c.bootups_held++;
                            if (c.bootups_held >= (uint64_t)hold) {
                                forwarding = true;
                                printf("pil-bridge: forwarding\n");
                                fflush(stdout);
                            }
                        }
                        continue;
                    }
                    struct can_frame *f = &out[n_out++];
                    memset(f, 0, sizeof *f);
                    f->can_id = l.frame.id | (l.frame.ext ? CAN_EFF_FLAG : 0u) |
                                (l.frame.rtr ? CAN_RTR_FLAG : 0u);
                    f->can_dlc = l.frame.dlc;
                    memcpy(f->data, l.frame.data, sizeof f->data);
                    c.image_frames++;
                } else if (l.kind == SLCAN_LINE_EMPTY) {
                    c.empties++;
                } else if (f0 == 'z' || f0 == 'Z') {
                    c.acks++; /* the answer to a frame taken ("z" CR) */
                } else {
                    c.malformed++;
                }
            }
            if (n_out > 0u) {
                send_bus(bus, out, n_out, &c);
            }
        }
        if ((p[1].revents & (POLLHUP | POLLERR)) != 0 && (p[1].revents & POLLIN) == 0) {
            break;
        }
    }
    print_counters(stderr, &c);
    close(bus);
    return rc;
}
