/* Rigid body with wheels, gravity gradient, energies; see sim/include/sim/dyn.h. */
#include "sim/dyn.h"

#include "sim/vec3.h"

static void mul_diag(double r[3], const double d[3], const double v[3])
{
    r[0] = d[0] * v[0]; r[1] = d[1] * v[1]; r[2] = d[2] * v[2];
}

void sim_euler_wdot(double w_dot[3], const double inertia_p[3], const double w[3],
                    const double h_w[3], const double h_w_dot[3], const double n[3])
{
    double l[3], wxl[3];
    mul_diag(l, inertia_p, w);
    sim_v3_add(l, l, h_w);          /* L = I w + h_w, eq. (5.8) */
    sim_v3_cross(wxl, w, l);
    for (int k = 0; k < 3; k++) {
        w_dot[k] = (-wxl[k] - h_w_dot[k] + n[k]) / inertia_p[k];
    }
}

void sim_gg_torque(double n_p[3], const double inertia_p[3], const double r_p_m[3],
                   double mu_m3_s2)
{
    double r2 = sim_v3_dot(r_p_m, r_p_m);
    double r = sqrt(r2);
    double u[3], iu[3];
    sim_v3_scale(u, r_p_m, 1.0 / r);
    mul_diag(iu, inertia_p, u);
    sim_v3_cross(n_p, u, iu);
    sim_v3_scale(n_p, n_p, 3.0 * mu_m3_s2 / (r2 * r));
}

void sim_gg_torque_circular(double n_p[3], const double inertia_p[3], const double k_o_p[3],
                            double w_o_rad_s)
{
    double ik[3];
    mul_diag(ik, inertia_p, k_o_p);
    sim_v3_cross(n_p, k_o_p, ik);
    sim_v3_scale(n_p, n_p, 3.0 * w_o_rad_s * w_o_rad_s);
}

static double quad(const double d[3], const double v[3])
{
    return d[0] * v[0] * v[0] + d[1] * v[1] * v[1] + d[2] * v[2] * v[2];
}

double sim_energy_kin(const double inertia_p[3], const double w_po_p[3])
{
    return 0.5 * quad(inertia_p, w_po_p);
}

double sim_energy_gg(const double inertia_p[3], const double k_o_p[3], double w_o_rad_s)
{
    return 1.5 * w_o_rad_s * w_o_rad_s * (quad(inertia_p, k_o_p) - inertia_p[2]);
}

double sim_energy_gyro(const double inertia_p[3], const double j_o_p[3], double w_o_rad_s)
{
    return 0.5 * w_o_rad_s * w_o_rad_s * (inertia_p[1] - quad(inertia_p, j_o_p));
}
