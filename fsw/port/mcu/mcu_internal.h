/*
 * Between the files of the mcu port (fsw/port/mcu): clock, UART rings, fault path.
 */
#ifndef ADCS_MCU_INTERNAL_H
#define ADCS_MCU_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/port_mcu.h"
#include "an385.h"

/* SysTick ticks per microsecond (25 MHz). */
#define MCU_TICKS_PER_US (AN385_SYSCLK_HZ / 1000000u)

/* Clock (mcu_clock.c): SysTick running, the wake-up timer ready. Idempotent. */
void mcu_clock_init(void);
/* Sleep (WFI) until an interrupt, or at the latest until deadline_ticks; returns at once if it
 * passed. Call with interrupts masked (PRIMASK) after checking the condition waited for, so
 * that an interrupt that makes it true cannot slip in between; returns with them masked. */
void mcu_clock_sleep_masked(uint64_t deadline_ticks);

/* UART 0 and its rings (mcu_uart.c). */
void mcu_uart_init(void);
bool mcu_uart_rx_pop(uint8_t *byte);
bool mcu_uart_rx_empty(void);
/* Queue all n bytes, or none (false) if the TX ring has not room for them. */
bool mcu_uart_tx_push(const char *bytes, size_t n);
/* With interrupts masked (fault path): write out the TX ring, then bytes[0..n-1], polling the
 * UART; each byte waits at most a bounded number of polls. */
void mcu_uart_flush_polled(const char *bytes, size_t n);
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
