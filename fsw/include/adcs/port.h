/*
 * The port boundary (CONTRIBUTING.md point 6): everything the flight software needs from the machine
 * it runs on, as a handful of functions. A port implements them: fsw/port/linux (SocketCAN raw
 * sockets, CLOCK_MONOTONIC), fsw/port/mcu (bare-metal Cortex-M3: slcan on a UART, SysTick),
 * fsw/port/fake (host and target tests: frame queues the test fills and drains, a clock the test
 * advances; its controls are in that port's own header, fsw/port/fake/include/adcs/port_fake.h).
 *
 * The CAN side is raw classic CAN as ARCHITECTURE.md "The CAN bus" lays it out: 11-bit identifiers,
 * data frames of 0..8 bytes (adcs/can_frame.h). Extended identifiers, remote frames and CAN FD
 * frames are not part of the flight ICD: a port refuses to send them and never delivers them.
 *
 * An interface is a small index 0..ADCS_PORT_CAN_MAX_IF-1 chosen by the caller, so a port
 * needs no heap: a process that is several bus nodes (the plant emulates several boards; a
 * test has a sender and a receiver) opens several interfaces, possibly on the same device.
 *
 * Arguments and state are checked once, for every port, by the functions below (fsw/port/port.c,
 * in the common flight library), always in the same order: the interface index (ADCS_E_RANGE),
 * then the pointers (ADCS_E_NULL), then the values (ADCS_E_RANGE: a frame's id or dlc, a
 * filter, a count), then whether the interface is open (ADCS_E_STATE). Only a call that passes
 * reaches the port's own implementation (fsw/port/port_impl.h), which touches the machine alone:
 * the same bad call gets the same answer on every port. Every function returns ADCS_OK or a
 * negative adcs_status_t, listed in its comment; every event that loses or rejects a frame is
 * counted in that interface's adcs_can_counters_t (CONTRIBUTING.md point 9).
 */
#ifndef ADCS_PORT_H
#define ADCS_PORT_H

#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/status.h"

/* Number of interfaces a port can hold open at once. */
#ifndef ADCS_PORT_CAN_MAX_IF
#define ADCS_PORT_CAN_MAX_IF 4u
#endif

/* Number of receive filters one interface accepts. */
#ifndef ADCS_PORT_CAN_MAX_FILTERS
#define ADCS_PORT_CAN_MAX_FILTERS 16u
#endif

/* Longest device name [characters] (Linux's IFNAMSIZ less its NUL). */
#define ADCS_PORT_CAN_DEVICE_MAX 15u

/* Back-pressure: how many times a send is retried before it gives up (ADCS_E_FULL), within
 * its timeout. A retry waits timeout / ADCS_PORT_CAN_TX_RETRIES. */
#ifndef ADCS_PORT_CAN_TX_RETRIES
#define ADCS_PORT_CAN_TX_RETRIES 8u
#endif

/* A receive filter: a frame with identifier id_rx is accepted when
 * (id_rx & mask) == (id & mask). mask 0x7FF matches one identifier, 0x780 a CANopen function
 * code (e.g. id 0x180: every node's measurements). With no filter every data frame is accepted. */
typedef struct {
    uint16_t id;
    uint16_t mask;
} adcs_can_filter_t;

/* Classes of error the controller reports (the bits of an error frame). The values are those of
 * Linux's <linux/can/error.h> CAN_ERR_* classes; a port maps its controller's report onto them. */
enum {
    ADCS_CAN_ERR_TX_TIMEOUT = 0x001, /* transmission timed out */
    ADCS_CAN_ERR_LOSTARB = 0x002,    /* arbitration lost */
    ADCS_CAN_ERR_CTRL = 0x004,       /* controller state: warning, error passive, overflow */
    ADCS_CAN_ERR_PROT = 0x008,       /* protocol violation (bit, form, stuff error) */
    ADCS_CAN_ERR_TRX = 0x010,        /* transceiver status */
    ADCS_CAN_ERR_ACK = 0x020,        /* no acknowledgement on transmission */
    ADCS_CAN_ERR_BUSOFF = 0x040,     /* the controller went bus-off */
    ADCS_CAN_ERR_BUSERROR = 0x080,   /* bus error */
    ADCS_CAN_ERR_RESTARTED = 0x100,  /* the controller restarted after bus-off */
};

/* Per-interface counters for housekeeping telemetry (libcsp's tx/rx/error/drop set). They
 * only grow (wrapping at 2^32); adcs_port_can_open zeroes them. */
typedef struct {
    uint32_t tx_frames;  /* frames accepted by the controller / kernel for transmission */
    uint32_t rx_frames;  /* data frames delivered to the caller */
    uint32_t tx_retries; /* send attempts repeated because of back-pressure */
    uint32_t tx_drops;   /* frames not sent: back-pressure outlasted the send's timeout */
    uint32_t rx_drops;   /* frames lost before the caller read them (receive queue overflow) */
    uint32_t tx_errors;  /* send failures other than back-pressure */
    uint32_t rx_errors;  /* receive failures and malformed frames discarded */
    uint32_t err_frames; /* error frames reported by the controller */
    uint32_t bus_off;    /* error frames that reported bus-off */
    uint32_t err_class;  /* ADCS_CAN_ERR_* bits of the last error frame (0: none yet) */
} adcs_can_counters_t;

