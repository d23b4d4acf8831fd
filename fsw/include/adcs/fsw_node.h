/*
 * The flight node: what the onboard computer (CANopen node 1) runs, as one pure function over
 * frames (no I/O, no clock of its own, no heap). Every port runs it the same way: the Linux
 * flight program (fsw/app/fsw), the Cortex-M3 image (fsw/app/cm3), and the in-process
 * flight node of the software-in-the-loop runner, so that the three behave alike bit for bit.
 *
 * It holds:
 *  - the object dictionary (adcs/od.h) with its SDO server (adcs/sdo.h): every flight
 *    parameter, written to a shadow copy, made active by a commit (0x2F00:1) that validates
 *    the whole set; a refused commit changes nothing and is counted (0x2F00:3 says why);
 *  - the CANopen NMT state: it boots pre-operational (boot-up frame 0x701 #00, heartbeat
 *    state 127), answers SDO, and runs the flight core only when started (NMT 0x01, state 5);
 *    NMT 0x80 back to pre-operational (coils off: no more commands), 0x81 reset node (the boot
 *    set again), 0x02 stopped;
 *  - the flight core (adcs/fsw_core.h) with the law the dictionary selects (0x2000: none, the
 *    B-dot law alone, the ADCS application) of the build's number system, bound through
 *    fsw_node_binding_t, behind the calibration wrapper: the magnetometer sample is corrected,
 *    b_b = C (b_s - bias) (0x2700), before the law sees it, and the commanded dipole is scaled
 *    per axis (0x2710) after;
 *  - the attitude telemetry OBC_ATT, sent after every OBC_TLM.
 *
 * Clock (fsw_node_clock_t):
 *  - FSW_NODE_LOCKSTEP: a lock-step harness owns time. A HARNESS_TIME(t) frame is the node's
 *    clock tick: the frames received since the previous tick (stamped with the clock as it
 *    read then, the previous tick's t) are stepped through the core at t, in their order. The
 *    harness sends a tick at every SYNC time and at every command phase (SYNC + deadline), so
 *    the node acts only at ticks, and the last frame it sends at a tick closes its answer:
 *    SYNC at a cycle start, OBC_ATT at a command phase (ARCHITECTURE.md "Time in a
 *    session"). SDO and NMT frames are served at once, whatever the clock.
 *    A command-phase tick with HARNESS_TIME_GRANT set is a time grant to the next cycle start
 *    t_k+1: the harness will deliver nothing before that tick but board frames, which cannot
 *    change what a cycle start sends (fsw_core_start_preview). The node answers the command
 *    phase, then sends at once, stamped t_k+1, the frames its cycle start will send (heartbeat,
 *    SYNC: SYNC closes the answer), and keeps them. The tick at t_k+1 still comes, after the
 *    frames delivered before it: the node steps on them as ever and sends nothing it sent
 *    ahead; frames of that step that differ from those sent ahead (the grant was wrong) are
 *    sent and counted (grant_mismatches). A node that ignores the bit runs one tick a phase.
 *  - FSW_NODE_OWN_CLOCK: the port's monotonic clock; frames carry their receive time, the
 *    caller steps the node with what it received and calls fsw_node_poll at
 *    fsw_node_next_wake_us. HARNESS_TIME frames are ignored (counted by the core).
 */
#ifndef ADCS_FSW_NODE_H
#define ADCS_FSW_NODE_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_app.h"
#include "adcs/ctrl_law.h"
#include "adcs/fsw_core.h"
#include "adcs/od.h"
#include "adcs/can_frame.h"
#include "adcs/sdo.h"
#include "adcs/status.h"

typedef enum {
    FSW_NODE_LOCKSTEP = 0,
    FSW_NODE_OWN_CLOCK = 1,
} fsw_node_clock_t;

/* CANopen NMT states, as the heartbeat reports them. */
typedef enum {
    FSW_NMT_BOOT = 0,
    FSW_NMT_STOPPED = 4,
    FSW_NMT_OPERATIONAL = 5,
    FSW_NMT_PREOP = 127,
} fsw_nmt_t;

#define FSW_NODE_ID_NMT 0x000u
#define FSW_NODE_NMT_START 0x01u
#define FSW_NODE_NMT_STOP 0x02u
#define FSW_NODE_NMT_PREOP 0x80u
#define FSW_NODE_NMT_RESET 0x81u
#define FSW_NODE_NMT_RESET_COMM 0x82u

