/*
 * The flight software's core as a pure step function (ARCHITECTURE.md): frames and time in, frames
 * out. No I/O, no clock, no heap: whoever runs it (the software-in-the-loop runner, the Linux
 * flight node, the microcontroller's main loop) passes the frames received since the last
 * call and the current time, sends the frames it returns, and calls it again at the latest at
 * fsw_core_next_wake_us().
 *
 * One control cycle (ARCHITECTURE.md "Time in a session"), period cycle_us, time-triggered:
 *   t_k                SYNC (counter 1..240), every board answers it;
 *   t_k .. t_k + deadline_us
 *                      measurements collected and validated by the drivers (adcs/drv.h);
 *   t_k + deadline_us  the command phase: the control law runs on what came and MTQ_CMD (a
 *                      pulse of duration_ms, ending quiet_us before the next SYNC), OBC_EST (the
 *                      law's estimator telemetry, fsw_est_tlm_t) and OBC_TLM go out; what never
 *                      came is counted missed, what comes later is stale;
 *   every heartbeat_cycles cycles, at SYNC: the OBC heartbeat.
 * The command goes out at a fixed phase of the cycle, never "as soon as everything is in": the
 * actuation delay is the same every cycle whatever the bus did, and a lock-step harness knows,
 * from the bus alone, at which instants the flight software acts (a time frame at t_k opens
 * the cycle, one at t_k + deadline_us closes it; ARCHITECTURE.md "Time in a
 * session").
 * The control law is a function pointer (the controllers of fsw/ plug in there); without one
 * the coils stay off. SAFE mode always switches the coils off.
 */
#ifndef ADCS_FSW_CORE_H
#define ADCS_FSW_CORE_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/drv.h"
#include "adcs/drv_css.h"
#include "adcs/status.h"

/* The flight modes (OBC_TLM_MODE). */
typedef enum {
    FSW_MODE_SAFE = 0,          /* coils off */
    FSW_MODE_DETUMBLE = 1,      /* rate damping (B-dot) */
    FSW_MODE_POINTING = 2,      /* the pointing law */
    FSW_MODE_SCRIPTED = 3,      /* the ICD's fourth mode: a law that sets no mode of its own; as a
                                   command to the ADCS application, AUTO (release the hold) */
} fsw_mode_t;

/* What the control law sees: only what arrived over the bus this cycle. */
typedef struct {
    uint64_t t_us;                  /* time of this cycle's SYNC */
    uint32_t cycle;                 /* cycles since start (first SYNC: 0) */
    uint8_t mode;                   /* fsw_mode_t */
    const drv_mag_sample_t *mag;    /* NULL: no usable sample this cycle */
    const drv_gyro_sample_t *gyro;  /* NULL: none this cycle */
    const drv_quat_sample_t *quat;  /* NULL: none this cycle */
    const drv_css_sample_t *css;    /* sun sensor board (node 5), NULL: none this cycle */
    const drv_mtq_tlm_t *mtq;       /* last accepted torquer telemetry, NULL before any */
    uint8_t mode_cmd;               /* law_owns_mode: the ground's mode command accepted since
                                       the last call (OBC_MODE_CMD_MODE 0..3), else
                                       FSW_MODE_CMD_NONE */
} fsw_law_in_t;

#define FSW_MODE_CMD_NONE 0xFFu /* fsw_law_in_t.mode_cmd: no mode command this cycle */

/* The law's estimator state, sent as OBC_EST every cycle (all zero: no estimator). */
typedef struct {
    int32_t m_res_uAm2[3];  /* residual dipole estimate, body frame [uA m^2] (the frame
                               carries 10 uA m^2, saturating at +-0.32767 A m^2) */
    uint8_t filter;         /* mekf_flag_t of the MEKF (adcs/mekf.h), 0 without one */
    uint8_t rdip;           /* 0 no estimate, 1 estimating, 2 valid, 3 valid and subtracted */
    uint8_t src;            /* knowledge source: 0 star tracker, 1 MEKF */
    bool lit;               /* the onboard shadow test finds the spacecraft sunlit */
    uint8_t vec;            /* vector the filter took: 0 none, 1 magnetometer, 2 sun, 3 TRIAD */
    uint32_t nis_q16;       /* the MEKF's NIS watch [Q16] */
} fsw_est_tlm_t;

