/*
 * The single-precision arithmetic of the control laws (private to fsw/ctrl; its twin is
 * ctrl_fixed.h): the saturation's scale factor (ctrl_num.c) and what B-dot (bdot_num.c) and
 * the pointing law (pointing_num.c) compute in floats: field in nT, dB/dt in nT/s, rate in
 * rad/s, dipole in A m^2, inertia in kg m^2, energy in J. Nothing here sets *sat: a float
 * result leaves no format (only the coil limits clip it).
 */
#ifndef ADCS_CTRL_FLOAT_H
#define ADCS_CTRL_FLOAT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/ctrl.h"
#include "adcs/mat3.h"
#include "adcs/num.h"
#include "adcs/od_gen.h"
#include "adcs/pointing.h"
#include "adcs/quat.h"

/* ---- saturation ------------------------------------------------------------------------ */

/* The largest per-axis dipole limit a table may hold [A m^2]: fsw/od/adcs_od.toml's
 * (0x2100, 0x2200 sub 5..7 [Q7.24]; one range for all six: ctrl_fixed.h), 100 A m^2. */
#define CTRL_DIPOLE_MAX ((float)(OD_MAX_BDOT_M_MAX_X >> OD_FRAC_BDOT_M_MAX_X))
_Static_assert(OD_MAX_BDOT_M_MAX_X % (1 << OD_FRAC_BDOT_M_MAX_X) == 0, "0x2100:5 in SI");

typedef float ctrl_scale_t;

/* SCALE: the factor f in (0, 1] that brings every axis inside its limit; returns whether any
 * axis was beyond it. */
static inline bool ctrl_scale_factor(ctrl_scale_t *f, const num_t m[3], const num_t m_max[3])
{
    bool sat = false;
    float g = 1.0f;
    for (int i = 0; i < 3; i++) {
        float a = (m[i] < 0.0f) ? -m[i] : m[i];
        if (a * g > m_max[i]) {
            g = m_max[i] / a;
            sat = true;
        }
    }
    *f = g;
    return sat;
}

/* f m; rounding of the product may leave a hair outside: clamp the last ulp. */
static inline num_t ctrl_scale(num_t m, ctrl_scale_t f, num_t m_max)
{
    const float v = m * f;
    return (v > m_max) ? m_max : (v < -m_max) ? -m_max : v;
}

/* ---- B-dot (bdot_num.c) ----------------------------------------------------------------- */

typedef float bdot_b2_t;   /* |B|^2 [nT^2] */
typedef float bdot_gain_t; /* k [N m s] */

/* The table's fields whose unit or type is the format's: true in range (false for NaN). tau and
 * the deadband are fsw/od/adcs_od.toml's ranges (0x2100 sub 4 [us], sub 9 [nT/s, Q12]) in SI,
 * exact in float (100 s, 10,000 nT/s). The gain's stays 0 .. 1 N m s, inside the
 * description's 0 .. 2^30 nN m s (1.07 N m s). */
static inline bool bdot_gain_ok(const bdot_float_params_t *p)
{
    return p->k_Nms >= 0.0f && p->k_Nms <= 1.0f;
}

static inline bool bdot_tau_ok(const bdot_float_params_t *p)
{
    return p->tau_s >= 0.0f && p->tau_s <= (float)(OD_MAX_BDOT_TAU_US / 1000000u);
}

#define BDOT_DEADBAND_MIN ((float)OD_MIN_BDOT_DEADBAND)
#define BDOT_DEADBAND_MAX ((float)(OD_MAX_BDOT_DEADBAND >> OD_FRAC_BDOT_DEADBAND))
_Static_assert(OD_MIN_BDOT_TAU_US == 0u && OD_MAX_BDOT_TAU_US % 1000000u == 0u &&
                   OD_MIN_BDOT_DEADBAND == 0 && OD_MAX_BDOT_DEADBAND % (1 << OD_FRAC_BDOT_DEADBAND) == 0,
               "0x2100:4, 9 in SI");

/* The derivative filter over dt_us (> 0): backward difference over the actual sample interval,
 * then y = d on the first difference, else the low-pass y += a (d - y), a = dt / (tau + dt)
 * (backward-Euler discretisation of tau y' = d - y). */
static inline void bdot_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                              int64_t dt_us, bool first, const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float dt_s = (float)dt_us * 1e-6f;
    const float a = dt_s / (p->tau_s + dt_s);
    for (int i = 0; i < 3; i++) {
        const float d = (b_nT[i] - b_prev[i]) / dt_s;
        y[i] = first ? d : y[i] + a * (d - y[i]);
    }
}

