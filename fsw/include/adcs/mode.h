/*
 * Mode manager: SAFE (coils off) -> DETUMBLE (B-dot) -> POINTING (energy-based law).
 *
 * Integer only (it is logic, not arithmetic): one implementation serves the float and the
 * fixed image. It is a pure state machine stepped once per control cycle with what that cycle
 * brought: whether a fresh magnetometer sample (coils off, not flagged) and fresh attitude data
 * arrived, the rate indicator, and a ground command.
 *
 * Rate indicator (params.rate_src): MODE_RATE_SRC_GYRO |W_pi| [urad/s] from the attitude board,
 * or MODE_RATE_SRC_BDOT |dB/dt| [nT/s] from the B-dot filter (bdot_*_dbdt_norm_nT_s; note that
 * at rest in LVLH the field still turns at ~2 w_o in the body, ~100 nT/s in LEO). It is low-pass
 * filtered here, y += (x - y) / 2^filter_shift, updated only in cycles where its source is fresh.
 *
 * Transitions, evaluated in this order each cycle (at most one per cycle):
 *  1. Ground command: CMD_SAFE -> SAFE and hold; CMD_DETUMBLE -> DETUMBLE and hold if the
 *     magnetometer is fresh this cycle, else rejected; CMD_POINTING -> POINTING and hold if both
 *     magnetometer and attitude are fresh, else rejected; CMD_AUTO releases the hold. Held
 *     modes take no automatic transitions (2 and 3 still apply).
 *  2. Fallback, magnetometer: not SAFE and mag_loss_cycles consecutive cycles without a fresh
 *     sample -> SAFE, within exactly mag_loss_cycles cycles of the last good sample.
 *  3. Fallback, attitude: POINTING and att_loss_cycles consecutive cycles without attitude ->
 *     DETUMBLE. A fallback releases the hold, so recovery below is automatic.
 *  4. Automatic (not held):
 *     SAFE -> DETUMBLE after at least safe_min_cycles in SAFE and mag_ok_cycles consecutive fresh
 *       samples (recovery when the magnetometer returns);
 *     DETUMBLE -> POINTING when the filtered indicator has been below rate_enter for
 *       enter_dwell_cycles consecutive cycles and attitude has been fresh for att_ok_cycles;
 *     POINTING -> DETUMBLE when it has been above rate_exit (> rate_enter: hysteresis) for
 *       exit_dwell_cycles consecutive cycles.
 * Every transition is counted in transitions[from][to]; commands accepted/rejected and
 * fallbacks are counted too.
 */
#ifndef ADCS_MODE_H
#define ADCS_MODE_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/status.h"

/* The flight modes (telemetry's mode field). */
typedef enum {
    ADCS_MODE_SAFE = 0,
    ADCS_MODE_DETUMBLE = 1,
    ADCS_MODE_POINTING = 2,
} adcs_mode_t;
#define ADCS_MODE_COUNT 3 /* how many modes */

/* Ground commands (transition 1 above). */
typedef enum {
    MODE_CMD_NONE = 0,
    MODE_CMD_SAFE = 1,
    MODE_CMD_DETUMBLE = 2,
    MODE_CMD_POINTING = 3,
    MODE_CMD_AUTO = 4,
} mode_cmd_t;

/* The rate indicator's source (params.rate_src). */
typedef enum {
    MODE_RATE_SRC_GYRO = 0,
    MODE_RATE_SRC_BDOT = 1,
} mode_rate_src_t;

/* The mode manager's parameters (objects of the dictionary), with their ranges. */
typedef struct {
    mode_rate_src_t rate_src;    /* the rate indicator's source */
    uint32_t filter_shift;       /* indicator low-pass 1/2^shift per cycle, 0 .. 10 */
    uint32_t rate_enter;         /* [urad/s or nT/s], 1 .. 10^7 */
    uint32_t rate_exit;          /* [same], rate_enter < rate_exit <= 10^8 */
    uint32_t enter_dwell_cycles; /* 1 .. 10^6 */
    uint32_t exit_dwell_cycles;  /* 1 .. 10^6 */
    uint32_t safe_min_cycles;    /* 0 .. 10^6 */
    uint32_t mag_ok_cycles;      /* 1 .. 10^4 */
    uint32_t mag_loss_cycles;    /* 1 .. 10^4 */
    uint32_t att_ok_cycles;      /* 1 .. 10^4 */
    uint32_t att_loss_cycles;    /* 1 .. 10^4 */
} mode_params_t;

/* What one control cycle brought. */
typedef struct {
    bool mag_fresh;        /* a new, unflagged magnetometer sample this cycle */
    bool att_fresh;        /* a new, valid attitude (quaternion and rate) this cycle */
    uint32_t rate_urad_s;  /* |W_pi| [urad/s], read when att_fresh */
    uint32_t dbdt_nT_s;    /* |dB/dt| [nT/s], read when mag_fresh */
    mode_cmd_t cmd;        /* ground command, MODE_CMD_NONE most cycles */
} mode_input_t;

/* The mode manager's state and counters. */
typedef struct {
    adcs_mode_t mode;           /* the current mode */
    bool hold;                  /* set by a ground command, cleared by CMD_AUTO or a fallback */
    bool ind_valid;             /* the filtered indicator has been seeded */
    uint64_t ind_q8;            /* filtered indicator [units of rate_src, Q8 FX_MODE_IND_FRAC] */
    uint32_t cycles_in_mode;    /* saturating */
    uint32_t below_run;         /* consecutive cycles below rate_enter */
    uint32_t above_run;         /* consecutive cycles above rate_exit */
    uint32_t mag_ok_run, mag_miss_run, att_ok_run, att_miss_run;
    uint32_t transitions[ADCS_MODE_COUNT][ADCS_MODE_COUNT]; /* [from][to], counted */
    uint32_t cmd_accepted, cmd_rejected;
    uint32_t fallbacks;         /* fallbacks taken (transitions 2 and 3) */
} mode_state_t;

/* Range-checks every field. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t mode_params_validate(const mode_params_t *p);
/* Starts in SAFE, not held, all counters zero. */
void mode_init(mode_state_t *s);
/*
 * One control cycle. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM (params invalid: nothing
 * changes), or ADCS_E_STATE when a command was rejected (the cycle is still evaluated).
 */
adcs_status_t mode_step(mode_state_t *s, const mode_params_t *p, const mode_input_t *in);
/* The filtered indicator, rounded [units of rate_src]; 0 before it is seeded. */
uint32_t mode_indicator(const mode_state_t *s);
/* Whether the mode drives the coils (every mode but SAFE). */
bool mode_coils_allowed(adcs_mode_t m);

#endif /* ADCS_MODE_H */
