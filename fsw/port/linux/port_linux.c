/*
 * Linux port: adcs/port.h over SocketCAN raw sockets and CLOCK_MONOTONIC (port_impl.h: the
 * common layer has checked the arguments and the interface's state). One implementation
 * for every node on the bus (the flight node, the plant's board emulators, the harness), as
 * libcsp's can_socketcan.c is for its nodes.
 *
 * Per interface one CAN_RAW socket bound to the device, non-blocking, with
 *  - the caller's receive filters installed in the kernel (CAN_RAW_FILTER), each also requiring
 *    a standard-format data frame (CAN_EFF_FLAG and CAN_RTR_FLAG in the mask, clear in the id),
 *    so extended and remote frames never reach the caller;
 *  - every error class reported (CAN_RAW_ERR_FILTER = CAN_ERR_MASK): error frames are counted
 *    (err_frames, bus_off, err_class) and skipped;
 *  - kernel receive timestamps (SO_TIMESTAMPNS) and the socket's receive-queue drop count
 *    (SO_RXQ_OVFL) delivered with every frame.
 *
 * Timestamps: the kernel stamps a frame on CLOCK_REALTIME when it enters the receive path (for
 * vcan: inside the sender's send call). The port reports it on CLOCK_MONOTONIC (the clock of
 * adcs_port_time_us, shared by all processes on the machine) by subtracting the REALTIME -
 * MONOTONIC offset sampled right after the read, never later than that read and never earlier
 * than the previous frame's stamp on the same interface. The offset is sampled by reading
 * REALTIME between two MONOTONIC reads m0 and m1: REALTIME was read at some MONOTONIC instant
 * in [m0, m1], so taking the midpoint errs by at most half the bracket, whatever a clock read
 * costs and wherever the thread was preempted. A preempted bracket is wide; the port takes up
 * to ADCS_PORT_LINUX_CLOCK_TRIES brackets and keeps the narrowest, stopping at the first no
 * wider than ADCS_PORT_LINUX_CLOCK_BRACKET_NS. The bound on each delivered frame's stamp error
 * is kept (adcs_port_linux_stamp_error_ns). A step of the system clock between the frame's
 * arrival and its read would shift that frame's stamp; NTP slewing moves both clocks alike.
 *
 * Drops: frames the kernel could not queue for this socket (receive buffer full) are counted
 * by the kernel; the port reads that count with every frame (SO_RXQ_OVFL) and in
 * adcs_port_can_counters (SO_MEMINFO).
 *
 * Back-pressure: a send that finds the socket's send buffer full (EAGAIN) or the device queue
 * full (ENOBUFS, what a real controller's driver reports once its TX queue is stopped) waits and
 * retries, at most ADCS_PORT_CAN_TX_RETRIES times within the caller's timeout.
 */
/* ppoll: microsecond waits (poll has milliseconds). */
#define _GNU_SOURCE

#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "port_impl.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/sock_diag.h>

#include "adcs/status.h"

/* Frames a receive may skip (error frames, malformed frames) before it gives up and returns
 * ADCS_E_TIMEOUT without a data frame: bounds the loop under an error-frame storm. */
#ifndef ADCS_PORT_LINUX_RX_SKIP_MAX
#define ADCS_PORT_LINUX_RX_SKIP_MAX 256u
#endif

/* Waits a receive may make (poll wake-ups without a frame, EINTR) before it gives up. */
#ifndef ADCS_PORT_LINUX_RX_WAIT_MAX
#define ADCS_PORT_LINUX_RX_WAIT_MAX 1024u
#endif

/* Brackets (MONOTONIC, REALTIME, MONOTONIC) a receive may take to sample the clock offset. */
#ifndef ADCS_PORT_LINUX_CLOCK_TRIES
#define ADCS_PORT_LINUX_CLOCK_TRIES 8u
#endif

/* A bracket no wider than this is taken at once [ns]. Inside User-Mode Linux a clock read is a
 * traced system call and a bracket takes about 10 us (p99 14 us, measured on an idle and on a
 * loaded guest); with the vDSO on a host about 40 ns. Wider ones mean the thread was preempted
 * between the reads: the port tries again. */
