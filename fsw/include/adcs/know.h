/*
 * Attitude knowledge from the attitude sensor board (adcs/drv.h): the star tracker's quaternion
 * q_bi (2 Hz, with outages) and the gyro's W_bi (every cycle), float (know_float_*) and fixed
 * point (know_fixed_*) with one API shape. Sensor frames are the body frame (the emulated
 * board's nominal alignment; a calibrated C_sb would be applied at the conversion).
 *
 * Each control cycle at the SYNC time t (know_*_update):
 *   1. the estimate is propagated from its time to t with the last gyro rate by the exponential
 *      map of fsw/num (fl_att_prop_exp / fx_att_prop_exp, kinematics eq. 4.27), in steps of at
 *      most 1 s, at most KNOW_PROP_MAX_STEPS of them (a longer gap drops the estimate);
 *   2. a fresh gyro sample replaces the rate (used from this cycle on);
 *   3. a fresh star-tracker fix replaces the quaternion (the board samples it a fraction of a
 *      millisecond after SYNC; |W| x 1 ms is below its noise for every rate it tracks at).
 * Gyro bias: at every fix after a propagated one, the innovation q_bb^ = q_fix q_est^-1
 * (quat_comp, eq. 3.33; body frame) is 2 vec(q_bb^) = (W - W^) T over the T since the last fix,
 * and W - W^ = b^ - b, so the estimate moves b^ -= (2 vec(q_bb^) / T) / 2^bias_shift (a
 * first-order complementary filter, time constant 2^bias_shift fixes). Innovations (largest
 * component of 2 vec(q_bb^)) above gate_urad are not used for the bias; a fix whose innovation
 * is above gate_urad and above 3 x the current uncertainty is rejected altogether (a bad fix:
 * the ICD drops the scalar part, which is poorly defined when q0 ~ 0, worth up to ~1 deg),
 * while one after a long bridge, whose uncertainty covers it, is taken. The rate used
 * everywhere is the gyro's less b^. For control, w_lp is that rate low-passed,
 * w_lp += (w - w_lp) / 2^rate_shift per gyro sample (rate_shift 0: no filter): the gyro's
 * angle random walk (0.15 deg/sqrt(h) is 1.4e-4 rad/s per 10 Hz sample) is ten times the W_po
 * the pointing law works on near the equilibrium.
 * Uncertainty (1-sigma bound, integer urad, shared by both builds): st_sigma_urad at a fix,
 * growing by gyro_bias_urad_s for every second propagated since (the gyro's bias, not estimated
 * on board, dominates its angle random walk after a few seconds).
 * Flag: KNOW_FIX (a fix this cycle), KNOW_PROPAGATED (bridged by the gyro, uncertainty at most
 * unc_max_urad, gyro sample not older than gyro_max_age_us), KNOW_UNCERTAIN (bridged too long,
 * or the gyro is gone), KNOW_NONE (never had a fix, or dropped). Valid for control: FIX or
 * PROPAGATED.
 */
#ifndef ADCS_KNOW_H
#define ADCS_KNOW_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/drv.h"
#include "adcs/quat.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

#define KNOW_PROP_MAX_STEPS 10u /* longest propagation: this many 1 s steps (a longer gap drops the estimate) */

/* The knowledge's flag (the file's description, "Flag"). */
typedef enum {
    KNOW_NONE = 0,              /* no estimate */
    KNOW_FIX = 1,               /* a star-tracker fix this cycle */
    KNOW_PROPAGATED = 2,        /* bridged by the gyro within the limits */
    KNOW_UNCERTAIN = 3,         /* bridged too long, or the gyro is gone */
} know_flag_t;

/* The knowledge's parameters (integer, one table for both builds; dictionary 0x2400). */
typedef struct {
    uint32_t st_sigma_urad;     /* star-tracker 1 sigma per axis [urad], 1 .. 10^5 */
    uint32_t gyro_bias_urad_s;  /* uncertainty growth [urad per s of propagation], 0 .. 10^5 */
    uint32_t unc_max_urad;      /* above: KNOW_UNCERTAIN [urad], st_sigma .. 10^6 */
    uint32_t gyro_max_age_us;   /* older gyro sample: KNOW_UNCERTAIN [us], 10^4 .. 10^7 */
    uint32_t bias_shift;        /* bias filter gain 2^-shift per fix, 1 .. 16 */
    uint32_t gate_urad;         /* innovations above are not used for the bias, 1 .. 10^6 */
    uint32_t rate_shift;        /* control-rate low-pass 2^-shift per sample, 0 .. 8 */
} know_params_t;

/* Defaults for the emulated board: 20 urad star tracker, 2e-4 rad/s bias bound, 35 mrad
 * (2 deg) limit, so that an outage is bridged for 175 s; gyro older than 0.5 s: uncertain;
 * bias gain 1/32 per fix (16 s at 2 Hz), gate 300 urad (15 sigma of a fix); control rate
 * low-pass 1/16 per sample (1.6 s at 10 Hz). */
