/*
 * Board lm3s6965evb (board.h): the core clock at 25 MHz from the PLL, UART 0 (a PL011 with its
 * FIFOs on) as the slcan line, general-purpose timer 0 as the wake-up timer, the watchdog with
 * its warning on IRQ 18.
 *
 * UART: receive interrupt at half a FIFO (8 bytes) plus the receive timeout (a line's last
 * bytes below the level), transmit interrupt at half a FIFO, both served by one handler that
 * empties the receive FIFO into the RX ring and fills the transmit FIFO from the TX ring while
 * it has room. The thread starts a transmission by pending that interrupt.
 * QEMU's model (hw/char/pl011.c, 7.2) differs from the silicon in ways this driver tolerates:
 * the receive interrupt is raised at the first byte whatever the level (the model's trigger is
 * 1) and the timeout interrupt never; the chardev may hand the UART up to 16 bytes in a row
 * (the model accepts bytes while its FIFO has room); a byte written is handed to the chardev at
 * once (the transmit FIFO never fills) and every write raises the transmit interrupt again
 * (cleared here once the TX ring is empty); no baud-rate timing, overruns or framing errors.
 *
 * Watchdog: QEMU's Luminary variant of the CMSDK watchdog (probed by tests/pil/pil_wdog_probe.c
 * on this board): the counter runs at the core clock from LOAD once INTEN is set, warns
 * (IRQ 18) at zero and reloads, and resets the machine at the second zero with the warning not
 * cleared (RESEN). INTEN cannot be cleared again but by a reset. A kick writes INTCLR.
 */
#include "mcu_internal.h"

/* 1.5625 Mbaud: UARTCLK 25 MHz / (16 x 1), the fastest divisor, the rate of mps2-an385's line;
 * 8 data bits, no parity, one stop bit. QEMU ignores the rate. */
#define UART_IBRD_VALUE 1u
#define UART_FBRD_VALUE 0u
#define POLL_BUDGET 100000u
#define PLL_LOCK_POLLS 100000u

void UART0_Handler(void);
void TIMER0A_Handler(void);

/* Marks the image's board for the tools that run it (hil/py/pil.py board_of). */
const uint8_t adcs_board_lm3s6965evb = 1u;

void board_init(void)
{
    (void)adcs_board_lm3s6965evb;
    /* The PLL (data sheet 6.3): bypass it while it is set up, the 8 MHz crystal as its input,
     * SYSDIV 7 (200 MHz / 8), wait for the lock, then run from it. */
    uint32_t rcc = SYSCTL_RCC;
    rcc |= RCC_BYPASS;
    rcc &= ~RCC_USESYSDIV;
    SYSCTL_RCC = rcc;
    rcc &= ~(RCC_XTAL_MASK | RCC_OSCSRC_MASK | RCC_PWRDN | RCC_MOSCDIS);
    rcc |= RCC_XTAL_8MHZ;
    SYSCTL_RCC = rcc;
    rcc = (rcc & ~RCC_SYSDIV_MASK) | RCC_SYSDIV(7u) | RCC_USESYSDIV;
    SYSCTL_RCC = rcc;
    for (uint32_t k = 0u; k < PLL_LOCK_POLLS && (SYSCTL_RIS & SYSCTL_RIS_PLLLRIS) == 0u; k++) {
    }
    SYSCTL_RCC = rcc & ~RCC_BYPASS;
    SYSCTL_RCGC0 |= RCGC0_WDT;
    SYSCTL_RCGC1 |= RCGC1_UART0 | RCGC1_TIMER0;
    SYSCTL_RCGC2 |= RCGC2_GPIOA;
    /* Priorities: the port's interrupts and SysTick below the watchdog's warning. */
    NVIC_IPR(UART0_IRQ) = BOARD_PRIO_PORT;
    NVIC_IPR(TIMER0A_IRQ) = BOARD_PRIO_PORT;
    NVIC_IPR(WDT_IRQ) = BOARD_PRIO_WDOG;
    SCB_SHPR3 = (SCB_SHPR3 & 0x00FFFFFFu) | (BOARD_PRIO_PORT << 24);
}

void board_uart_init(void)
{
    GPIO_AFSEL(GPIOA_BASE) |= 3u; /* PA0 U0Rx, PA1 U0Tx */
    GPIO_DEN(GPIOA_BASE) |= 3u;
    UART_CTL(UART0_BASE) = 0u;
    UART_IBRD(UART0_BASE) = UART_IBRD_VALUE;
    UART_FBRD(UART0_BASE) = UART_FBRD_VALUE;
    UART_LCRH(UART0_BASE) = UART_LCRH_WLEN_8 | UART_LCRH_FEN; /* after the divisors (6.6) */
    UART_IFLS(UART0_BASE) = UART_IFLS_RX_HALF | UART_IFLS_TX_HALF;
    UART_ECR(UART0_BASE) = 0u;
    UART_ICR(UART0_BASE) = 0x7FFu;
    UART_IM(UART0_BASE) = UART_INT_RX | UART_INT_RT | UART_INT_TX | UART_INT_OE | UART_INT_FE |
                          UART_INT_PE | UART_INT_BE;
    UART_CTL(UART0_BASE) = UART_CTL_UARTEN | UART_CTL_TXE | UART_CTL_RXE;
    mcu_irq_enable(UART0_IRQ);
}

