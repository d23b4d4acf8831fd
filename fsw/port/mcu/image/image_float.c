/*
 * Cortex-M3 flight image, float flavour (build/cm3/bin/adcs-fsw-float.elf): single precision in
 * software floating point (the Cortex-M3 has no FPU). Until the flight application exists this
 * image runs the same chain as image_fixed.c with the float library: one orbit of 10 Hz
 * exponential-map propagation (fl_att_prop_exp), then z-x-y Euler angles (fl_euler_from_quat),
 * reported on the semihosting console in the fixed image's units so the two lines compare
 * directly. No stdio, no heap.
 */
#include <stdint.h>

#include "adcs/att.h"
#include "adcs/euler.h"
#include "adcs/qformat.h"
#include "mcu_rt.h"

int main(void);

#define STEPS 57000u
#define STEP_US 100000u

static int32_t scaled(float v, float scale)
{
    return (int32_t)(v * scale + (v >= 0.0f ? 0.5f : -0.5f));
}

int main(void)
{
    const vec3_fl_t w_rad_s = {0.001f, -0.0005f, 0.0012f};
    const float q30 = (float)FX_ONE(FX_QUAT_FRAC), q28 = (float)FX_ONE(FX_ANGLE_FRAC);
    quat_fl_t q;
    euler_fl_t e = {0.0f, 0.0f, 0.0f};
    adcs_status_t st = fl_quat_identity(&q);
    for (uint32_t k = 0u; k < STEPS && st == ADCS_OK; k++) {
        st = fl_att_prop_exp(&q, &q, &w_rad_s, STEP_US);
    }
    if (st == ADCS_OK) {
        st = fl_euler_from_quat(&e, &q, EULER_SEQ_ZXY);
    }
    mcu_write("adcs-fsw-float: q after one orbit at 10 Hz [Q1.30] ");
    mcu_write_i32(scaled(q.q0, q30));
    mcu_write(" ");
    mcu_write_i32(scaled(q.q1, q30));
    mcu_write(" ");
    mcu_write_i32(scaled(q.q2, q30));
    mcu_write(" ");
    mcu_write_i32(scaled(q.q3, q30));
    mcu_write(", z-x-y Euler [Q3.28 rad] ");
    mcu_write_i32(scaled(e.a1, q28));
    mcu_write(" ");
    mcu_write_i32(scaled(e.a2, q28));
    mcu_write(" ");
    mcu_write_i32(scaled(e.a3, q28));
    mcu_write(st == ADCS_OK ? "\n" : ", FAILED\n");
    return st == ADCS_OK ? 0 : 1;
}
