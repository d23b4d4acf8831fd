/*
 * The main loop of the Cortex-M3 flight image: the flight node (adcs/fsw_node.h, lock-step
 * clock) on the mcu port (adcs/port.h, adcs/port_mcu.h). What fsw/app/fsw/main.c's lock-step
 * loop is on Linux, with the port's bursts:
 *
 *   every frame of a receive burst (what the line delivered by the time the loop woke: a time
 *   grant's burst is the boards' frames and the HARNESS_TIME that grants) goes to fsw_node_rx
 *   in its order (the node holds the frames for the core until the HARNESS_TIME tick that
 *   steps them: the clock rule is the node's), and whatever the node returned for the burst
 *   is sent in one send burst, in its order, before the loop waits again.
 *
 * At start, and whenever the host reopens the slcan channel (Linux's slcan driver sends C, S8,
 * O when its interface comes up), the image sends the CANopen boot-up message (0x701 #00): the
 * sign that the node is on the link, before any harness talks to it. (The node itself sends
 * its boot-up frame again at its first tick, as every port's node does: that is the one a
 * session sees.) The watchdog starts with the first tick and is kicked after every frame and
 * whenever the loop wakes while it waits (in lock-step time stands still for the flight
 * software between two ticks: waiting is not a fault; a step that hangs, or an interrupt
 * storm that keeps the loop from running, is).
 */
#ifndef ADCS_IMAGE_LOOP_H
#define ADCS_IMAGE_LOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"
#include "adcs/port.h"
#include "adcs/port_mcu.h"

#define IMAGE_IFC 0u
#define IMAGE_DEVICE "uart0"
/* Frames one call of the node may return (FSW_NODE_MIN_OUT is enough for one frame in). */
#define IMAGE_OUT_CAP (FSW_NODE_MIN_OUT + 4u)
/* Frames one receive burst takes at most, and the answers one send burst holds (sent early
 * when fewer than IMAGE_OUT_CAP places are left). */
#define IMAGE_BURST_IN 16u
#define IMAGE_BURST_OUT (2u * IMAGE_OUT_CAP)
/* First watchdog stage [us]: warning (EMCY) after this long without a kick, reset after twice
 * that. Five control cycles. */
#define IMAGE_WDOG_US 500000u
/* Longest wait for a frame before the loop kicks and waits again [us]. */
#define IMAGE_WAIT_US 100000u
#define IMAGE_SEND_TIMEOUT_US 20000u

/* The loop's account, in RAM for a debugger (QEMU's monitor) to read; saturating counts.
 * hil/py/pil.py reads it by its generated layout (hil/py/cm3_layout.py). */
typedef struct {
    uint32_t ticks;            /* HARNESS_TIME frames handed to the node */
    uint32_t node_errors;      /* fsw_node_rx calls that did not return ADCS_OK */
    uint32_t frames_in;        /* frames handed to the node */
    uint32_t frames_out;       /* frames the node returned and the port accepted */
    uint32_t tx_failed;        /* frames the port did not accept */
    uint32_t steps;            /* ticks that stepped the flight core (a control phase) */
    uint32_t cycles;           /* of those, the cycles' command phases (the law ran) */
    uint32_t step_ticks_last;  /* SysTick ticks (25 MHz) of the last tick's fsw_node_rx */
    uint32_t step_ticks_max;   /* the longest of any tick */
    uint32_t cycle_ticks_max;  /* the longest control cycle (its ticks summed) */
    uint64_t step_ticks_sum;   /* every tick that stepped the core */
    uint32_t stack_high_water_B;
    uint32_t starts;           /* starts since power-on (adcs_port_mcu_starts) */
    uint32_t last_cause;       /* adcs_mcu_cause_t of the fault before this start */
    uint32_t wdog_kicks;       /* watchdog reloads (it never fired while this grows and
                                  starts stays 1) */
    uint32_t bootups;          /* boot-up messages the loop sent (at start, on reopens) */
    uint32_t channel_opens;    /* the slcan channel's opens, as the loop last saw them */
    uint32_t opens_announced;  /* ... and as its last boot-up message announced them: equal
                                  once the boot-up for the host's last "O" has gone out */
    uint32_t bursts_in;        /* receive bursts (each one wake-up of the loop with frames) */
    uint32_t burst_in_max;     /* the most frames one of them carried */
    uint32_t bursts_out;       /* send bursts of the node's answers */
} image_loop_stats_t;

extern volatile image_loop_stats_t image_loop_stats;

/* Where a debugger finds the node's own account: IMAGE_NODE_MAP_N pairs (address, bytes),
 * filled by image_loop_init, in this order (hil/py/pil.py NODE_MAP reads them): the node's
 * counters (fsw_node_counters_t), its SDO server's (sdo_counters_t), the NMT state, the last
 * refusal, the active set's CRC, the core's cycles, mode, transitions, law errors and
 * saturated commands, and the driver counters (drv_counters_t) of the magnetometer, torquer
 * and attitude boards, of the ground's mode commands and of frames from no known sender. */
#define IMAGE_NODE_MAP_N 15u
extern volatile uint32_t image_node_map[2u * IMAGE_NODE_MAP_N];

/* One call into the node: fsw_node_rx, or a test image's wrapper of it (tests/pil). */
typedef adcs_status_t (*image_rx_fn)(fsw_node_t *n, const adcs_can_frame_t *in,
                                     adcs_can_frame_t *out, uint32_t cap, uint32_t *n_out);

/* The loop's state. */
typedef struct {
    fsw_node_t *node;
    image_rx_fn rx;
    uint32_t opens;    /* adcs_port_mcu_channel_opens at the last boot-up message */
    bool wdog_on;
} image_loop_t;

/* Opens the port, installs the fault hook, sends the boot-up message. rx NULL: fsw_node_rx.
 * Returns ADCS_OK, ADCS_E_NULL or the port's error. */
adcs_status_t image_loop_init(image_loop_t *l, fsw_node_t *node, image_rx_fn rx);

/* Runs the loop for ever. */
void image_loop_run(image_loop_t *l) __attribute__((noreturn));

/* The fault hook (adcs_mcu_fault_hook_t): OBC_EMCY with code 0x6100 (internal software),
 * error register 0x01 (generic) after a HardFault or another exception, 0x81 (generic +
 * manufacturer bit 7) for the watchdog's warning, the counter the fault count mod 16, the
 * info the PC that was interrupted. */
bool image_emcy_hook(const adcs_mcu_fault_record_t *rec, adcs_can_frame_t *frame);

/* The node every flight image runs (image_main.c, tests/pil): lock-step clock, the binding
 * of the library the image links (fsw_node_binding_build), the dictionary's defaults as the
 * boot set (parameters arrive over SDO), no store (0x1010 refused: this board has no
 * parameter memory). Returns fsw_node_init's status. */
adcs_status_t image_node_init(fsw_node_t *node);

#endif /* ADCS_IMAGE_LOOP_H */
