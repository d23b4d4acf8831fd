/*
 * The watchdog both boards have, as QEMU models them: Arm's CMSDK APB watchdog (mps2-an385, DDI
 * 0479 section 4.6) and its Luminary variant (lm3s6965evb, data sheet section 10), the same
 * registers at the base the board's header gives (WDOG_BASE). Its driver: cmsdk_wdog.c.
 */
#ifndef ADCS_MCU_CMSDK_WDOG_H
#define ADCS_MCU_CMSDK_WDOG_H

#include "cm3.h"

#define WDOG_LOAD REG32(WDOG_BASE + 0x000u)
#define WDOG_VALUE REG32(WDOG_BASE + 0x004u)
#define WDOG_CTRL REG32(WDOG_BASE + 0x008u)
#define WDOG_INTCLR REG32(WDOG_BASE + 0x00Cu)
#define WDOG_RIS REG32(WDOG_BASE + 0x010u)
#define WDOG_LOCK REG32(WDOG_BASE + 0xC00u)
#define WDOG_CTRL_INTEN (1u << 0)
#define WDOG_CTRL_RESEN (1u << 1)
#define WDOG_UNLOCK 0x1ACCE551u

#endif /* ADCS_MCU_CMSDK_WDOG_H */