static inline bdot_b2_t bdot_b2(const num_t b_nT[3])
{
    return b_nT[0] * b_nT[0] + b_nT[1] * b_nT[1] + b_nT[2] * b_nT[2];
}

/* |B| below b_min (no command). */
static inline bool bdot_weak(bdot_b2_t b2_nT2, const bdot_float_params_t *p)
{
    return b2_nT2 < p->b_min_nT * p->b_min_nT;
}

/* BCROSS: m = (k/|B|^2)(W x B); with B in nT, k in N m s and W in rad/s the units give
 * 1e-9 * 1e18 / 1e9 = 1, so m is in A m^2. */
static inline void bdot_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                               bdot_b2_t b2_nT2, const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float f = p->k_Nms * 1e9f / b2_nT2;
    m_Am2[0] = f * (w_rad_s[1] * b_nT[2] - w_rad_s[2] * b_nT[1]);
    m_Am2[1] = f * (w_rad_s[2] * b_nT[0] - w_rad_s[0] * b_nT[2]);
    m_Am2[2] = f * (w_rad_s[0] * b_nT[1] - w_rad_s[1] * b_nT[0]);
}

/* DERIV: m = -(k/|B|^2) dB/dt: k [N m s] * (nT/s) / nT^2 -> 1e-9 * 1e-9 / 1e-18 = 1. */
static inline void bdot_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3], bdot_b2_t b2_nT2,
                                     const bdot_float_params_t *p, bool *sat)
{
    (void)sat;
    const float f = -p->k_Nms * 1e9f / b2_nT2;
    for (int i = 0; i < 3; i++) {
        m_Am2[i] = f * dbdt_nT_s[i];
    }
}

/* |dB/dt| [nT/s] rounded, saturated to UINT32_MAX. */
static inline uint32_t bdot_norm_nT_s(const num_vec3_t *d)
{
    float n = sqrtf(d->x * d->x + d->y * d->y + d->z * d->z);
    if (!(n < 4.0e9f)) {
        return UINT32_MAX;
    }
    return (uint32_t)(n + 0.5f);
}

/* The Avanzini-Giulietti gain's arguments: n in (0, 0.01] rad/s, xi_m in [0, pi], J_min in
 * (0, 2048] kg m^2 (false for NaN). */
static inline bool bdot_gain_ag_args_ok(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2)
{
    return (n_rad_s > 0.0f && n_rad_s <= 0.01f) && (xi_m_rad >= 0.0f && xi_m_rad <= 3.1415927f) &&
           (j_min_kgm2 > 0.0f && j_min_kgm2 <= 2048.0f);
}

/* k = 2 n (1 + sin xi_m) J_min. */
static inline adcs_status_t bdot_gain_ag_k(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2,
                                           bdot_gain_t *k_Nms)
{
    *k_Nms = 2.0f * n_rad_s * (1.0f + sinf(xi_m_rad)) * j_min_kgm2;
    return ADCS_OK;
}

/* ---- energy-based pointing (pointing_num.c) ---------------------------------------------- */

/* Table bounds [A m^2 / (rad/s nT)], [kg m^2]. */
#define POINTING_K_MAX 7.9f

static inline bool pointing_inertia_max_ok(num_t i_y)
{
    return i_y <= 2048.0f;
}

typedef mat3_fl_t ctrl_mat3_t;
typedef float pointing_energy_t; /* [J] */

/* Inputs finite, |q|^2 within 1 +- 0.02. */
static inline adcs_status_t pointing_check_in(const num_vec3_t *w, const num_quat_t *q, num_t w_o)
{
    if (!isfinite(w->x) || !isfinite(w->y) || !isfinite(w->z) || !isfinite(w_o)) {
        return ADCS_E_NAN;
    }
    if (!isfinite(q->q0) || !isfinite(q->q1) || !isfinite(q->q2) || !isfinite(q->q3)) {
        return ADCS_E_NAN;
    }
    float n2 = q->q0 * q->q0 + q->q1 * q->q1 + q->q2 * q->q2 + q->q3 * q->q3;
    if (!(n2 > 0.98f && n2 < 1.02f)) {
        return ADCS_E_ZERO_NORM;
    }
    return ADCS_OK;
}

static inline bool pointing_finite(const num_t b[3])
{
    return isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]);
}