/** A fault-management event, sent as OBC_FDIR in the cycle it is given (kind 0: none). */
typedef struct {
    uint8_t kind;           /**< 1 DETECT, 2 ISOLATE, 3 RECOVER (adcs/fdir.h), 0 none */
    uint8_t unit;           /**< fdir_unit_t */
    uint8_t test;           /**< fdir_test_t */
    uint8_t axis;           /**< 0..2, 3 none */
    uint8_t excluded;       /**< bit per unit excluded after the event */
    uint32_t detections;    /**< counts so far (the frame saturates them) */
    uint32_t isolations;    /**< ... */
    uint32_t recoveries;    /**< ... */
} fsw_fdir_tlm_t;

/* What the control law returns for one cycle: the command and its telemetry. */
typedef struct {
    int32_t m_uAm2[3];      /* dipole per coil [uA m^2] */
    uint32_t duration_ms;   /* pulse length [ms], 0..250 */
    bool enable;            /* false: coils off */
    bool set_mode;          /* law_owns_mode: the law's mode manager picked mode (below) */
    uint8_t mode;           /* fsw_mode_t SAFE, DETUMBLE or POINTING; a change is counted in
                               transitions and takes effect for this cycle's command */
    fsw_est_tlm_t est;      /* OBC_EST of this cycle (zero: no estimator) */
    fsw_fdir_tlm_t fdir;    /* OBC_FDIR of this cycle (kind 0: none sent) */
} fsw_law_out_t;

/* Returns ADCS_OK, or an error (the coils are then switched off and the error counted). */
typedef adcs_status_t (*fsw_law_fn)(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out);

/* The flight core's configuration (fsw_core_config_check says what is accepted). */
typedef struct {
    uint64_t cycle_us;          /* control period [us]; range 0x2010 sub 1 */
    uint64_t deadline_us;       /* command phase after SYNC [us], 1..cycle_us/2 */
    uint32_t duration_ms;       /* pulse length if the law says 0 [ms], 0..250 */
    uint64_t quiet_us;          /* the coils are off this long before the next SYNC, so that
                                   the magnetometer samples their field decayed [us]; any
                                   longer pulse is shortened to keep it; deadline + quiet must
                                   stay below the cycle */
    uint64_t board_timeout_us;  /* a board without heartbeat for this long is lost [us] */
    uint32_t heartbeat_cycles;  /* OBC heartbeat every N cycles, 1..1000 */
    uint8_t initial_mode;       /* fsw_mode_t */
    bool need_gyro;             /* a cycle without a gyro sample counts the gyro missed */
    bool law_owns_mode;         /* the law runs in every mode (SAFE included: its mode manager
                                   must see the data return), takes the ground's mode commands
                                   (fsw_law_in_t.mode_cmd) and sets the mode
                                   (fsw_law_out_t.set_mode); SAFE still forces the coils off */
    fsw_law_fn law;             /* NULL: coils off */
    void *law_ctx;              /* law's ctx */
} fsw_core_config_t;

/* The default configuration of the ICD: 100 ms cycle, command 20 ms after SYNC, 65 ms pulse
 * ending 15 ms before the next SYNC (7 coil time constants of the torquer board), 3 s board
 * timeout, 1 Hz
 * heartbeat, SAFE, no law. */
void fsw_core_config_default(fsw_core_config_t *cfg);
/* Returns ADCS_OK or ADCS_E_PARAM (a field outside its range), ADCS_E_NULL. */
adcs_status_t fsw_core_config_check(const fsw_core_config_t *cfg);

