/*
 * Board mps2-an385 (board.h): CMSDK UART 0 as the slcan line, CMSDK timer 0 as the wake-up
 * timer, the CMSDK watchdog with its warning on the NMI.
 *
 * QEMU's UART model (hw/char/cmsdk-apb-uart.c, 7.2): a one-byte holding register each way, no
 * baud-rate timing (a byte written is handed to the chardev at once, TXFULL clears and the TX
 * interrupt is raised in the same access unless the chardev is busy); a received byte waits in
 * the chardev until RXFULL is clear, so the model never overruns; no framing errors.
 *
 * Watchdog (QEMU 7.2's cmsdk-apb-watchdog, probed by tests/pil/pil_wdog_probe.c): the counter
 * runs at WDOGCLK 25 MHz from its load value; the first time it reaches zero it raises WDOGINT
 * (the NMI) and reloads, the second time, with the interrupt not cleared, it resets the machine
 * (QEMU's watchdog action, reset by default). A kick writes INTCLR, which also reloads.
 */
#include "mcu_internal.h"

/* 1.5625 Mbaud, the fastest the CMSDK UART divides 25 MHz into (BAUDDIV >= 16): a 1 Mbit/s CAN
 * frame of 8 bytes (at least 111 bit times) is a 22-byte line (220 bit times at 10 bits a byte),
 * so a real board at this rate carries about half a fully loaded bus; QEMU ignores the rate. */
#define UART_DIV 16u
/* Polls of STATE per byte on the fault path before it gives up on the UART. */
#define POLL_BUDGET 100000u

void UART0RX_Handler(void);
void UART0TX_Handler(void);
void UARTOVF_Handler(void);
void TIMER0_Handler(void);

/* Marks the image's board for the tools that run it (hil/py/pil.py board_of). */
const uint8_t adcs_board_mps2_an385 = 1u;

void board_init(void)
{
    (void)adcs_board_mps2_an385;
}

void board_uart_init(void)
{
    UART_CTRL(UART0_BASE) = 0u;
    UART_BAUDDIV(UART0_BASE) = UART_DIV;
    UART_STATE(UART0_BASE) = UART_STATE_TXOVR | UART_STATE_RXOVR;
    UART_INTSTATUS(UART0_BASE) = UART_INT_TX | UART_INT_RX | UART_INT_TXO | UART_INT_RXO;
    UART_CTRL(UART0_BASE) = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_TXIE | UART_CTRL_RXIE |
                            UART_CTRL_TXOIE | UART_CTRL_RXOIE;
    mcu_irq_enable(UART0_RX_IRQ);
    mcu_irq_enable(UART0_TX_IRQ);
    mcu_irq_enable(UART_OVF_IRQ);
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
        if (!mcu_rx_room()) {
            /* Full: leave the byte in the UART and stop taking interrupts until the thread
             * has made room. The sender's next byte would overrun the UART on silicon
             * (counted by UARTOVF_Handler); QEMU's UART holds it back. */
            board_uart_rx_pause();
            mcu_rx_throttle();
            return;
        }
        mcu_rx_put((uint8_t)UART_DATA(UART0_BASE));
    }
}

void board_uart_rx_pause(void)
{
    UART_CTRL(UART0_BASE) &= ~UART_CTRL_RXIE;
}

void board_uart_rx_resume(void)
{
    UART_CTRL(UART0_BASE) |= UART_CTRL_RXIE;
    mcu_irq_pend(UART0_RX_IRQ); /* its arrival raised none while it was off */
}

void UART0TX_Handler(void)
{
    UART_INTSTATUS(UART0_BASE) = UART_INT_TX;
    /* Under QEMU TXFULL clears within the write: this sends the ring out in one go. */
    uint8_t b;
    for (uint32_t k = 0u; k < ADCS_PORT_MCU_TX_RING &&
                          (UART_STATE(UART0_BASE) & UART_STATE_TXFULL) == 0u && mcu_tx_take(&b);
         k++) {
        UART_DATA(UART0_BASE) = b;
    }
}

void board_uart_tx_kick(void)
{
    mcu_irq_pend(UART0_TX_IRQ);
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

void board_uart_tx_enable_polled(void)
{
    UART_CTRL(UART0_BASE) |= UART_CTRL_TXEN;
}

bool board_uart_put_polled(uint8_t b)
{
    for (uint32_t k = 0u; k < POLL_BUDGET; k++) {
        if ((UART_STATE(UART0_BASE) & UART_STATE_TXFULL) == 0u) {
            UART_DATA(UART0_BASE) = b;
            return true;
        }
    }
    return false;
}

/* One-shot: the timer stops at its interrupt. */
void TIMER0_Handler(void)
{
    TIMER_INTCLEAR(TIMER0_BASE) = 1u;
    TIMER_CTRL(TIMER0_BASE) = 0u;
}

void board_wake_init(void)
{
    TIMER_CTRL(TIMER0_BASE) = 0u;
    TIMER_INTCLEAR(TIMER0_BASE) = 1u;
    mcu_irq_enable(TIMER0_IRQ);
}

void board_wake_arm(uint32_t ticks)
{
    TIMER_CTRL(TIMER0_BASE) = 0u;
    TIMER_INTCLEAR(TIMER0_BASE) = 1u;
    TIMER_RELOAD(TIMER0_BASE) = ticks;
    TIMER_VALUE(TIMER0_BASE) = ticks;
    TIMER_CTRL(TIMER0_BASE) = TIMER_CTRL_EN | TIMER_CTRL_IE;
}

bool board_wake_running(void)
{
    return (TIMER_CTRL(TIMER0_BASE) & TIMER_CTRL_EN) != 0u;
}