/* A(q) of eq. (3.32), its status. */
static inline adcs_status_t pointing_quat_to_mat(ctrl_mat3_t *a, const num_quat_t *q, bool *sat)
{
    (void)sat;
    return fl_quat_to_mat(a, q);
}

static inline num_t pointing_add_wj(num_t w, num_t w_o, num_t j, bool *sat)
{
    (void)sat;
    return w + w_o * j;
}

/* m = k (W_po x B): dH/dt = -k |W_po x B|^2 (adcs/pointing.h). */
static inline void pointing_dipole(num_t m[3], num_t g, const num_t w[3], const num_t b[3],
                                   bool *sat)
{
    (void)sat;
    m[0] = g * (w[1] * b[2] - w[2] * b[1]);
    m[1] = g * (w[2] * b[0] - w[0] * b[2]);
    m[2] = g * (w[0] * b[1] - w[1] * b[0]);
}

/* H = E_kin + E_gg + E_gyro (adcs/pointing.h). k^T I k - I_z and I_y - j^T I j are written as
 * sums of non-negative terms with a unit vector's components so that they do not lose the small
 * differences near the minimum: k^T I k - I_z = (I_x - I_z) k_x^2 + (I_y - I_z) k_y^2 +
 * I_z (|k|^2 - 1), and likewise. */
static inline pointing_energy_t pointing_hamiltonian(const num_t in[3], const num_t j[3],
                                                     const num_t k[3], const num_t w[3],
                                                     num_t w_o_rad_s, bool *sat)
{
    (void)sat;
    float e_kin = 0.5f * (in[0] * w[0] * w[0] + in[1] * w[1] * w[1] + in[2] * w[2] * w[2]);
    float kk = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
    float jj = j[0] * j[0] + j[1] * j[1] + j[2] * j[2];
    float gg = (in[0] - in[2]) * k[0] * k[0] + (in[1] - in[2]) * k[1] * k[1] + in[2] * (kk - 1.0f);
    float gy = (in[1] - in[0]) * j[0] * j[0] + (in[1] - in[2]) * j[2] * j[2] - in[1] * (jj - 1.0f);
    float w2 = w_o_rad_s * w_o_rad_s;
    return e_kin + 1.5f * w2 * gg + 0.5f * w2 * gy;
}

/* ---- tilt hold (pointing_num.c) ----------------------------------------------------------- */

typedef float tilt_torque_t; /* [N m] */
typedef float tilt_int_t;    /* [N m] */

static inline num_t tilt_dot2(num_t a0, num_t a1, num_t e0, num_t e1)
{
    return a0 * e0 + a1 * e1;
}

/* N_i += k_i e dt, clipped to +-lim (the table's integers: 1e-12 SI, k_d 1e-9). */
static inline void tilt_integrate(tilt_int_t *n, uint32_t ki, num_t e, uint32_t dt_us, uint32_t lim)
{
    const float l = (float)lim * 1e-12f;
    const float v = *n + (float)ki * 1e-12f * e * ((float)dt_us * 1e-6f);
    *n = v > l ? l : (v < -l ? -l : v);
}

static inline tilt_torque_t tilt_int_out(tilt_int_t n)
{
    return n;
}

static inline tilt_torque_t tilt_torque(uint32_t kp, num_t e, uint32_t kd, num_t w, num_t a0,
                                        num_t a1, const tilt_torque_t ni[2], bool *sat)
{
    (void)sat;
    return (float)kp * 1e-12f * e - (float)kd * 1e-9f * w + (a0 * ni[0] + a1 * ni[1]);
}

static inline bool tilt_weak(bdot_b2_t b2_nT2)
{
    return !(b2_nT2 >= (float)TILT_B_MIN_NT * (float)TILT_B_MIN_NT);
}

/* m = (B x N) / |B|^2: nT and N m give m [A m^2] = 1e9 (B x N) / |B|^2. */
static inline void tilt_dipole(num_t m[3], const num_t b[3], const tilt_torque_t n[3],
                               bdot_b2_t b2_nT2, bool *sat)
{
    (void)sat;
    const float f = 1e9f / b2_nT2;
    m[0] = f * (b[1] * n[2] - b[2] * n[1]);
    m[1] = f * (b[2] * n[0] - b[0] * n[2]);
    m[2] = f * (b[0] * n[1] - b[1] * n[0]);
}

#endif /* ADCS_CTRL_FLOAT_H */
