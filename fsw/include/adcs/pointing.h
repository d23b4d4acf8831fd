/*
 * Energy-based magnetic pointing (Wisniewski), float (pointing_float_*) and fixed point
 * (pointing_fixed_*) with one API shape, one source for both builds (fsw/ctrl/pointing_num.c,
 * adcs/num.h). All vectors in the principal frame p.
 *
 * Inputs: W_pi [rad/s] (gyro), q_po (LVLH -> PCS, quat_fl_t / quat_fx_t of adcs/quat.h),
 * the orbit rate w_o [rad/s], the field B [nT]. From A(q_po) of eq. (3.32):
 *   j_o = second column of A(q_po) (LVLH y axis in p), k_o = third column (LVLH z axis, nadir),
 *   W_po = W_pi + w_o j_o                                                      eq. (4.28).
 *
 * Hamiltonian (Wisniewski section 6; (6.1) prints "Omega_co", read Omega_po):
 *   H = 1/2 W_po^T I W_po                           E_kin   (6.1)
 *     + 3/2 w_o^2 (k_o^T I k_o - I_z)               E_gg    (6.2)
 *     + 1/2 w_o^2 (I_y - j_o^T I j_o)               E_gyro  (6.4)
 * with I = diag(I_x, I_y, I_z), I_y >= I_x >= I_z (the principal axes of CONTRIBUTING.md point 1), so H >= 0 and H = 0 exactly
 * at rest in LVLH with the minimum axis on the LVLH z axis and the maximum axis on the orbit
 * normal.
 *
 * Why H decreases. Write W = W_po, W_pi = W - w_o j (4.28). A vector u fixed in LVLH moves in p
 * as du/dt = S(W) u = u x W (eqs. 4.17, 4.19, S(v) w = w x v). Euler's equation (5.4) with the
 * gravity-gradient torque N_gg = 3 w_o^2 k x I k (5.12) and N_ctrl = m x B (5.6):
 *   I dW/dt = -W_pi x I W_pi + N_gg + N_ctrl + w_o I (j x W).
 * Expanding W_pi x I W_pi as in (6.3) and dotting with W, the terms W.(W x IW), W.(W x Ij) vanish
 * and -w_o W.(j x IW) cancels w_o W.I(j x W) (both are w_o j.(W x IW) with opposite signs), so
 *   dE_kin/dt  = W.N_ctrl + W.N_gg - w_o^2 W.(j x I j).
 *   dE_gg/dt   = 3 w_o^2 (I k).(k x W) = -3 w_o^2 W.(k x I k) = -W.N_gg,
 *   dE_gyro/dt = -w_o^2 (I j).(j x W) =  w_o^2 W.(j x I j),
 * hence dH/dt = W_po . (m x B) = m . (B x W_po) (circular orbit, w_o constant, no other torque).
 * The law m = k (W_po x B), k > 0, gives dH/dt = -k |W_po x B|^2 <= 0. Saturation keeps it:
 * dH/dt = -sum_i m_i c_i with c = W_po x B, and both CTRL_SAT_PER_AXIS (m_i = clip(k c_i)) and
 * CTRL_SAT_SCALE (m = s k c, 0 < s <= 1) keep sign(m_i) = sign(c_i), so every term stays <= 0.
 * dH/dt = 0 only while W_po is parallel to B; the field turns over the orbit, so that cannot
 * last unless W_po = 0, and the motion settles at a rest point of H (Wisniewski's argument).
 *
 * Upright or inverted: H is a quadratic form in k_o and in j_o, so it is even in each: the four
 * attitudes z_p = +-k_o, y_p = +-j_o all have H = 0. The law picks none of them; which one the
 * satellite ends in is decided by the initial state (and for a boom satellite by deploying the
 * boom in the right hemisphere). Turning an inverted satellite upright needs a separate
 * manoeuvre that first raises H above the barrier 3/2 w_o^2 (I_x - I_z) between the minima.
 *
 * In discrete time the dipole is held over the actuation window while W and B move, and the
 * coils are off for part of the period, so H can rise by a small amount within a step; the
 * closed-loop test bounds it.
 *
 * Status: ADCS_OK, ADCS_E_SATURATED (m written, clipped), ADCS_E_NULL, ADCS_E_NAN (float,
 * m = 0), ADCS_E_ZERO_NORM (|q_po| far from 1: m = 0).
 */
