/*
 * Euler angles of three Tait-Bryan sequences, each to and from rotation matrix and quaternion,
 * float and fixed point with one API shape (see vec3.h for the error rules).
 *
 * C_k(a) is the frame rotation about axis k by angle a, (3.35)-(3.36): C_3(a) = [c s 0; -s c 0;
 * 0 0 1], C_1(a) = [1 0 0; 0 c s; 0 -s c], C_2(a) = [c 0 -s; 0 1 0; s 0 c]. The same matrices are
 * the textbook's C_1, C_2, C_3 (eq. 6.150 ff.). A = A(q) of eq. (3.32): v_s = A v_r.
 *
 *   EULER_SEQ_ZXY  lecture notes (3.34)-(3.37): A = C_2(psi) C_1(theta) C_3(phi), first phi about
 *                  z, then theta about x', then psi about y''. a1 = phi (pitch), a2 = theta
 *                  (roll), a3 = psi (yaw).
 *   EULER_SEQ_123  textbook C_1(theta1) <- C_2(theta2) <- C_3(theta3), A = C_1 C_2 C_3 (the
 *                  matrix printed before eq. 6.150). a1 = theta1, a2 = theta2, a3 = theta3.
 *   EULER_SEQ_231  textbook problem 6.10/6.11: C_1(theta1) <- C_3(theta3) <- C_2(theta2),
 *                  A = C_1 C_3 C_2. a1 = theta1, a2 = theta2, a3 = theta3.
 *
 * For the textbook sequences a_i is the angle about axis i, as the textbook names them.
 *
 * Ranges returned by from_mat / from_quat: the middle angle of the sequence (theta for ZXY,
 * theta2 for 123, theta3 for 231) in [-pi/2, pi/2], the other two in [-pi, pi].
 *
 * Singularity (gimbal lock, middle angle +-pi/2): when the cosine of the middle angle is below
 * FL_EULER_SINGULAR / FX_EULER_SINGULAR, the FIRST angle of the rotation sequence (phi for ZXY,
 * theta3 for 123, theta2 for 231) is set to 0, the last one carries the whole rotation about the
 * coincident axes, and the call returns ADCS_E_SINGULAR with the output written. The angles
 * returned then still reproduce the matrix. Away from it the third angle is computed after
 * removing the first rotation, so near-singular matrices round-trip too.
 */
#ifndef ADCS_EULER_H
#define ADCS_EULER_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/mat3.h"
#include "adcs/quat.h"

typedef enum {
    EULER_SEQ_ZXY = 0,
    EULER_SEQ_123 = 1,
    EULER_SEQ_231 = 2,
} euler_seq_t;

/* The sequences as data, one definition for both number systems. */
static inline bool euler_seq_ok(euler_seq_t seq)
{
    return seq == EULER_SEQ_ZXY || seq == EULER_SEQ_123 || seq == EULER_SEQ_231;
}

/* The axis (0 = x/1, 1 = y/2, 2 = z/3) of rotation n = 0, 1, 2 (first rotation first) of a valid
 * sequence: ZXY A = C_2(psi) C_1(theta) C_3(phi) (3.34); 123 A = C_1 C_2 C_3; 231 A = C_1 C_3 C_2. */
static inline int euler_seq_axis(euler_seq_t seq, int n)
{
    static const signed char axes[3][3] = {{2, 0, 1}, {2, 1, 0}, {1, 2, 0}};
    return axes[seq][n];
}

/* Which angle (0 = a1, 1 = a2, 2 = a3) rotation n of a valid sequence turns by. */
static inline int euler_seq_angle(euler_seq_t seq, int n)
{
    static const signed char angles[3][3] = {{0, 1, 2}, {2, 1, 0}, {1, 2, 0}};
    return angles[seq][n];
}

/* [rad] */
typedef struct {
    float a1, a2, a3;
} euler_fl_t;

/* [Q3.28 rad, FX_ANGLE_FRAC] */
typedef struct {
    int32_t a1, a2, a3;
} euler_fx_t;

/* cos(middle angle) below which the sequence is treated as singular: 1e-6 (0.2 arcsec from
 * gimbal lock). Fixed point: 1024 LSB of Q1.30 (9.5e-7). */
#define FL_EULER_SINGULAR 1e-6f
#define FX_EULER_SINGULAR ((int32_t)1024)

/* ADCS_E_RANGE for an unknown sequence. */
adcs_status_t fl_euler_to_mat(mat3_fl_t *m, const euler_fl_t *e, euler_seq_t seq);
adcs_status_t fl_euler_from_mat(euler_fl_t *e, const mat3_fl_t *m, euler_seq_t seq);
/* q = q(first) q(second) q(third) in the product of (3.12), q(a) about axis k =
 * (cos a/2, sin a/2 e_k) (3.26); A(q) equals fl_euler_to_mat. */
adcs_status_t fl_euler_to_quat(quat_fl_t *q, const euler_fl_t *e, euler_seq_t seq);
adcs_status_t fl_euler_from_quat(euler_fl_t *e, const quat_fl_t *q, euler_seq_t seq);

adcs_status_t fx_euler_to_mat(mat3_fx_t *m, const euler_fx_t *e, euler_seq_t seq);
adcs_status_t fx_euler_from_mat(euler_fx_t *e, const mat3_fx_t *m, euler_seq_t seq);
adcs_status_t fx_euler_to_quat(quat_fx_t *q, const euler_fx_t *e, euler_seq_t seq);
adcs_status_t fx_euler_from_quat(euler_fx_t *e, const quat_fx_t *q, euler_seq_t seq);

#endif /* ADCS_EULER_H */