extern const know_params_t know_params_default;

/* The knowledge's counters (saturating). */
typedef struct {
    uint32_t fixes;             /* fixes taken */
    uint32_t propagated;        /* cycles bridged by the gyro */
    uint32_t uncertain;         /* cycles flagged KNOW_UNCERTAIN */
    uint32_t dropped;           /* estimates dropped (gap above KNOW_PROP_MAX_STEPS s) */
    uint32_t prop_errors;       /* propagation steps refused by fsw/num */
    uint32_t bias_updates;      /* fixes used for the bias */
    uint32_t gated;             /* fixes whose innovation was above the gate */
    uint32_t rejected_fixes;    /* ... and above 3 x the uncertainty: not taken */
    uint32_t math_errors;       /* innovations not formed (fix taken, bias kept) or clipped */
} know_counters_t;

/* Integer part shared by both builds (know.c); the update itself is one source for both
 * (know_num.c, adcs/num.h). Every counter saturates (adcs/counter.h). */
typedef struct {
    bool have_q, have_w;        /* an attitude estimate exists; a gyro rate exists */
    uint64_t t_us;              /* time of the estimate */
    uint64_t fix_t_us;          /* time of the last fix */
    uint64_t gyro_t_us;         /* time of the last gyro sample */
    bool prop_since_fix;        /* the estimate was propagated since the last fix */
    bool have_lp;               /* the control-rate filter is seeded */
    uint32_t unc_urad;          /* the uncertainty at t_us [urad] */
    know_flag_t flag;           /* the flag at t_us */
    know_counters_t cnt;        /* counters */
    uint32_t innov_urad;        /* angle of the last innovation formed [urad] (fault management) */
    uint32_t innovations;       /* innovations formed (saturating) */
    bool fix_monitor;           /* fixes only monitored (innovation formed, never taken): fault
                                   management excluded the tracker (adcs/fdir.h) */
} know_common_t;

/* Range-check every field of p (the ranges above). ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t know_params_validate(const know_params_t *p);
/* The uncertainty at t [urad] (UINT32_MAX without an estimate), no side effect. */
uint32_t know_common_unc(const know_common_t *c, const know_params_t *p, uint64_t t_us);
/* The uncertainty and the flag at t after the update (step 4 of both builds), counted. */
void know_common_flag(know_common_t *c, const know_params_t *p, uint64_t t_us, bool fix_now);
/* |W| [urad/s] of a gyro sample (rate indicator of the mode manager). */
uint32_t know_gyro_norm_urad_s(const drv_gyro_sample_t *g);

/* The knowledge, float. */
typedef struct {
    know_common_t c;            /* times, flag, uncertainty, counters */
    quat_fl_t q_bi;             /* the estimate: ECI -> body */
    vec3_fl_t w_bi_b_rad_s;     /* gyro less bias */
    vec3_fl_t gyro_rad_s;       /* last gyro sample */
    vec3_fl_t bias_rad_s;       /* estimated gyro bias */
    vec3_fl_t w_lp_rad_s;       /* w_bi_b low-passed, for control */
} know_float_t;

/* The knowledge, fixed point. */
typedef struct {
    know_common_t c;            /* times, flag, uncertainty, counters */
    quat_fx_t q_bi;             /* the estimate: ECI -> body [Q1.30] */
    vec3_fx_t w_bi_b_rad_s;     /* gyro less bias [Q3.28] */
    vec3_fx_t gyro_rad_s;       /* last gyro sample [Q3.28] */
    vec3_fx_t bias_rad_s;       /* estimated gyro bias [Q3.28] */
    vec3_fx_t w_lp_rad_s;       /* w_bi_b low-passed, for control [Q3.28] */
} know_fixed_t;

/* Clear k: no estimate (KNOW_NONE), counters zero. */
void know_float_init(know_float_t *k);
void know_fixed_init(know_fixed_t *k);
/* One cycle at t_us (non-decreasing); gyro, quat: this cycle's fresh samples or NULL.
 * ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t know_float_update(know_float_t *k, const know_params_t *p, uint64_t t_us,
                                const drv_gyro_sample_t *gyro, const drv_quat_sample_t *quat);
adcs_status_t know_fixed_update(know_fixed_t *k, const know_params_t *p, uint64_t t_us,
                                const drv_gyro_sample_t *gyro, const drv_quat_sample_t *quat);
/* Is knowledge with flag f valid for control (FIX or PROPAGATED)? */
static inline bool know_valid(know_flag_t f)
{
    return f == KNOW_FIX || f == KNOW_PROPAGATED;
}

#endif /* ADCS_KNOW_H */