/* 0x2F00:1 and 0x1010:1 keys (the ASCII of "cmit" and "save", little-endian; adcs_od.toml). */
#define FSW_NODE_COMMIT_KEY OD_KEY_COMMIT
#define FSW_NODE_STORE_KEY OD_KEY_STORE

/* Laws of the node: ADCS_PARAM 0x2000. */
typedef enum {
    FSW_NODE_LAW_NONE = 0,
    FSW_NODE_LAW_BDOT = 1,
    FSW_NODE_LAW_ADCS = 2,
    FSW_NODE_LAW_MANUAL = 3,
} fsw_node_law_id_t;

/* Frames the node holds between two lock-step ticks; one more steps the core at once (at the
 * clock's current reading) and is counted. */
#ifndef FSW_NODE_PENDING_MAX
#define FSW_NODE_PENDING_MAX 48u
#endif

/* The smallest output buffer a call needs: the core's frames, OBC_ATT, the boot-up frame,
 * one SDO reply and one heartbeat. A larger input batch may need more: frames that do not fit
 * are dropped and counted (out_overflows). */
#define FSW_NODE_MIN_OUT (FSW_CORE_MIN_OUT + 4u)

/* OBC_ATT follows OBC_TLM by this much on the bus [us] (stamped by whoever puts it there). */
#define FSW_NODE_ATT_DELAY_US (2u * FSW_CORE_TLM_DELAY_US)

/* The onboard estimate the attitude telemetry carries. */
typedef struct {
    quat_fx_t q_po;         /* LVLH to principal [Q1.30] */
    uint8_t know;           /* know_flag_t, KNOW_NONE without an estimate */
    uint32_t unc_urad;      /* 1-sigma [urad] */
} fsw_node_att_t;

/* The laws a node may run, of one number system (the binding says which). */
typedef union {
    struct {
        ctrl_law_fixed_t bdot;
        adcs_app_fixed_t app;
    } fx;
    struct {
        ctrl_law_float_t bdot;
        adcs_app_float_t app;
    } fl;
} fsw_node_laws_t;

/* A bound law: the core's hook, whether it owns the mode, and its attitude telemetry. */
typedef struct {
    fsw_law_fn fn;              /* NULL: coils off */
    void *ctx;
    bool owns_mode;
    void (*att)(const void *ctx, fsw_node_att_t *out); /* NULL: no estimate */
    /* what the report shows of the law (NULL: not this law) */
    const ctrl_law_counters_t *bdot;
    const adcs_app_common_t *app;
    const know_common_t *know;
} fsw_node_law_t;

/* What a number system provides (fsw/node/node_bind_num.c, once per number system). check: validates p's
 * law tables (converted to that number system) without touching any state; bind: initialises
 * the selected law in *laws from p; set_params: gives the law bound by bind (the same law id)
 * the new set p while it runs, keeping its state (the ADCS application's mode manager and
 * knowledge: adcs_app_*_set_params; the B-dot law's filter is re-initialised only when its
 * table changed) and refreshing *out, nothing changed on a refusal; for a commit while
 * operational that leaves the law id as it is. All return ADCS_OK, or ADCS_E_PARAM with
 * *refusal = index << 8 | subindex of the object found inconsistent (sub-index 0: the record
 * as a whole). */
typedef struct {
    const char *name;           /* "fixed" | "float" */
    adcs_status_t (*check)(const fsw_params_t *p, uint32_t *refusal);
    adcs_status_t (*bind)(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                          uint32_t *refusal);
    adcs_status_t (*set_params)(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                                uint32_t *refusal);
} fsw_node_binding_t;

extern const fsw_node_binding_t fsw_node_binding_fixed;
extern const fsw_node_binding_t fsw_node_binding_float;
/* The binding of the build's number system (FSW_NUM): defined by whichever flight library a
 * program links, for the flight programs that link one. */
extern const fsw_node_binding_t *const fsw_node_binding_build;

typedef struct {
    fsw_node_clock_t clock;
    const fsw_node_binding_t *binding;
    const fsw_params_t *boot;   /* a stored set (checked again here), NULL: the dictionary's
                                   defaults */
    uint32_t serial;            /* 0x1018:4 */
    /* 0x1010:1: stores the active set; NULL: this port cannot store (writes are refused). */
    adcs_status_t (*store)(void *ctx, const fsw_params_t *p);
    void *store_ctx;
} fsw_node_config_t;

