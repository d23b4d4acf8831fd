/* Tilted centred dipole field (scenario `field = dipole`); see sim/field.h. */
#include "sim/field.h"

#include <stddef.h>

#include "sim/vec3.h"

adcs_status_t sim_field_tilted_dipole(void *ctx, double decimal_year, const double r_e_m[3],
                                           double b_e_T[3])
{
    (void)ctx;
    (void)decimal_year;
    if (r_e_m == NULL || b_e_T == NULL) {
        return ADCS_E_NULL;
    }
    double r = sim_v3_norm(r_e_m);
    if (!(r > 0.0)) {
        return ADCS_E_ZERO_NORM;
    }
    const double g[3] = {SIM_DIPOLE_G11_NT * 1e-9, SIM_DIPOLE_H11_NT * 1e-9,
                         SIM_DIPOLE_G10_NT * 1e-9};
    double u[3];
    sim_v3_scale(u, r_e_m, 1.0 / r);
    double ar = SIM_DIPOLE_A_M / r;
    double c = ar * ar * ar;
    double gu = sim_v3_dot(g, u);
    for (int k = 0; k < 3; k++) {
        b_e_T[k] = c * (3.0 * gu * u[k] - g[k]);
    }
    return ADCS_OK;
}
