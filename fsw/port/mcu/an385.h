/*
 * The parts of Arm's mps2-an385 board (Cortex-M3, CMSDK peripherals) the mcu port uses, as
 * QEMU 7.2 models them (`qemu-system-arm -M mps2-an385`; `info mtree` and `info qtree` in its
 * monitor list them): Arm AN385 and the CMSDK technical reference manual (DDI 0479) give the
 * register layouts. Private to fsw/port/mcu.
 *
 *   0x40000000  CMSDK APB timer 0, IRQ 8 (the port's wake-up timer)
 *   0x40004000  CMSDK APB UART 0, RX IRQ 0, TX IRQ 1, overrun IRQ 12 (UARTs 0-2 ORed): the slcan
 *               line; QEMU's first -serial (or -chardev + -serial chardev:ID)
 *   0x40008000  CMSDK APB watchdog, WDOGCLK 25 MHz, its interrupt on the NMI
 *   SYSCLK 25 MHz: SysTick (core clock), timer, UART PCLK.
 */
#ifndef ADCS_MCU_AN385_H
#define ADCS_MCU_AN385_H

#include <stdint.h>

#define AN385_SYSCLK_HZ 25000000u

#define REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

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
#define WDOG_LOAD REG32(WDOG_BASE + 0x000u)
#define WDOG_VALUE REG32(WDOG_BASE + 0x004u)
#define WDOG_CTRL REG32(WDOG_BASE + 0x008u)
#define WDOG_INTCLR REG32(WDOG_BASE + 0x00Cu)
#define WDOG_RIS REG32(WDOG_BASE + 0x010u)
#define WDOG_LOCK REG32(WDOG_BASE + 0xC00u)
#define WDOG_CTRL_INTEN (1u << 0)
#define WDOG_CTRL_RESEN (1u << 1)
#define WDOG_UNLOCK 0x1ACCE551u

/* Cortex-M3 system control space (ARMv7-M ARM, B3). */
#define SYST_CSR REG32(0xE000E010u)
#define SYST_RVR REG32(0xE000E014u)
#define SYST_CVR REG32(0xE000E018u)
#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_TICKINT (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2)
#define SYST_CSR_COUNTFLAG (1u << 16)
#define NVIC_ISER0 REG32(0xE000E100u)
#define NVIC_ICER0 REG32(0xE000E180u)
#define NVIC_ICPR0 REG32(0xE000E280u)
#define SCB_ICSR REG32(0xE000ED04u)
#define SCB_AIRCR REG32(0xE000ED0Cu)
#define SCB_ICSR_PENDSTSET (1u << 26)
#define SCB_AIRCR_SYSRESETREQ (0x05FA0000u | (1u << 2))

static inline void an385_irq_enable(uint32_t irq)
{
    NVIC_ICPR0 = 1u << irq;
    NVIC_ISER0 = 1u << irq;
}

static inline void an385_irq_disable(uint32_t irq)
{
    NVIC_ICER0 = 1u << irq;
}

/* PRIMASK: mask every interrupt but NMI and HardFault; returns the previous state. */
static inline uint32_t an385_irq_save(void)
{
    uint32_t primask;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    return primask;
}

static inline void an385_irq_restore(uint32_t primask)
{
    __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
}

/* Sleep until an interrupt is pending (taken or not: with PRIMASK set it wakes and stays
 * masked, which closes the check-then-sleep race). */
static inline void an385_wfi(void)
{
    __asm__ volatile("dsb\n\twfi" ::: "memory");
}

#endif /* ADCS_MCU_AN385_H */