#ifndef ADCS_PORT_LINUX_CLOCK_BRACKET_NS
#define ADCS_PORT_LINUX_CLOCK_BRACKET_NS 20000u
#endif

#define US_PER_S 1000000ull
#define NS_PER_US 1000ull

typedef struct {
    int fd;   /* -1 when closed */
    int open;
    int stamps;          /* receive time from the kernel's stamp (1) or not taken at all (0) */
    uint32_t rcvtimeo_us; /* the socket's SO_RCVTIMEO as last set (UINT32_MAX: never) */
    uint64_t last_rx_ns; /* stamp of the last frame delivered [ns, CLOCK_MONOTONIC] */
    uint32_t last_err_ns; /* bound on that stamp's error [ns] */
    adcs_can_counters_t cnt;
} linux_if_t;

/* Zeroed static storage: open == 0 marks every interface closed; fd is only read when open. */
static linux_if_t lx_if[ADCS_PORT_CAN_MAX_IF];

static uint64_t ts_to_ns(const struct timespec *ts)
{
    return (uint64_t)ts->tv_sec * 1000000000ull + (uint64_t)ts->tv_nsec;
}

static uint64_t clock_ns(clockid_t clk)
{
    struct timespec ts;
    if (clock_gettime(clk, &ts) != 0) {
        return 0u; /* CLOCK_MONOTONIC and CLOCK_REALTIME cannot fail on Linux */
    }
    return ts_to_ns(&ts);
}

uint64_t adcs_port_time_us(void)
{
    return clock_ns(CLOCK_MONOTONIC) / NS_PER_US;
}

void adcs_port_sleep_until_us(uint64_t t_us)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(t_us / US_PER_S);
    ts.tv_nsec = (long)((t_us % US_PER_S) * NS_PER_US);
    /* Absolute deadline: an interrupted sleep resumes towards the same instant. */
    for (uint32_t k = 0u; k < 64u; k++) {
        int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
        if (rc != EINTR) {
            return;
        }
    }
}

static void sleep_us(uint32_t us)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(us / US_PER_S);
    ts.tv_nsec = (long)((us % US_PER_S) * NS_PER_US);
    (void)nanosleep(&ts, NULL); /* an early wake-up only shortens one retry's wait */
}

/* Wait up to us for events on fd; returns poll's result (-1 on error, 0 on timeout). */
static int wait_fd(int fd, short events, uint64_t us)
{
    struct pollfd p = {.fd = fd, .events = events, .revents = 0};
    struct timespec ts;
    ts.tv_sec = (time_t)(us / US_PER_S);
    ts.tv_nsec = (long)((us % US_PER_S) * NS_PER_US);
    return ppoll(&p, 1, &ts, NULL);
}

/* The REALTIME - MONOTONIC offset, sampled now. */
typedef struct {
    uint64_t mono_ns;   /* the first MONOTONIC read, right after the frame was read [ns] */
    uint64_t real_ns;   /* REALTIME, read at MONOTONIC instant mid_ns +- half_ns [ns] */
    uint64_t mid_ns;    /* midpoint of the narrowest bracket [ns, CLOCK_MONOTONIC] */
    uint32_t half_ns;   /* half its width, rounded up: the bound on the offset's error [ns] */
} clock_pair_t;

static clock_pair_t clock_pair(void)
{
    clock_pair_t best = {0u, 0u, 0u, 0u};
    uint64_t best_half = UINT64_MAX;
    uint64_t m0 = clock_ns(CLOCK_MONOTONIC);
    best.mono_ns = m0;
    /* Chained: each bracket's closing MONOTONIC read opens the next. */
    for (uint32_t k = 0u; k < ADCS_PORT_LINUX_CLOCK_TRIES; k++) {
        const uint64_t r = clock_ns(CLOCK_REALTIME);
        const uint64_t m1 = clock_ns(CLOCK_MONOTONIC);
        const uint64_t w = m1 - m0; /* MONOTONIC never goes back */
        /* The REALTIME read's instant t lies in [m0, m1]: |t - (m0 + floor(w/2))| <= ceil(w/2). */
        const uint64_t half = w / 2u + (w & 1u);
        if (half < best_half) {
            best_half = half;
            best.real_ns = r;
            best.mid_ns = m0 + w / 2u;
        }
        if (w <= ADCS_PORT_LINUX_CLOCK_BRACKET_NS) {
            break;
        }
        m0 = m1;
    }
    best.half_ns = (best_half < UINT32_MAX) ? (uint32_t)best_half : UINT32_MAX;
    return best;
}