/*
 * Open interface ifc on a device and install its receive filters.
 * device:    the port's name for the bus ("vcan0" for SocketCAN, "uart0" on the mcu); the fake
 *            port accepts any name and records it.
 * filters:   n_filters entries (copied); NULL with n_filters 0 accepts every data frame.
 * The error-frame report is always enabled: error frames are counted, never delivered.
 * Returns ADCS_OK; ADCS_E_RANGE (ifc); ADCS_E_NULL (device, or filters with n_filters > 0);
 * ADCS_E_RANGE (a device name longer than ADCS_PORT_CAN_DEVICE_MAX, n_filters above
 * ADCS_PORT_CAN_MAX_FILTERS, a filter id/mask above 0x7FF); ADCS_E_STATE (ifc already open);
 * ADCS_E_IO (the port cannot open it: no such device, no CAN support, the mcu's one link
 * already open on another interface).
 */
adcs_status_t adcs_port_can_open(uint32_t ifc, const char *device,
                                 const adcs_can_filter_t *filters, uint32_t n_filters);

/* Close interface ifc. Returns ADCS_OK; ADCS_E_RANGE (ifc); ADCS_E_STATE (not open). */
adcs_status_t adcs_port_can_close(uint32_t ifc);

/*
 * Send one data frame on interface ifc; returns within about timeout_us.
 * Under back-pressure (the transmit queue is full) the send is retried, waiting
 * timeout_us / ADCS_PORT_CAN_TX_RETRIES between attempts (each retry counted in tx_retries);
 * timeout_us 0 tries once.
 * Returns ADCS_OK (queued for transmission); ADCS_E_FULL (still back-pressured at the timeout:
 * the frame is dropped and counted in tx_drops, the caller decides whether to resend);
 * ADCS_E_IO (any other failure, counted in tx_errors); ADCS_E_RANGE (ifc); ADCS_E_NULL;
 * ADCS_E_RANGE (id, dlc); ADCS_E_STATE (ifc not open).
 */
adcs_status_t adcs_port_can_send(uint32_t ifc, const adcs_can_frame_t *frame, uint32_t timeout_us);

/*
 * Receive the next data frame accepted by interface ifc's filters, waiting at most timeout_us
 * (0: do not wait). frame->t_us is the time the frame arrived (the kernel's receive timestamp
 * on Linux), on the clock of adcs_port_time_us. Error frames met while waiting are counted and
 * skipped, as are malformed frames (rx_errors).
 * Returns ADCS_OK; ADCS_E_TIMEOUT (no frame within timeout_us; *frame untouched); ADCS_E_IO
 * (the OS failed, counted in rx_errors); ADCS_E_RANGE (ifc); ADCS_E_NULL; ADCS_E_STATE.
 */
adcs_status_t adcs_port_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us);

/*
 * The bursts: every port has them. A port with batched I/O (Linux: sendmmsg, recvmmsg) moves a
 * burst in as few system calls as the OS allows; on the others (the mcu, the fake) the common
 * layer (fsw/port/port.c) moves it frame by frame through the port's single-frame functions,
 * with the same contract. *n_sent / *n is zeroed first whenever it is not NULL.
 *
 * Send frames[0..n-1] in order on interface ifc; back-pressure is handled as adcs_port_can_send
 * does, within timeout_us for the whole burst (frame by frame: for each frame). *n_sent: how
 * many were queued (they are the first *n_sent, in order). Returns ADCS_OK (all queued; also
 * for n == 0); ADCS_E_FULL (back-pressure outlasted the timeout: the rest dropped and counted);
 * ADCS_E_IO; ADCS_E_RANGE (ifc); ADCS_E_NULL (n_sent, or frames with n > 0); ADCS_E_RANGE (a
 * frame's id/dlc: nothing sent); ADCS_E_STATE.
 */
adcs_status_t adcs_port_can_send_burst(uint32_t ifc, const adcs_can_frame_t *frames, uint32_t n,
                                       uint32_t timeout_us, uint32_t *n_sent);

/*
 * Receive what interface ifc has: wait at most timeout_us for a first data frame, then take
 * every frame already queued without waiting, up to cap, into frames[0..*n-1] (in arrival
 * order, each as adcs_port_can_recv would deliver it). Returns ADCS_OK (*n >= 1);
 * ADCS_E_TIMEOUT (*n == 0); ADCS_E_IO; ADCS_E_RANGE (ifc); ADCS_E_NULL (frames, n);
 * ADCS_E_RANGE (cap 0); ADCS_E_STATE.
 */
adcs_status_t adcs_port_can_recv_burst(uint32_t ifc, adcs_can_frame_t *frames, uint32_t cap,
                                       uint32_t *n, uint32_t timeout_us);

/* Copy interface ifc's counters (also after it was closed, until it is opened again).
 * Returns ADCS_OK; ADCS_E_RANGE (ifc); ADCS_E_NULL. */
adcs_status_t adcs_port_can_counters(uint32_t ifc, adcs_can_counters_t *out);

/* Monotonic time [us] since an arbitrary origin fixed at start-up; never goes backwards. */
uint64_t adcs_port_time_us(void);

/* Wait until adcs_port_time_us() >= t_us (an absolute deadline, so a periodic task does not
 * drift: ARCHITECTURE.md "Time in a session"). Returns at once if t_us has passed. */
void adcs_port_sleep_until_us(uint64_t t_us);


/* Does filter set (filters, n) accept identifier id? With n == 0 every identifier is accepted.
 * Ports without hardware filtering (the fake, the mcu) use it; Linux leaves it to the kernel. */
static inline int adcs_can_filter_accepts(const adcs_can_filter_t *filters, uint32_t n,
                                          uint16_t id)
{
    if (n == 0u) {
        return 1;
    }
    for (uint32_t k = 0u; k < n && k < ADCS_PORT_CAN_MAX_FILTERS; k++) {
        if ((uint16_t)(id & filters[k].mask) == (uint16_t)(filters[k].id & filters[k].mask)) {
            return 1;
        }
    }
    return 0;
}

#endif /* ADCS_PORT_H */
