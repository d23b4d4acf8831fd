/*
 * adcs-pil-relay: the host end of the processor-in-the-loop link's fast way (hil/py/pil.py,
 * HostCm3 way "udp"). It joins two byte streams that are the same slcan line:
 *
 *   User-Mode Linux's serial line (the guest's /dev/ttyS0 with Linux's slcan discipline) on
 *   one end of a host stream socket pair (--line-fd), and
 *   QEMU's UART 0 on a UDP chardev (-chardev udp,...,mux=on), a datagram socket connected to
 *   it (--udp-fd).
 *
 * Why: QEMU hands a stream chardev's bytes to the CMSDK UART one per main-loop iteration (the
 * UART has one holding register and asks for one byte at a time), which costs tens of
 * microseconds of thread hand-offs a byte; its UDP backend reads a whole datagram and, behind
 * a mux, the UART takes the buffered bytes as fast as the image reads them. User-Mode Linux's
 * serial line, for its part, never wakes a writer after a write the host took whole, so
 * Linux's slcan driver sends its next frame only when input arrives on the line (hil/README.md
 * "Processor in the loop"). The relay therefore answers every line it takes from the guest
 * with a CR, an empty slcan line (the driver ignores it), put between the image's lines,
 * never inside one: that is the wake-up the driver waits for, so frames no longer wait for
 * the image's own answer (its "z"), which still follows.
 *
 * Bytes are passed unchanged and in order both ways; the relay only adds those CRs. Buffers
 * are bounded (RELAY_BUF each way); a byte that does not fit is dropped and counted, which a
 * session shows as a malformed line. Runs until SIGTERM / SIGINT or until either end closes,
 * then prints its counters on standard error ("pil-relay: name value ..."); exit status 0,
 * 1 on an I/O error, 2 on bad usage.
 *
 * With --no-crs (the burst link, hil/py/pil.py link "burst": adcs-pil-bridge in the guest writes
 * a burst of lines at once and waits for no wake-up) no CR is added, and the image's bytes,
 * which QEMU sends one datagram a byte, go to the line in bursts: up to the end of the image's
 * last burst (an empty line right after a line's end: the image ends every burst of frames it
 * sends with one, fsw/port/mcu), or all of them once they have waited HOLD_MS or fill half the
 * buffer: the bridge is woken once per burst of the image, not per datagram.
 *
 * Usage: adcs-pil-relay --line-fd N --udp-fd M [--no-crs]
 *        adcs-pil-relay --line-fd N --sink    (no QEMU: every line of the guest is answered
 *                                              with a CR and dropped; the guest's side alone,
 *                                              for tools/bench/85-pil.sh)
 */
#include <errno.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#define RELAY_BUF 65536u
#define DGRAM_MAX 4096u /* QEMU's UDP chardev reads at most this much at once */
#define RECV_BATCH 64u  /* datagrams taken from QEMU per wake-up */
#define HOLD_MS 20      /* --no-crs: the longest the image's bytes wait for their burst's end */

typedef struct {
    uint64_t line_in_bytes, line_in_lines, udp_out_datagrams;
    uint64_t udp_in_datagrams, udp_in_bytes, line_out_bytes, crs_added;
    uint64_t dropped_to_qemu, dropped_to_line, wakes, line_writes, holds_expired;
} relay_counters_t;

typedef struct {
    uint8_t b[RELAY_BUF];
    uint32_t len;
} buf_t;

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static bool is_eol(uint8_t c)
{
    return c == '\r' || c == 0x07; /* CR, or BEL (a refusal) */
}

static uint32_t put(buf_t *o, const uint8_t *p, uint32_t n, uint64_t *dropped)
{
    const uint32_t room = RELAY_BUF - o->len;
    const uint32_t k = n < room ? n : room;
    memcpy(o->b + o->len, p, k);
    o->len += k;
    *dropped += n - k;
    return k;
}

/* Write o's first *ready bytes to fd without blocking; keep the rest. Returns false on an
 * error. */
static bool flush(int fd, buf_t *o, uint32_t *ready, relay_counters_t *c)
{
    if (*ready == 0u) {
        return true;
    }
    const ssize_t w = write(fd, o->b, *ready);
    if (w < 0) {
        return errno == EAGAIN || errno == EINTR;
    }
    memmove(o->b, o->b + w, o->len - (uint32_t)w);
    o->len -= (uint32_t)w;
    *ready -= (uint32_t)w;
    c->line_out_bytes += (uint64_t)w;
    c->line_writes++;
    return true;
}

/* Datagrams of o to the connected socket fd, DGRAM_MAX bytes at most each. */
static bool flush_dgrams(int fd, buf_t *o, uint64_t *count)
{
    uint32_t off = 0u;
    bool ok = true;
    while (off < o->len) {
        const uint32_t n = o->len - off < DGRAM_MAX ? o->len - off : DGRAM_MAX;
        const ssize_t w = send(fd, o->b + off, n, MSG_DONTWAIT);
        if (w < 0) {
            ok = errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED;
            break;
        }
        off += (uint32_t)w;
        (*count)++;
    }
    memmove(o->b, o->b + off, o->len - off);
    o->len -= off;
    return ok;
}

static int parse_fd(const char *s)
{
    char *end = 0;
    const long v = s != 0 ? strtol(s, &end, 10) : -1;
    return (s == 0 || *s == '\0' || *end != '\0' || v < 0 || v > 65535) ? -1 : (int)v;
}