static linux_if_t *lx_get(uint32_t ifc)
{
    return (ifc < ADCS_PORT_CAN_MAX_IF) ? &lx_if[ifc] : NULL;
}

_Static_assert(ADCS_PORT_CAN_DEVICE_MAX < IFNAMSIZ, "a device name the port accepts fits ifreq");

bool adcs_port_impl_is_open(uint32_t ifc)
{
    return lx_if[ifc].open != 0;
}

adcs_status_t adcs_port_impl_can_open(uint32_t ifc, const char *device,
                                      const adcs_can_filter_t *filters, uint32_t n_filters)
{
    linux_if_t *li = &lx_if[ifc];
    unsigned int ifindex = if_nametoindex(device);
    if (ifindex == 0u) {
        return ADCS_E_IO;
    }
    /* A blocking socket: every single-frame call passes MSG_DONTWAIT, and the batched receive
     * waits inside one recvmmsg, bounded by SO_RCVTIMEO (one system call per burst). */
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        return ADCS_E_IO;
    }

    /* Standard-format data frames only: EFF and RTR must be clear in every accepted frame. */
    struct can_filter kf[ADCS_PORT_CAN_MAX_FILTERS];
    uint32_t nk = n_filters;
    if (nk == 0u) {
        kf[0].can_id = 0u;
        kf[0].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG;
        nk = 1u;
    } else {
        for (uint32_t k = 0u; k < n_filters; k++) {
            kf[k].can_id = filters[k].id;
            kf[k].can_mask = (canid_t)filters[k].mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
        }
    }
    const can_err_mask_t err_mask = CAN_ERR_MASK;
    const int on = 1;
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)ifindex;
    /* Under qemu-arm's user-mode emulation (7.2) the CAN_RAW options and SO_RXQ_OVFL are not
     * translated (ENOPROTOOPT). With no filter asked for, the port does without them: read_one
     * discards extended and remote frames itself, frames are stamped when read instead of by
     * the kernel, and neither error frames nor the queue's drop count are reported (the
     * emulated flight node of a HIL session). */
    const int relaxed = (n_filters == 0u);
    if ((setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf, (socklen_t)(nk * sizeof kf[0])) != 0 &&
         !(relaxed && errno == ENOPROTOOPT)) ||
        (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0 &&
         !(relaxed && errno == ENOPROTOOPT)) ||
        (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 &&
         !(relaxed && errno == ENOPROTOOPT)) ||
        (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0 &&
         !(relaxed && errno == ENOPROTOOPT)) ||
        bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        (void)close(fd);
        return ADCS_E_IO;
    }
    li->fd = fd;
    li->stamps = 1;
    li->rcvtimeo_us = UINT32_MAX;
    li->last_rx_ns = 0u;
    li->last_err_ns = 0u;
    li->cnt = (adcs_can_counters_t){0};
    li->open = 1;
    return ADCS_OK;
}

void adcs_port_impl_can_close(uint32_t ifc)
{
    linux_if_t *li = &lx_if[ifc];
    (void)close(li->fd);
    li->fd = -1;
    li->open = 0;
}

