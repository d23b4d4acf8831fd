/*
 * The ADCS application: what the flight core runs through its law hook (adcs/fsw_core.h,
 * fsw_law_fn with law_owns_mode), float (adcs_app_float) and fixed point (adcs_app_fixed) with
 * one shape. Everything it knows came over the bus this cycle, or with the uplink at start.
 *
 * Each control cycle (the core calls it once, when the measurement window closes):
 *   1. onboard orbit at the SYNC time (adcs/orb.h): LVLH q_oi, w_o, the Earth-fixed position;
 *   2. the field B_exp of the truncated IGRF at the flight degree (adcs/igrf.h,
 *      IGRF_TAB_*_FLIGHT) at the onboard position and date, and its magnitude;
 *   3. the magnetometer sample counts as fresh only if it came this cycle, is not flagged
 *      COILS_ACTIVE or saturated, is not stuck (CTRL_LAW_STUCK_CYCLES identical samples,
 *      adcs/ctrl_law.h) and its magnitude lies within mag_tol_pct of |B_exp| (attitude-free
 *      plausibility check);
 *   4. attitude knowledge from the source the parameters choose (est.src): the star tracker
 *      and gyro (adcs/know.h: fix or gyro propagation, flag), or the magnetometer, sun sensors
 *      and gyro in the MEKF (adcs/adcs_est.h, with B_exp as the field reference);
 *   5. the mode manager (adcs/mode.h) with the fresh sample, attitude fresh = a gyro sample this
 *      cycle and knowledge valid (a filter not CONVERGED counts as a silent attitude board), the
 *      gyro rate indicator |W_bi|, and the ground's mode command (OBC_MODE_CMD_MODE 0 SAFE,
 *      1 DETUMBLE, 2 POINTING, 3 AUTO: release the hold);
 *   6. the law of the mode: SAFE coils off; DETUMBLE the B-dot law (adcs/ctrl_law.h) on the
 *      fresh sample; POINTING the energy-based law (adcs/pointing.h) with W_pi = W_bi (body =
 *      principal frame, q_bp = 1 in every preset; a calibrated q_pb would go here),
 *      q_po = q_pi q_io composed (quat_comp, eq. 3.33) from knowledge and orbit, B = the sample,
 *      (or, with tilt.on, the tilt hold of adcs/pointing.h on the same inputs and the SYNC time),
 *      less the residual-dipole estimate when it is valid and est.rdip_on (m = m_law - m_res,
 *      clipped to the law's limits);
 *   7. the residual-dipole estimator on the cycle (adcs/adcs_est.h) and the estimator
 *      telemetry OBC_EST (fsw_law_out_t.est).
 * The mode goes back to the core (fsw_law_out_t.set_mode), which counts every change in
 * OBC_TLM_TRANSITIONS; the app counts them per pair (mode_state_t.transitions).
 */
#ifndef ADCS_ADCS_APP_H
#define ADCS_ADCS_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_est.h"
#include "adcs/bdot.h"
#include "adcs/ctrl_law.h"
#include "adcs/fdir.h"
#include "adcs/fsw_core.h"
#include "adcs/know.h"
#include "adcs/mode.h"
#include "adcs/orb.h"
#include "adcs/pointing.h"
#include "adcs/status.h"

/* The parameters both number systems share (integer tables). */
typedef struct {
    mode_params_t mode;         /* mode manager: thresholds and hold times */
    know_params_t know;         /* star-tracker knowledge: gating, uncertainty */
    orb_uplink_t uplink;        /* the onboard orbit's uplinked elements */
    uint32_t mag_tol_pct;       /* | |B| - |B_exp| | <= tol |B_exp| / 100, 1 .. 100 */
    adcs_est_params_t est;      /* knowledge source, MEKF, sun sensors, residual dipole */
    fdir_params_t fdir;         /* fault detection, isolation, recovery (all 0: off) */
} adcs_app_common_params_t;

/* Mode table for the ICD's 10 Hz cycle: POINTING below 0.5 deg/s held 60 s, back above
 * 1.5 deg/s held 30 s, SAFE after 1 s without magnetometer (10 cycles), DETUMBLE after 10 s
 * without attitude (100 cycles), SAFE -> DETUMBLE after 2 s in SAFE and 1 s of good samples. */
extern const mode_params_t adcs_app_mode_params_10hz;

