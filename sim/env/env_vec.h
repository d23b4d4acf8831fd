/* Private 3-vector helpers of sim/env (double precision). */
#ifndef SIM_ENV_VEC_H
#define SIM_ENV_VEC_H

#include <math.h>
#include <stdbool.h>

static inline double ev_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double ev_norm(const double a[3])
{
    return sqrt(ev_dot(a, a));
}

/* c = a x b (right-handed cross product); c may alias neither a nor b. */
static inline void ev_cross(double c[3], const double a[3], const double b[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline bool ev_finite(const double a[3])
{
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

#endif /* SIM_ENV_VEC_H */
