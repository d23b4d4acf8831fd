/*
 * Test image of the mcu port's clock (tests/py/test_pil.py): adcs_port_time_us and
 * adcs_port_sleep_until_us against an independent clock, CMSDK timer 1 counting the same
 * 25 MHz down over its 32 bits, across six sleeps of 250 ms (1.5 s: two wraps of the 24-bit
 * SysTick the port extends to 64 bits). Prints one line per sleep on the semihosting console:
 *   sleep K late_us L drift_us D
 * (L: how long after its deadline the sleep returned; D: the port's elapsed time minus the
 * timer's) and exits 0 when every L is within 0..50,000 us (a sleep that missed its wake-up
 * timer would wait for the next SysTick wrap, up to 671 ms) and every |D| within 2 us.
 * Run with -icount shift=0 and sleep=on, as the loop runs: while the core sleeps QEMU's virtual
 * clock follows real time, so L carries the host's scheduling; D does not (both clocks are
 * read back to back). (With sleep=off QEMU 7.2 jumps over the CMSDK timer's deadline to the
 * next SysTick wrap, and SysTick gains a span against timer 1: fsw/port/mcu/README.md.)
 */
#include <stdint.h>

#include "adcs/port.h"
#include "mcu_rt.h"

#define TIMER1_CTRL (*(volatile uint32_t *)0x40001000u)
#define TIMER1_VALUE (*(volatile uint32_t *)0x40001004u)
#define TIMER1_RELOAD (*(volatile uint32_t *)0x40001008u)

int main(void);

int main(void)
{
    TIMER1_CTRL = 0u;
    TIMER1_RELOAD = 0xFFFFFFFFu;
    TIMER1_VALUE = 0xFFFFFFFFu;
    TIMER1_CTRL = 1u; /* enabled, no interrupt */
    const uint64_t t0 = adcs_port_time_us();
    const uint32_t c0 = TIMER1_VALUE;
    uint64_t last = t0;
    int bad = 0;
    for (uint32_t k = 0u; k < 6u; k++) {
        const uint64_t deadline = t0 + (uint64_t)(k + 1u) * 250000u;
        adcs_port_sleep_until_us(deadline);
        const uint64_t now = adcs_port_time_us();
        const uint32_t c = TIMER1_VALUE;
        const int64_t late = (int64_t)(now - deadline);
        const int64_t drift = (int64_t)(now - t0) - (int64_t)((c0 - c) / 25u);
        mcu_write("sleep ");
        mcu_write_u32(k);
        mcu_write(" late_us ");
        mcu_write_i32((int32_t)late);
        mcu_write(" drift_us ");
        mcu_write_i32((int32_t)drift);
        mcu_write("\n");
        if (late < 0 || late > 50000 || drift < -2 || drift > 2 || now < last) {
            bad = 1;
        }
        last = now;
    }
    return bad;
}
