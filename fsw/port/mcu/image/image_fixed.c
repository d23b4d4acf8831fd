/*
 * Cortex-M3 flight image, fixed-point flavour (build/cm3/bin/adcs-fsw-fixed.elf). Until the
 * flight application exists this image runs the fixed-point primitives at a 10 Hz control
 * cycle for one 95-minute orbit, integrating a constant rate into an angle with the rounding and
 * saturation of qformat.h, and reports the result on the semihosting console. It proves that
 * the fixed flight libraries link into a bare-metal image that holds no floating point (the
 * build checks it with nm) and that the image boots and ends cleanly. No stdio, no heap.
 */
#include <stdbool.h>
#include <stdint.h>

#include "adcs/qformat.h"
#include "mcu_rt.h"

int main(void);

int main(void)
{
    const int32_t rate_q28 = 268435; /* 0.001 rad/s in Q3.28: round(0.001 * 2^28) */
    int32_t angle_q28 = 0;
    bool sat = false;
    for (uint32_t k = 0u; k < 57000u; k++) {
        /* dt = 0.1 s: angle += rate * dt, rate [Q28] * dt [Q30] >> 30 -> [Q28]. */
        angle_q28 = fx_add(angle_q28, fx_mul(rate_q28, 107374182, 30, &sat), &sat);
    }
    mcu_write("adcs-fsw-fixed: angle after 57000 steps [Q3.28] ");
    mcu_write_i32(angle_q28);
    mcu_write(sat ? " (saturated)\n" : "\n");
    return sat ? 1 : 0;
}
