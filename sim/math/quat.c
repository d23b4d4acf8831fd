/* Double-precision quaternions for the plant; conventions in sim/include/sim/quat.h. */
#include "sim/quat.h"

#include <math.h>

#include "sim/vec3.h"

void sim_quat_mul(double r[4], const double q[4], const double s[4])
{
    /* eq. (3.12): (q0 s0 - <q,s>) e + q0 s + s0 q + q x s */
    double r0 = q[0] * s[0] - q[1] * s[1] - q[2] * s[2] - q[3] * s[3];
    double r1 = q[0] * s[1] + s[0] * q[1] + q[2] * s[3] - q[3] * s[2];
    double r2 = q[0] * s[2] + s[0] * q[2] + q[3] * s[1] - q[1] * s[3];
    double r3 = q[0] * s[3] + s[0] * q[3] + q[1] * s[2] - q[2] * s[1];
    r[0] = r0; r[1] = r1; r[2] = r2; r[3] = r3;
}

void sim_quat_comp(double q_si[4], const double q_sr[4], const double q_ri[4])
{
    sim_quat_mul(q_si, q_ri, q_sr);
}

void sim_quat_conj(double r[4], const double q[4])
{
    r[0] = q[0]; r[1] = -q[1]; r[2] = -q[2]; r[3] = -q[3];
}

double sim_quat_normalize(double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0) {
        for (int i = 0; i < 4; i++) {
            q[i] /= n;
        }
    }
    return n;
}

void sim_quat_to_dcm(double a[3][3], const double q[4])
{
    double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
    /* eq. (3.32): columns are i_r, j_r, k_r resolved in {s}. */
    a[0][0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3;
    a[1][0] = 2.0 * (q1 * q2 - q3 * q0);
    a[2][0] = 2.0 * (q1 * q3 + q2 * q0);
    a[0][1] = 2.0 * (q1 * q2 + q3 * q0);
    a[1][1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3;
    a[2][1] = 2.0 * (q2 * q3 - q1 * q0);
    a[0][2] = 2.0 * (q1 * q3 - q2 * q0);
    a[1][2] = 2.0 * (q2 * q3 + q1 * q0);
    a[2][2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
}

void sim_quat_from_dcm(double q[4], const double a[3][3])
{
    /* From A = (q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q): trace = 4 q0^2 - 1,
     * A_ii = 2 qi^2 + q0^2 - |q|^2, A - A^T = 4 q0 S(q), A + A^T off-diagonal = 4 qi qj.
     * Shepperd: divide by the largest of the four squared components. */
    double tr = a[0][0] + a[1][1] + a[2][2];
    double c[4] = {tr, a[0][0], a[1][1], a[2][2]};
    int k = 0;
    for (int i = 1; i < 4; i++) {
        if (c[i] > c[k]) {
            k = i;
        }
    }
    double s01 = a[0][1] - a[1][0]; /* 4 q0 q3 */
    double s12 = a[1][2] - a[2][1]; /* 4 q0 q1 */
    double s20 = a[2][0] - a[0][2]; /* 4 q0 q2 */
    double p01 = a[0][1] + a[1][0]; /* 4 q1 q2 */
    double p12 = a[1][2] + a[2][1]; /* 4 q2 q3 */
    double p20 = a[2][0] + a[0][2]; /* 4 q1 q3 */
    double x;
    switch (k) {
    case 0:
        x = 2.0 * sqrt(1.0 + tr); /* 4 q0 */
        q[0] = 0.25 * x; q[1] = s12 / x; q[2] = s20 / x; q[3] = s01 / x;
        break;
    case 1:
        x = 2.0 * sqrt(1.0 + 2.0 * a[0][0] - tr); /* 4 q1 */
        q[0] = s12 / x; q[1] = 0.25 * x; q[2] = p01 / x; q[3] = p20 / x;
        break;
    case 2:
        x = 2.0 * sqrt(1.0 + 2.0 * a[1][1] - tr); /* 4 q2 */
        q[0] = s20 / x; q[1] = p01 / x; q[2] = 0.25 * x; q[3] = p12 / x;
        break;
    default:
        x = 2.0 * sqrt(1.0 + 2.0 * a[2][2] - tr); /* 4 q3 */
        q[0] = s01 / x; q[1] = p20 / x; q[2] = p12 / x; q[3] = 0.25 * x;
        break;
    }
    if (q[0] < 0.0) {
        for (int i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    (void)sim_quat_normalize(q);
}

void sim_quat_rotate(double v_s[3], const double q_sr[4], const double v_r[3])
{
    /* A v = (q0^2 - |q|^2) v + 2 q <q, v> + 2 q0 (v x q) */
    const double *qv = &q_sr[1];
    double q0 = q_sr[0];
    double qq = sim_v3_dot(qv, qv);
    double qd = sim_v3_dot(qv, v_r);
    double vxq[3];
    sim_v3_cross(vxq, v_r, qv);
    double c = q0 * q0 - qq;
    for (int i = 0; i < 3; i++) {
        v_s[i] = c * v_r[i] + 2.0 * qd * qv[i] + 2.0 * q0 * vxq[i];
    }
}

void sim_quat_deriv(double q_dot[4], const double q[4], const double w[3])
{
    double wq[4] = {0.0, w[0], w[1], w[2]};
    sim_quat_mul(q_dot, q, wq);
    for (int i = 0; i < 4; i++) {
        q_dot[i] *= 0.5;
    }
}

double sim_quat_angle(const double q[4])
{
    double v = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return 2.0 * atan2(v, fabs(q[0]));
}

void sim_quat_from_axis_angle(double q[4], const double axis[3], double angle_rad)
{
    double s = sin(0.5 * angle_rad);
    q[0] = cos(0.5 * angle_rad);
    q[1] = axis[0] * s; q[2] = axis[1] * s; q[3] = axis[2] * s;
}
