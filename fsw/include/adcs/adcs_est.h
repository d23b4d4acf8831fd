/*
 * Attitude knowledge without a star tracker, and the residual dipole, as the ADCS application
 * runs them (adcs/adcs_app.h): float (adcs_est_float_*) and fixed point (adcs_est_fixed_*) with
 * one API shape, one source for both (fsw/adcs/est_num.c, adcs/num.h) above the twin units of
 * fsw/est and fsw/ephem.
 *
 * Knowledge, every control cycle at the SYNC time t_k (adcs_est_*_know), the magnetometer +
 * sun sensor + gyro MEKF of adcs/mekf.h:
 *   1. propagation from t_k-1 to t_k with the gyro rate measured at t_k-1 (the exponential map
 *      of fsw/num inside the filter), in at most MEKF_PROP_MAX_STEPS steps; a longer gap, or a
 *      gyro silent for longer than know_params_t.gyro_max_age_us, drops the filter (flag NONE:
 *      it restarts from a TRIAD when both vectors are back);
 *   2. the references in ECI: the Sun of the onboard model (adcs/sun.h) and its visible
 *      fraction from the onboard orbit's position (the shadow test), both once a second
 *      (EST_SUN_PERIOD_CYCLES: the Sun moves 0.0007 deg in that time, the shadow boundary
 *      7.6 km); the truncated IGRF at the onboard Earth-fixed position rotated to ECI by the
 *      Earth rotation angle, b_i = R3(theta)^T b_e (adcs/orb.h: precession and nutation since
 *      J2000 are left out, 0.36 deg about the pole in 2026, inside the vector noise below);
 *   3. the measurements in the body frame: the magnetometer sample (calibrated by the node,
 *      taken when the application's plausibility check passed it) and the sun vector of the
 *      photodiodes' least squares (adcs/drv_css.h), used only while the shadow test says lit
 *      (visible fraction above lit_min) and the board sees three or more lit photodiodes, and
 *      only if it can be the Sun's (Earth albedo on the photodiodes can pull the least squares
 *      far toward the Earth): with the filter running, not inside the Earth's disc seen from
 *      the onboard position less EST_SUN_EARTH_MARGIN (a sunlit spacecraft never sees the Sun
 *      there: angle(s_b, nadir_b) > asin(R_E / r)); for a TRIAD, its angle to the field as the
 *      references' (|m_b . s_b - b_i . s_i| <= EST_TRIAD_DOT_TOL, attitude-free);
 *   4. start: with the filter NONE or DIVERGED, a TRIAD (adcs/triad.h; the magnetometer first,
 *      the more accurate vector) of the two vectors when both are there, bias 0, the
 *      MEKF's initial sigmas;
 *   5. otherwise at most one vector a cycle (the Cortex-M3 budget): none in a cycle whose
 *      propagation folded the process noise, the sun on odd cycles when it is usable, the
 *      magnetometer otherwise (sigma sig_mag_urad / sig_sun_urad);
 *   6. the estimate at t_k: q_bi, the rate less the MEKF's bias and its control low-pass
 *      (know_params_t.rate_shift, as adcs/know.h), valid for control while CONVERGED with a
 *      fresh gyro.
 * In eclipse the magnetometer and the gyro carry the filter (adcs/mekf.h).
 *
 * Residual dipole, every cycle after the law (adcs_est_*_rdip), for either knowledge source:
 * the estimator of adcs/rdip.h on the gyro less the knowledge's bias, the magnetometer sample,
 * the dipole this cycle's command realises (m x pulse / cycle while the coils are on: the pulse
 * is pulse_us of every cycle_us, the coil time constant is far shorter than the quiet time),
 * the nadir A(q_bi) (-r_hat_i) and the orbit rate; only in cycles with valid knowledge, a fresh
 * sample and gyro, outside DETUMBLE (the B-dot law's saturated commands would make the torquer's
 * PWM and coil errors larger than the residual) and below rdip w_max. The estimate is solved
 * once per completed window; when valid and rdip_on it is subtracted from the pointing
 * command (adcs/adcs_app.h).
 */