adcs_status_t adcs_port_impl_can_send(uint32_t ifc, const adcs_can_frame_t *frame,
                                      uint32_t timeout_us)
{
    linux_if_t *li = &lx_if[ifc];
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = frame->id;
    cf.can_dlc = frame->dlc;
    memcpy(cf.data, frame->data, frame->dlc);

    const uint32_t wait_us = timeout_us / ADCS_PORT_CAN_TX_RETRIES;
    const uint32_t attempts = (timeout_us == 0u) ? 1u : ADCS_PORT_CAN_TX_RETRIES + 1u;
    for (uint32_t a = 0u; a < attempts; a++) {
        ssize_t n = send(li->fd, &cf, sizeof cf, MSG_DONTWAIT);
        if (n == (ssize_t)sizeof cf) {
            li->cnt.tx_frames++;
            return ADCS_OK;
        }
        if (n >= 0) {
            li->cnt.tx_errors++; /* a raw socket never writes part of a frame */
            return ADCS_E_IO;
        }
        const int e = errno;
        if (e != EAGAIN && e != EWOULDBLOCK && e != ENOBUFS && e != EINTR) {
            li->cnt.tx_errors++;
            return ADCS_E_IO;
        }
        if (a + 1u < attempts) {
            li->cnt.tx_retries++;
            if (e == ENOBUFS) {
                sleep_us(wait_us); /* the device queue: poll reports the socket writable */
            } else if (e != EINTR) {
                (void)wait_fd(li->fd, POLLOUT, wait_us);
            }
        }
    }
    li->cnt.tx_drops++;
    return ADCS_E_FULL;
}

/* One frame read from the socket: what to do with it. */
typedef enum {
    RX_DATA,    /* a data frame for the caller */
    RX_SKIP,    /* counted and skipped (error frame, malformed) */
    RX_EMPTY,   /* nothing to read */
    RX_FAIL,    /* the read failed */
} rx_kind_t;

/* The control buffer of one received frame: its kernel stamp and the queue's drop count. */
typedef union {
    char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
    struct cmsghdr align;
} rx_ctrl_t;

/* What read_one / the batched receive got: one message (n bytes, its header) to classify and
 * convert. now: the clock sample of this read (unused when stamps are off). */
static rx_kind_t take_frame(linux_if_t *li, const struct can_frame *cf, ssize_t n,
                            struct msghdr *msg, const clock_pair_t *now, adcs_can_frame_t *out)
{
    uint64_t rx_real_ns = 0u;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(msg); c != NULL; c = CMSG_NXTHDR(msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) {
            continue;
        }
        if (c->cmsg_type == SO_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            rx_real_ns = ts_to_ns(&ts);
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
            uint32_t drops;
            memcpy(&drops, CMSG_DATA(c), sizeof drops);
            if (drops > li->cnt.rx_drops) {
                li->cnt.rx_drops = drops; /* the socket's running count since it was opened */
            }
        }
    }

    if (n != (ssize_t)sizeof *cf || (msg->msg_flags & (MSG_TRUNC | MSG_CTRUNC)) != 0) {
        li->cnt.rx_errors++;
        return RX_SKIP;
    }
    if ((cf->can_id & CAN_ERR_FLAG) != 0u) {
        const uint32_t cls = cf->can_id & CAN_ERR_MASK;
        li->cnt.err_frames++;
        li->cnt.err_class = cls;
        if ((cls & CAN_ERR_BUSOFF) != 0u) {
            li->cnt.bus_off++;
        }
        return RX_SKIP;
    }
    if ((cf->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0u || cf->can_dlc > ADCS_CAN_DLC_MAX) {
        li->cnt.rx_errors++; /* the kernel filter keeps these out; counted if one slips by */
        return RX_SKIP;
    }
    memset(out, 0, sizeof *out);
    out->id = (uint16_t)(cf->can_id & CAN_SFF_MASK);
    out->dlc = cf->can_dlc;
    memcpy(out->data, cf->data, cf->can_dlc);
    if (!li->stamps) {
        out->t_us = 0u; /* the caller keeps its own time (adcs_port_linux_set_stamps) */
        return RX_DATA;
    }

    /* REALTIME stamp -> MONOTONIC: the frame's age at the sampled instant, taken from that
     * instant; in error by at most now->half_ns. Without a stamp: the read time, error
     * unknown. */
    uint64_t t_ns = now->mono_ns;
    uint32_t err_ns = UINT32_MAX;
    if (rx_real_ns != 0u) {
        err_ns = now->half_ns;
        if (now->real_ns >= rx_real_ns) {
            const uint64_t age_ns = now->real_ns - rx_real_ns;
            t_ns = (age_ns < now->mid_ns) ? now->mid_ns - age_ns : 0u;
        } else {
            t_ns = now->mid_ns; /* stamped "after" the sample: only by the sampling error */
        }
    }
    /* The frame was in the queue before the read returned, which was before now->mono_ns: a
     * stamp after that is wrong by more than what it is brought back by. */
    if (t_ns > now->mono_ns) {
        t_ns = now->mono_ns;
    }
    /* One interface's stamps never decrease. Raising a stamp to the previous one (which arrived
     * no later) errs by at most that one's bound. */
    if (t_ns < li->last_rx_ns) {
        t_ns = li->last_rx_ns;
        if (li->last_err_ns > err_ns) {
            err_ns = li->last_err_ns;
        }
    }
    li->last_rx_ns = t_ns;
    li->last_err_ns = err_ns;
    out->t_us = t_ns / NS_PER_US;
    return RX_DATA;
}

