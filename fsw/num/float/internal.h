/* Private helpers of the float layer (the .c files of fsw/num/float): input checks. */
#ifndef ADCS_NUM_FLOAT_INTERNAL_H
#define ADCS_NUM_FLOAT_INTERNAL_H

#include <math.h>
#include <stdbool.h>

#include "adcs/mat3.h"
#include "adcs/quat.h"
#include "adcs/vec3.h"

static inline bool fl_ok3(const vec3_fl_t *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

static inline bool fl_ok4(const quat_fl_t *q)
{
    return isfinite(q->q0) && isfinite(q->q1) && isfinite(q->q2) && isfinite(q->q3);
}

static inline bool fl_ok9(const mat3_fl_t *m)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (!isfinite(m->m[i][j])) {
                return false;
            }
        }
    }
    return true;
}

#endif /* ADCS_NUM_FLOAT_INTERNAL_H */
