/*
 * adcs/port.h on the bare-metal Cortex-M3, on every board: CAN through the slcan line protocol
 * (adcs/slcan.h) on the board's UART (mcu_line.c, mcu_board.h), the SysTick clock
 * (mcu_clock.c); the arguments checked by the common layer (port_impl.h). See adcs/port_mcu.h
 * for how the port answers a host's adapter commands. One CAN link: one interface open at a
 * time, on device "uart0". The bursts: a receive burst takes every complete line the RX ring
 * holds after one wait at most, a send burst queues its lines and starts the UART once (the
 * answers "z" of a receive burst's frames likewise), so a burst of lines is one wake-up of the
 * thread and one start of transmission; a send burst ends with an empty line (CR alone), which
 * marks its end for the host.
 */
#include <string.h>

#include "adcs/port.h"
#include "adcs/port_mcu.h"
#include "adcs/slcan.h"
#include "mcu_internal.h"
#include "port_impl.h"

#define DEVICE_NAME "uart0"
/* How long a receive burst waits for the rest of a line it has the start of [us]. */
#define LINE_REST_US 2000u

/* device names DEVICE_NAME: at most sizeof DEVICE_NAME bytes compared, none read past the end of
 * a shorter name (its NUL differs first). Not strcmp: newlib's is 440 B of flash for this one
 * comparison in a 64 KiB image. */
static bool is_device(const char *device)
{
    for (size_t i = 0u; i < sizeof DEVICE_NAME; i++) {
        if (device[i] != DEVICE_NAME[i]) {
            return false;
        }
    }
    return true;
}

/* Answers of the LAWICEL protocol. */
static const char ans_ok[] = {SLCAN_CR};
static const char ans_frame[] = {'z', SLCAN_CR}; /* a t-line taken (LAWICEL) */
static const char ans_err[] = {SLCAN_BEL};
static const char ans_version[] = "V0101\r"; /* hardware 01, software 01 */
static const char ans_serial[] = BOARD_SLCAN_SERIAL "\r";

typedef struct {
    bool open;          /* adcs_port_can_open done */
    uint32_t ifc;
    bool chan_open;     /* slcan channel open (O/L), closed by C */
    bool listen_only;   /* opened with L: no transmission */
    uint8_t speed;      /* S setting, 0..8 (8: 1 Mbit/s) */
    uint8_t flags;      /* status flags since the last F */
    uint32_t overruns_seen; /* UART RX overruns at the last look */
    uint32_t opens;     /* times the channel was opened */
    adcs_can_filter_t filters[ADCS_PORT_CAN_MAX_FILTERS];
    uint32_t n_filters;
    slcan_rx_t rx;
} mcu_link_t;

static mcu_link_t g_link;
static bool g_counted_once; /* counters kept after close until the next open */

static void answer(const char *s, size_t n, bool ok)
{
    mcu_count(ok ? &mcu_link_cnt.commands : &mcu_link_cnt.commands_refused);
    if (!mcu_uart_tx_push(s, n)) {
        mcu_count(&mcu_link_cnt.tx_ring_full);
        g_link.flags |= SLCAN_FLAG_TX_FIFO_FULL;
    }
}

static void reject_line(void)
{
    mcu_count(&mcu_can_cnt.rx_errors);
}