static rx_kind_t read_one(linux_if_t *li, adcs_can_frame_t *out)
{
    struct can_frame cf;
    rx_ctrl_t ctrl;
    struct iovec iov = {.iov_base = &cf, .iov_len = sizeof cf};
    struct msghdr msg;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof ctrl.buf;

    ssize_t n = recvmsg(li->fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return RX_EMPTY;
        }
        li->cnt.rx_errors++;
        return RX_FAIL;
    }
    const clock_pair_t now = li->stamps ? clock_pair() : (clock_pair_t){0u, 0u, 0u, 0u};
    return take_frame(li, &cf, n, &msg, &now, out);
}

adcs_status_t adcs_port_impl_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us)
{
    linux_if_t *li = &lx_if[ifc];
    uint64_t deadline_us = 0u; /* set when the first read finds nothing */
    uint32_t skipped = 0u;
    for (uint32_t waits = 0u; waits <= ADCS_PORT_LINUX_RX_WAIT_MAX;) {
        adcs_can_frame_t f;
        rx_kind_t k = read_one(li, &f);
        if (k == RX_DATA) {
            *frame = f;
            li->cnt.rx_frames++;
            return ADCS_OK;
        }
        if (k == RX_FAIL) {
            return ADCS_E_IO;
        }
        if (k == RX_SKIP) {
            if (++skipped >= ADCS_PORT_LINUX_RX_SKIP_MAX) {
                return ADCS_E_TIMEOUT;
            }
            continue;
        }
        const uint64_t now_us = adcs_port_time_us();
        if (deadline_us == 0u) {
            deadline_us = now_us + timeout_us;
        }
        if (now_us >= deadline_us) {
            return ADCS_E_TIMEOUT;
        }
        if (wait_fd(li->fd, POLLIN, deadline_us - now_us) < 0 && errno != EINTR) {
            li->cnt.rx_errors++;
            return ADCS_E_IO;
        }
        waits++;
    }
    return ADCS_E_TIMEOUT;
}

/* Waits at least this long use the socket's receive timeout (one system call for the wait and
 * the receive), shorter ones ppoll: SO_RCVTIMEO counts in scheduler ticks, so it is a bound,
 * not a time [us]. */
#ifndef ADCS_PORT_LINUX_RCVTIMEO_MIN_US
#define ADCS_PORT_LINUX_RCVTIMEO_MIN_US 100000u
#endif

/* Frames one batched system call moves. */
#define BURST_MAX 64u

