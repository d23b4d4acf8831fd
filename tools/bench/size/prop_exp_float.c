/* Flash probe: one float exponential-map propagation step (software floating point and libm on
 * the Cortex-M3). */
#include "adcs/att.h"
#include "adcs/quat.h"

int main(void);

static volatile float w_rad_s[3] = {0.10f, -0.05f, 0.12f};

int main(void)
{
    quat_fl_t q = {1.0f, 0.0f, 0.0f, 0.0f};
    const vec3_fl_t w = {w_rad_s[0], w_rad_s[1], w_rad_s[2]};
    return (int)fl_att_prop_exp(&q, &q, &w, 100000u) + (q.q1 > 0.0f);
}
