/*
 * The fixed-point arithmetic of the control laws (private to fsw/ctrl; its twin is
 * ctrl_float.h): the saturation's scale factor (ctrl_num.c), int64 helpers, and the Q-format
 * arithmetic of B-dot (bdot_num.c) and of the pointing law (pointing_num.c). Formats
 * (adcs/qformat.h): field Q19.12 nT, dB/dt Q19.12 nT/s, W x B Q19.12 rad/s nT, rate Q3.28 rad/s,
 * q and unit vectors Q1.30, dipole Q7.24 A m^2, inertia Q11.20 kg m^2, energy int64 Q23.40 J,
 * pointing gain Q3.28. Every product that could leave its format sets *sat (the law then
 * reports ADCS_E_SATURATED).
 */
#ifndef ADCS_CTRL_FIXED_H
#define ADCS_CTRL_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/ctrl.h"
#include "adcs/fxmath.h"
#include "adcs/mat3.h"
#include "adcs/num.h"
#include "adcs/od_gen.h"
#include "adcs/pointing.h"
#include "adcs/qformat.h"
#include "adcs/quat.h"

/* ---- saturation and int64 helpers ----------------------------------------------------- */

/* The largest per-axis dipole limit a table may hold [Q7.24]: fsw/od/adcs_od.toml's for B-dot
 * (0x2100 sub 5..7) and pointing (0x2200 sub 5..7), one range for all six (its minimum, one LSB,
 * is the validators' > 0). */
#define CTRL_DIPOLE_MAX OD_MAX_BDOT_M_MAX_X
_Static_assert(OD_FRAC_BDOT_M_MAX_X == FX_DIPOLE_FRAC && OD_MIN_BDOT_M_MAX_X == 1 &&
                   OD_MAX_BDOT_M_MAX_Y == CTRL_DIPOLE_MAX && OD_MIN_BDOT_M_MAX_Y == 1 &&
                   OD_MAX_BDOT_M_MAX_Z == CTRL_DIPOLE_MAX && OD_MIN_BDOT_M_MAX_Z == 1 &&
                   OD_MAX_POINT_M_MAX_X == CTRL_DIPOLE_MAX && OD_MIN_POINT_M_MAX_X == 1 &&
                   OD_MAX_POINT_M_MAX_Y == CTRL_DIPOLE_MAX && OD_MIN_POINT_M_MAX_Y == 1 &&
                   OD_MAX_POINT_M_MAX_Z == CTRL_DIPOLE_MAX && OD_MIN_POINT_M_MAX_Z == 1,
               "one dipole range: 0x2100, 0x2200 sub 5..7");

typedef int64_t ctrl_scale_t; /* Q1.30 */

/* SCALE: f = min_i m_max_i / |m_i| over the axes beyond their limit, in Q1.30; returns
 * whether any was. */
static inline bool ctrl_scale_factor(ctrl_scale_t *f, const num_t m[3], const num_t m_max[3])
{
    bool sat = false;
    int64_t f_q30 = (int64_t)1 << FX_UNIT_FRAC;
    for (int i = 0; i < 3; i++) {
        int64_t a = (m[i] < 0) ? -(int64_t)m[i] : (int64_t)m[i];
        if (a > m_max[i]) {
            int64_t fi = ((int64_t)m_max[i] << FX_UNIT_FRAC) / a;
            if (fi < f_q30) {
                f_q30 = fi;
            }
            sat = true;
        }
    }
    *f = f_q30;
    return sat;
}

/* f m, clamped to +-m_max after rounding toward -inf (|f m| <= m_max + 1). */
static inline num_t ctrl_scale(num_t m, ctrl_scale_t f_q30, num_t m_max)
{
    int64_t v = ((int64_t)m * f_q30) >> FX_UNIT_FRAC;
    return (v > m_max) ? m_max : (v < -(int64_t)m_max) ? -m_max : (num_t)v;
}

