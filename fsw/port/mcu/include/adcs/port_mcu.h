/*
 * What the bare-metal Cortex-M3 port (fsw/port/mcu, on QEMU's mps2-an385 or lm3s6965evb: its
 * boards, fsw/port/mcu/board/) offers besides
 * adcs/port.h: the details of its CAN link, the watchdog, the fault path, the stack high-water
 * mark. Only an image's main loop includes this; drivers, core and application see port.h.
 *
 * The CAN link is the slcan (LAWICEL) line protocol (adcs/slcan.h) on the board's UART 0:
 * frames are t-lines both ways, and the port answers the adapter commands a host sends (Linux's slcan
 * driver, can-utils' slcan_attach) as an slcan adapter would: CR when accepted, BEL when
 * refused. The channel is open from adcs_port_can_open on (the adapter's auto-start: a flight
 * node is back on the bus after a reset without being told); C closes it (no frame in or out),
 * O or L opens it again, S/s are accepted only while closed, F answers the status flags, V and
 * N the version and serial number, Z0 is accepted and Z1 refused (no time stamps). A t-line
 * taken from the host is acknowledged with "z" + CR as LAWICEL adapters do (Linux's driver
 * ignores the answer; it is what lets the host side of User-Mode Linux's serial line release
 * the driver's next frame, hil/README.md "Processor in the loop"). Device name: "uart0".
 */
#ifndef ADCS_PORT_MCU_H
#define ADCS_PORT_MCU_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/port.h"

/* Byte rings between the UART interrupts and the port [bytes, powers of two]. */
#ifndef ADCS_PORT_MCU_RX_RING
#define ADCS_PORT_MCU_RX_RING 512u
#endif
#ifndef ADCS_PORT_MCU_TX_RING
#define ADCS_PORT_MCU_TX_RING 1024u
#endif

/* The link's own account, finer than adcs_can_counters_t (which the port keeps as well:
 * rx_drops = bytes lost to UART RX overruns, err_frames = UART overruns with err_class
 * ADCS_CAN_ERR_CTRL, rx_errors = every line below that delivered no frame, tx_errors = sends
 * while the channel was closed or listen-only). Counters saturate. */
typedef struct {
    uint32_t rx_bytes;          /* bytes the UART delivered */
    uint32_t tx_bytes;          /* bytes written to the UART */
    uint32_t rx_ring_full;      /* times the RX ring filled: reception paused (the RX
                                   interrupt off) until the thread had made room; no byte is
                                   lost here (a UART that goes on receiving overruns) */
    uint32_t tx_ring_full;      /* send attempts that found the TX ring full */
    uint32_t uart_rx_overruns;  /* UART RX overrun (a byte arrived before the last was read) */
    uint32_t uart_tx_overruns;  /* UART TX overrun (DATA written while full: a port bug) */
    uint32_t framing_errors;    /* bytes received with a framing, parity or break error (the
                                   PL011 of lm3s6965evb flags them; always 0 on mps2-an385,
                                   whose CMSDK UART has no such flag: a corrupted byte shows
                                   as a malformed line) */
    uint32_t lines_malformed;   /* lines that decode to nothing (slcan SLCAN_LINE_BAD) */
    uint32_t lines_too_long;    /* of those, longer than SLCAN_LINE_MAX */
    uint32_t frames_not_icd;    /* 29-bit or remote frames (not part of the flight ICD) */
    uint32_t frames_closed;     /* frames that came while the channel was closed */
    uint32_t frames_filtered;   /* frames the receive filters did not accept */
    uint32_t commands;          /* adapter commands answered with CR (not the z of a frame) */
    uint32_t commands_refused;  /* adapter commands answered with BEL */
    uint32_t rx_sleeps;         /* the thread slept (WFI) waiting for bytes: its wake-ups */
    uint32_t rx_bursts;         /* receive bursts that returned frames (one wait at most each,
                                   then every complete line the RX ring held) */
    uint32_t tx_bursts;         /* send bursts: their lines queued with one start of the
                                   UART's transmission */
} adcs_port_mcu_counters_t;

/* Copy the link's counters. Returns ADCS_OK or ADCS_E_NULL. */
adcs_status_t adcs_port_mcu_counters(adcs_port_mcu_counters_t *out);

