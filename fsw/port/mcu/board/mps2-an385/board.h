/*
 * Board mps2-an385: Arm's MPS2 with the AN385 Cortex-M3 image (CMSDK peripherals), as QEMU 7.2
 * models it (`qemu-system-arm -M mps2-an385`; `info mtree` and `info qtree` in its monitor list
 * them): Arm AN385 and the CMSDK technical reference manual (DDI 0479) give the register
 * layouts. Private to fsw/port/mcu.
 *
 *   0x00000000  4 MiB flash (ZBT SSRAM1), 0x20000000 4 MiB RAM (ZBT SSRAM2/3): board.ld
 *   0x40000000  CMSDK APB timer 0, IRQ 8 (the port's wake-up timer)
 *   0x40004000  CMSDK APB UART 0, RX IRQ 0, TX IRQ 1, overrun IRQ 12 (UARTs 0-2 ORed): the slcan
 *               line; QEMU's first -serial (or -chardev + -serial chardev:ID)
 *   0x40008000  CMSDK APB watchdog, WDOGCLK 25 MHz, its interrupt on the NMI
 *   SYSCLK 25 MHz: SysTick (core clock), timer, UART PCLK.
 */
#ifndef ADCS_MCU_BOARD_MPS2_AN385_H
#define ADCS_MCU_BOARD_MPS2_AN385_H

#include "cm3.h"

#define BOARD_NAME "mps2-an385"
#define BOARD_SYSCLK_HZ 25000000u
#define BOARD_WDOG_EXCEPTION 2u /* the NMI */
#define BOARD_SLCAN_SERIAL "NA385" /* the slcan "N" answer */

/* CMSDK APB UART (DDI 0479 section 4.3). */
#define UART0_BASE 0x40004000u
#define UART_DATA(b) REG32((b) + 0x000u)
#define UART_STATE(b) REG32((b) + 0x004u)
#define UART_CTRL(b) REG32((b) + 0x008u)
#define UART_INTSTATUS(b) REG32((b) + 0x00Cu) /* read: status; write 1: clear */
#define UART_BAUDDIV(b) REG32((b) + 0x010u)
#define UART_STATE_TXFULL (1u << 0)
#define UART_STATE_RXFULL (1u << 1)
#define UART_STATE_TXOVR (1u << 2)
#define UART_STATE_RXOVR (1u << 3)
#define UART_CTRL_TXEN (1u << 0)
#define UART_CTRL_RXEN (1u << 1)
#define UART_CTRL_TXIE (1u << 2)
#define UART_CTRL_RXIE (1u << 3)
#define UART_CTRL_TXOIE (1u << 4)
#define UART_CTRL_RXOIE (1u << 5)
#define UART_INT_TX (1u << 0)
#define UART_INT_RX (1u << 1)
#define UART_INT_TXO (1u << 2)
#define UART_INT_RXO (1u << 3)
#define UART0_RX_IRQ 0u
#define UART0_TX_IRQ 1u
#define UART_OVF_IRQ 12u

/* CMSDK APB timer (DDI 0479 section 4.4): counts VALUE down at PCLK, interrupt at 0, reloads. */
#define TIMER0_BASE 0x40000000u
#define TIMER_CTRL(b) REG32((b) + 0x000u)
#define TIMER_VALUE(b) REG32((b) + 0x004u)
#define TIMER_RELOAD(b) REG32((b) + 0x008u)
#define TIMER_INTCLEAR(b) REG32((b) + 0x00Cu)
#define TIMER_CTRL_EN (1u << 0)
#define TIMER_CTRL_IE (1u << 3)
#define TIMER0_IRQ 8u

/* CMSDK APB watchdog (DDI 0479 section 4.6). */
#define WDOG_BASE 0x40008000u
#include "../cmsdk_wdog.h" /* its registers */

#endif /* ADCS_MCU_BOARD_MPS2_AN385_H */
