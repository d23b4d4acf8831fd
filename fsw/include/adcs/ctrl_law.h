/*
 * The B-dot law as the flight core's control-law hook (adcs/fsw_core.h fsw_law_fn), float and
 * fixed point with one shape: what arrives over the bus in, a coil command out.
 *
 * Per cycle: in DETUMBLE, a fresh magnetometer sample not flagged COILS_ACTIVE goes through
 * bdot_*_step with the cycle's SYNC time as its sample time (the board samples a fixed offset
 * after SYNC, so the differences are exact); the dipole [A m^2] becomes the command in uA m^2,
 * enabled. A missing or flagged sample, the first sample after a restart, or a field below
 * b_min gives coils off for the cycle (enable = false, ADCS_OK: nothing wrong with the law) and
 * is counted. A magnetometer that repeats the same three counts for CTRL_LAW_STUCK_CYCLES
 * consecutive cycles is taken as stuck (with its 2 nT counts and ~14 nT noise a repeat of all
 * three is a few-in-10^4 event per cycle, ten in a row never): coils off and counted until the
 * sample changes, and the derivative restarts then. Any other mode: coils off. The sensor frame is taken as the body frame (nominal
 * alignment; a calibrated C_sb would be applied here).
 *
 * This is the detumbling half of the flight application; the whole application (mode manager,
 * knowledge, onboard orbit, this law in DETUMBLE and the pointing law) is adcs/adcs_app.h,
 * which calls ctrl_law_* in DETUMBLE. Used alone (adcs-sil --law bdot), the core owns the mode.
 * Both builds are one source (fsw/ctrl/law_num.c, adcs/num.h).
 */
#ifndef ADCS_CTRL_LAW_H
#define ADCS_CTRL_LAW_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/bdot.h"
#include "adcs/fsw_core.h"
#include "adcs/status.h"

/* A magnetometer whose last this many samples are all equal is taken as stuck. */
#define CTRL_LAW_STUCK_CYCLES 10u

/* Every counter saturates (adcs/counter.h). */
typedef struct {
    uint32_t commanded;     /* cycles with the coils driven */
    uint32_t stuck;         /* DETUMBLE cycles with the magnetometer taken as stuck */
    uint32_t no_sample;     /* DETUMBLE cycles without a usable sample (missing or flagged) */
    uint32_t flagged;       /* ... of which flagged COILS_ACTIVE */
    uint32_t no_derivative; /* first sample after a restart or a gap (ADCS_E_STALE) */
    uint32_t weak_field;    /* |B| below b_min (ADCS_E_RANGE) */
    uint32_t other_mode;    /* cycles in a mode other than DETUMBLE */
    uint32_t saturated;     /* commands clipped to the coil limits (ADCS_E_SATURATED) */
    uint32_t field_clipped; /* samples outside the fixed-point field format */
    uint32_t step_errors;   /* B-dot steps refused (ADCS_E_NAN...): coils off, error returned */
} ctrl_law_counters_t;

/* Stuck-sensor watch shared by both builds (integer counts). */
typedef struct {
    int32_t last_nT[3];     /* the last sample [nT] */
    uint32_t repeats;       /* consecutive samples equal to the one before */
    bool have;              /* last_nT holds a sample */
} ctrl_law_stuck_t;

/* The B-dot law as the flight core's law (fsw_law_fn ctrl_law_float), float. */
typedef struct {
    bdot_float_params_t p;  /* the law's parameters */
    bdot_float_state_t s;   /* the law's state */
    ctrl_law_stuck_t stuck; /* the stuck-magnetometer watch */
    ctrl_law_counters_t cnt; /* counters */
} ctrl_law_float_t;

/* The B-dot law as the flight core's law (fsw_law_fn ctrl_law_fixed), fixed point. */
typedef struct {
    bdot_fixed_params_t p;  /* the law's parameters */
    bdot_fixed_state_t s;   /* the law's state */
    ctrl_law_stuck_t stuck; /* the stuck-magnetometer watch */
    ctrl_law_counters_t cnt; /* counters */
} ctrl_law_fixed_t;

/* Feeds one sample [nT counts] to the watch; returns whether the sensor is taken as stuck. */
bool ctrl_law_stuck_update(ctrl_law_stuck_t *w, const int32_t b_nT[3]);

/* Validates p and clears the state. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t ctrl_law_float_init(ctrl_law_float_t *l, const bdot_float_params_t *p);
adcs_status_t ctrl_law_fixed_init(ctrl_law_fixed_t *l, const bdot_fixed_params_t *p);

/* fsw_law_fn: ctx is a ctrl_law_float_t / ctrl_law_fixed_t. ADCS_OK, or ADCS_E_NULL, or the
 * B-dot step's ADCS_E_NAN. */
adcs_status_t ctrl_law_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out);
adcs_status_t ctrl_law_fixed(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out);

#endif /* ADCS_CTRL_LAW_H */