#ifndef ADCS_ADCS_EST_H
#define ADCS_ADCS_EST_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/drv_css.h"
#include "adcs/fsw_core.h"
#include "adcs/know.h"
#include "adcs/mekf.h"
#include "adcs/orb.h"
#include "adcs/rdip.h"
#include "adcs/status.h"
#include "adcs/sun.h"

/* The Sun model and the shadow test run once every this many cycles. */
#define EST_SUN_PERIOD_CYCLES 10u
/* Sun checks (step 3): the margin taken off the Earth's apparent radius (the attitude's and the
 * least squares' errors) [deg], and the largest difference of the two vectors' dot products a
 * TRIAD start accepts (about 6 deg of angle at 90 deg). */
#define EST_SUN_EARTH_MARGIN_DEG 10
#define EST_TRIAD_DOT_TOL_Q30 107374182 /* 0.1 */

/* Where the attitude knowledge comes from (0x2800 src). */
typedef enum {
    ADCS_KNOW_SRC_TRACKER = 0,  /* star tracker + gyro (adcs/know.h) */
    ADCS_KNOW_SRC_MEKF = 1,     /* magnetometer + sun sensors + gyro (adcs/mekf.h) */
} adcs_know_src_t;

/* The vector measurement a knowledge cycle applied. */
typedef enum {
    EST_VEC_NONE = 0,           /* none: propagation only */
    EST_VEC_MAG = 1,            /* the magnetometer's field */
    EST_VEC_SUN = 2,            /* the sun sensors' vector */
    EST_VEC_TRIAD = 3,          /* a TRIAD start from both */
} est_vec_t;

/* Integer tables, one for both builds (dictionary 0x2800-0x2830; validated before use). */
typedef struct {
    uint8_t src;                /* adcs_know_src_t */
    bool rdip_on;               /* subtract the valid residual-dipole estimate */
    uint32_t sig_mag_urad;      /* magnetometer vector noise [urad], 10 .. 10^6 */
    uint32_t sig_sun_urad;      /* sun vector noise [urad], 10 .. 10^6 */
    int32_t lit_min_q30;        /* sun vectors only above this visible fraction [Q1.30] */
    int32_t alb_q30;            /* the albedo prediction's uniform Bond albedo [Q1.30], 0 .. 1
                                   (0: off; est_num.c albedo_correct) */
    int32_t alb_gate_q30;       /* below this cosine of the Sun's zenith angle under the
                                   spacecraft, photodiodes that see the Earth are left out of
                                   the least squares [Q1.30], -1 .. 1 (with alb_q30 > 0) */
    sun_params_t sun;           /* the onboard Sun model's epoch */
    mekf_params_t mekf;         /* the MEKF's noises and gates */
    css_params_t css;           /* the coarse sun sensors' calibration */
    rdip_params_t rdip;         /* its inertia: the pointing law's, body = principal */
    uint32_t cycle_us;          /* the control cycle [us], 10^4 .. 10^7 (the estimator of the
                                   residual dipole takes cycles up to 1 s) */
    uint32_t pulse_us;          /* the pulse a command is held each cycle [us], <= cycle_us */
} adcs_est_params_t;

/* The tables of the 3U preset (sim/scenarios/cubesat-3u.scn): tracker knowledge, no
 * subtraction, 0.5 deg magnetometer and 1.5 deg sun sensor noise, the defaults of mekf,
 * css and rdip, 100 ms cycle with a 65 ms pulse, the Sun model's epoch 2026-03-20. */
extern const adcs_est_params_t adcs_est_params_default;

