/*
 * Cortex-M3 flight image, fixed-point flavour (build/cm3/bin/adcs-fsw-fixed.elf). Until the
 * flight application exists this image runs the fixed-point attitude chain of the flight
 * library the way a 10 Hz control cycle would: one 95-minute orbit (57,000 steps) of
 * exponential-map propagation (fx_att_prop_exp) at a constant rate, then the attitude as
 * lecture-notes z-x-y Euler angles (fx_euler_from_quat), reported on the semihosting console.
 * It proves that the fixed flight libraries link into a bare-metal image that holds no floating
 * point (the build checks it with nm) and that the image boots and ends cleanly; the accuracy
 * of the numbers is the unit tests' business (tests/fsw). No stdio, no heap.
 */
#include <stdint.h>

#include "adcs/att.h"
#include "adcs/euler.h"
#include "adcs/qformat.h"
#include "mcu_rt.h"

int main(void);

#define STEPS 57000u
#define STEP_US 100000u

int main(void)
{
    /* w = (0.001, -0.0005, 0.0012) rad/s in Q3.28 */
    const vec3_fx_t w_q28 = {FX_CONST(0.001, FX_RATE_FRAC), FX_CONST(-0.0005, FX_RATE_FRAC),
                             FX_CONST(0.0012, FX_RATE_FRAC)};
    quat_fx_t q;
    euler_fx_t e;
    adcs_status_t st = fx_quat_identity(&q);
    for (uint32_t k = 0u; k < STEPS && st == ADCS_OK; k++) {
        st = fx_att_prop_exp(&q, &q, &w_q28, STEP_US);
    }
    if (st == ADCS_OK) {
        st = fx_euler_from_quat(&e, &q, EULER_SEQ_ZXY);
    }
    mcu_write("adcs-fsw-fixed: q after one orbit at 10 Hz [Q1.30] ");
    mcu_write_i32(q.q0);
    mcu_write(" ");
    mcu_write_i32(q.q1);
    mcu_write(" ");
    mcu_write_i32(q.q2);
    mcu_write(" ");
    mcu_write_i32(q.q3);
    mcu_write(", z-x-y Euler [Q3.28 rad] ");
    mcu_write_i32(e.a1);
    mcu_write(" ");
    mcu_write_i32(e.a2);
    mcu_write(" ");
    mcu_write_i32(e.a3);
    mcu_write(st == ADCS_OK ? "\n" : ", FAILED\n");
    return st == ADCS_OK ? 0 : 1;
}