/* Every counter saturates (adcs/counter.h); all of them are housekeeping telemetry. */
typedef struct {
    uint32_t cycles;            /* control cycles run */
    uint32_t mag_used;          /* samples fresh for the mode manager */
    uint32_t mag_missing, mag_flagged, mag_stuck, mag_implausible; /* cycles whose magnetometer sample was: absent; flagged by the board (coils on, saturated); stuck (repeated); implausible against |B_exp| */
    uint32_t att_used;          /* cycles with an attitude estimate valid for pointing */
    uint32_t pointing_steps;    /* POINTING cycles with the coils commanded */
    uint32_t pointing_errors;   /* ... refused by the energy law (coils off) */
    uint32_t igrf_errors;       /* cycles without |B_exp| (no plausibility check) */
    uint32_t orb_errors;        /* onboard orbit refused or clipped */
    uint32_t cmd_rejected;      /* ground mode commands the mode manager refused */
    uint32_t know_errors;       /* knowledge updates refused (estimate not updated) */
    uint32_t bdot_errors;       /* DETUMBLE cycles the B-dot law refused (coils off) */
    uint32_t att_errors;        /* q_po = q_pi q_io not formed (no pointing) or clipped */
    uint32_t pointing_saturated; /* POINTING commands clipped to the coil limits */
    uint32_t field_clipped;     /* field samples outside the fixed-point format */
    uint32_t mode_errors;       /* mode manager steps refused */
    uint32_t param_sets;        /* parameter sets taken while running (set_params) */
    uint32_t param_refused;     /* ... refused (nothing changed) */
} adcs_app_counters_t;

/* What one cycle saw and did (telemetry of the run; the float build's figures as float). */
typedef struct {
    uint8_t mode;               /* the mode of this cycle (adcs_mode_t) */
    know_flag_t know;           /* the knowledge's state */
    uint32_t unc_urad;          /* the knowledge's 1-sigma attitude uncertainty [urad] */
    int32_t b_exp_nT;           /* |B_exp| of the onboard field model [nT] */
    int32_t b_meas_nT;          /* |B| of the sample, 0 without one */
    bool mag_ok;                /* the sample was fresh and plausible */
    quat_fx_t q_po;             /* onboard estimate [Q1.30] (both builds) */
    int32_t w_o_q28;            /* the onboard orbit's rate of LVLH relative to ECI [rad/s, Q4.28] */
    fsw_est_tlm_t est;          /* what OBC_EST carries */
} adcs_app_tlm_t;

/* Every parameter of the float build's application. */
typedef struct {
    adcs_app_common_params_t c;     /* the tables both builds share */
    pointing_float_params_t point;  /* the pointing law's gains, inertia and limits */
    bdot_float_params_t bdot;       /* the B-dot law's gain, filter and limits */
    pointing_tilt_params_t tilt; /* tilt.on: the tilt hold instead of the energy law */
} adcs_app_float_params_t;

/* Every parameter of the fixed-point build's application. */
typedef struct {
    adcs_app_common_params_t c;     /* the tables both builds share */
    pointing_fixed_params_t point;  /* the pointing law's gains, inertia and limits */
    bdot_fixed_params_t bdot;       /* the B-dot law's gain, filter and limits */
    pointing_tilt_params_t tilt; /* tilt.on: the tilt hold instead of the energy law */
} adcs_app_fixed_params_t;

/* The application's integer state both builds share. */
typedef struct {
    mode_state_t mode;          /* the mode manager */
    ctrl_law_stuck_t stuck;     /* the stuck-magnetometer watch */
    adcs_app_counters_t cnt;    /* the application's counters */
    adcs_app_tlm_t tlm;         /* what the last cycle saw and did */
    adcs_est_counters_t est_cnt; /* the estimator's counters as of the last cycle */
    fdir_state_t fdir;          /* adcs/fdir.h: what is excluded, the events to send */
    uint64_t fdir_mtq_t_us;     /* the torquer telemetry already judged */
    bool fdir_conv;             /* the MEKF has converged since its start: NIS judged */
} adcs_app_common_t;

/* The float build's application (the law of fsw_core_t: ctx of adcs_app_float). */
typedef struct {
    adcs_app_float_params_t p;  /* the parameters in use */
    adcs_app_common_t c;        /* the shared integer state */
    orb_float_t orb;            /* the onboard orbit */
    know_float_t know;          /* est.src tracker */
    adcs_est_float_t est;       /* est.src MEKF; the residual dipole for either */
    ctrl_law_float_t bdot;      /* the B-dot law and its filter */
    pointing_float_tilt_t tilt; /* the tilt hold's integral */
} adcs_app_float_t;

