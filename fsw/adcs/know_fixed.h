/*
 * Attitude knowledge, the fixed-point arithmetic of know_num.c (private; its twin is
 * know_float.h). Formats: quaternions Q1.30, rates Q3.28 (adcs/qformat.h).
 */
#ifndef ADCS_KNOW_FIXED_H
#define ADCS_KNOW_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/num.h"

/* An angle [urad] held for comparisons with the integer limits. */
typedef int64_t know_urad_t;

/* The innovation angle of d = q_fix q_est^-1 (d0 >= 0) [urad]: 2 max_i |vec(d)_i|, the
 * small-angle rotation about the worst axis; 2 |d_i| 1e6 / 2^30. */
static inline know_urad_t know_k_innov_urad(const num_quat_t *d)
{
    const int64_t ax = d->q1 < 0 ? -(int64_t)d->q1 : d->q1, ay = d->q2 < 0 ? -(int64_t)d->q2 : d->q2,
                  az = d->q3 < 0 ? -(int64_t)d->q3 : d->q3;
    const int64_t amax = ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az);
    return (2 * amax * 1000000) >> FX_QUAT_FRAC;
}

/* The angle as an integer [urad], saturating. */
static inline uint32_t know_k_urad_u32(know_urad_t a)
{
    return a <= 0 ? 0u : (a >= (int64_t)UINT32_MAX ? UINT32_MAX : (uint32_t)a);
}

/* ang > factor x limit. */
static inline bool know_k_above(know_urad_t ang_urad, uint32_t limit_urad, uint32_t factor)
{
    return ang_urad > (int64_t)factor * (int64_t)limit_urad;
}

/* The bias filter on one innovation d over T_us since the last fix (adcs/know.h):
 * (W - W^) [Q28] = 2 vec(d) [Q30] 1e6 / T_us / 4 = vec(d) 5e5 / T, b^ -= that / 2^shift. */
static inline void know_k_bias_step(num_vec3_t *bias, const num_quat_t *d, uint64_t T_us,
                                         uint32_t shift)
{
    const int32_t dv[3] = {d->q1, d->q2, d->q3};
    int32_t *b[3] = {&bias->x, &bias->y, &bias->z};
    for (int i = 0; i < 3; i++) {
        const int64_t e = ((int64_t)dv[i] * 500000) / (int64_t)T_us;
        *b[i] -= (int32_t)(e >> shift);
    }
}

/* a - b, per component (rates of one format, |w| < 8 rad/s: no overflow). */
static inline num_vec3_t know_k_sub(const num_vec3_t *a, const num_vec3_t *b)
{
    return (num_vec3_t){a->x - b->x, a->y - b->y, a->z - b->z};
}

/* y += (x - y) / 2^shift, per component: an arithmetic shift of the difference (|w| < 8
 * rad/s, no overflow). */
static inline void know_k_lowpass(num_vec3_t *y, const num_vec3_t *x, uint32_t shift)
{
    y->x += (x->x - y->x) >> shift;
    y->y += (x->y - y->y) >> shift;
    y->z += (x->z - y->z) >> shift;
}

#endif /* ADCS_KNOW_FIXED_H */