static void count_errors(uint32_t e)
{
    if ((e & UART_INT_OE) != 0u) {
        mcu_count(&mcu_link_cnt.uart_rx_overruns);
        mcu_count(&mcu_can_cnt.rx_drops); /* bytes the full FIFO could not take were lost */
    }
    if ((e & (UART_INT_FE | UART_INT_PE | UART_INT_BE)) != 0u) {
        mcu_count(&mcu_link_cnt.framing_errors);
    }
    if (e != 0u) {
        mcu_count(&mcu_can_cnt.err_frames);
        mcu_can_cnt.err_class = ADCS_CAN_ERR_CTRL;
    }
}

void UART0_Handler(void)
{
    /* Clear first, then serve: what arrives after the clear raises the interrupt again. */
    const uint32_t mis = UART_MIS(UART0_BASE);
    UART_ICR(UART0_BASE) = mis & (UART_INT_RX | UART_INT_RT | UART_INT_OE | UART_INT_FE |
                                  UART_INT_PE | UART_INT_BE);
    count_errors(mis & UART_INT_OE);
    if ((UART_IM(UART0_BASE) & UART_INT_RX) != 0u) {
        for (uint32_t k = 0u; k < ADCS_PORT_MCU_RX_RING &&
                              (UART_FR(UART0_BASE) & UART_FR_RXFE) == 0u;
             k++) {
            if (!mcu_rx_room()) {
                /* Full: the bytes stay in the FIFO, reception pauses until the thread has
                 * made room (on silicon the FIFO may then overrun: counted above). */
                board_uart_rx_pause();
                mcu_rx_throttle();
                break;
            }
            const uint32_t d = UART_DR(UART0_BASE);
            /* A byte received with a framing, parity or break error is no byte of the line:
             * counted and dropped (the line it belonged to then fails its parse, counted). */
            const uint32_t err = (d & UART_DR_FE ? UART_INT_FE : 0u) |
                                 (d & UART_DR_PE ? UART_INT_PE : 0u) |
                                 (d & UART_DR_BE ? UART_INT_BE : 0u);
            if (err != 0u) {
                count_errors(err);
                continue;
            }
            mcu_rx_put((uint8_t)d);
        }
    }
    uint8_t b;
    bool more = true;
    while ((UART_FR(UART0_BASE) & UART_FR_TXFF) == 0u && (more = mcu_tx_take(&b))) {
        UART_DR(UART0_BASE) = b;
    }
    if (!more) {
        /* The TX ring is empty: nothing to refill at the transmit level. */
        UART_ICR(UART0_BASE) = UART_INT_TX;
    }
}

void board_uart_rx_pause(void)
{
    UART_IM(UART0_BASE) &= ~(UART_INT_RX | UART_INT_RT);
}

void board_uart_rx_resume(void)
{
    UART_IM(UART0_BASE) |= UART_INT_RX | UART_INT_RT;
    mcu_irq_pend(UART0_IRQ); /* for what the FIFO took while it was off */
}

void board_uart_tx_kick(void)
{
    mcu_irq_pend(UART0_IRQ);
}

void board_uart_tx_enable_polled(void)
{
    UART_CTL(UART0_BASE) |= UART_CTL_UARTEN | UART_CTL_TXE;
}

bool board_uart_put_polled(uint8_t b)
{
    for (uint32_t k = 0u; k < POLL_BUDGET; k++) {
        if ((UART_FR(UART0_BASE) & UART_FR_TXFF) == 0u) {
            UART_DR(UART0_BASE) = b;
            return true;
        }
    }
    return false;
}

/* One-shot: the timer has stopped itself (TAEN cleared) when this runs. */
void TIMER0A_Handler(void)
{
    GPTM_ICR(GPTM0_BASE) = GPTM_INT_TATO;
    GPTM_CTL(GPTM0_BASE) = 0u;
}

void board_wake_init(void)
{
    GPTM_CTL(GPTM0_BASE) = 0u;
    GPTM_CFG(GPTM0_BASE) = 0u; /* 32-bit */
    GPTM_TAMR(GPTM0_BASE) = GPTM_TAMR_ONESHOT;
    GPTM_ICR(GPTM0_BASE) = GPTM_INT_TATO;
    GPTM_IMR(GPTM0_BASE) = GPTM_INT_TATO;
    mcu_irq_enable(TIMER0A_IRQ);
}

void board_wake_arm(uint32_t ticks)
{
    GPTM_CTL(GPTM0_BASE) = 0u;
    GPTM_ICR(GPTM0_BASE) = GPTM_INT_TATO;
    GPTM_TAILR(GPTM0_BASE) = ticks;
    GPTM_CTL(GPTM0_BASE) = GPTM_CTL_TAEN; /* loads TAILR and counts down */
}

bool board_wake_running(void)
{
    return (GPTM_CTL(GPTM0_BASE) & GPTM_CTL_TAEN) != 0u;
}
