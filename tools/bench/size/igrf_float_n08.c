/* Flash probe: the float IGRF routine (Earth-fixed entry, software floating point and libm on
 * the Cortex-M3) with the degree-8 flight table. */
#include "adcs/igrf.h"

int main(void);

static volatile float pos_m[3] = {4100000.0f, -3300000.0f, 4200000.0f};

int main(void)
{
    const float p[3] = {pos_m[0], pos_m[1], pos_m[2]};
    igrf_field_float_t b;
    return (int)igrf_ecef_float(&b, &igrf_tab_float_n08, 8u, 2027.5f, p) + (b.e_nT[0] > 0.0f);
}