/* The channel state the host set (open after adcs_port_can_open), and how many times it was
 * opened (1 after adcs_port_can_open, +1 for every O or L that reopened it): a node announces
 * itself again when it is back on the bus. */
bool adcs_port_mcu_channel_open(void);
uint32_t adcs_port_mcu_channel_opens(void);

/*
 * The board's watchdog (the CMSDK one on mps2-an385, its Luminary variant on lm3s6965evb, as
 * QEMU models them): it counts the 25 MHz clock down from its load value; at zero it raises its
 * warning (the NMI on mps2-an385, IRQ 18 on lm3s6965evb) and reloads; at zero again with the
 * warning still raised it resets the system. Start with a stage of timeout_us (first warning at
 * timeout_us, reset at 2 x timeout_us without a kick), 1 ms .. 100 s. The warning runs the
 * fault hook with cause ADCS_MCU_CAUSE_WATCHDOG and waits for the reset.
 * Returns ADCS_OK or ADCS_E_RANGE.
 */
adcs_status_t adcs_port_mcu_wdog_start(uint32_t timeout_us);
/* Reload the watchdog. */
void adcs_port_mcu_wdog_kick(void);

typedef enum {
    ADCS_MCU_CAUSE_POWER_ON = 0, /* no fault recorded before this start */
    ADCS_MCU_CAUSE_HARDFAULT = 1,
    ADCS_MCU_CAUSE_WATCHDOG = 2,
    ADCS_MCU_CAUSE_EXCEPTION = 3, /* any other unexpected exception (number in the record) */
} adcs_mcu_cause_t;

/* What the fault path records in RAM that survives the reset (not cleared at start-up). */
typedef struct {
    uint32_t cause;       /* adcs_mcu_cause_t of the last fault */
    uint32_t pc;          /* stacked PC of the code that was interrupted */
    uint32_t exception;   /* exception number (IPSR) */
    uint32_t faults;      /* faults since power-on (saturating) */
} adcs_mcu_fault_record_t;

/*
 * The fault hook: called from the HardFault and watchdog-warning handlers, and from every other
 * unexpected exception, with interrupts masked; it fills *frame with the frame the node
 * sends before it resets (the image sends its OBC_EMCY). Return false to send nothing.
 */
typedef bool (*adcs_mcu_fault_hook_t)(const adcs_mcu_fault_record_t *rec, adcs_can_frame_t *frame);

/* Install the hook (NULL: none). The fault path then drains the TX ring by polling the UART
 * (bounded), writes the hook's frame, and resets the system (SYSRESETREQ), except after the
 * watchdog's warning, where it waits for the watchdog's own reset. */
void adcs_port_mcu_set_fault_hook(adcs_mcu_fault_hook_t hook);

/* The record of the fault before this start (cause POWER_ON after a cold start), and the
 * number of starts since power-on. */
adcs_mcu_fault_record_t adcs_port_mcu_last_fault(void);
uint32_t adcs_port_mcu_starts(void);

/* Called once by the image's start-up before anything else runs: classifies the start (cold
 * or after a fault), paints the free stack for the high-water mark. */
void adcs_port_mcu_boot(void);

/* The main stack: its size [bytes] (linker script), and the deepest use since boot [bytes]
 * (paint and scan: the lowest word that no longer holds the paint, scanned from the bottom of
 * the stack up, a few thousand instructions for a 4 KiB stack); the value is kept in
 * adcs_port_mcu_stack_high_water_B for a debugger to read. */
uint32_t adcs_port_mcu_stack_size(void);
uint32_t adcs_port_mcu_stack_scan(void);
extern volatile uint32_t adcs_port_mcu_stack_high_water_B;

/* SysTick ticks (25 MHz) since start-up: the clock behind adcs_port_time_us, 40 ns a tick.
 * Under QEMU -icount shift=N a tick is 40 / 2^N instructions (tools/bench/README.md). */
uint64_t adcs_port_mcu_ticks(void);

/* The fault path itself (exception number, stacked frame): what the HardFault and NMI handlers
 * run, and what an image's handler of any other unexpected exception calls. */
void adcs_port_mcu_fault(uint32_t ipsr, const uint32_t *frame) __attribute__((noreturn));

/* Reset the system now (SYSRESETREQ). */
void adcs_port_mcu_reset(void) __attribute__((noreturn));

#endif /* ADCS_PORT_MCU_H */
