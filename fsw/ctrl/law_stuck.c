/* Stuck-magnetometer watch of the law hook (integer only: both images). See adcs/ctrl_law.h. */
#include "adcs/ctrl_law.h"

#include <stddef.h>

#include "adcs/counter.h"

bool ctrl_law_stuck_update(ctrl_law_stuck_t *w, const int32_t b_nT[3])
{
    if (w == NULL || b_nT == NULL) {
        return false;
    }
    bool same = w->have && b_nT[0] == w->last_nT[0] && b_nT[1] == w->last_nT[1] &&
                b_nT[2] == w->last_nT[2];
    if (same) {
        adcs_count(&w->repeats);
    } else {
        w->repeats = 0u;
    }
    for (int i = 0; i < 3; i++) {
        w->last_nT[i] = b_nT[i];
    }
    w->have = true;
    return w->repeats + 1u >= CTRL_LAW_STUCK_CYCLES;
}