/* One complete line. Returns true (and fills *out) when it delivers a frame. */
static bool handle_line(const slcan_line_t *l, adcs_can_frame_t *out)
{
    mcu_link_t *k = &g_link;
    switch (l->kind) {
    case SLCAN_LINE_FRAME:
        if (!k->chan_open) {
            mcu_count(&mcu_link_cnt.frames_closed);
            reject_line();
            answer(ans_err, sizeof ans_err, false);
            return false;
        }
        if (l->frame.ext || l->frame.rtr) {
            mcu_count(&mcu_link_cnt.frames_not_icd);
            reject_line();
            return false;
        }
        if (!adcs_can_filter_accepts(k->filters, k->n_filters, (uint16_t)l->frame.id)) {
            mcu_count(&mcu_link_cnt.frames_filtered);
            return false;
        }
        if (!mcu_uart_tx_push(ans_frame, sizeof ans_frame)) { /* not a command: not counted */
            mcu_count(&mcu_link_cnt.tx_ring_full);
            k->flags |= SLCAN_FLAG_TX_FIFO_FULL;
        }
        memset(out, 0, sizeof *out);
        out->t_us = adcs_port_time_us();
        out->id = (uint16_t)l->frame.id;
        out->dlc = l->frame.dlc;
        memcpy(out->data, l->frame.data, l->frame.dlc);
        mcu_count(&mcu_can_cnt.rx_frames);
        return true;
    case SLCAN_LINE_EMPTY:
        answer(ans_ok, sizeof ans_ok, true);
        return false;
    case SLCAN_LINE_OPEN:
    case SLCAN_LINE_LISTEN:
        if (k->chan_open) {
            answer(ans_err, sizeof ans_err, false);
        } else {
            k->chan_open = true;
            k->listen_only = l->kind == SLCAN_LINE_LISTEN;
            mcu_count(&k->opens);
            answer(ans_ok, sizeof ans_ok, true);
        }
        return false;
    case SLCAN_LINE_CLOSE:
        k->chan_open = false;
        k->listen_only = false;
        answer(ans_ok, sizeof ans_ok, true);
        return false;
    case SLCAN_LINE_SPEED:
    case SLCAN_LINE_BTR:
        if (k->chan_open) {
            answer(ans_err, sizeof ans_err, false);
        } else {
            if (l->kind == SLCAN_LINE_SPEED) {
                k->speed = (uint8_t)l->arg;
            }
            answer(ans_ok, sizeof ans_ok, true);
        }
        return false;
    case SLCAN_LINE_FLAGS: {
        char buf[4];
        size_t n = 0u;
        if (slcan_encode_flags(buf, sizeof buf, k->flags, &n) == ADCS_OK) {
            k->flags = 0u;
            answer(buf, n, true);
        }
        return false;
    }
    case SLCAN_LINE_VERSION:
        answer(ans_version, sizeof ans_version - 1u, true);
        return false;
    case SLCAN_LINE_SERIAL:
        answer(ans_serial, sizeof ans_serial - 1u, true);
        return false;
    case SLCAN_LINE_TIMESTAMP:
        answer(l->arg == 0u ? ans_ok : ans_err, 1u, l->arg == 0u);
        return false;
    case SLCAN_LINE_BAD:
    default:
        mcu_count(&mcu_link_cnt.lines_malformed);
        if (l->err == SLCAN_ERR_LONG) {
            mcu_count(&mcu_link_cnt.lines_too_long);
        }
        reject_line();
        answer(ans_err, sizeof ans_err, false);
        return false;
    }
}

bool adcs_port_impl_is_open(uint32_t ifc)
{
    return g_link.open && g_link.ifc == ifc;
}

adcs_status_t adcs_port_impl_can_open(uint32_t ifc, const char *device,
                                      const adcs_can_filter_t *filters, uint32_t n_filters)
{
    if (g_link.open || !is_device(device)) {
        return ADCS_E_IO; /* one CAN link, held by another interface; or not its device */
    }
    memset(&g_link, 0, sizeof g_link);
    memset(&mcu_link_cnt, 0, sizeof mcu_link_cnt);
    memset(&mcu_can_cnt, 0, sizeof mcu_can_cnt);
    if (n_filters > 0u) {
        memcpy(g_link.filters, filters, n_filters * sizeof filters[0]);
    }
    g_link.n_filters = n_filters;
    g_link.ifc = ifc;
    g_link.speed = SLCAN_SPEED_MAX;
    g_link.chan_open = true; /* auto-start: see adcs/port_mcu.h */
    g_link.opens = 1u;
    (void)slcan_rx_init(&g_link.rx);
    mcu_clock_init();
    mcu_uart_init();
    g_link.open = true;
    g_counted_once = true;
    return ADCS_OK;
}

void adcs_port_impl_can_close(uint32_t ifc)
{
    (void)ifc;
    g_link.open = false;
}

adcs_status_t adcs_port_impl_can_send(uint32_t ifc, const adcs_can_frame_t *frame,
                                      uint32_t timeout_us)
{
    (void)ifc;
    if (!g_link.chan_open || g_link.listen_only) {
        mcu_count(&mcu_can_cnt.tx_errors);
        return ADCS_E_IO;
    }
    slcan_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = frame->id;
    f.dlc = frame->dlc;
    memcpy(f.data, frame->data, frame->dlc);
    char line[SLCAN_FRAME_LINE_MAX];
    size_t n = 0u;
    if (slcan_encode_frame(line, sizeof line, &f, &n) != ADCS_OK) {
        mcu_count(&mcu_can_cnt.tx_errors);
        return ADCS_E_IO;
    }
    const uint64_t wait_ticks = (uint64_t)(timeout_us / ADCS_PORT_CAN_TX_RETRIES) * MCU_TICKS_PER_US;
    for (uint32_t attempt = 0u;; attempt++) {
        if (mcu_uart_tx_push(line, n)) {
            mcu_count(&mcu_can_cnt.tx_frames);
            return ADCS_OK;
        }
        mcu_count(&mcu_link_cnt.tx_ring_full);
        g_link.flags |= SLCAN_FLAG_TX_FIFO_FULL;
        mcu_uart_tx_kick(); /* a held burst: what it queued so far makes the room */
        if (timeout_us == 0u || attempt >= ADCS_PORT_CAN_TX_RETRIES) {
            mcu_count(&mcu_can_cnt.tx_drops);
            return ADCS_E_FULL;
        }
        mcu_count(&mcu_can_cnt.tx_retries);
        const uint64_t until = adcs_port_mcu_ticks() + wait_ticks;
        for (uint32_t naps = 0u; naps < 64u && adcs_port_mcu_ticks() < until; naps++) {
            const uint32_t primask = mcu_irq_save();
            mcu_clock_sleep_masked(until); /* the TX interrupt or the deadline wakes it */
            mcu_irq_restore(primask);
        }
    }
}

