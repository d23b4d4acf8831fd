/*
 * CMSDK UART 0 of the mcu port: interrupt-driven receive and transmit byte rings (bounded, no
 * heap), the slcan line's physical layer. Single producer / single consumer each: the RX
 * interrupt fills the RX ring, the port's thread empties it; the thread fills the TX ring, the
 * TX interrupt empties it. Indices are free-running 32-bit counts (length = head - tail).
 *
 * QEMU's model (hw/char/cmsdk-apb-uart.c, 7.2): a one-byte holding register each way, no
 * baud-rate timing (a byte written is handed to the chardev at once, TXFULL clears and the TX
 * interrupt is raised in the same access unless the chardev is busy); a received byte waits in
 * the chardev until RXFULL is clear, so the model never overruns; no framing errors.
 */
#include <string.h>

#include "an385.h"
#include "mcu_internal.h"

_Static_assert((ADCS_PORT_MCU_RX_RING & (ADCS_PORT_MCU_RX_RING - 1u)) == 0u, "RX ring: power of 2");
_Static_assert((ADCS_PORT_MCU_TX_RING & (ADCS_PORT_MCU_TX_RING - 1u)) == 0u, "TX ring: power of 2");

/* 1.5625 Mbaud, the fastest the CMSDK UART divides 25 MHz into (BAUDDIV >= 16): a 1 Mbit/s CAN
 * frame of 8 bytes (at least 111 bit times) is a 22-byte line (220 bit times at 10 bits a byte),
 * so a real board at this rate carries about half a fully loaded bus; QEMU ignores the rate. */
#define UART_DIV 16u
/* Polls of STATE per byte on the fault path before it gives up on the UART. */
#define POLL_BUDGET 100000u

void UART0RX_Handler(void);
void UART0TX_Handler(void);
void UARTOVF_Handler(void);

adcs_port_mcu_counters_t mcu_link_cnt;
adcs_can_counters_t mcu_can_cnt;

static uint8_t g_rx[ADCS_PORT_MCU_RX_RING];
static uint8_t g_tx[ADCS_PORT_MCU_TX_RING];
static volatile uint32_t g_rx_head, g_rx_tail; /* head: ISR, tail: thread */
static volatile uint32_t g_tx_head, g_tx_tail; /* head: thread, tail: ISR */
static volatile bool g_rx_throttled;           /* RX interrupt off: the ring was full */

void mcu_uart_init(void)
{
    UART_CTRL(UART0_BASE) = 0u;
    g_rx_head = g_rx_tail = 0u;
    g_tx_head = g_tx_tail = 0u;
    g_rx_throttled = false;
    UART_BAUDDIV(UART0_BASE) = UART_DIV;
    UART_STATE(UART0_BASE) = UART_STATE_TXOVR | UART_STATE_RXOVR;
    UART_INTSTATUS(UART0_BASE) = UART_INT_TX | UART_INT_RX | UART_INT_TXO | UART_INT_RXO;
    UART_CTRL(UART0_BASE) = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_TXIE | UART_CTRL_RXIE |
                            UART_CTRL_TXOIE | UART_CTRL_RXOIE;
    an385_irq_enable(UART0_RX_IRQ);
    an385_irq_enable(UART0_TX_IRQ);
    an385_irq_enable(UART_OVF_IRQ);
}

