/*
 * The slcan line's byte rings of the mcu port, on every board: interrupt-driven receive and
 * transmit rings (bounded, no heap) between the board's UART driver (its interrupt handlers
 * call mcu_rx_* and mcu_tx_*, mcu_internal.h) and the port's thread (port_mcu.c). Single
 * producer / single consumer each: the RX interrupt fills the RX ring, the thread empties it;
 * the thread fills the TX ring, the TX interrupt empties it. Indices are free-running 32-bit
 * counts (length = head - tail).
 */
#include <string.h>

#include "mcu_board.h"
#include "mcu_internal.h"

_Static_assert((ADCS_PORT_MCU_RX_RING & (ADCS_PORT_MCU_RX_RING - 1u)) == 0u, "RX ring: power of 2");
_Static_assert((ADCS_PORT_MCU_TX_RING & (ADCS_PORT_MCU_TX_RING - 1u)) == 0u, "TX ring: power of 2");

adcs_port_mcu_counters_t mcu_link_cnt;
adcs_can_counters_t mcu_can_cnt;

static uint8_t g_rx[ADCS_PORT_MCU_RX_RING];
static uint8_t g_tx[ADCS_PORT_MCU_TX_RING];
static volatile uint32_t g_rx_head, g_rx_tail; /* head: ISR, tail: thread */
static volatile uint32_t g_tx_head, g_tx_tail; /* head: thread, tail: ISR */
static volatile bool g_rx_throttled;           /* RX interrupt off: the ring was full */
static bool g_tx_held;                         /* a burst is being queued: no kick yet */

void mcu_uart_init(void)
{
    g_rx_head = g_rx_tail = 0u;
    g_tx_head = g_tx_tail = 0u;
    g_rx_throttled = false;
    g_tx_held = false;
    board_uart_init();
}

bool mcu_rx_room(void)
{
    return g_rx_head - g_rx_tail < ADCS_PORT_MCU_RX_RING;
}

void mcu_rx_put(uint8_t b)
{
    const uint32_t head = g_rx_head;
    g_rx[head & (ADCS_PORT_MCU_RX_RING - 1u)] = b;
    g_rx_head = head + 1u;
    mcu_count(&mcu_link_cnt.rx_bytes);
}

void mcu_rx_throttle(void)
{
    g_rx_throttled = true;
    mcu_count(&mcu_link_cnt.rx_ring_full);
}

bool mcu_tx_take(uint8_t *b)
{
    const uint32_t tail = g_tx_tail;
    if (tail == g_tx_head) {
        return false;
    }
    *b = g_tx[tail & (ADCS_PORT_MCU_TX_RING - 1u)];
    g_tx_tail = tail + 1u;
    mcu_count(&mcu_link_cnt.tx_bytes);
    return true;
}

bool mcu_uart_rx_pop(uint8_t *byte)
{
    const uint32_t tail = g_rx_tail;
    if (tail == g_rx_head) {
        return false;
    }
    *byte = g_rx[tail & (ADCS_PORT_MCU_RX_RING - 1u)];
    g_rx_tail = tail + 1u;
    if (g_rx_throttled && g_rx_head - (tail + 1u) <= ADCS_PORT_MCU_RX_RING / 2u) {
        /* Half empty again: the board's receive interrupt back on. */
        const uint32_t primask = mcu_irq_save();
        g_rx_throttled = false;
        board_uart_rx_resume();
        mcu_irq_restore(primask);
    }
    return true;
}

bool mcu_uart_rx_empty(void)
{
    return g_rx_tail == g_rx_head;
}

bool mcu_uart_tx_push(const char *bytes, size_t n)
{
    const uint32_t head = g_tx_head;
    if (n > ADCS_PORT_MCU_TX_RING - (head - g_tx_tail)) {
        return false;
    }
    for (size_t k = 0u; k < n; k++) {
        g_tx[(head + (uint32_t)k) & (ADCS_PORT_MCU_TX_RING - 1u)] = (uint8_t)bytes[k];
    }
    g_tx_head = head + (uint32_t)n;
    if (!g_tx_held) {
        board_uart_tx_kick();
    }
    return true;
}

void mcu_uart_tx_hold(bool hold)
{
    g_tx_held = hold;
    if (!hold && g_tx_head != g_tx_tail) {
        board_uart_tx_kick();
    }
}

void mcu_uart_tx_kick(void)
{
    board_uart_tx_kick();
}

void mcu_uart_flush_polled(const char *bytes, size_t n)
{
    board_uart_tx_enable_polled();
    for (uint32_t k = 0u; k < ADCS_PORT_MCU_TX_RING && g_tx_tail != g_tx_head; k++) {
        const uint32_t tail = g_tx_tail;
        if (!board_uart_put_polled(g_tx[tail & (ADCS_PORT_MCU_TX_RING - 1u)])) {
            return;
        }
        g_tx_tail = tail + 1u;
    }
    for (size_t k = 0u; k < n; k++) {
        if (!board_uart_put_polled((uint8_t)bytes[k])) {
            return;
        }
    }
}