/* The fixed-point build's application (the law of fsw_core_t: ctx of adcs_app_fixed). */
typedef struct {
    adcs_app_fixed_params_t p;  /* the parameters in use */
    adcs_app_common_t c;        /* the shared integer state */
    orb_fixed_t orb;            /* the onboard orbit */
    know_fixed_t know;          /* est.src tracker */
    adcs_est_fixed_t est;       /* est.src MEKF; the residual dipole for either */
    ctrl_law_fixed_t bdot;      /* the B-dot law and its filter */
    pointing_fixed_tilt_t tilt; /* the tilt hold's integral */
} adcs_app_fixed_t;

/**
 * The cycle's inputs less the units fault management excluded (adcs/fdir.h "Reconfiguration"):
 * magnetometer, gyro and tracker, sun sensors (an excluded tracker's fixes are only monitored,
 * know_common_t.fix_monitor).
 * @param c the application's common part @param in the cycle as the core gave it
 * @return the inputs knowledge, the mode manager and the laws take
 */
fsw_law_in_t adcs_app_fdir_mask(const adcs_app_common_t *c, const fsw_law_in_t *in);

/**
 * Fault management's cycle: the evidence of the raw inputs (samples, |B| against |B_exp|, the
 * torquer telemetry not yet judged) with what knowledge saw (k: the vector's NIS, the fixes),
 * then fdir_step.
 * @param c the application's common part @param p its parameters @param in the raw inputs
 * @param b_exp_nT |B_exp| [nT], 0 without one @param k nis_kind, nis_q16, star_used,
 * star_innov, star_innov_urad filled by the caller, the rest filled here
 */
void adcs_app_common_fdir(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                          const fsw_law_in_t *in, int32_t b_exp_nT, fdir_input_t *k);

/**
 * After the law: the excluded coils commanded 0, the command remembered for the coil test,
 * the oldest queued event into out->fdir.
 * @param c the application's common part @param out the cycle's output @param coils_on the
 * coils are driven this cycle (the core forces them off in SAFE)
 */
void adcs_app_common_fdir_out(adcs_app_common_t *c, fsw_law_out_t *out, bool coils_on);

/* Validates every table (mode, knowledge, uplink, laws) and starts in SAFE.
 * ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t adcs_app_float_init(adcs_app_float_t *a, const adcs_app_float_params_t *p);
adcs_status_t adcs_app_fixed_init(adcs_app_fixed_t *a, const adcs_app_fixed_params_t *p);
/*
 * A new parameter set for the running application (a commit while operational): validated
 * like init, and on ADCS_E_PARAM nothing changes. The mode manager's state, the knowledge and
 * the laws' filters are kept; what the changed tables need is re-initialised: the onboard
 * orbit on a new uplink, the B-dot law's filter on new B-dot tables (its counters kept), the
 * new source's knowledge when the source changes, the residual-dipole estimator on a new
 * window, inertia or its other tables. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM.
 */
adcs_status_t adcs_app_float_set_params(adcs_app_float_t *a, const adcs_app_float_params_t *p);
adcs_status_t adcs_app_fixed_set_params(adcs_app_fixed_t *a, const adcs_app_fixed_params_t *p);
/* fsw_law_fn (ctx: the app). ADCS_OK or ADCS_E_NULL. */
adcs_status_t adcs_app_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out);
adcs_status_t adcs_app_fixed(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out);

/* Shared integer steps (adcs_app.c); the rest is one source for both builds
 * (adcs_app_num.c, adcs/num.h). adcs_app_common_init validates p (as
 * adcs_app_common_params_validate) and clears c, mode SAFE: ADCS_OK, ADCS_E_NULL,
 * ADCS_E_PARAM. */
adcs_status_t adcs_app_common_init(adcs_app_common_t *c, const adcs_app_common_params_t *p);
/* Step 3: plausibility and stuck watch; returns whether the sample is fresh (tlm.mag_ok). */
bool adcs_app_common_mag(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                         const fsw_law_in_t *in, int32_t b_exp_nT);
/* Step 5: the mode manager on the sample of step 3; returns the mode for this cycle. */
adcs_mode_t adcs_app_common_step(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                                 const fsw_law_in_t *in, bool att_valid);
/* Steps 3 and 5 together. */
adcs_mode_t adcs_app_common_mode(adcs_app_common_t *c, const adcs_app_common_params_t *p,
                                 const fsw_law_in_t *in, int32_t b_exp_nT, bool att_valid);
/* The common tables: mode, knowledge, plausibility, estimation (the uplink is the orbit's).
 * ADCS_OK, ADCS_E_PARAM. */
adcs_status_t adcs_app_common_params_validate(const adcs_app_common_params_t *p);
/* Converts the core's mode command to the mode manager's. */
mode_cmd_t adcs_app_mode_cmd(uint8_t fsw_cmd);

#endif /* ADCS_ADCS_APP_H */
