/* The plant's IGRF-14 (sim/igrf) as a field model; see sim/include/sim/field.h. */
#include <stddef.h>

#include "sim/field.h"
#include "sim/igrf.h"

adcs_status_t sim_field_igrf(void *ctx, double decimal_year, const double r_e_m[3],
                             double b_e_T[3])
{
    if (ctx == NULL || r_e_m == NULL || b_e_T == NULL) {
        return ADCS_E_NULL;
    }
    sim_igrf_field_t f;
    adcs_status_t st = sim_igrf_ecef(&f, decimal_year, r_e_m, *(const unsigned *)ctx);
    if (st != ADCS_OK) {
        return st;
    }
    for (int k = 0; k < 3; k++) {
        b_e_T[k] = f.e_nT[k] * 1e-9;
    }
    return ADCS_OK;
}