adcs_status_t adcs_port_impl_can_send_burst(uint32_t ifc, const adcs_can_frame_t *frames,
                                            uint32_t n, uint32_t timeout_us, uint32_t *n_sent)
{
    linux_if_t *li = &lx_if[ifc];
    struct can_frame cf[BURST_MAX];
    struct iovec iov[BURST_MAX];
    struct mmsghdr mm[BURST_MAX];
    const uint32_t wait_us = timeout_us / ADCS_PORT_CAN_TX_RETRIES;
    uint32_t retries = 0u;
    while (*n_sent < n) {
        const uint32_t m = (n - *n_sent) < BURST_MAX ? n - *n_sent : BURST_MAX;
        for (uint32_t k = 0u; k < m; k++) {
            const adcs_can_frame_t *f = &frames[*n_sent + k];
            memset(&cf[k], 0, sizeof cf[k]);
            cf[k].can_id = f->id;
            cf[k].can_dlc = f->dlc;
            memcpy(cf[k].data, f->data, f->dlc);
            iov[k].iov_base = &cf[k];
            iov[k].iov_len = sizeof cf[k];
            memset(&mm[k], 0, sizeof mm[k]);
            mm[k].msg_hdr.msg_iov = &iov[k];
            mm[k].msg_hdr.msg_iovlen = 1;
        }
        const int r = sendmmsg(li->fd, mm, m, MSG_DONTWAIT);
        if (r > 0) {
            *n_sent += (uint32_t)r;
            li->cnt.tx_frames += (uint32_t)r;
            continue;
        }
        const int e = errno;
        if (r == 0 || (e != EAGAIN && e != EWOULDBLOCK && e != ENOBUFS && e != EINTR)) {
            li->cnt.tx_errors++;
            return ADCS_E_IO;
        }
        if (timeout_us == 0u || retries >= ADCS_PORT_CAN_TX_RETRIES) {
            li->cnt.tx_drops += n - *n_sent;
            return ADCS_E_FULL;
        }
        retries++;
        li->cnt.tx_retries++;
        if (e == ENOBUFS) {
            sleep_us(wait_us);
        } else if (e != EINTR) {
            (void)wait_fd(li->fd, POLLOUT, wait_us);
        }
    }
    return ADCS_OK;
}

/* The socket's receive timeout, set only when it changes (a system call each time). */
static int set_rcvtimeo(linux_if_t *li, uint32_t timeout_us)
{
    if (li->rcvtimeo_us == timeout_us) {
        return 0;
    }
    struct timeval tv;
    tv.tv_sec = (time_t)(timeout_us / US_PER_S);
    tv.tv_usec = (suseconds_t)(timeout_us % US_PER_S);
    if (timeout_us > 0u && tv.tv_sec == 0 && tv.tv_usec == 0) {
        tv.tv_usec = 1;
    }
    if (setsockopt(li->fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) {
        return -1;
    }
    li->rcvtimeo_us = timeout_us;
    return 0;
}

adcs_status_t adcs_port_linux_set_rcvbuf(uint32_t ifc, uint32_t bytes)
{
    const linux_if_t *li = lx_get(ifc);
    if (li == NULL || bytes == 0u || bytes > (1u << 30)) {
        return ADCS_E_RANGE;
    }
    if (!li->open) {
        return ADCS_E_STATE;
    }
    const int size = (int)(bytes / 2u);
    if (setsockopt(li->fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) != 0 &&
        setsockopt(li->fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size) != 0) {
        return ADCS_E_IO;
    }
    return ADCS_OK;
}

adcs_status_t adcs_port_impl_can_recv_burst(uint32_t ifc, adcs_can_frame_t *frames, uint32_t cap,
                                            uint32_t *n, uint32_t timeout_us)
{
    linux_if_t *li = &lx_if[ifc];
    struct can_frame cf[BURST_MAX];
    struct iovec iov[BURST_MAX];
    rx_ctrl_t ctrl[BURST_MAX];
    struct mmsghdr mm[BURST_MAX];
    /* Skipped frames (error frames, malformed) do not count towards the first frame; a storm
     * of them ends the call as a timeout after ADCS_PORT_LINUX_RX_SKIP_MAX. */
    uint32_t skipped = 0u;
    for (uint32_t round = 0u; round <= ADCS_PORT_LINUX_RX_WAIT_MAX && *n < cap; round++) {
        const uint32_t m = (cap - *n) < BURST_MAX ? cap - *n : BURST_MAX;
        for (uint32_t k = 0u; k < m; k++) {
            iov[k].iov_base = &cf[k];
            iov[k].iov_len = sizeof cf[k];
            memset(&mm[k], 0, sizeof mm[k]);
            mm[k].msg_hdr.msg_iov = &iov[k];
            mm[k].msg_hdr.msg_iovlen = 1;
            mm[k].msg_hdr.msg_control = ctrl[k].buf;
            mm[k].msg_hdr.msg_controllen = sizeof ctrl[k].buf;
        }
        int r;
        if (timeout_us == 0u || *n > 0u) {
            r = recvmmsg(li->fd, mm, m, MSG_DONTWAIT, NULL);
        } else if (timeout_us >= ADCS_PORT_LINUX_RCVTIMEO_MIN_US) {
            if (set_rcvtimeo(li, timeout_us) != 0) {
                li->cnt.rx_errors++;
                return ADCS_E_IO;
            }
            /* blocks for the first (SO_RCVTIMEO), then takes what is queued: one system call */
            r = recvmmsg(li->fd, mm, m, MSG_WAITFORONE, NULL);
        } else {
            /* a short wait is a time, not a bound: ppoll's high-resolution timer (a socket's
             * receive timeout counts in scheduler ticks, 4-10 ms) */
            if (wait_fd(li->fd, POLLIN, timeout_us) < 0 && errno != EINTR) {
                li->cnt.rx_errors++;
                return ADCS_E_IO;
            }
            r = recvmmsg(li->fd, mm, m, MSG_DONTWAIT, NULL);
        }
        if (r < 0) {
            if (errno == EINTR && *n == 0u && timeout_us > 0u) {
                continue; /* a signal: the caller's stop flag is checked by the caller */
            }
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
                break;
            }
            li->cnt.rx_errors++;
            return *n > 0u ? ADCS_OK : ADCS_E_IO;
        }
        const clock_pair_t now = li->stamps ? clock_pair() : (clock_pair_t){0u, 0u, 0u, 0u};
        for (int k = 0; k < r; k++) {
            const rx_kind_t kind = take_frame(li, &cf[k], (ssize_t)mm[k].msg_len, &mm[k].msg_hdr,
                                              &now, &frames[*n]);
            if (kind == RX_DATA) {
                (*n)++;
                li->cnt.rx_frames++;
            } else {
                skipped++;
            }
        }
        if ((uint32_t)r < m || skipped >= ADCS_PORT_LINUX_RX_SKIP_MAX) {
            break; /* the queue is empty (or the caller's buffer full) */
        }
    }
    return *n > 0u ? ADCS_OK : ADCS_E_TIMEOUT;
}