/* Every table in range (and rdip's window a whole number of cycles). ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t adcs_est_params_validate(const adcs_est_params_t *p);

/* Every counter saturates (adcs/counter.h). */
typedef struct {
    uint32_t cycles;            /* MEKF cycles */
    uint32_t triad;             /* starts from a TRIAD */
    uint32_t triad_failed;      /* TRIADs refused (vectors too close) */
    uint32_t dropped;           /* filter dropped: gyro silent or a gap too long */
    uint32_t mag_updates, sun_updates;  /* vectors applied */
    uint32_t gated;             /* vectors the filter's gate refused */
    uint32_t update_errors;     /* vectors refused for bad input */
    uint32_t prop_errors;       /* propagations refused */
    uint32_t sun_errors;        /* Sun model or shadow test without an answer */
    uint32_t ref_errors;        /* no ECI field reference (IGRF, rotation) */
    uint32_t css_invalid;       /* sun sensor samples without a vector (fewer than 3 lit) */
    uint32_t css_dark;          /* ... with none lit */
    uint32_t sun_rejected;      /* sun vectors that cannot be the Sun's (see sun checks) */
    uint32_t rdip_steps;        /* cycles offered to the residual-dipole estimator as valid */
    uint32_t rdip_solves;       /* solutions (one per window) */
    uint32_t rdip_errors;       /* steps or solutions refused */
    uint32_t rdip_subtracted;   /* commands with the estimate subtracted */
} adcs_est_counters_t;

/* Integer part shared by both builds. */
typedef struct {
    bool have_gyro;             /* a gyro sample was taken */
    uint64_t gyro_t_us;         /* time of the last gyro sample */
    uint64_t t_us;              /* time of the filter's estimate */
    uint32_t sun_cycles;        /* cycles since the Sun model ran */
    bool have_sun;              /* the Sun model has an answer (sun_i, lit) */
    bool lit;                   /* the shadow test's answer */
    bool have_lp;               /* the low-passed rate is started */
    uint8_t vec;                /* est_vec_t of this cycle */
    uint32_t rdip_intervals;    /* intervals at the last solution */
    bool rdip_have;             /* a solution exists */
    bool rdip_valid;            /* ... and it is valid */
    adcs_est_counters_t cnt;    /* counters */
} adcs_est_common_t;

/* The estimator of the float build: MEKF and residual dipole. */
typedef struct {
    adcs_est_common_t c;        /* the integer part */
    mekf_float_t k;             /* the MEKF */
    rdip_float_t rd;            /* the residual-dipole estimator */
    vec3_fl_t gyro_rad_s;       /* last gyro sample */
    vec3_fl_t sun_i;            /* the Sun, ECI, unit */
    quat_fl_t q_bi;             /* the estimate at t_k */
    vec3_fl_t w_bi_b_rad_s;     /* gyro less the MEKF's bias */
    vec3_fl_t w_lp_rad_s;       /* ... low-passed for control */
    vec3_fl_t m_res_Am2;        /* the last residual-dipole solution */
    vec3_fl_t nadir_b;          /* A(q_bi) (-r_hat_i) of this cycle's prior (filter running) */
    bool have_nadir;            /* nadir_b is this cycle's */
    float cos_earth;            /* cos(asin(R_E / r) - margin), once a second */
} adcs_est_float_t;

/* The estimator of the fixed-point build (the fields of adcs_est_float_t). */
typedef struct {
    adcs_est_common_t c;        /* the integer part */
    mekf_fixed_t k;             /* the MEKF */
    rdip_fixed_t rd;            /* the residual-dipole estimator */
    vec3_fx_t gyro_rad_s;       /* [Q3.28] */
    vec3_fx_t sun_i;            /* [Q1.30] */
    quat_fx_t q_bi;             /* [Q1.30] */
    vec3_fx_t w_bi_b_rad_s;     /* [Q3.28] */
    vec3_fx_t w_lp_rad_s;       /* [Q3.28] */
    vec3_fx_t m_res_Am2;        /* [Q7.24] */
    vec3_fx_t nadir_b;          /* [Q1.30] */
    bool have_nadir;            /* nadir_b is this cycle's */
    int32_t cos_earth;          /* [Q1.30] */
} adcs_est_fixed_t;