void UART0RX_Handler(void)
{
    /* Clear first, then read: a byte that lands after the clear raises the interrupt again.
     * Behind QEMU's chardev multiplexer the next byte is there as soon as DATA is read, so
     * one interrupt takes a whole line or more (at most the ring's room). */
    UART_INTSTATUS(UART0_BASE) = UART_INT_RX;
    for (uint32_t k = 0u; k < ADCS_PORT_MCU_RX_RING &&
                          (UART_STATE(UART0_BASE) & UART_STATE_RXFULL) != 0u;
         k++) {
        const uint32_t head = g_rx_head;
        if (head - g_rx_tail >= ADCS_PORT_MCU_RX_RING) {
            /* Full: leave the byte in the UART and stop taking interrupts until the thread
             * has made room (mcu_uart_rx_pop). The sender's next byte would overrun the UART
             * on silicon (counted by UARTOVF_Handler); QEMU's UART holds it back. */
            UART_CTRL(UART0_BASE) &= ~UART_CTRL_RXIE;
            g_rx_throttled = true;
            mcu_count(&mcu_link_cnt.rx_ring_full);
            return;
        }
        g_rx[head & (ADCS_PORT_MCU_RX_RING - 1u)] = (uint8_t)UART_DATA(UART0_BASE);
        g_rx_head = head + 1u;
        mcu_count(&mcu_link_cnt.rx_bytes);
    }
}

void UART0TX_Handler(void)
{
    UART_INTSTATUS(UART0_BASE) = UART_INT_TX;
    /* Under QEMU TXFULL clears within the write: this sends the ring out in one go. */
    for (uint32_t k = 0u; k < ADCS_PORT_MCU_TX_RING &&
                          (UART_STATE(UART0_BASE) & UART_STATE_TXFULL) == 0u;
         k++) {
        const uint32_t tail = g_tx_tail;
        if (tail == g_tx_head) {
            return;
        }
        UART_DATA(UART0_BASE) = g_tx[tail & (ADCS_PORT_MCU_TX_RING - 1u)];
        g_tx_tail = tail + 1u;
        mcu_count(&mcu_link_cnt.tx_bytes);
    }
}

void UARTOVF_Handler(void)
{
    const uint32_t st = UART_STATE(UART0_BASE);
    if ((st & UART_STATE_RXOVR) != 0u) {
        mcu_count(&mcu_link_cnt.uart_rx_overruns);
        mcu_count(&mcu_can_cnt.rx_drops); /* the byte in the holding register was lost */
    }
    if ((st & UART_STATE_TXOVR) != 0u) {
        mcu_count(&mcu_link_cnt.uart_tx_overruns);
    }
    if ((st & (UART_STATE_RXOVR | UART_STATE_TXOVR)) != 0u) {
        mcu_count(&mcu_can_cnt.err_frames);
        mcu_can_cnt.err_class = ADCS_CAN_ERR_CTRL;
    }
    UART_STATE(UART0_BASE) = st & (UART_STATE_RXOVR | UART_STATE_TXOVR); /* W1C */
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
        /* Half empty again: interrupts back on, and one now for the byte the UART holds
         * (its arrival raised none while they were off). */
        const uint32_t primask = an385_irq_save();
        g_rx_throttled = false;
        UART_CTRL(UART0_BASE) |= UART_CTRL_RXIE;
        REG32(0xE000E200u) = 1u << UART0_RX_IRQ; /* NVIC_ISPR0 */
        an385_irq_restore(primask);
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
    /* Start (or continue) the transmission in the TX interrupt: pend it by software. */
    REG32(0xE000E200u) = 1u << UART0_TX_IRQ; /* NVIC_ISPR0 */
    return true;
}

static bool put_polled(uint8_t b)
{
    for (uint32_t k = 0u; k < POLL_BUDGET; k++) {
        if ((UART_STATE(UART0_BASE) & UART_STATE_TXFULL) == 0u) {
            UART_DATA(UART0_BASE) = b;
            return true;
        }
    }
    return false;
}

void mcu_uart_flush_polled(const char *bytes, size_t n)
{
    UART_CTRL(UART0_BASE) |= UART_CTRL_TXEN;
    for (uint32_t k = 0u; k < ADCS_PORT_MCU_TX_RING && g_tx_tail != g_tx_head; k++) {
        const uint32_t tail = g_tx_tail;
        if (!put_polled(g_tx[tail & (ADCS_PORT_MCU_TX_RING - 1u)])) {
            return;
        }
        g_tx_tail = tail + 1u;
    }
    for (size_t k = 0u; k < n; k++) {
        if (!put_polled((uint8_t)bytes[k])) {
            return;
        }
    }
}
