/* Flash probe: the fixed-point IGRF routine (Earth-fixed entry) with the degree-13 flight table. */
#include "adcs/igrf.h"

int main(void);

static volatile int32_t pos_m[3] = {4100000, -3300000, 4200000};

int main(void)
{
    const int32_t p[3] = {pos_m[0], pos_m[1], pos_m[2]};
    igrf_field_fixed_t b;
    return (int)igrf_ecef_fixed(&b, &igrf_tab_fixed_n13, 13u, 2125987840 /* 2027.5 [Q20] */, p) + (b.e_nT[0] & 1);
}
