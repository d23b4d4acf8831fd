/* Flash probe: one fixed-point exponential-map propagation step. */
#include "adcs/att.h"
#include "adcs/quat.h"

int main(void);

static volatile int32_t w_q28[3] = {26843546, -13421773, 32212255};

int main(void)
{
    quat_fx_t q = {1 << 30, 0, 0, 0};
    const vec3_fx_t w = {w_q28[0], w_q28[1], w_q28[2]};
    return (int)fx_att_prop_exp(&q, &q, &w, 100000u) + (q.q1 & 1);
}
