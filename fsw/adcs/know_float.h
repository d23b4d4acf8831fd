/*
 * Attitude knowledge, the single-precision arithmetic of know_num.c (private; its twin is
 * know_fixed.h).
 */
#ifndef ADCS_KNOW_FLOAT_H
#define ADCS_KNOW_FLOAT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "adcs/num.h"

/* An angle [urad]. */
typedef float know_urad_t;

/* The innovation angle of d = q_fix q_est^-1 (d0 >= 0) [urad]: 2 max_i |vec(d)_i|. */
static inline know_urad_t know_k_innov_urad(const num_quat_t *d)
{
    const float ax = fabsf(d->q1), ay = fabsf(d->q2), az = fabsf(d->q3);
    const float amax = fmaxf(ax, fmaxf(ay, az));
    return 2.0f * amax * 1e6f;
}

/* The angle as an integer [urad], saturating. */
static inline uint32_t know_k_urad_u32(know_urad_t a)
{
    return !(a > 0.0f) ? 0u : (a >= 4.0e9f ? UINT32_MAX : (uint32_t)a);
}

/* ang > factor x limit. */
static inline bool know_k_above(know_urad_t ang_urad, uint32_t limit_urad, uint32_t factor)
{
    return ang_urad > (float)factor * (float)limit_urad;
}

/* The bias filter on one innovation d over T_us since the last fix (adcs/know.h):
 * W - W^ = 2 vec(d) / T, b^ -= that / 2^shift. */
static inline void know_k_bias_step(num_vec3_t *bias, const num_quat_t *d, uint64_t T_us,
                                         uint32_t shift)
{
    const float g = 2.0f / ((float)T_us * 1e-6f) / (float)(1u << shift);
    bias->x -= g * d->q1;
    bias->y -= g * d->q2;
    bias->z -= g * d->q3;
}

/* a - b, per component. */
static inline num_vec3_t know_k_sub(const num_vec3_t *a, const num_vec3_t *b)
{
    return (num_vec3_t){a->x - b->x, a->y - b->y, a->z - b->z};
}

/* y += (x - y) / 2^shift, per component. */
static inline void know_k_lowpass(num_vec3_t *y, const num_vec3_t *x, uint32_t shift)
{
    const float g = 1.0f / (float)(1u << shift);
    y->x += (x->x - y->x) * g;
    y->y += (x->y - y->y) * g;
    y->z += (x->z - y->z) * g;
}

#endif /* ADCS_KNOW_FLOAT_H */