int main(int argc, char **argv)
{
    int line_fd = -1, udp_fd = -1;
    bool sink = false, bad = false, add_crs = true;
    for (int i = 1; i < argc; i++) {
        const bool more = i + 1 < argc;
        if (strcmp(argv[i], "--line-fd") == 0 && more) {
            line_fd = parse_fd(argv[++i]);
        } else if (strcmp(argv[i], "--udp-fd") == 0 && more) {
            udp_fd = parse_fd(argv[++i]);
        } else if (strcmp(argv[i], "--no-crs") == 0) {
            add_crs = false;
        } else if (strcmp(argv[i], "--sink") == 0) {
            sink = true;
        } else {
            bad = true;
        }
    }
    if (bad || line_fd < 0 || (udp_fd < 0) != sink) {
        fprintf(stderr, "usage: adcs-pil-relay --line-fd N --udp-fd M [--no-crs] | --line-fd N "
                        "--sink\n");
        return 2;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGTERM, &sa, 0);
    (void)sigaction(SIGINT, &sa, 0);
    signal(SIGPIPE, SIG_IGN);

    static buf_t to_qemu, to_line;
    relay_counters_t c;
    memset(&c, 0, sizeof c);
    uint64_t owed = 0u;      /* CRs the guest's lines are owed */
    bool at_boundary = true; /* the image's stream is between lines */
    uint32_t ready = 0u;     /* bytes of to_line that may go (--no-crs: up to a burst's end) */
    int rc = 0;
    while (!g_stop) {
        struct pollfd p[2] = {{line_fd, POLLIN, 0}, {udp_fd, sink ? 0 : POLLIN, 0}};
        if (ready > 0u) {
            p[0].events |= POLLOUT;
        }
        if (to_qemu.len > 0u && !sink) {
            p[1].events |= POLLOUT;
        }
        const int np = poll(p, sink ? 1 : 2, to_line.len > ready ? HOLD_MS : 1000);
        if (np < 0) {
            if (errno == EINTR) {
                continue;
            }
            rc = 1;
            break;
        }
        if (np == 0 && to_line.len > ready) {
            ready = to_line.len; /* held long enough: no burst's end is coming */
            c.holds_expired++;
        }
        c.wakes++;
        if ((p[0].revents & (POLLHUP | POLLERR)) != 0 && (p[0].revents & POLLIN) == 0) {
            break; /* the guest is gone */
        }
        if ((p[0].revents & POLLIN) != 0) {
            uint8_t b[DGRAM_MAX];
            const ssize_t n = read(line_fd, b, sizeof b);
            if (n == 0) {
                break;
            }
            if (n > 0) {
                c.line_in_bytes += (uint64_t)n;
                for (ssize_t k = 0; k < n; k++) {
                    if (b[k] == '\r') {
                        owed += add_crs ? 1u : 0u;
                        c.line_in_lines++;
                    }
                }
                if (!sink) {
                    (void)put(&to_qemu, b, (uint32_t)n, &c.dropped_to_qemu);
                }
            } else if (errno != EAGAIN && errno != EINTR) {
                rc = 1;
                break;
            }
        }
        if (!sink && (p[1].revents & POLLIN) != 0) {
            for (uint32_t d = 0u; d < RECV_BATCH; d++) {
                uint8_t b[DGRAM_MAX];
                const ssize_t n = recv(udp_fd, b, sizeof b, MSG_DONTWAIT);
                if (n <= 0) {
                    break;
                }
                c.udp_in_datagrams++;
                c.udp_in_bytes += (uint64_t)n;
                const uint32_t base = to_line.len;
                const uint32_t k = put(&to_line, b, (uint32_t)n, &c.dropped_to_line);
                for (uint32_t i = 0u; i < k && !add_crs; i++) {
                    if (b[i] == '\r' && at_boundary) {
                        ready = base + i + 1u; /* an empty line after a line: a burst's end */
                    }
                    at_boundary = is_eol(b[i]);
                }
                at_boundary = is_eol(b[n - 1]);
            }
        }
        if (owed > 0u && at_boundary) {
            /* the wake-ups, between the image's lines */
            static const uint8_t crs[64] = {
                '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r',
                '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r',
                '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r',
                '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r',
                '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r', '\r'};
            const uint32_t k = owed < sizeof crs ? (uint32_t)owed : (uint32_t)sizeof crs;
            uint64_t lost = 0u;
            const uint32_t done = put(&to_line, crs, k, &lost);
            owed -= done;
            c.crs_added += done;
        }
        if (add_crs || to_line.len >= RELAY_BUF / 2u) {
            ready = to_line.len;
        }
        if ((!sink && !flush_dgrams(udp_fd, &to_qemu, &c.udp_out_datagrams)) ||
            !flush(line_fd, &to_line, &ready, &c)) {
            rc = 1;
            break;
        }
    }
    fprintf(stderr,
            "pil-relay: line_in_bytes %" PRIu64 " line_in_lines %" PRIu64 " udp_out_datagrams %" PRIu64
            " udp_in_datagrams %" PRIu64 " udp_in_bytes %" PRIu64 " line_out_bytes %" PRIu64
            " crs_added %" PRIu64 " dropped_to_qemu %" PRIu64 " dropped_to_line %" PRIu64
            " wakes %" PRIu64 " line_writes %" PRIu64 " holds_expired %" PRIu64 "\n",
            c.line_in_bytes, c.line_in_lines, c.udp_out_datagrams, c.udp_in_datagrams,
            c.udp_in_bytes, c.line_out_bytes, c.crs_added, c.dropped_to_qemu, c.dropped_to_line,
            c.wakes, c.line_writes, c.holds_expired);
    return rc;
}