#ifndef ADCS_POINTING_H
#define ADCS_POINTING_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/ctrl.h"
#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

/* ---- float ---------------------------------------------------------------------------- */

typedef struct {
    vec3_fl_t inertia_kgm2;  /* I_x, I_y, I_z [kg m^2], I_y >= I_x >= I_z > 0, each <= 2048 */
    float k_Am2_per_radsnT;  /* gain k [A m^2 / (rad/s nT)], (0, 7.9] */
    ctrl_sat_t sat;          /* how a dipole above the limits is clipped */
    vec3_fl_t m_max_Am2;     /* per-axis dipole limit [A m^2], (0, 100] */
} pointing_float_params_t;

/* Range-check every field (the ranges above, the order I_y >= I_x >= I_z of the principal
 * moments included). ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t pointing_float_params_validate(const pointing_float_params_t *p);
/* m = sat(k (W_po x B)). q_po must have |q| within 1 +- 0.01. */
adcs_status_t pointing_float_step(const pointing_float_params_t *p, const vec3_fl_t *w_pi_p_rad_s,
                                  const quat_fl_t *q_po, float w_o_rad_s, const vec3_fl_t *b_p_nT,
                                  vec3_fl_t *m_Am2);
/* H [J] of the header above. Status as step; *h_J = 0 on error. */
adcs_status_t pointing_float_energy(const pointing_float_params_t *p,
                                    const vec3_fl_t *w_pi_p_rad_s, const quat_fl_t *q_po,
                                    float w_o_rad_s, float *h_J);

/* ---- fixed point ---------------------------------------------------------------------- */

typedef struct {
    vec3_fx_t inertia_kgm2;    /* [Q11.20 FX_INERTIA_FRAC], I_y >= I_x >= I_z > 0 */
    int32_t k_Am2_per_radsnT;  /* [Q3.28 FX_PGAIN_FRAC], (0, 7.9] */
    ctrl_sat_t sat;            /* how a dipole above the limits is clipped */
    vec3_fx_t m_max_Am2;       /* [Q7.24 FX_DIPOLE_FRAC], (0, 100] */
} pointing_fixed_params_t;

/* As pointing_float_params_validate. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t pointing_fixed_params_validate(const pointing_fixed_params_t *p);
/* w [Q3.28], q_po [Q1.30], w_o [Q3.28], B [Q19.12], m [Q7.24]. */
adcs_status_t pointing_fixed_step(const pointing_fixed_params_t *p, const vec3_fx_t *w_pi_p_rad_s,
                                  const quat_fx_t *q_po, int32_t w_o_rad_s, const vec3_fx_t *b_p_nT,
                                  vec3_fx_t *m_Am2);
/* H [J, int64 Q23.40 FX_ENERGY_FRAC]; ADCS_E_SATURATED if a term clipped (value written). */
adcs_status_t pointing_fixed_energy(const pointing_fixed_params_t *p,
                                    const vec3_fx_t *w_pi_p_rad_s, const quat_fx_t *q_po,
                                    int32_t w_o_rad_s, int64_t *h_J);

/* ---- tilt hold (pointing_num.c; fsw/ctrl/README.md "Tilt hold") --------------------------- *
 *
 * The minimum axis z_p held on the vertical, yaw about the vertical free. With k_o of A(q_po)
 * (the LVLH z axis in p) and s = sign(k_o,z) (the nearer end of the vertical: upright or
 * inverted, as the tilt is counted), the error is the rotation axis that turns z_p onto s k_o,
 *   e = z_p x s k_o = s (-k_o,y, k_o,x, 0),   |e| = sin(tilt),
 * and the law asks for the torque
 *   N = k_p e - K_d W_po + N_i,   K_d = diag(k_d, k_d, k_dz),   N_i = i_o N_ix + j_o N_iy,
 *   dN_ix/dt = k_i (i_o . e),  dN_iy/dt = k_i (j_o . e)     (each clipped to +-n_i_max)
 * with i_o, j_o the LVLH x and y axes in p (columns 1, 2 of A(q_po)) and W_po of (4.28): the
 * integral is kept in LVLH, where the aerodynamic bias of a nadir-pointing body is constant
 * whatever its yaw. The coils can only give the part of N normal to B:
 *   m = (B x N) / |B|^2   (so m x B = N - (N . b) b, b = B / |B|),
 * so the yaw damping -k_dz W_z z_p comes with a horizontal torque k_dz W_z b_z b_h, nearly
 * constant in LVLH over minutes (b_h turns with the orbit, not the spin): k_dz is its own gain
 * (fsw/ctrl/README.md "Tilt hold": the yaw spin's cross-coupling).
 * then the pointing table's limits and saturation mode (ctrl_sat_*: SCALE keeps the direction).
 * The integral restarts when the law was not called for more than TILT_GAP_MAX_US (another
 * mode, no sample); |B| below TILT_B_MIN_NT gives no command (ADCS_E_RANGE, m = 0).
 * Gains are dictionary integers (tools/ctrl/tilt_gains.py designs them), one table for both
 * number systems. */
