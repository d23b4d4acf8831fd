/* Dipole saturation shared by the float control laws (private to fsw/ctrl). */
#ifndef ADCS_CTRL_SAT_FLOAT_H
#define ADCS_CTRL_SAT_FLOAT_H

#include <stdbool.h>

#include "adcs/ctrl.h"
#include "adcs/vec3.h"

/* The laws loop over axes: vec3 <-> array at their boundary. */
static inline void ctrl_fl_get(float a[3], const vec3_fl_t *v)
{
    a[0] = v->x;
    a[1] = v->y;
    a[2] = v->z;
}

static inline void ctrl_fl_put(vec3_fl_t *v, const float a[3])
{
    v->x = a[0];
    v->y = a[1];
    v->z = a[2];
}

/*
 * Brings m [A m^2] inside the per-axis limits m_max [A m^2] (> 0) by mode; returns whether it
 * had to. Both modes keep the sign of every component, and SCALE also its direction.
 */
static inline bool ctrl_sat_float(float m[3], const float m_max[3], ctrl_sat_t mode)
{
    bool sat = false;
    if (mode == CTRL_SAT_SCALE) {
        float f = 1.0f;
        for (int i = 0; i < 3; i++) {
            float a = (m[i] < 0.0f) ? -m[i] : m[i];
            if (a * f > m_max[i]) {
                f = m_max[i] / a;
                sat = true;
            }
        }
        if (sat) {
            for (int i = 0; i < 3; i++) {
                m[i] *= f;
                /* Rounding of the product may leave a hair outside: clamp the last ulp. */
                if (m[i] > m_max[i]) {
                    m[i] = m_max[i];
                } else if (m[i] < -m_max[i]) {
                    m[i] = -m_max[i];
                }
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

#endif /* ADCS_CTRL_SAT_FLOAT_H */
