/*
 * Double-precision unit quaternions for the plant, following fsw/README.md's conventions
 * (the plant has its own copy; it never links fsw/num):
 *   q = {q0, q1, q2, q3}, scalar first;
 *   A(q) of Wisniewski eq. (3.32), a frame transformation: v_s = A(q_sr) v_r,
 *     A(q) = (q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q), with S of eq. (4.9): S(v) w = w x v;
 *   sim_quat_mul is the product of eq. (3.12) (Hamilton);
 *   composition q_si = q_sr (x) q_ri in the sense of eq. (3.33), A(q_si) = A(q_sr) A(q_ri),
 *     which is sim_quat_mul(q_ri, q_sr) (see fsw/README.md on eq. 3.27);
 *   kinematics q_sr' = 1/2 q_sr W_sr (product 3.12, W_sr resolved in {s}), eq. (4.27).
 */
#ifndef SIM_QUAT_H
#define SIM_QUAT_H

/* r = q s, eq. (3.12). r may alias q or s. */
void sim_quat_mul(double r[4], const double q[4], const double s[4]);

/* q_si from q_sr and q_ri so that A(q_si) = A(q_sr) A(q_ri), eq. (3.33). */
void sim_quat_comp(double q_si[4], const double q_sr[4], const double q_ri[4]);

/* r = q*, eq. (3.14). */
void sim_quat_conj(double r[4], const double q[4]);

/* Normalises q in place; returns its norm before normalisation (0: q left unchanged). */
double sim_quat_normalize(double q[4]);

/* A(q) of eq. (3.32); q must be unit. */
void sim_quat_to_dcm(double a[3][3], const double q[4]);

/* The unit quaternion q with A(q) = a (Shepperd's method), sign chosen so that q0 >= 0. */
void sim_quat_from_dcm(double q[4], const double a[3][3]);

/* v_s = A(q_sr) v_r; v_s may alias v_r. */
void sim_quat_rotate(double v_s[3], const double q_sr[4], const double v_r[3]);

/* q' = 1/2 q W (eq. 4.27 in the product of 3.12), W resolved in the rotated frame. */
void sim_quat_deriv(double q_dot[4], const double q[4], const double w[3]);

/* Rotation angle of q in [0, pi] [rad]: 2 acos(|q0|) computed robustly. */
double sim_quat_angle(const double q[4]);

/* Quaternion of a rotation by angle [rad] about a unit axis (eq. 3.26). */
void sim_quat_from_axis_angle(double q[4], const double axis[3], double angle_rad);

#endif /* SIM_QUAT_H */
