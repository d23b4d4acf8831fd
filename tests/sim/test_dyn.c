/* Rigid-body functions: gravity gradient against seed (5.12) and textbook (6.153), Euler's
 * equation against the textbook's component form, energies against (6.1), (6.2), (6.4). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "adcs/consts.h"
#include "sim/dyn.h"
#include "sim/quat.h"
#include "sim/vec3.h"

static void assert_near(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%.17g != %.17g (tol %g)", a, b, tol);
    }
}

static const double J[3] = {181.2, 181.8, 1.9};

static void test_gg_forms(void **s)
{
    (void)s;
    const double mu = ADCS_MU_EARTH_M3_S2, rr = 7000e3, n = sqrt(mu / (rr * rr * rr));
    const double axis[3] = {0.3, -0.5, 0.81};
    double ax[3], q_po[4], c[3][3];
    sim_v3_scale(ax, axis, 1.0 / sim_v3_norm(axis));
    sim_quat_from_axis_angle(q_po, ax, 0.9);
    sim_quat_to_dcm(c, q_po); /* C = A_po, the textbook's C^{B/A} */
    double k_o_p[3] = {c[0][2], c[1][2], c[2][2]}; /* a3 in B: (C13, C23, C33) */
    double r_p[3];
    sim_v3_scale(r_p, k_o_p, -rr); /* the spacecraft is at -R k_o from the Earth's centre */
    double n511[3], n512[3];
    sim_gg_torque(n511, J, r_p, mu);
    sim_gg_torque_circular(n512, J, k_o_p, n);
    /* textbook eq. (6.153), right-hand sides */
    double n6153[3] = {-3 * n * n * (J[1] - J[2]) * c[1][2] * c[2][2],
                       -3 * n * n * (J[2] - J[0]) * c[2][2] * c[0][2],
                       -3 * n * n * (J[0] - J[1]) * c[0][2] * c[1][2]};
    for (int k = 0; k < 3; k++) {
        assert_near(n511[k], n512[k], 1e-12 * sim_v3_norm(n512));
        assert_near(n511[k], n6153[k], 1e-12 * sim_v3_norm(n512));
    }
    assert_true(sim_v3_norm(n511) > 1e-6);
    /* True distance: the torque scales with R^-3. */
    double r2[3], n2[3];
    sim_v3_scale(r2, r_p, 1.1);
    sim_gg_torque(n2, J, r2, mu);
    assert_near(n2[0], n511[0] / (1.1 * 1.1 * 1.1), 1e-12 * fabs(n511[0]));
}

/* Euler's equation (5.9) against the textbook's component form (6.153, left-hand side) and the
 * gyrostat momentum (6.169). */
static void test_euler(void **s)
{
    (void)s;
    const double w[3] = {0.01, -0.02, 0.03}, h[3] = {0.1, -0.5, 0.05}, hd[3] = {1e-3, 0, -2e-3};
    const double nn[3] = {1e-4, 2e-4, -3e-4};
    double wd[3];
    sim_euler_wdot(wd, J, w, (const double[3]){0, 0, 0}, (const double[3]){0, 0, 0}, nn);
    assert_near(J[0] * wd[0] - (J[1] - J[2]) * w[1] * w[2], nn[0], 1e-15);
    assert_near(J[1] * wd[1] - (J[2] - J[0]) * w[2] * w[0], nn[1], 1e-15);
    assert_near(J[2] * wd[2] - (J[0] - J[1]) * w[0] * w[1], nn[2], 1e-15);
    /* dL/dt in the body = -w x L + N with L = I w + h (5.3, 5.8). */
    sim_euler_wdot(wd, J, w, h, hd, nn);
    for (int k = 0; k < 3; k++) {
        double l[3] = {J[0] * w[0] + h[0], J[1] * w[1] + h[1], J[2] * w[2] + h[2]}, wxl[3];
        sim_v3_cross(wxl, w, l);
        assert_near(J[k] * wd[k] + hd[k], -wxl[k] + nn[k], 1e-15);
    }
}

static void test_energies(void **s)
{
    (void)s;
    const double n = 1.1e-3;
    const double ez[3] = {0, 0, 1}, ey[3] = {0, 1, 0}, ex[3] = {1, 0, 0};
    /* (6.2) is zero with z_p on z_o and maximal, 3/2 n^2 (Iy - Iz), with y_p on z_o. */
    assert_near(sim_energy_gg(J, ez, n), 0.0, 1e-20);
    assert_near(sim_energy_gg(J, ey, n), 1.5 * n * n * (J[1] - J[2]), 1e-15);
    /* (6.4) is zero with y_p on y_o and maximal, 1/2 n^2 (Iy - Iz), with z_p on y_o. */
    assert_near(sim_energy_gyro(J, ey, n), 0.0, 1e-20);
    assert_near(sim_energy_gyro(J, ez, n), 0.5 * n * n * (J[1] - J[2]), 1e-15);
    assert_near(sim_energy_gyro(J, ex, n), 0.5 * n * n * (J[1] - J[0]), 1e-15);
    const double w[3] = {0.01, 0.02, -0.03};
    assert_near(sim_energy_kin(J, w),
                0.5 * (J[0] * 1e-4 + J[1] * 4e-4 + J[2] * 9e-4), 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gg_forms),
        cmocka_unit_test(test_euler),
        cmocka_unit_test(test_energies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
