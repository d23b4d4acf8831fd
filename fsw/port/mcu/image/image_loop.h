/*
 * The main loop of the Cortex-M3 flight image: the mcu port (adcs/port.h, adcs/port_mcu.h) and
 * the flight core, driven in lock-step by the harness time frame HARNESS_TIME (0x010), with
 * the clock rule of the flight node:
 *
 *   frames received are buffered; each HARNESS_TIME(t) frame steps the core at t with the
 *   frames received since the previous one (each stamped t), in their order, and the core's
 *   frames are sent in the order it returns them.
 *
 * A malformed HARNESS_TIME, or one earlier than the clock, steps nothing (counted); frames
 * before the first HARNESS_TIME are dropped (counted), as adcs-fsw does. At start, and
 * whenever the host reopens the slcan channel (Linux's slcan driver sends C, S8, O when its
 * interface comes up), the image sends the CANopen boot-up message (OBC_HEARTBEAT, state 0):
 * the harness's sign that the node is on the bus. The watchdog starts with the first step and is kicked once per step and
 * whenever the loop wakes while it waits for the harness (in lock-step time stands still for
 * the flight software between two time frames: waiting is not a fault; a step that hangs, or
 * an interrupt storm that keeps the loop from running, is).
 *
 * This is the one place that knows the core: when fsw/node lands, image_loop_step calls it
 * instead (frames in, frames out, at the time frame's t).
 */
#ifndef ADCS_IMAGE_LOOP_H
#define ADCS_IMAGE_LOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/fsw_core.h"
#include "adcs/port.h"
#include "adcs/port_mcu.h"

#define IMAGE_IFC 0u
#define IMAGE_DEVICE "uart0"
/* Frames buffered between two time frames (a cycle brings about 12). */
#define IMAGE_IN_CAP 32u
/* Frames one step may return. */
#define IMAGE_OUT_CAP 8u
/* First watchdog stage [us]: warning (EMCY) after this long without a kick, reset after twice
 * that. Five control cycles. */
#define IMAGE_WDOG_US 500000u
/* Longest wait for a frame before the loop kicks and waits again [us]. */
#define IMAGE_WAIT_US 100000u
#define IMAGE_SEND_TIMEOUT_US 20000u

/* The loop's account, in RAM for a debugger (QEMU's monitor) to read; saturating counts. */
typedef struct {
    uint32_t steps;            /* time frames that stepped the core */
    uint32_t step_errors;      /* steps that returned an error */
    uint32_t frames_in;        /* frames buffered and stepped */
    uint32_t frames_out;       /* frames the core returned and the port accepted */
    uint32_t tx_failed;        /* frames the port did not accept */
    uint32_t in_dropped;       /* frames lost to a full buffer */
    uint32_t early;            /* frames before the first time frame, bad or backward times */
    uint32_t step_ticks_last;  /* SysTick ticks (25 MHz) of the last fsw_core_step */
    uint32_t step_ticks_max;
    uint64_t step_ticks_sum;
    uint32_t stack_high_water_B;
    uint32_t starts;           /* starts since power-on (adcs_port_mcu_starts) */
    uint32_t last_cause;       /* adcs_mcu_cause_t of the fault before this start */
} image_loop_stats_t;

extern volatile image_loop_stats_t image_loop_stats;

/* The lock-step state: the clock, the buffered frames. */
typedef struct {
    fsw_core_t *core;
    uint64_t now_us;
    bool have_time;
    adcs_can_frame_t in[IMAGE_IN_CAP];
    uint32_t n_in;
    uint32_t opens; /* adcs_port_mcu_channel_opens at the last boot-up message */
} image_loop_t;

/* Opens the port, installs the fault hook, sends the boot-up message. Returns ADCS_OK or the
 * port's error. */
adcs_status_t image_loop_init(image_loop_t *l, fsw_core_t *core);

/* Runs the loop for ever. */
void image_loop_run(image_loop_t *l) __attribute__((noreturn));

/* The fault hook (adcs_mcu_fault_hook_t): OBC_EMCY with code 0x6100 (internal software),
 * error register 0x01 (generic) after a HardFault or another exception, 0x81 (generic +
 * manufacturer bit 7) for the watchdog's warning, the counter the fault count mod 16, the
 * info the PC that was interrupted. */
bool image_emcy_hook(const adcs_mcu_fault_record_t *rec, adcs_can_frame_t *frame);

#endif /* ADCS_IMAGE_LOOP_H */