/* The flight core: the cycle's schedule, the boards' drivers and the law's hook. */
typedef struct {
    fsw_core_config_t cfg;      /* as checked by fsw_core_init */
    drv_mag_t mag;              /* magnetometer board */
    drv_mtq_t mtq;              /* magnetorquer board */
    drv_asb_t asb;              /* attitude sensor board */
    drv_css_t css;              /* sun sensor board: a missed sample is counted only while the
                                   board is alive (a fitted board that stops answering) */
    drv_mode_cmd_t mode_cmd;    /* the ground's mode command */
    drv_counters_t other;       /* frames of no known sender (unknown IDs, our own IDs) */
    uint32_t ignored;           /* harness time frames (the clock port's, not the core's) */
    uint8_t mode;               /* fsw_mode_t of the current cycle */
    uint32_t transitions;       /* mode changes */
    uint32_t law_errors;        /* law calls that returned an error (coils off) */
    uint32_t cmd_saturated;     /* commands clipped to the ICD's dipole range */
    uint32_t cycles;            /* cycles started */
    uint8_t sync_counter;       /* counter of the current cycle's SYNC */
    uint64_t sync_t_us;         /* time of the current cycle's SYNC [us] */
    uint64_t next_sync_us;      /* time of the next SYNC [us] */
    bool started;               /* the first SYNC went out */
    bool window_open;           /* this cycle's command not sent yet */
    bool cmd_sent_last;         /* a command went out in the previous cycle */
    uint8_t tlm_counter;        /* rolling counter of the next OBC_TLM, 0..15 */
    uint8_t est_counter;        /* rolling counter of the next OBC_EST, 0..15 */
    uint8_t fdir_counter;       /**< OBC_FDIR's rolling counter */
    uint64_t quat_t_us;         /* time of the last accepted star-tracker quaternion */
    bool have_quat;             /* a quaternion was accepted */
    uint8_t pending_cmd;        /* law_owns_mode: mode command for the next law call */
} fsw_core_t;

/* Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. The first SYNC goes out at the first step. */
adcs_status_t fsw_core_init(fsw_core_t *c, const fsw_core_config_t *cfg);

/*
 * One step at time now_us (non-decreasing from call to call): takes n_in frames received since
 * the last step (in their order), returns up to cap frames to send in out[0..*n_out-1], each
 * stamped t_us = now_us (OBC_EST: + FSW_CORE_EST_DELAY_US, OBC_TLM: + FSW_CORE_TLM_DELAY_US). Bad frames are rejected and counted;
 * they never stop the step.
 * Returns ADCS_OK; ADCS_E_NULL; ADCS_E_FULL (cap below FSW_CORE_MIN_OUT: frames that did not
 * fit were dropped); ADCS_E_RANGE (now_us earlier than the current cycle's SYNC: nothing done).
 */
adcs_status_t fsw_core_step(fsw_core_t *c, uint64_t now_us, const adcs_can_frame_t *in,
                            uint32_t n_in, adcs_can_frame_t *out, uint32_t cap, uint32_t *n_out);

/* The frames the step at t_us would send if it found only board frames to take (a lock-step
 * time grant, adcs/fsw_node.h): true, and those frames in out[0..*n_out-1] (cap >= 2), only
 * when t_us is the next cycle start and the current cycle's command phase is behind it, so
 * that the step at t_us does nothing but start the cycle: its heartbeat (every
 * heartbeat_cycles) and SYNC, which depend on the cycle count and the SYNC counter alone (what
 * a board sends changes neither). Changes nothing. */
bool fsw_core_start_preview(const fsw_core_t *c, uint64_t t_us, adcs_can_frame_t *out,
                            uint32_t cap, uint32_t *n_out);

/* The next time the core has something to do if no frame arrives: the next SYNC, or the
 * current cycle's deadline. */
uint64_t fsw_core_next_wake_us(const fsw_core_t *c);

/* Counters the telemetry frame reports: frames rejected by every driver (saturating sum). */
uint32_t fsw_core_rejected(const fsw_core_t *c);
/* Measurements missed by the boards' drivers (saturating sum). */
uint32_t fsw_core_missed(const fsw_core_t *c);
/* Stale measurements rejected by the boards' drivers (saturating sum). */
uint32_t fsw_core_stale(const fsw_core_t *c);

/* The smallest output buffer fsw_core_step needs [frames]. */
#define FSW_CORE_MIN_OUT 5u
/* OBC_TLM is stamped this long after the command it follows [us]. */
#define FSW_CORE_TLM_DELAY_US 200u
/* OBC_EST, between the command and OBC_TLM [us]. */
#define FSW_CORE_EST_DELAY_US 100u
/* OBC_FDIR (an event), after OBC_EST and before OBC_TLM [us]. */
#define FSW_CORE_FDIR_DELAY_US 150u

#endif /* ADCS_FSW_CORE_H */
