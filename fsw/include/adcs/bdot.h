/*
 * B-dot detumbling, float (bdot_float_*) and fixed point (bdot_fixed_*) with one API shape.
 *
 * Laws (all vectors in one body frame, field in nT, dipole in A m^2):
 *
 *   BDOT_LAW_DERIV   m = -(k / |B|^2) dB/dt, dB/dt from successive magnetometer samples taken
 *                    with the coils off, through a first-order low-pass derivative filter.
 *                    dB/dt seen in the body is B x W_bi + (dB/dt)_i (Wisniewski eq. 4.19 with
 *                    S(W) B = B x W); the first term dominates when tumbling, so the torque
 *                    N = m x B of eq. (5.6) is ~ -(k/|B|^2)(B x W) x B, and the kinetic energy
 *                    rate W . N = -(k/|B|^2) |B x W|^2 <= 0. The 1/|B|^2 makes k the same
 *                    quantity [N m s] as in Avanzini & Giulietti (JGCD 35(4), 2012), whose law
 *                    m = (k/|B|) W x b_hat this is once dB/dt ~ B x W; the part of dB/dt
 *                    along B that 1/|B|^2 keeps (where -(k/|B|) d(b_hat)/dt would drop it)
 *                    makes no torque.
 *   BDOT_LAW_BANG    m_i = -m_max_i sign(dB/dt_i) where |dB/dt_i| > deadband, else 0.
 *   BDOT_LAW_BCROSS  m = (k / |B|^2) (W x B) = (k/|B|) (W x b_hat), for when a rate W_bi
 *                    [rad/s] is known (gyro): kinetic energy rate -(k/|B|^2)|W x B|^2 <= 0.
 *
 * In the fixed build k is stored as k_nNms [1e-9 N m s]: with the field in nT and dB/dt in
 * nT/s the unit factors cancel exactly, m [A m^2] = k_nNms * dBdt [nT/s] / |B|^2 [nT^2].
 *
 * Feed only samples taken with the coils off (the flight core ends every pulse quiet_us before
 * the next SYNC, adcs/fsw_core.h, so the magnetometer samples inside the quiet window). A
 * sample the magnetometer flags as taken with the coils active, or one that is missing, is
 * simply not fed: the next step bridges the gap up to dt_max_us; *_reset restarts the
 * derivative explicitly. One source for both builds: fsw/ctrl/bdot_num.c (adcs/num.h).
 *
 * Step status (both builds): ADCS_OK (m written), ADCS_E_SATURATED (m written, clipped: count
 * it), ADCS_E_STALE (no derivative yet: the first sample after init/reset or after a gap
 * longer than dt_max_us or a time that did not advance; m = 0, the sample is kept as the new
 * start), ADCS_E_RANGE (|B| below b_min_nT: m = 0), ADCS_E_NULL, ADCS_E_NAN (float: m = 0,
 * state reset).
 */
#ifndef ADCS_BDOT_H
#define ADCS_BDOT_H

#include <stdint.h>

#include "adcs/ctrl.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

typedef enum {
    BDOT_LAW_DERIV = 0,
    BDOT_LAW_BANG = 1,
    BDOT_LAW_BCROSS = 2,
} bdot_law_t;

/* ---- float ---------------------------------------------------------------------------- */

/* "range 0x2100 sub N": the parameter's min and max in fsw/od/adcs_od.toml (OD_MIN_ / OD_MAX_ in
 * adcs/od_gen.h), in the field's unit; *_params_validate holds each field to it. */

typedef struct {
    bdot_law_t law;
    ctrl_sat_t sat;
    float k_Nms;               /* gain k [N m s], DERIV and BCROSS, 0 .. 1 (in sub 3's) */
    float tau_s;               /* derivative low-pass tau [s], 0: none; range 0x2100 sub 4 */
    vec3_fl_t m_max_Am2;       /* per-axis dipole limit [A m^2], > 0; range 0x2100 sub 5..7 */
    float b_min_nT;            /* no command below this |B| [nT]; range 0x2100 sub 8 */
    float deadband_nT_s;       /* BANG: |dB/dt_i| below this gives 0 [nT/s]; range 0x2100 sub 9 */
    uint32_t dt_max_us;        /* longest sample gap bridged [us]; range 0x2100 sub 10 */
} bdot_float_params_t;

typedef struct {
    vec3_fl_t b_prev_nT;       /* previous sample [nT] */
    vec3_fl_t dbdt_nT_s;       /* filtered dB/dt [nT/s] (valid once n_samples >= 2) */
    int64_t t_prev_us;         /* time of the previous sample [us] */
    uint32_t n_samples;        /* samples since reset, saturating at 2 */
    uint32_t resets;           /* derivative restarts (gaps, time faults, NaN) */
    uint32_t saturations;      /* steps whose dipole was clipped */
} bdot_float_state_t;