/* Filter NONE, residual-dipole estimator empty. */
void adcs_est_float_init(adcs_est_float_t *e);
void adcs_est_fixed_init(adcs_est_fixed_t *e);
/* The residual-dipole estimator alone emptied (its tables changed). */
void adcs_est_float_rdip_reset(adcs_est_float_t *e);
void adcs_est_fixed_rdip_reset(adcs_est_fixed_t *e);

/*
 * One knowledge cycle (steps 1-6 above) at in->t_us. mag_ok: the sample passed the
 * application's checks this cycle; b_e_nT: the flight IGRF at the onboard position, Earth
 * frame [nT; Q19.12 in fixed], NULL when the model gave none; os: the onboard orbit at t.
 * ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM.
 */
adcs_status_t adcs_est_float_know(adcs_est_float_t *e, const adcs_est_params_t *p,
                                  const know_params_t *kp, const fsw_law_in_t *in, bool mag_ok,
                                  const orb_float_state_t *os, const vec3_fl_t *b_e_nT);
adcs_status_t adcs_est_fixed_know(adcs_est_fixed_t *e, const adcs_est_params_t *p,
                                  const know_params_t *kp, const fsw_law_in_t *in, bool mag_ok,
                                  const orb_fixed_state_t *os, const vec3_fx_t *b_e_nT);

/* Valid for control (CONVERGED with a fresh gyro). */
bool adcs_est_float_valid(const adcs_est_float_t *e, const know_params_t *kp, uint64_t t_us);
bool adcs_est_fixed_valid(const adcs_est_fixed_t *e, const know_params_t *kp, uint64_t t_us);

/*
 * One residual-dipole cycle after the law: use says the cycle may be used (valid knowledge,
 * not DETUMBLE; the sample and gyro are checked here); q_bi, w_b: the knowledge's attitude and
 * gyro less bias [rad/s; Q1.30, Q3.28] (the nadir is the knowledge cycle's when the MEKF gave
 * one this cycle, else formed from q_bi); m_uAm2: the command the cycle sends, on: the coils
 * enabled. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM.
 */
adcs_status_t adcs_est_float_rdip(adcs_est_float_t *e, const adcs_est_params_t *p,
                                  const fsw_law_in_t *in, bool use, bool mag_ok,
                                  const quat_fl_t *q_bi, const vec3_fl_t *w_b,
                                  const orb_float_state_t *os, const int32_t m_uAm2[3], bool on);
adcs_status_t adcs_est_fixed_rdip(adcs_est_fixed_t *e, const adcs_est_params_t *p,
                                  const fsw_law_in_t *in, bool use, bool mag_ok,
                                  const quat_fx_t *q_bi, const vec3_fx_t *w_b,
                                  const orb_fixed_state_t *os, const int32_t m_uAm2[3], bool on);

/* The dipole to subtract from a pulse's command [uA m^2]: the valid solution times
 * cycle / pulse (the residual acts all cycle, the coils only during the pulse) when rdip_on,
 * else false. */
bool adcs_est_float_m_res(const adcs_est_float_t *e, const adcs_est_params_t *p, int32_t m_uAm2[3]);
bool adcs_est_fixed_m_res(const adcs_est_fixed_t *e, const adcs_est_params_t *p, int32_t m_uAm2[3]);

/* What OBC_EST carries (adcs/fsw_core.h); src from p. */
void adcs_est_float_tlm(const adcs_est_float_t *e, const adcs_est_params_t *p, fsw_est_tlm_t *t);
void adcs_est_fixed_tlm(const adcs_est_fixed_t *e, const adcs_est_params_t *p, fsw_est_tlm_t *t);

/* The MEKF flag as the attitude telemetry's know_flag_t: CONVERGED is FIX in a cycle with a
 * vector, else PROPAGATED; CONVERGING and DIVERGED are UNCERTAIN; NONE is NONE. */
know_flag_t adcs_est_know_flag(mekf_flag_t f, uint8_t vec);

#endif /* ADCS_ADCS_EST_H */
