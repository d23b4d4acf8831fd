/*
 * Board lm3s6965evb: Texas Instruments' (Luminary Micro's) Stellaris LM3S6965 evaluation board,
 * as QEMU 7.2 models it (`qemu-system-arm -M lm3s6965evb`, hw/arm/stellaris.c): the LM3S6965
 * data sheet gives the register layouts. Private to fsw/port/mcu.
 *
 *   0x00000000  256 KiB flash, 0x20000000 64 KiB SRAM: board.ld
 *   0x40000000  watchdog (QEMU: the CMSDK model's Luminary variant), its interrupt IRQ 18
 *   0x40004000  GPIO port A (UART 0 on PA0/PA1)
 *   0x4000C000  UART 0, a PL011 with 16-entry FIFOs each way, IRQ 5: the slcan line; QEMU's first
 *               -serial (or -chardev + -serial chardev:ID)
 *   0x40030000  general-purpose timer 0, timer A IRQ 19 (the port's wake-up timer)
 *   0x400FE000  system control: RCC (the core clock), RCGC0-2 (peripheral clocks)
 *   The core clock: the PLL's 200 MHz divided by SYSDIV + 1 = 8, 25 MHz (as mps2-an385's, so
 *   that the SysTick tick is 40 ns on both boards); SysTick, UART, timer and watchdog run on it.
 */
#ifndef ADCS_MCU_BOARD_LM3S6965EVB_H
#define ADCS_MCU_BOARD_LM3S6965EVB_H

#include "cm3.h"

#define BOARD_NAME "lm3s6965evb"
#define BOARD_SYSCLK_HZ 25000000u
#define BOARD_WDOG_EXCEPTION (16u + WDT_IRQ) /* an interrupt, not the NMI */
#define BOARD_WDOG_IRQ WDT_IRQ /* enabled with the watchdog (board/cmsdk_wdog.c) */
#define BOARD_WDOG_HANDLER WDT_Handler       /* its vector (vectors.inc) */
#define BOARD_SLCAN_SERIAL "NLM3S"

/* System control (data sheet section 6). */
#define SYSCTL_BASE 0x400FE000u
#define SYSCTL_RIS REG32(SYSCTL_BASE + 0x050u)
#define SYSCTL_RCC REG32(SYSCTL_BASE + 0x060u)
#define SYSCTL_RCGC0 REG32(SYSCTL_BASE + 0x100u)
#define SYSCTL_RCGC1 REG32(SYSCTL_BASE + 0x104u)
#define SYSCTL_RCGC2 REG32(SYSCTL_BASE + 0x108u)
#define SYSCTL_RIS_PLLLRIS (1u << 6)
#define RCC_MOSCDIS (1u << 0)
#define RCC_OSCSRC_MASK (3u << 4)
#define RCC_XTAL_MASK (0xFu << 6)
#define RCC_XTAL_8MHZ (0xEu << 6) /* the evaluation board's crystal */
#define RCC_BYPASS (1u << 11)
#define RCC_PWRDN (1u << 13)
#define RCC_USESYSDIV (1u << 22)
#define RCC_SYSDIV_MASK (0xFu << 23)
#define RCC_SYSDIV(d) ((uint32_t)(d) << 23) /* divide the PLL's 200 MHz by d + 1 */
#define RCGC0_WDT (1u << 3)
#define RCGC1_UART0 (1u << 0)
#define RCGC1_TIMER0 (1u << 16)
#define RCGC2_GPIOA (1u << 0)

/* GPIO port A: UART 0's pins to the UART (alternate function, digital). */
#define GPIOA_BASE 0x40004000u
#define GPIO_AFSEL(b) REG32((b) + 0x420u)
#define GPIO_DEN(b) REG32((b) + 0x51Cu)

/* UART 0, a PL011 (data sheet section 12). */
#define UART0_BASE 0x4000C000u
#define UART_DR(b) REG32((b) + 0x000u)
#define UART_ECR(b) REG32((b) + 0x004u)
#define UART_FR(b) REG32((b) + 0x018u)
#define UART_IBRD(b) REG32((b) + 0x024u)
#define UART_FBRD(b) REG32((b) + 0x028u)
#define UART_LCRH(b) REG32((b) + 0x02Cu)
#define UART_CTL(b) REG32((b) + 0x030u)
#define UART_IFLS(b) REG32((b) + 0x034u)
#define UART_IM(b) REG32((b) + 0x038u)
#define UART_RIS(b) REG32((b) + 0x03Cu)
#define UART_MIS(b) REG32((b) + 0x040u)
#define UART_ICR(b) REG32((b) + 0x044u)
#define UART_DR_FE (1u << 8)
#define UART_DR_PE (1u << 9)
#define UART_DR_BE (1u << 10)
#define UART_DR_OE (1u << 11)
#define UART_FR_RXFE (1u << 4)
#define UART_FR_TXFF (1u << 5)
#define UART_LCRH_FEN (1u << 4)
#define UART_LCRH_WLEN_8 (3u << 5)
#define UART_CTL_UARTEN (1u << 0)
#define UART_CTL_TXE (1u << 8)
#define UART_CTL_RXE (1u << 9)
#define UART_IFLS_RX_HALF (2u << 3) /* receive interrupt at 8 of 16 */
#define UART_IFLS_TX_HALF (2u << 0) /* transmit interrupt at 8 of 16 */
#define UART_INT_RX (1u << 4)
#define UART_INT_TX (1u << 5)
#define UART_INT_RT (1u << 6)
#define UART_INT_FE (1u << 7)
#define UART_INT_PE (1u << 8)
#define UART_INT_BE (1u << 9)
#define UART_INT_OE (1u << 10)
#define UART0_IRQ 5u

/* General-purpose timer 0 (data sheet section 9), timer A as one 32-bit one-shot. */
#define GPTM0_BASE 0x40030000u
#define GPTM_CFG(b) REG32((b) + 0x000u)
#define GPTM_TAMR(b) REG32((b) + 0x004u)
#define GPTM_CTL(b) REG32((b) + 0x00Cu)
#define GPTM_IMR(b) REG32((b) + 0x018u)
#define GPTM_ICR(b) REG32((b) + 0x024u)
#define GPTM_TAILR(b) REG32((b) + 0x028u)
#define GPTM_TAMR_ONESHOT 1u
#define GPTM_CTL_TAEN (1u << 0)
#define GPTM_INT_TATO (1u << 0)
#define TIMER0A_IRQ 19u

/* Watchdog (data sheet section 10). */
#define WDOG_BASE 0x40000000u
#include "../cmsdk_wdog.h" /* its registers */
#define WDT_IRQ 18u

/* Interrupt priorities (3 bits, 7:5): the watchdog's warning above everything else the port
 * uses, so that a dead lock that masks the others with BASEPRI (BOARD_PRIO_PORT) still gets
 * its warning; PRIMASK masks it too (the LM3S6965 has no watchdog NMI). */
#define BOARD_PRIO_WDOG 0x00u
#define BOARD_PRIO_PORT 0x80u
#define SCB_SHPR3 REG32(0xE000ED20u)

#endif /* ADCS_MCU_BOARD_LM3S6965EVB_H */