#define TILT_GAP_MAX_US 1000000u
#define TILT_B_MIN_NT 1000
#define TILT_GAIN_MAX 1000000000u /* each table field at most 1e9 of its unit */

/** The tilt hold's gains (dictionary 0x2210, integers in both number systems). */
typedef struct {
    uint8_t on;                /* 0: the energy law, 1: this law */
    uint32_t kp_pNm_rad;       /* k_p [1e-12 N m/rad] */
    uint32_t kd_nNms_rad;      /* k_d [1e-9 N m s/rad] */
    uint32_t ki_pNm_rad_s;     /* k_i [1e-12 N m/(rad s)] */
    uint32_t n_i_max_pNm;      /* integral limit per LVLH axis [1e-12 N m] */
    uint32_t kdz_nNms_rad;     /* k_dz, the damping about z_p (yaw) [1e-9 N m s/rad] */
} pointing_tilt_params_t;

/** The tilt hold's state in float: the LVLH integral and the time of the last call. */
typedef struct {
    float n_i[2];              /* N_ix, N_iy [N m] */
    uint64_t t_us;             /* last call [us] */
    bool have;                 /* false: no call yet (the integral starts at 0) */
} pointing_float_tilt_t;

/** The tilt hold's state in fixed point: the LVLH integral and the time of the last call. */
typedef struct {
    int64_t n_i[2];            /* N_ix, N_iy [1e-18 N m] */
    uint64_t t_us;             /* last call [us] */
    bool have;                 /* false: no call yet (the integral starts at 0) */
} pointing_fixed_tilt_t;

/** Checks the tilt hold's table (float build).
 * @param t the table: each gain at most TILT_GAIN_MAX, on 0 or 1
 * @return ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM */
adcs_status_t pointing_float_tilt_validate(const pointing_tilt_params_t *t);
/** Checks the tilt hold's table (fixed build). @param t the table @return as the float one */
adcs_status_t pointing_fixed_tilt_validate(const pointing_tilt_params_t *t);
/** The tilt hold's dipole (float build): the law above, the integral advanced to t_us.
 * @param s state (integral, last time)  @param t gains  @param p dipole limits, saturation mode
 * @param w_pi_p_rad_s W_pi in p [rad/s]  @param q_po attitude of p in LVLH
 * @param w_o_rad_s orbit rate [rad/s]  @param b_p_nT field in p [nT]  @param t_us SYNC time [us]
 * @param m_Am2 dipole in p [A m^2]
 * @return as pointing_float_step, and ADCS_E_RANGE for a weak field (m = 0) */
adcs_status_t pointing_float_tilt_step(pointing_float_tilt_t *s, const pointing_tilt_params_t *t,
                                       const pointing_float_params_t *p, const vec3_fl_t *w_pi_p_rad_s,
                                       const quat_fl_t *q_po, float w_o_rad_s, const vec3_fl_t *b_p_nT,
                                       uint64_t t_us, vec3_fl_t *m_Am2);
/** The tilt hold's dipole (fixed build): W_pi [Q3.28 rad/s], q_po [Q1.30], w_o [Q3.28],
 * B [Q19.12 nT], m [Q7.24 A m^2]. @param s state @param t gains @param p limits
 * @param w_pi_p_rad_s rate @param q_po attitude @param w_o_rad_s orbit rate @param b_p_nT field
 * @param t_us SYNC time [us] @param m_Am2 dipole @return as pointing_float_tilt_step */
