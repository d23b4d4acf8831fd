/*
 * Probe of QEMU's CMSDK APB watchdog on mps2-an385 (tests/py/test_pil.py; what
 * fsw/port/mcu/README.md says of the model comes from here). Semihosting console, one line per
 * finding, exit 0 when the model behaves as the port assumes:
 *   reset      LOAD, CTRL and LOCK after reset (0xffffffff, 0, 0)
 *   runs       whether the counter runs from reset without INTEN (1: it does)
 *   nmi_period instructions between two NMIs with LOAD = 25,000 (1 ms at 25 MHz) and the NMI
 *              clearing the interrupt, under -icount shift=0 (1 ns an instruction: 1,000,000)
 *   masked     NMIs taken while PRIMASK masks every interrupt (the NMI is not maskable)
 * The reset at the second expiry is seen by the watchdog test of the flight image.
 */
#include <stdint.h>

#include "mcu_rt.h"

#define R(a) (*(volatile uint32_t *)(uintptr_t)(a))
#define WDOG 0x40008000u
#define SYST_CVR 0xE000E018u

int main(void);
void NMI_Handler(void);

static volatile uint32_t g_nmis;
static volatile uint32_t g_ticks[3]; /* SysTick at the first three NMIs */

void NMI_Handler(void)
{
    if (g_nmis < 3u) {
        g_ticks[g_nmis] = R(SYST_CVR);
    }
    g_nmis++;
    R(WDOG + 0xC00u) = 0x1ACCE551u;
    R(WDOG + 0x00Cu) = 1u; /* INTCLR: clears and reloads */
}

int main(void)
{
    int bad = 0;
    const uint32_t load = R(WDOG), ctrl = R(WDOG + 8u), lock = R(WDOG + 0xC00u);
    mcu_write("reset LOAD ");
    mcu_write_hex(load);
    mcu_write(" CTRL ");
    mcu_write_hex(ctrl);
    mcu_write(" LOCK ");
    mcu_write_hex(lock);
    mcu_write("\n");
    bad |= load != 0xFFFFFFFFu || ctrl != 0u || lock != 0u;
    const uint32_t v0 = R(WDOG + 4u);
    for (volatile uint32_t i = 0u; i < 1000u; i++) {
    }
    const uint32_t runs = R(WDOG + 4u) != v0;
    mcu_write("runs ");
    mcu_write_u32(runs);
    mcu_write("\n");
    /* SysTick free-running at 25 MHz as the yardstick (24 bits: 0.67 s). */
    R(0xE000E010u) = 0u;
    R(0xE000E014u) = 0x00FFFFFFu;
    R(0xE000E018u) = 0u;
    R(0xE000E010u) = 5u;
    R(WDOG + 0xC00u) = 0x1ACCE551u;
    R(WDOG) = 25000u;
    R(WDOG + 8u) = 1u; /* INTEN */
    for (uint32_t spin = 0u; spin < 100000000u && g_nmis < 3u; spin++) {
    }
    const uint32_t period_ticks = g_ticks[1] - g_ticks[2]; /* SysTick counts down */
    mcu_write("nmi_period ");
    mcu_write_u32(period_ticks * 40u); /* 40 instructions a tick at shift=0 */
    mcu_write("\n");
    bad |= g_nmis < 3u;
    __asm__ volatile("cpsid i" ::: "memory");
    const uint32_t n0 = g_nmis;
    for (uint32_t spin = 0u; spin < 100000000u && g_nmis < n0 + 3u; spin++) {
    }
    __asm__ volatile("cpsie i" ::: "memory");
    mcu_write("masked ");
    mcu_write_u32(g_nmis - n0);
    mcu_write("\n");
    bad |= g_nmis - n0 < 3u;
    R(WDOG + 8u) = 0u;
    return bad;
}
