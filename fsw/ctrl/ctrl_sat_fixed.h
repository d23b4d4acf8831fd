/* Dipole saturation and small int64 helpers shared by the fixed-point control laws (private). */
#ifndef ADCS_CTRL_SAT_FIXED_H
#define ADCS_CTRL_SAT_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/ctrl.h"
#include "adcs/qformat.h"
#include "adcs/vec3.h"

/* The laws loop over axes: vec3 <-> array at their boundary. */
static inline void ctrl_fx_get(int32_t a[3], const vec3_fx_t *v)
{
    a[0] = v->x;
    a[1] = v->y;
    a[2] = v->z;
}

static inline void ctrl_fx_put(vec3_fx_t *v, const int32_t a[3])
{
    v->x = a[0];
    v->y = a[1];
    v->z = a[2];
}

/*
 * Brings m [Q7.24 A m^2] inside the per-axis limits m_max [Q7.24, > 0] by mode; returns whether
 * it had to. SCALE uses one factor f = min_i m_max_i / |m_i| in Q1.30, so every component keeps
 * its sign; the result is clamped to the limits after rounding.
 */
static inline bool ctrl_sat_fixed(int32_t m[3], const int32_t m_max[3], ctrl_sat_t mode)
{
    bool sat = false;
    if (mode == CTRL_SAT_SCALE) {
        int64_t f_q30 = (int64_t)1 << FX_UNIT_FRAC;
        for (int i = 0; i < 3; i++) {
            int64_t a = (m[i] < 0) ? -(int64_t)m[i] : (int64_t)m[i];
            if (a > m_max[i]) {
                int64_t fi = ((int64_t)m_max[i] << FX_UNIT_FRAC) / a;
                if (fi < f_q30) {
                    f_q30 = fi;
                }
                sat = true;
            }
        }
        if (sat) {
            for (int i = 0; i < 3; i++) {
                int64_t v = ((int64_t)m[i] * f_q30) >> FX_UNIT_FRAC; /* toward -inf: |v| <= limit+1 */
                if (v > m_max[i]) {
                    v = m_max[i];
                } else if (v < -(int64_t)m_max[i]) {
                    v = -(int64_t)m_max[i];
                }
                m[i] = (int32_t)v;
            }
        }
        return sat;
    }
    for (int i = 0; i < 3; i++) {
        if (m[i] > m_max[i]) {
            m[i] = m_max[i];
            sat = true;
        } else if (m[i] < -m_max[i]) {
            m[i] = -m_max[i];
            sat = true;
        }
    }
    return sat;
}

/* a * b in int64, saturated (never wraps); sets *sat when clipped. */
static inline int64_t ctrl_mul64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_mul_overflow(a, b, &r)) {
        *sat = true;
        return ((a < 0) != (b < 0)) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* a + b in int64, saturated. */
static inline int64_t ctrl_add64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_add_overflow(a, b, &r)) {
        *sat = true;
        return (a < 0) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* Rounding right shift of an int64 that cannot overflow on the rounding add. */
static inline int64_t ctrl_rshift64(int64_t v, unsigned shift)
{
    if (shift == 0u) {
        return v;
    }
    if (v > INT64_MAX - ((int64_t)1 << (shift - 1u))) {
        return v >> shift;
    }
    return (v + ((int64_t)1 << (shift - 1u))) >> shift;
}

#endif /* ADCS_CTRL_SAT_FIXED_H */
