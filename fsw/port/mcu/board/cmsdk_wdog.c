/*
 * board_wdog_* of mcu_board.h for both boards: their watchdog is the same device (cmsdk_wdog.h).
 * Where its warning is an interrupt rather than the NMI, the board names it (BOARD_WDOG_IRQ) and
 * the start enables it.
 */
#include "mcu_internal.h"

void board_wdog_start(uint32_t ticks)
{
    WDOG_LOCK = WDOG_UNLOCK;
    WDOG_LOAD = ticks;
    WDOG_INTCLR = 1u;
    WDOG_CTRL = WDOG_CTRL_INTEN | WDOG_CTRL_RESEN;
    WDOG_LOCK = 0u; /* any other value locks the registers again */
#ifdef BOARD_WDOG_IRQ
    mcu_irq_enable(BOARD_WDOG_IRQ);
#endif
}

void board_wdog_kick(void)
{
    WDOG_LOCK = WDOG_UNLOCK;
    WDOG_INTCLR = 1u;
    WDOG_LOCK = 0u;
}

bool board_wdog_reset_armed(void)
{
    return (WDOG_CTRL & WDOG_CTRL_RESEN) != 0u;
}
