/*
 * Between the files of the mcu port (fsw/port/mcu): clock, UART rings, fault path.
 */
#ifndef ADCS_MCU_INTERNAL_H
#define ADCS_MCU_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/port_mcu.h"
#include "mcu_board.h"

/* SysTick ticks per microsecond (the board's core clock). */
#define MCU_TICKS_PER_US (BOARD_SYSCLK_HZ / 1000000u)
_Static_assert(BOARD_SYSCLK_HZ % 1000000u == 0u, "the core clock: whole MHz");

/* Clock (mcu_clock.c): SysTick running, the wake-up timer ready. Idempotent. */
void mcu_clock_init(void);
/* Sleep (WFI) until an interrupt, or at the latest until deadline_ticks; returns at once if it
 * passed. Call with interrupts masked (PRIMASK) after checking the condition waited for, so
 * that an interrupt that makes it true cannot slip in between; returns with them masked. */
void mcu_clock_sleep_masked(uint64_t deadline_ticks);

/* The slcan line's rings (mcu_line.c) over the board's UART. */
void mcu_uart_init(void);
bool mcu_uart_rx_pop(uint8_t *byte);
bool mcu_uart_rx_empty(void);
/* Queue all n bytes, or none (false) if the TX ring has not room for them; transmission starts
 * at once unless held. */
bool mcu_uart_tx_push(const char *bytes, size_t n);
/* Hold (true) the start of transmission while a burst's lines are queued; release (false)
 * starts it for what was queued meanwhile. */
void mcu_uart_tx_hold(bool hold);
/* Start transmission of what the TX ring holds (a held burst waiting for room). */
void mcu_uart_tx_kick(void);
/* With interrupts masked (fault path): write out the TX ring, then bytes[0..n-1], polling the
 * UART; each byte waits at most a bounded number of polls. */
void mcu_uart_flush_polled(const char *bytes, size_t n);
/* The ISR side, for the board's UART handlers: room in the RX ring; a byte into it (call only
 * with room); the ring found full (the board paused its receive interrupt: counted, resumed by
 * mcu_uart_rx_pop at half empty); the next byte to send (false: the TX ring is empty). */
bool mcu_rx_room(void);
void mcu_rx_put(uint8_t b);
void mcu_rx_throttle(void);
bool mcu_tx_take(uint8_t *b);
/* The link counters, shared by the UART and the port (saturating increments). */
extern adcs_port_mcu_counters_t mcu_link_cnt;
extern adcs_can_counters_t mcu_can_cnt;

static inline void mcu_count(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

#endif /* ADCS_MCU_INTERNAL_H */
