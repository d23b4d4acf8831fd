/*
 * Run time of the Cortex-M3 flight images, instead of mcu_rt.c (which the test and bench
 * images keep): no semihosting (a real board has no debugger attached), no C library start-up
 * or exit. After reset: the port's boot (start-up record, stack paint), then main, which does
 * not return; an unexpected exception goes to the port's fault path (EMCY, reset) instead of
 * ending the run.
 */
#include <stdint.h>

#include "adcs/port_mcu.h"
#include "mcu_rt.h"

int main(void);

void mcu_start(void)
{
    adcs_port_mcu_boot();
    (void)main();
    adcs_port_mcu_reset();
}

void mcu_exception(uint32_t ipsr, const uint32_t *frame)
{
    adcs_port_mcu_fault(ipsr, frame);
}