#ifndef SCHED_BATCH
#define SCHED_BATCH 3 /* <linux/sched.h>; glibc defines it under _GNU_SOURCE only */
#endif

int adcs_port_linux_sched_batch(void)
{
    const char *e = getenv("ADCS_LOCKSTEP_SCHED");
    if (e != NULL && strcmp(e, "normal") == 0) {
        return 0;
    }
    const struct sched_param sp = {.sched_priority = 0};
    return sched_setscheduler(0, SCHED_BATCH, &sp) == 0 ? 1 : -1;
}

void adcs_port_linux_set_stamps(uint32_t ifc, int on)
{
    linux_if_t *li = lx_get(ifc);
    if (li != NULL && li->open) {
        li->stamps = on ? 1 : 0;
    }
}

void adcs_port_impl_can_counters(uint32_t ifc, adcs_can_counters_t *out)
{
    linux_if_t *li = &lx_if[ifc];
    if (li->open) {
        /* The socket's drop count now: SO_RXQ_OVFL only reports drops with the next frame
         * that gets through, which may never come. */
        uint32_t mem[SK_MEMINFO_VARS];
        socklen_t len = sizeof mem;
        if (getsockopt(li->fd, SOL_SOCKET, SO_MEMINFO, mem, &len) == 0 &&
            len > (socklen_t)(SK_MEMINFO_DROPS * sizeof mem[0]) &&
            mem[SK_MEMINFO_DROPS] > li->cnt.rx_drops) {
            li->cnt.rx_drops = mem[SK_MEMINFO_DROPS];
        }
    }
    *out = li->cnt;
}

int adcs_port_linux_fd(uint32_t ifc)
{
    const linux_if_t *li = lx_get(ifc);
    return (li == NULL || !li->open) ? -1 : li->fd;
}

uint32_t adcs_port_linux_stamp_error_ns(uint32_t ifc)
{
    const linux_if_t *li = lx_get(ifc);
    return (li == NULL || !li->open) ? UINT32_MAX : li->last_err_ns;
}