/* Range-checks every field. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t bdot_float_params_validate(const bdot_float_params_t *p);
/* Clears the state (all counters too). */
void bdot_float_init(bdot_float_state_t *s);
/* Restarts the derivative (the next sample is a first sample); counts a reset. */
void bdot_float_reset(bdot_float_state_t *s);
/*
 * One control step with the sample b_nT [nT] taken at t_us [us] with the coils off. w_rad_s
 * [rad/s] is needed by BCROSS only (may be NULL otherwise). Writes m_Am2 [A m^2]. Status: see
 * the top of this header.
 */
adcs_status_t bdot_float_step(bdot_float_state_t *s, const bdot_float_params_t *p,
                              const vec3_fl_t *b_nT, int64_t t_us, const vec3_fl_t *w_rad_s,
                              vec3_fl_t *m_Am2);
/* |filtered dB/dt| [nT/s] rounded, saturated to UINT32_MAX; 0 before the derivative exists. */
uint32_t bdot_float_dbdt_norm_nT_s(const bdot_float_state_t *s);
/*
 * Avanzini-Giulietti gain k = 2 n (1 + sin xi_m) J_min [N m s]: n orbit rate [rad/s], xi_m
 * inclination of the orbit to the geomagnetic equator [rad], J_min smallest principal moment
 * of inertia [kg m^2]. ADCS_E_RANGE for n outside (0, 0.01], xi_m outside [0, pi], J_min outside
 * (0, 2048]; ADCS_E_NULL.
 */
adcs_status_t bdot_float_gain_ag(float n_rad_s, float xi_m_rad, float j_min_kgm2, float *k_Nms);

/* ---- fixed point ---------------------------------------------------------------------- */

/* Largest gain the fixed-point format holds [1e-9 N m s]: 2^30, 1.07 N m s (k |dB/dt| / |B|^2
 * stays in Q32); 0x2100 sub 3's range must lie within it (ctrl_fixed.h). */
#define BDOT_K_MAX_NNMS (1u << 30)

typedef struct {
    bdot_law_t law;
    ctrl_sat_t sat;
    uint32_t k_nNms;           /* gain k [1e-9 N m s], DERIV and BCROSS; range 0x2100 sub 3 */
    uint32_t tau_us;           /* derivative low-pass time constant [us]; range 0x2100 sub 4 */
    vec3_fx_t m_max_Am2;       /* per-axis dipole limit [A m^2, Q7.24 FX_DIPOLE_FRAC]; sub 5..7 */
    int32_t b_min_nT;          /* no command below this |B| [nT, Q0]; range 0x2100 sub 8 */
    int32_t deadband_nT_s;     /* BANG [nT/s, Q19.12 FX_FIELD_RATE_FRAC]; range 0x2100 sub 9 */
    uint32_t dt_max_us;        /* longest sample gap bridged [us]; range 0x2100 sub 10 */
} bdot_fixed_params_t;

typedef struct {
    vec3_fx_t b_prev_nT;       /* [nT, Q19.12 FX_FIELD_FRAC] */
    vec3_fx_t dbdt_nT_s;       /* filtered [nT/s, Q19.12 FX_FIELD_RATE_FRAC] */
    int64_t t_prev_us;
    uint32_t n_samples;
    uint32_t resets;
    uint32_t saturations;
} bdot_fixed_state_t;

adcs_status_t bdot_fixed_params_validate(const bdot_fixed_params_t *p);
void bdot_fixed_init(bdot_fixed_state_t *s);
void bdot_fixed_reset(bdot_fixed_state_t *s);
/* b_nT [Q19.12], w_rad_s [Q3.28 FX_RATE_FRAC], m_Am2 [Q7.24]. */
adcs_status_t bdot_fixed_step(bdot_fixed_state_t *s, const bdot_fixed_params_t *p,
                              const vec3_fx_t *b_nT, int64_t t_us, const vec3_fx_t *w_rad_s,
                              vec3_fx_t *m_Am2);
uint32_t bdot_fixed_dbdt_norm_nT_s(const bdot_fixed_state_t *s);
/*
 * n_rad_s [Q3.28], xi_m_rad [Q3.28], j_min_kgm2 [Q11.20 FX_INERTIA_FRAC] -> k_nNms. Same
 * ranges as the float version; ADCS_E_SATURATED (k_nNms = 2^30 written) when k exceeds 1.07 N m s.
 */
adcs_status_t bdot_fixed_gain_ag(int32_t n_rad_s, int32_t xi_m_rad, int32_t j_min_kgm2,
                                 uint32_t *k_nNms);

#endif /* ADCS_BDOT_H */
