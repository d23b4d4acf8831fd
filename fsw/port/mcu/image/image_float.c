/*
 * Cortex-M3 flight image, float flavour (build/cm3/bin/adcs-fsw-float.elf): single precision in
 * software floating point (the Cortex-M3 has no FPU). Until the flight application exists this
 * image runs the same one-orbit, 10 Hz constant-rate integration as image_fixed.c in float and
 * reports the result on the semihosting console. No stdio, no heap.
 */
#include <stdint.h>

#include "mcu_rt.h"

int main(void);

int main(void)
{
    const float rate_rad_s = 0.001f;
    float angle_rad = 0.0f;
    for (uint32_t k = 0u; k < 57000u; k++) {
        angle_rad += rate_rad_s * 0.1f;
    }
    /* Report in Q3.28 like the fixed image, so the two lines compare directly. */
    mcu_write("adcs-fsw-float: angle after 57000 steps [Q3.28] ");
    mcu_write_i32((int32_t)(angle_rad * 268435456.0f));
    mcu_write("\n");
    return (angle_rad > 5.6f && angle_rad < 5.8f) ? 0 : 1;
}