/* a * b in int64, saturated (never wraps); sets *sat when clipped. */
static inline int64_t ctrl_mul64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_mul_overflow(a, b, &r)) {
        *sat = true;
        return ((a < 0) != (b < 0)) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* a + b in int64, saturated. */
static inline int64_t ctrl_add64_sat(int64_t a, int64_t b, bool *sat)
{
    int64_t r;
    if (__builtin_add_overflow(a, b, &r)) {
        *sat = true;
        return (a < 0) ? INT64_MIN : INT64_MAX;
    }
    return r;
}

/* Rounding right shift of an int64 that cannot overflow on the rounding add. */
static inline int64_t ctrl_rshift64(int64_t v, unsigned shift)
{
    if (shift == 0u) {
        return v;
    }
    if (v > INT64_MAX - ((int64_t)1 << (shift - 1u))) {
        return v >> shift;
    }
    return (v + ((int64_t)1 << (shift - 1u))) >> shift;
}

/* c = a x b in int64 (Q of a plus Q of b): for a rate |W| < 8 [Q3.28] and a field |B| < 2^19
 * [Q19.12] each product is < 2^61, so the difference fits. */
static inline void ctrl_cross64(int64_t c[3], const num_t a[3], const num_t b[3])
{
    c[0] = (int64_t)a[1] * b[2] - (int64_t)a[2] * b[1];
    c[1] = (int64_t)a[2] * b[0] - (int64_t)a[0] * b[2];
    c[2] = (int64_t)a[0] * b[1] - (int64_t)a[1] * b[0];
}


/* ---- B-dot (bdot_num.c) ----------------------------------------------------------------- */

/* f = k/|B|^2 [A m^2 / (nT/s)] in int64 Q32, clamped to |f| <= 2^31 LSB (0.5): m [Q24] =
 * f [Q32] * dBdt [Q12] >> (32 + 12 - 24). */
#define BDOT_F_FRAC 32

typedef uint64_t bdot_b2_t; /* |B|^2 [nT^2, Q0] */
typedef uint32_t bdot_gain_t; /* k [1e-9 N m s] */

/* The table's fields whose unit or type is the format's, held to fsw/od/adcs_od.toml's ranges
 * (0x2100 sub 3, 4, 9; the unsigned minima are 0). The gain's range must fit the format's. */
_Static_assert(OD_MIN_BDOT_K_NNMS == 0u && OD_MAX_BDOT_K_NNMS <= BDOT_K_MAX_NNMS, "0x2100:3 range");
_Static_assert(OD_MIN_BDOT_TAU_US == 0u, "0x2100:4 range");
static inline bool bdot_gain_ok(const bdot_fixed_params_t *p)
{
    return p->k_nNms <= OD_MAX_BDOT_K_NNMS;
}

static inline bool bdot_tau_ok(const bdot_fixed_params_t *p)
{
    return p->tau_us <= OD_MAX_BDOT_TAU_US;
}

#define BDOT_DEADBAND_MIN OD_MIN_BDOT_DEADBAND
#define BDOT_DEADBAND_MAX OD_MAX_BDOT_DEADBAND

/* The derivative filter over dt_us (> 0): d = (b - b_prev) / dt, then y = d on the first
 * difference, else y += a (d - y) with a = dt / (tau + dt) (backward Euler of tau y' = d - y). */
static inline void bdot_deriv(num_t y[3], const num_t b_nT[3], const num_t b_prev[3],
                              int64_t dt_us, bool first, const bdot_fixed_params_t *p, bool *sat)
{
    /* a in Q1.30 */
    const int64_t a_q30 = (dt_us << FX_UNIT_FRAC) / (dt_us + (int64_t)p->tau_us);
    for (int i = 0; i < 3; i++) {
        /* d [Q12 nT/s] = dB [Q12 nT] * 1e6 / dt [us]; |dB| < 2^32, so the product < 2^52. */
        const int64_t db = (int64_t)b_nT[i] - (int64_t)b_prev[i];
        const int64_t num = db * 1000000;
        const int64_t d = (num >= 0) ? (num + dt_us / 2) / dt_us : -((-num + dt_us / 2) / dt_us);
        const int32_t d32 = fx_sat32(d, sat);
        if (first) {
            y[i] = d32;
        } else {
            const int64_t e = (int64_t)d32 - (int64_t)y[i];
            y[i] = fx_sat32((int64_t)y[i] + fx_rshift_round(e * a_q30, FX_UNIT_FRAC), sat);
        }
    }
}

/* |B|^2 in whole nT^2: components rounded to Q6, squared (Q12, < 2^52), shifted to Q0. */
static inline bdot_b2_t bdot_b2(const num_t b_nT[3])
{
    const unsigned q6 = 6u;
    uint64_t b2_q12 = 0u;
    for (int i = 0; i < 3; i++) {
        const int64_t c = fx_rshift_round(b_nT[i], FX_FIELD_FRAC - q6);
        b2_q12 += (uint64_t)(c * c);
    }
    return (uint64_t)fx_rshift_round((int64_t)b2_q12, 2u * q6);
}

/* |B| below b_min (no command). */
static inline bool bdot_weak(bdot_b2_t b2_nT2, const bdot_fixed_params_t *p)
{
    return b2_nT2 < (uint64_t)((int64_t)p->b_min_nT * p->b_min_nT);
}

/* f = k_nNms / |B|^2 in Q32; |B|^2 [nT^2, Q0] >= b_min^2 >= 1e4. */
static inline int64_t bdot_gain_q32(uint32_t k_nNms, bdot_b2_t b2_nT2, bool *sat)
{
    int64_t f = (int64_t)(((uint64_t)k_nNms << BDOT_F_FRAC) / b2_nT2);
    if (f > INT32_MAX) {
        *sat = true;
        f = INT32_MAX;
    }
    return f;
}

/* BCROSS: m = (k/|B|^2) (W x B). */
static inline void bdot_bcross(num_t m_Am2[3], const num_t w_rad_s[3], const num_t b_nT[3],
                               bdot_b2_t b2_nT2, const bdot_fixed_params_t *p, bool *sat)
{
    const int64_t f = bdot_gain_q32(p->k_nNms, b2_nT2, sat);
    /* (W x B): Q28 * Q12 = Q40, to Q12 FX_RATE_FIELD_FRAC by >> 28. */
    int64_t c[3];
    ctrl_cross64(c, w_rad_s, b_nT);
    for (int i = 0; i < 3; i++) {
        const int32_t c12 = fx_sat32(ctrl_rshift64(c[i], FX_RATE_FRAC), sat);
        const int64_t m = ctrl_rshift64(f * c12, BDOT_F_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* DERIV: m = -(k/|B|^2) dB/dt. */
static inline void bdot_deriv_dipole(num_t m_Am2[3], const num_t dbdt_nT_s[3], bdot_b2_t b2_nT2,
                                     const bdot_fixed_params_t *p, bool *sat)
{
    const int64_t f = bdot_gain_q32(p->k_nNms, b2_nT2, sat);
    for (int i = 0; i < 3; i++) {
        /* |f| <= 2^31, |dBdt| <= 2^31: the product fits int64. */
        const int64_t m =
            ctrl_rshift64(-f * dbdt_nT_s[i], BDOT_F_FRAC + FX_FIELD_RATE_FRAC - FX_DIPOLE_FRAC);
        m_Am2[i] = fx_sat32(m, sat);
    }
}

/* |dB/dt| [nT/s] rounded: components rounded to Q6, squared (Q12 < 2^52), integer root. */
static inline uint32_t bdot_norm_nT_s(const num_vec3_t *v)
{
    const int32_t d[3] = {v->x, v->y, v->z};
    uint64_t n2 = 0u;
    for (int i = 0; i < 3; i++) {
        int64_t c = fx_rshift_round(d[i], FX_FIELD_RATE_FRAC - 6u); /* Q6 */
        n2 += (uint64_t)(c * c);                                   /* Q12 < 2^52 */
    }
    uint32_t r_q6 = fx_isqrt64(n2);
    return (uint32_t)fx_rshift_round(r_q6, 6u);
}

/* The Avanzini-Giulietti gain's arguments: n in (0, 0.01] rad/s (0.01 in Q28 = 2684355), xi_m
 * in [0, pi], J_min > 0 (its Q11.20 format ends at 2048). */
static inline bool bdot_gain_ag_args_ok(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2)
{
    return n_rad_s > 0 && n_rad_s <= 2684355 && xi_m_rad >= 0 && xi_m_rad <= FX_PI_Q28 &&
           j_min_kgm2 > 0;
}

/* k = 2 n (1 + sin xi_m) J_min, ordered so that a 1U body's k ~ 4e-6 N m s keeps 7 digits:
 *   a = n (1 + sin xi_m): Q28 * Q30 = Q58, exact (< 2^53);
 *   b = 2e9 a: Q58 -> Q31 (>> 27), * 2e9 (< 2^57), -> Q11 (>> 20): b < 4e7, b [Q11] < 2^47;
 *   k [nN m s] = b J: Q11 * Q20 = Q31 -> Q0; below 2^61 whenever k <= 2^30, so a product
 *   that overflows int64 is one that saturates k anyway (k_nNms = 2^30, ADCS_E_SATURATED). */
static inline adcs_status_t bdot_gain_ag_k(num_t n_rad_s, num_t xi_m_rad, num_t j_min_kgm2,
                                           bdot_gain_t *k_nNms)
{
    int32_t sin_q30, cos_q30;
    if (fx_sincos(&sin_q30, &cos_q30, xi_m_rad) != ADCS_OK) {
        return ADCS_E_NULL;
    }
    int64_t s1_q30 = ((int64_t)1 << FX_UNIT_FRAC) + sin_q30;
    int64_t a_q58 = (int64_t)n_rad_s * s1_q30;
    int64_t b_q11 = fx_rshift_round(fx_rshift_round(a_q58, 27) * 2000000000, 20);
    bool sat = false;
    int64_t k = ctrl_rshift64(ctrl_mul64_sat(b_q11, j_min_kgm2, &sat), 11u + FX_INERTIA_FRAC);
    if (sat || k > (int64_t)BDOT_K_MAX_NNMS) {
        *k_nNms = BDOT_K_MAX_NNMS;
        return ADCS_E_SATURATED;
    }
    *k_nNms = (uint32_t)k;
    return ADCS_OK;
}

/* ---- energy-based pointing (pointing_num.c) ---------------------------------------------- */

/* Table bounds in the format: gain (0, 7.9] [Q3.28]; the inertia's Q11.20 ends at 2048. */
#define POINTING_K_MAX (79 * (FX_ONE(FX_PGAIN_FRAC) / 10))

static inline bool pointing_inertia_max_ok(num_t i_y)
{
    (void)i_y;
    return true;
}

typedef mat3_fx_t ctrl_mat3_t;
typedef int64_t pointing_energy_t; /* [J, Q23.40 FX_ENERGY_FRAC] */

/* q_a q_b [Q1.30 * Q1.30 = Q60]. */
static inline int64_t pointing_qq(int32_t a, int32_t b)
{
    return (int64_t)a * b;
}

/* The inputs usable: |q|^2 within 1 +- 0.02, the squares shifted to Q58 so that four of them
 * cannot overflow (fixed point has no NaN). */
static inline adcs_status_t pointing_check_in(const num_vec3_t *w, const num_quat_t *q, num_t w_o)
{
    (void)w;
    (void)w_o;
    const int32_t c[4] = {q->q0, q->q1, q->q2, q->q3};
    int64_t n2 = 0;
    for (int i = 0; i < 4; i++) {
        n2 += pointing_qq(c[i], c[i]) >> 2;
    }
    const int64_t one = (int64_t)1 << (2 * FX_QUAT_FRAC - 2);
    return (n2 > one - one / 50 && n2 < one + one / 50) ? ADCS_OK : ADCS_E_ZERO_NORM;
}

static inline bool pointing_finite(const num_t b[3])
{
    (void)b;
    return true;
}

/* A(q) of eq. (3.32); a failure sets *sat (the law then reports ADCS_E_SATURATED). */
static inline adcs_status_t pointing_quat_to_mat(ctrl_mat3_t *a, const num_quat_t *q, bool *sat)
{
    if (fx_quat_to_mat(a, q) != ADCS_OK) {
        *sat = true;
    }
    return ADCS_OK;
}

/* w + w_o j [Q3.28], j [Q1.30]. */
static inline num_t pointing_add_wj(num_t w, num_t w_o, num_t j, bool *sat)
{
    int32_t wj = fx_mul(w_o, j, FX_UNIT_FRAC, sat);
    return fx_add(w, wj, sat);
}

/* m = k (W_po x B): W x B Q28 * Q12 = Q40, to Q12 by >> 28; m = k c: Q28 * Q12 -> Q24 by
 * >> 16. An internal clip keeps sign(m_i) = sign(c_i) (fx_sat32 is monotone), so the
 * dH/dt <= 0 argument survives it as it survives the coil limits. */
static inline void pointing_dipole(num_t m[3], num_t k, const num_t w[3], const num_t b[3],
                                   bool *sat)
{
    int64_t c40[3];
    ctrl_cross64(c40, w, b);
    for (int i = 0; i < 3; i++) {
        int32_t c = fx_sat32(ctrl_rshift64(c40[i], FX_RATE_FRAC + FX_FIELD_FRAC - FX_RATE_FIELD_FRAC), sat);
        m[i] = fx_mul(k, c, FX_PGAIN_FRAC + FX_RATE_FIELD_FRAC - FX_DIPOLE_FRAC, sat);
    }
}

/* H = E_kin + E_gg + E_gyro (adcs/pointing.h), every int64 product whose bound depends on the
 * inputs through ctrl_mul64_sat. */
static inline pointing_energy_t pointing_hamiltonian(const num_t in[3], const num_t j[3],
                                                     const num_t k[3], const num_t w[3],
                                                     num_t w_o_rad_s, bool *sat)
{
    /* E_kin = 1/2 sum I_i W_i^2: W_i^2 Q56 (< 2^62) -> Q36; I_i W_i^2 Q20 * Q36 = Q56
     * (saturating beyond 2^63, i.e. 64 J); the half and the step to Q40 in one shift of 17.
     * Q36 keeps a 1e-3 rad/s rate to 1.5e-5 and costs at most 2^-37 I J per axis. */
    int64_t e_kin = 0;
    for (int i = 0; i < 3; i++) {
        int64_t w2_36 = fx_rshift_round((int64_t)w[i] * w[i], 2u * FX_RATE_FRAC - 36u);
        int64_t iw2_56 = ctrl_mul64_sat(w2_36, in[i], sat);
        e_kin = ctrl_add64_sat(e_kin, ctrl_rshift64(iw2_56, 36u + FX_INERTIA_FRAC - FX_ENERGY_FRAC + 1u), sat);
    }

    /* The inertia differences times squared unit-vector components, as in ctrl_float.h:
     *   gg = (I_x - I_z) k_x^2 + (I_y - I_z) k_y^2 + I_z (|k|^2 - 1)
     *   gy = (I_y - I_x) j_x^2 + (I_y - I_z) j_z^2 - I_y (|j|^2 - 1)
     * squares Q60 -> Q30; inertia Q20 * Q30 = Q50 (< 2^62); sums Q50 -> Q30. */
    const unsigned u2 = 2u * FX_UNIT_FRAC - FX_UNIT_FRAC;
    int64_t kx2 = fx_rshift_round(pointing_qq(k[0], k[0]), u2);
    int64_t ky2 = fx_rshift_round(pointing_qq(k[1], k[1]), u2);
    int64_t kz2 = fx_rshift_round(pointing_qq(k[2], k[2]), u2);
    int64_t jx2 = fx_rshift_round(pointing_qq(j[0], j[0]), u2);
    int64_t jy2 = fx_rshift_round(pointing_qq(j[1], j[1]), u2);
    int64_t jz2 = fx_rshift_round(pointing_qq(j[2], j[2]), u2);
    int64_t one = (int64_t)1 << FX_UNIT_FRAC;
    int64_t dxz = (int64_t)in[0] - in[2], dyz = (int64_t)in[1] - in[2], dyx = (int64_t)in[1] - in[0];
    int64_t gg50 = dxz * kx2 + dyz * ky2 + (int64_t)in[2] * (kx2 + ky2 + kz2 - one);
    int64_t gy50 = dyx * jx2 + dyz * jz2 - (int64_t)in[1] * (jx2 + jy2 + jz2 - one);
    const unsigned to30 = FX_INERTIA_FRAC + FX_UNIT_FRAC - 30u;
    int64_t gg30 = ctrl_rshift64(gg50, to30);
    int64_t gy30 = ctrl_rshift64(gy50, to30);

    /* w_o^2 x (3/2 gg + 1/2 gy): t = (3 gg + gy) [Q30] * w_o [Q28] -> Q30; t * w_o -> Q58;
     * the half and the step to Q40 in one shift of 19. */
    int64_t t30 = ctrl_add64_sat(ctrl_mul64_sat(gg30, 3, sat), gy30, sat);
    int64_t t_w = ctrl_rshift64(ctrl_mul64_sat(t30, w_o_rad_s, sat), FX_RATE_FRAC);
    int64_t e_pot = ctrl_rshift64(ctrl_mul64_sat(t_w, w_o_rad_s, sat),
                                  30u + FX_RATE_FRAC - FX_ENERGY_FRAC + 1u);
    return ctrl_add64_sat(e_kin, e_pot, sat);
}

/* ---- tilt hold (pointing_num.c) ----------------------------------------------------------- */

/* Torque [1e-12 N m, int32], clipped to +-2^24 (1.7e-5 N m, above what 0.19 A m^2 in 60 uT
 * gives) so that B x N fits: |B| < 2^31 [Q12] times 2^24, twice, < 2^56; the integral's
 * output (at most its limit, <= TILT_GAIN_MAX < 2^30) fits it too. The integral
 * [1e-18 N m, int64]. */
typedef int32_t tilt_torque_t;
typedef int64_t tilt_int_t;
#define TILT_N_MAX ((int64_t)1 << 24)

/* a0 e0 + a1 e1 of unit components [Q1.30]. */
static inline num_t tilt_dot2(num_t a0, num_t a1, num_t e0, num_t e1)
{
    return (num_t)fx_rshift_round((int64_t)a0 * e0 + (int64_t)a1 * e1, FX_UNIT_FRAC);
}

/* N_i += k_i e dt, clipped to +-lim: (k_i [pN m/(rad s)] e [Q30]) >> 30 < 2^30 [pN m/s],
 * times dt [us] < 2^20: [1e-18 N m]. */
static inline void tilt_integrate(tilt_int_t *n, uint32_t ki, num_t e, uint32_t dt_us, uint32_t lim)
{
    /* ki, dt_us <= 1e9 < 2^31: 32 x 32 -> 64 bit products */
    const int64_t r = (int64_t)(int32_t)fx_rshift_round((int64_t)(int32_t)ki * e, FX_UNIT_FRAC) * (int32_t)dt_us;
    const int64_t l = (int64_t)lim * 1000000;
    const int64_t v = *n + r;
    *n = v > l ? l : (v < -l ? -l : v);
}

/* The integral in torque units [pN m]. */
static inline tilt_torque_t tilt_int_out(tilt_int_t n)
{
    return (tilt_torque_t)(n / 1000000);
}

/* k_p e - k_d w + a0 N_ix + a1 N_iy [pN m]: gains and limits <= 1e9 (< 2^30), e, a in Q30,
 * w in Q28 < 2^31, so k_p e and a N_i < 2^61; k_d [nN m s] w [Q28] < 2^61 goes to nN m in Q10
 * (< 2^43) before the factor 1000; the sum clipped to +-TILT_N_MAX. */
static inline tilt_torque_t tilt_torque(uint32_t kp, num_t e, uint32_t kd, num_t w, num_t a0,
                                        num_t a1, const tilt_torque_t ni[2], bool *sat)
{
    int64_t t = fx_rshift_round((int64_t)(int32_t)kp * e, FX_UNIT_FRAC);
    t -= fx_rshift_round(fx_rshift_round((int64_t)(int32_t)kd * w, FX_RATE_FRAC - 10u) * 1000, 10u);
    t += fx_rshift_round((int64_t)a0 * ni[0] + (int64_t)a1 * ni[1], FX_UNIT_FRAC);
    if (t > TILT_N_MAX || t < -TILT_N_MAX) {
        *sat = true;
        t = t > 0 ? TILT_N_MAX : -TILT_N_MAX;
    }
    return (tilt_torque_t)t;
}

/* |B|^2 below TILT_B_MIN_NT^2 (bdot_b2 [nT^2]). */
static inline bool tilt_weak(bdot_b2_t b2_nT2)
{
    return b2_nT2 < (uint64_t)TILT_B_MIN_NT * TILT_B_MIN_NT;
}

/* m = (B x N) / |B|^2: B [Q12 nT] x N [pN m] -> m [Q24 A m^2] = c 2^12 / (1000 |B|^2)
 * = 512 c / (125 |B|^2) (|512 c| < 2^62). */
static inline void tilt_dipole(num_t m[3], const num_t b[3], const tilt_torque_t n[3],
                               bdot_b2_t b2_nT2, bool *sat)
{
    int64_t c[3];
    ctrl_cross64(c, b, n);
    for (int i = 0; i < 3; i++) {
        m[i] = fx_sat32(ctrl_mul64_sat(c[i], 512, sat) / (int64_t)(125u * b2_nT2), sat);
    }
}

#endif /* ADCS_CTRL_FIXED_H */