adcs_status_t adcs_port_impl_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us)
{
    (void)ifc;
    const uint64_t deadline = adcs_port_mcu_ticks() + (uint64_t)timeout_us * MCU_TICKS_PER_US;
    for (;;) {
        uint8_t b;
        adcs_can_frame_t f;
        /* A full ring's worth of bytes at most per pass, then the deadline is looked at. */
        for (uint32_t k = 0u; k < ADCS_PORT_MCU_RX_RING && mcu_uart_rx_pop(&b); k++) {
            slcan_line_t l;
            if (slcan_rx_push(&g_link.rx, b, &l) && handle_line(&l, &f)) {
                *frame = f;
                return ADCS_OK;
            }
        }
        const uint32_t overruns = mcu_link_cnt.uart_rx_overruns;
        if (overruns != g_link.overruns_seen) {
            g_link.overruns_seen = overruns;
            g_link.flags |= SLCAN_FLAG_DATA_OVERRUN;
        }
        if (timeout_us == 0u || adcs_port_mcu_ticks() >= deadline) {
            return ADCS_E_TIMEOUT;
        }
        const uint32_t primask = mcu_irq_save();
        if (mcu_uart_rx_empty()) {
            mcu_clock_sleep_masked(deadline);
            mcu_count(&mcu_link_cnt.rx_sleeps);
        }
        mcu_irq_restore(primask);
    }
}

adcs_status_t adcs_port_impl_can_recv_burst(uint32_t ifc, adcs_can_frame_t *frames, uint32_t cap,
                                            uint32_t *n, uint32_t timeout_us)
{
    const adcs_status_t st = adcs_port_impl_can_recv(ifc, &frames[0], timeout_us);
    if (st != ADCS_OK) {
        return st;
    }
    *n = 1u;
    mcu_uart_tx_hold(true); /* the frames' answers "z" go out together */
    for (;;) {
        while (*n < cap && adcs_port_impl_can_recv(ifc, &frames[*n], 0u) == ADCS_OK) {
            (*n)++;
        }
        /* A line begun: its rest is on its way (a burst ends between lines), within
         * LINE_REST_US at most. */
        if (*n >= cap || g_link.rx.len == 0u ||
            adcs_port_impl_can_recv(ifc, &frames[*n], LINE_REST_US) != ADCS_OK) {
            break;
        }
        (*n)++;
    }
    mcu_uart_tx_hold(false);
    mcu_count(&mcu_link_cnt.rx_bursts);
    return ADCS_OK;
}

adcs_status_t adcs_port_impl_can_send_burst(uint32_t ifc, const adcs_can_frame_t *frames,
                                            uint32_t n, uint32_t timeout_us, uint32_t *n_sent)
{
    adcs_status_t st = ADCS_OK;
    mcu_uart_tx_hold(true);
    for (uint32_t k = 0u; k < n && st == ADCS_OK; k++) {
        st = adcs_port_impl_can_send(ifc, &frames[k], timeout_us);
        *n_sent += st == ADCS_OK ? 1u : 0u;
    }
    /* The burst's end: an empty line (a LAWICEL host ignores it; the burst link's relay
     * passes the image's bytes on at it). Lost with a full ring: the relay's hold expires. */
    if (*n_sent > 0u && !mcu_uart_tx_push(ans_ok, sizeof ans_ok)) {
        mcu_count(&mcu_link_cnt.tx_ring_full);
    }
    mcu_uart_tx_hold(false);
    mcu_count(&mcu_link_cnt.tx_bursts);
    return st;
}

void adcs_port_impl_can_counters(uint32_t ifc, adcs_can_counters_t *out)
{
    if (g_counted_once && ifc == g_link.ifc) {
        *out = mcu_can_cnt;
    } else {
        memset(out, 0, sizeof *out);
    }
}


adcs_status_t adcs_port_mcu_counters(adcs_port_mcu_counters_t *out)
{
    if (out == 0) {
        return ADCS_E_NULL;
    }
    *out = mcu_link_cnt;
    return ADCS_OK;
}

bool adcs_port_mcu_channel_open(void)
{
    return g_link.open && g_link.chan_open;
}

uint32_t adcs_port_mcu_channel_opens(void)
{
    return g_link.opens;
}
