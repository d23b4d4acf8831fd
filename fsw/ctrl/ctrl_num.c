/*
 * Dipole saturation (adcs/ctrl.h), one source for both number systems (adcs/num.h): the
 * per-axis clip, and the one-factor scale whose factor and rounding are the format's
 * (ctrl_fixed.h / ctrl_float.h).
 */
#include "adcs/ctrl.h"

#include "adcs/num.h"

#ifdef ADCS_NUM_FIXED
#include "ctrl_fixed.h"
#define ctrl_num_sat ctrl_sat_fixed /* adcs/ctrl.h */
#else
#include "ctrl_float.h"
#define ctrl_num_sat ctrl_sat_float
#endif

bool ctrl_num_sat(num_t m[3], const num_t m_max[3], ctrl_sat_t mode)
{
    bool sat = false;
    if (mode == CTRL_SAT_SCALE) {
        ctrl_scale_t f;
        sat = ctrl_scale_factor(&f, m, m_max);
        if (sat) {
            for (int i = 0; i < 3; i++) {
                m[i] = ctrl_scale(m[i], f, m_max[i]);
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