adcs_status_t pointing_fixed_tilt_step(pointing_fixed_tilt_t *s, const pointing_tilt_params_t *t,
                                       const pointing_fixed_params_t *p, const vec3_fx_t *w_pi_p_rad_s,
                                       const quat_fx_t *q_po, int32_t w_o_rad_s, const vec3_fx_t *b_p_nT,
                                       uint64_t t_us, vec3_fx_t *m_Am2);

/* ---- in the number system of a one-source unit (a *_num.c file, adcs/num.h): the build's
 * parameter type and operations, here with the law rather than in the layer's headers. */
#if defined(ADCS_NUM_FIXED) || defined(ADCS_NUM_FLOAT)
#include "adcs/num.h"
#endif

#if defined(ADCS_NUM_FIXED)
typedef pointing_fixed_params_t num_pointing_params_t;

/* pointing_fixed_params_validate or pointing_float_params_validate. */
static inline adcs_status_t num_pointing_params_validate(const num_pointing_params_t *p)
{
    return pointing_fixed_params_validate(p);
}

/* m [A m^2, Q7.24] from W_pi [Q3.28], q_po [Q1.30], w_o [Q3.28], B [Q19.12] (adcs/pointing.h). */
static inline adcs_status_t num_pointing_step(const num_pointing_params_t *p,
                                              const num_vec3_t *w_pi_p_rad_s,
                                              const num_quat_t *q_po, num_t w_o_rad_s,
                                              const num_vec3_t *b_p_nT, num_vec3_t *m_Am2)
{
    return pointing_fixed_step(p, w_pi_p_rad_s, q_po, w_o_rad_s, b_p_nT, m_Am2);
}
/** The tilt hold's state in the build's number system. */
typedef pointing_fixed_tilt_t num_pointing_tilt_t;
/** The build's tilt hold function of operation op (validate, step). */
#define NUM_POINTING_TILT(op) pointing_fixed_tilt_##op
#elif defined(ADCS_NUM_FLOAT)
typedef pointing_float_params_t num_pointing_params_t;

static inline adcs_status_t num_pointing_params_validate(const num_pointing_params_t *p)
{
    return pointing_float_params_validate(p);
}

static inline adcs_status_t num_pointing_step(const num_pointing_params_t *p,
                                              const num_vec3_t *w_pi_p_rad_s,
                                              const num_quat_t *q_po, num_t w_o_rad_s,
                                              const num_vec3_t *b_p_nT, num_vec3_t *m_Am2)
{
    return pointing_float_step(p, w_pi_p_rad_s, q_po, w_o_rad_s, b_p_nT, m_Am2);
}
/** The tilt hold's state in the build's number system. */
typedef pointing_float_tilt_t num_pointing_tilt_t;
/** The build's tilt hold function of operation op (validate, step). */
#define NUM_POINTING_TILT(op) pointing_float_tilt_##op
#endif

#if defined(ADCS_NUM_FIXED) || defined(ADCS_NUM_FLOAT)
/** The tilt hold's table check in the build's number system.
 * @param t the table @return as pointing_float_tilt_validate */
static inline adcs_status_t num_pointing_tilt_validate(const pointing_tilt_params_t *t)
{
    return NUM_POINTING_TILT(validate)(t);
}

/** The tilt hold's dipole in the build's number system (the formats of pointing_*_tilt_step).
 * @param s state @param t gains @param p limits and saturation mode @param w_pi_p_rad_s W_pi in p
 * @param q_po attitude of p in LVLH @param w_o_rad_s orbit rate @param b_p_nT field in p
 * @param t_us SYNC time [us] @param m_Am2 dipole in p @return as pointing_float_tilt_step */
static inline adcs_status_t num_pointing_tilt_step(num_pointing_tilt_t *s,
                                                   const pointing_tilt_params_t *t,
                                                   const num_pointing_params_t *p,
                                                   const num_vec3_t *w_pi_p_rad_s,
                                                   const num_quat_t *q_po, num_t w_o_rad_s,
                                                   const num_vec3_t *b_p_nT, uint64_t t_us,
                                                   num_vec3_t *m_Am2)
{
    return NUM_POINTING_TILT(step)(s, t, p, w_pi_p_rad_s, q_po, w_o_rad_s, b_p_nT, t_us, m_Am2);
}
#endif

#endif /* ADCS_POINTING_H */