typedef struct {
    uint32_t ticks;             /* lock-step ticks taken */
    uint32_t early_frames;      /* lock-step: frames before the first tick (dropped) */
    uint32_t bad_ticks;         /* malformed time frames, or time going backwards (dropped) */
    uint32_t preop_frames;      /* frames for the core while not operational (dropped) */
    uint32_t pending_overflows; /* lock-step: the buffer was full, the core stepped early */
    uint32_t out_overflows;     /* frames dropped: the caller's buffer was full */
    uint32_t step_errors;       /* core steps that failed */
    uint32_t nmt_commands;      /* NMT commands taken */
    uint32_t nmt_rejected;      /* NMT frames of the wrong length or unknown command */
    uint32_t start_refused;     /* NMT start without a valid active set */
    uint32_t commits;           /* parameter sets made active */
    uint32_t commits_refused;
    uint32_t stores, stores_failed;
    uint32_t grants;            /* lock-step time grants taken: cycle starts sent ahead */
    uint32_t grant_mismatches;  /* cycle starts that did not send what was sent ahead */
} fsw_node_counters_t;

typedef struct {
    fsw_node_config_t cfg;
    uint8_t nmt;                /* fsw_nmt_t */
    bool booted;                /* the boot-up frame went out */
    fsw_params_t shadow;        /* what SDO writes */
    fsw_params_t active;        /* what flies */
    uint32_t active_crc;
    uint32_t refusal;           /* why the last commit was refused (0x2F00:3) */
    uint8_t error_register;     /* 0x1001 */
    sdo_server_t sdo;
    od_ctx_t od;
    fsw_core_t core;
    fsw_node_laws_t laws;
    fsw_node_law_t law;         /* the bound law, behind node_law's calibration */
    drv_mag_sample_t mag_cal;   /* this cycle's calibrated sample */
    uint64_t now_us;            /* the clock's last reading */
    bool have_time;
    uint64_t next_hb_us;        /* pre-operational heartbeat */
    uint8_t att_counter;
    adcs_can_frame_t ahead[2];  /* a time grant: the cycle start's frames, sent ahead */
    uint32_t n_ahead;
    uint64_t ahead_t_us;        /* ... for the tick at this time */
    bool have_ahead;
    adcs_can_frame_t pending[FSW_NODE_PENDING_MAX];
    uint32_t n_pending;
    fsw_node_counters_t cnt;    /* saturating */
} fsw_node_t;

/* Boots the node (pre-operational, the boot set active). ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM
 * (no binding, or a boot set that fails validation: the node then starts from the defaults,
 * flags error register bit 7 and still returns ADCS_OK only if the defaults pass). */
adcs_status_t fsw_node_init(fsw_node_t *n, const fsw_node_config_t *cfg);

/*
 * Frames received, in order (own clock: frame->t_us is the receive time and now_us the time
 * of the call; lock-step: both ignored). Appends the frames to send to out[0..*n_out-1].
 * Returns ADCS_OK; ADCS_E_NULL; ADCS_E_RANGE (cap below FSW_NODE_MIN_OUT); ADCS_E_FULL
 * (frames were dropped for want of room, counted).
 */
adcs_status_t fsw_node_rx(fsw_node_t *n, uint64_t now_us, const adcs_can_frame_t *in,
                          uint32_t n_in, adcs_can_frame_t *out, uint32_t cap, uint32_t *n_out);

/* Own clock: what is due at now_us (the core's SYNC and command phase, the pre-operational
 * heartbeat, an SDO timeout). Lock-step: the SDO timeout only, on the tick clock. Status as
 * fsw_node_rx. */
adcs_status_t fsw_node_poll(fsw_node_t *n, uint64_t now_us, adcs_can_frame_t *out, uint32_t cap,
                            uint32_t *n_out);

/* Own clock: the latest time fsw_node_poll must be called. */
uint64_t fsw_node_next_wake_us(const fsw_node_t *n);

/* The node's counters, one call of fn per "name value" (the core's and its drivers', the
 * law's, the application's): what housekeeping telemetry and the runners' statistics show. */
typedef void (*fsw_node_report_fn)(void *ctx, const char *name, int64_t value);
void fsw_node_report(const fsw_node_t *n, fsw_node_report_fn fn, void *ctx);

/* The flight core's configuration the parameter set p describes (no law). */
void fsw_node_core_config(const fsw_params_t *p, fsw_core_config_t *cc);

/* Validates a whole parameter set as a commit does: ranges (adcs/od.h), the core's
 * configuration, the law tables of the binding. Returns ADCS_OK or ADCS_E_PARAM with
 * *refusal as fsw_node_binding_t says. */
adcs_status_t fsw_node_params_check(const fsw_node_binding_t *b, const fsw_params_t *p,
                                    uint32_t *refusal);

#endif /* ADCS_FSW_NODE_H */
