/*
 * Board drivers of the flight software: decode and validate every frame a board sends, encode
 * the frames the onboard computer sends, and count everything (CONTRIBUTING.md point 9).
 *
 * The frame layouts are those of the ICD (fsw/icd/adcs.dbc, packed by the generated
 * adcs/adcs_icd.h). A driver accepts a frame only if all of these hold, checked in this order,
 * and counts the first failure under its reason:
 *
 *   ID       the identifier belongs to the board and the driver knows it   (DRV_REJ_ID)
 *   DLC      the data length is the ICD's                                 (DRV_REJ_DLC)
 *   RANGE    every raw value inside the DBC's [min|max], every bit that is
 *            not part of a signal zero (the frame re-packs to the same
 *            bytes), and the scaled value meaningful (|q| <= 1 for the
 *            star-tracker vector part: its scalar part would be NaN)     (DRV_REJ_RANGE)
 *   STALE    a measurement answers the SYNC the onboard computer sent
 *            last (its SYNC counter echo), inside that cycle             (DRV_REJ_STALE)
 *   COUNTER  the 4-bit rolling counter differs from the last accepted
 *            one (a repeat is rejected; a jump is accepted and the frames
 *            in the gap are counted missed); one measurement per SYNC    (DRV_REJ_COUNTER)
 *   FLAG     the board's VALID flag is clear (the board says: do not use)  (DRV_REJ_FLAG)
 *
 * Everything here is integer-only (it goes into both flight images). Physical values come out
 * in integer units that hold the ICD's scaling exactly: nT, urad/s, uA, Q1.30 quaternions.
 * A rejected frame changes nothing but the counters.
 */
#ifndef ADCS_DRV_H
#define ADCS_DRV_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/status.h"

/* CANopen-style node ids (DBC comment). */
#define DRV_NODE_OBC 1u
#define DRV_NODE_MAG 2u
#define DRV_NODE_MTQ 3u
#define DRV_NODE_ASB 4u
#define DRV_NODE_CSS 5u

/* Function codes of the identifier: id = function + node (CANopen predefined set). The upper
 * four bits of the 11-bit identifier are the function, the lower seven the node. */
#define DRV_FC_EMCY 0x080u
#define DRV_FC_MEAS 0x180u
#define DRV_FC_CMD 0x200u
#define DRV_FC_STATUS 0x280u
#define DRV_FC_MEAS2 0x380u
#define DRV_FC_CFG_REP 0x580u
#define DRV_FC_CFG_REQ 0x600u
#define DRV_FC_HEARTBEAT 0x700u
#define DRV_ID_SYNC 0x080u
#define DRV_ID_HARNESS_TIME 0x010u

/* The function code of identifier id (its upper four bits: one of DRV_FC_*). */
static inline uint16_t drv_id_function(uint16_t id) { return (uint16_t)(id & 0x780u); }
/* The node id of identifier id (its lower seven bits: one of DRV_NODE_*). */
static inline uint16_t drv_id_node(uint16_t id) { return (uint16_t)(id & 0x07Fu); }

/* The SYNC counter runs 1..240 (CANopen's synchronous counter overflow value). */
#define DRV_SYNC_COUNTER_MAX 240u
/* The SYNC counter after c: c + 1, and 1 after DRV_SYNC_COUNTER_MAX (or after 0, the value
 * before the first SYNC). */
static inline uint8_t drv_sync_counter_next(uint8_t c)
{
    return (uint8_t)((c >= DRV_SYNC_COUNTER_MAX || c == 0u) ? 1u : c + 1u);
}

/* Reasons a frame is rejected. */
typedef enum {
    DRV_REJ_ID = 0,     /* the identifier is not the board's, or the driver does not know it */
    DRV_REJ_DLC,        /* the data length is not the ICD's */
    DRV_REJ_RANGE,      /* a raw value outside the DBC's range, or a reserved bit set */
    DRV_REJ_STALE,      /* the measurement does not answer the last SYNC */
    DRV_REJ_COUNTER,    /* the rolling counter repeats the last accepted one */
    DRV_REJ_FLAG,       /* the board's VALID flag is clear */
    DRV_REJ_N           /* the number of reasons (array size) */
} drv_reject_t;

/* Counters of one board (or of the onboard computer's own inputs). Saturating at UINT32_MAX. */
typedef struct {
    uint32_t received;              /* frames offered to this driver */
    uint32_t accepted;              /* frames that passed every check */
    uint32_t rejected[DRV_REJ_N];   /* frames rejected, by reason */
    uint32_t missed;                /* measurements that never came: counter gaps, and cycles
                                       closed without a measurement */
    uint32_t flagged;               /* accepted with a caution flag (magnetometer: coils were
                                       active; saturated) */
    uint32_t emergencies;           /* emergency frames with a non-zero code */
    uint32_t heartbeats;            /* heartbeat frames */
    uint32_t cfg_replies;           /* configuration replies */
    uint32_t cfg_aborts;            /* configuration replies that were aborts */
} drv_counters_t;

/* Total rejected over every reason. */
uint32_t drv_counters_rejected(const drv_counters_t *c);

/* Rolling 4-bit counter tracker of one message. */
typedef struct {
    uint8_t last;   /* the last accepted counter value, 0..15 */
    bool have;      /* a value was accepted since init (the first one is never a repeat) */
} drv_seq_t;

/*
 * Check counter c against seq: ADCS_E_COUNTER for a repeat of the last accepted value
 * (nothing changes); otherwise ADCS_OK with *gap the number of values skipped (0 when c is
 * the successor), and seq NOT yet updated: call drv_seq_accept once the frame is accepted.
 */
adcs_status_t drv_seq_check(const drv_seq_t *seq, uint8_t c, uint32_t *gap);
/* Record c (0..15) as the last accepted counter value of seq. */
void drv_seq_accept(drv_seq_t *seq, uint8_t c);

/* What every board has in common: heartbeat, status, emergency, configuration replies. */
typedef struct {
    uint8_t node;               /* the board's node id (DRV_NODE_*) */
    drv_counters_t cnt;         /* every frame of the node, counted */
    uint8_t nmt_state;          /* last heartbeat state (CANopen NMT), 0xFF before any */
    uint64_t heartbeat_t_us;    /* time of the last heartbeat [us, monotonic] */
    bool have_heartbeat;        /* a heartbeat arrived since init */
    uint8_t status_state;       /* last status: 0 BOOT, 1 OK, 2 DEGRADED, 3 FAULT */
    uint8_t status_errors;      /* board-specific error bits of the last status */
    int32_t temp_halfdeg;       /* board temperature [0.5 degC] */
    uint32_t uptime_s;          /* the board's uptime in its last status [s] */
    drv_seq_t status_seq;       /* rolling counter of the status frames */
    uint16_t emcy_code;         /* last emergency code (0: reset / none) */
    uint32_t emcy_info;         /* the board-specific word of the last emergency */
    drv_seq_t emcy_seq;         /* rolling counter of the emergency frames */
    uint8_t cfg_cmd;            /* last configuration reply: its command byte (DRV_CFG_*) */
    uint16_t cfg_index;         /* last configuration reply: object index */
    uint8_t cfg_subindex;       /* last configuration reply: object subindex */
    int32_t cfg_value;          /* last configuration reply: value (or abort code) */
} drv_board_t;

/* Clear b for the board of node id node: no heartbeat, nmt_state 0xFF, counters zero. */
void drv_board_init(drv_board_t *b, uint8_t node);

/* Is the board alive at now_us: a heartbeat within timeout_us, state OPERATIONAL (5)? */
bool drv_board_alive(const drv_board_t *b, uint64_t now_us, uint64_t timeout_us);

/*
 * Offer a frame of board b's node that is not a measurement (emergency, status, config reply,
 * heartbeat). Returns ADCS_OK, or the reject reason's status (ADCS_E_ID, ADCS_E_DLC,
 * ADCS_E_RANGE, ADCS_E_COUNTER), counted in b->cnt.
 */
adcs_status_t drv_board_rx(drv_board_t *b, const adcs_can_frame_t *f);

/* Count one rejection of reason r (and return its status code). */
adcs_status_t drv_reject(drv_counters_t *c, drv_reject_t r);
/* Count one accepted frame (saturating). */
void drv_count_accept(drv_counters_t *c);
/* Count n measurements missed. */
void drv_count_missed(drv_counters_t *c, uint32_t n);
/* Count a frame offered (received). */
void drv_count_received(drv_counters_t *c);
/* Count an accepted frame that carried a caution flag. */
void drv_count_flagged(drv_counters_t *c);

/** A decoded measurement frame as the checks after DLC see it (raw ICD values; four bytes,
 * passed by value). */
typedef struct {
    bool in_range;      /**< every signal inside its DBC range, the scaled value meaningful and
                             the frame re-packed to its own bytes */
    uint8_t sync_echo;  /**< the SYNC counter the board answers */
    uint8_t counter;    /**< the frame's 4-bit rolling counter */
    bool valid;         /**< the board's VALID flag (true for a frame without one) */
} drv_meas_t;

/**
 * @brief The RANGE, STALE, COUNTER and FLAG checks of a measurement frame, in that order (the
 * DLC check comes first, in the driver, before it decodes the frame).
 * @param c the board's counters: the first failure counted under its reason
 * @param seq the frame's rolling counter: updated once the counter is consumed (also when the
 *        board flags the sample invalid, so that the next good one is not counted as a gap),
 *        the gap counted missed
 * @param m the decoded frame
 * @param sync_counter the SYNC the onboard computer sent last (0: every measurement stale)
 * @param fresh a measurement of this frame was already accepted in the cycle
 * @return ADCS_OK (the driver then stores the sample and counts it accepted), or the reject
 *         status (ADCS_E_RANGE, ADCS_E_STALE, ADCS_E_COUNTER, ADCS_E_FLAG)
 */
adcs_status_t drv_meas_admit(drv_counters_t *c, drv_seq_t *seq, drv_meas_t m,
                             uint8_t sync_counter, bool fresh);

/* ---- Magnetometer board ---------------------------------------------------------------- */

#define DRV_MAG_NT_PER_LSB 2   /* MAG_MEAS_X..Z factor [nT] */

/* One accepted magnetometer measurement. */
typedef struct {
    int32_t b_s_nT[3];      /* field in the sensor frame [nT] */
    uint8_t sync_counter;   /* SYNC it answers */
    bool coils_active;      /* the torquer coils were on while sampling: do not use for control */
    bool saturated;         /* an axis at the end of the sensor's range */
    uint64_t t_us;          /* receive time stamp [us, monotonic] */
} drv_mag_sample_t;

/* The magnetometer board's driver. */
typedef struct {
    drv_board_t board;          /* heartbeat, status, emergencies, configuration replies */
    drv_seq_t meas_seq;         /* rolling counter of the measurement frames */
    drv_mag_sample_t sample;    /* last accepted sample */
    bool fresh;                 /* sample answers the current SYNC */
} drv_mag_t;

/* Clear d: no sample, every counter zero. */
void drv_mag_init(drv_mag_t *d);
/* A new SYNC was sent: the last sample is no longer fresh. */
void drv_mag_new_cycle(drv_mag_t *d);

/*
 * Offer any frame of the magnetometer's node. sync_counter is the SYNC the onboard computer
 * sent last, or 0 once that cycle's measurement window has closed (every measurement is then
 * stale). Returns ADCS_OK (accepted: measurement in d->sample with d->fresh set, or a
 * board frame), or the reject status. Counted in d->board.cnt.
 */
adcs_status_t drv_mag_rx(drv_mag_t *d, const adcs_can_frame_t *f, uint8_t sync_counter);

/* ---- Magnetorquer board ---------------------------------------------------------------- */

#define DRV_MTQ_UAM2_PER_LSB 500    /* MTQ_CMD_X..Z factor 0.5 mA m^2 = 500 uA m^2 */
#define DRV_MTQ_CMD_RAW_MAX 32000   /* DBC range +-16000 mA m^2 */
#define DRV_MTQ_DURATION_MAX_MS 250u /* longest pulse a command may ask for [ms] */
#define DRV_MTQ_UA_PER_LSB 50       /* MTQ_TLM_I_X..Z factor 0.05 mA = 50 uA */

/* One accepted magnetorquer telemetry frame. */
typedef struct {
    int32_t i_uA[3];        /* coil currents at the end of the last pulse [uA] */
    uint8_t sync_counter;   /* SYNC it answers */
    bool on, limited, timeout; /* the board's flags: coils on; current limited; the pulse ended by its timeout */
    uint64_t t_us;          /* receive time stamp [us, monotonic] */
} drv_mtq_tlm_t;

/* The magnetorquer board's driver. */
typedef struct {
    drv_board_t board;          /* heartbeat, status, emergencies, configuration replies */
    drv_seq_t tlm_seq;          /* rolling counter of the telemetry frames */
    drv_mtq_tlm_t tlm;          /* last accepted telemetry */
    bool fresh;                 /* tlm answers the current SYNC */
    uint8_t cmd_counter;        /* counter of the next command frame */
    uint32_t cmd_sent;          /* command frames encoded */
    uint32_t cmd_saturated;     /* commands whose dipole was clipped to the ICD range */
} drv_mtq_t;

/* Clear d: no telemetry, command counter 0, every counter zero. */
void drv_mtq_init(drv_mtq_t *d);
/* A new SYNC was sent: the last telemetry is no longer fresh. */
void drv_mtq_new_cycle(drv_mtq_t *d);
/* Offer any frame of the magnetorquer's node (sync_counter as drv_mag_rx). Returns ADCS_OK
 * (telemetry in d->tlm with d->fresh set, or a board frame) or the reject status, counted in
 * d->board.cnt. */
adcs_status_t drv_mtq_rx(drv_mtq_t *d, const adcs_can_frame_t *f, uint8_t sync_counter);

/*
 * Encode a dipole command: m_uAm2 per coil [uA m^2], clipped to the ICD's +-16000 mA m^2
 * (counted, ADCS_E_SATURATED returned with the frame written); duration_ms 0..250 (else
 * ADCS_E_RANGE, no frame); enable false switches the coils off whatever m says.
 * Returns ADCS_OK, ADCS_E_SATURATED, ADCS_E_RANGE or ADCS_E_NULL.
 */
adcs_status_t drv_mtq_cmd_encode(drv_mtq_t *d, adcs_can_frame_t *f, const int32_t m_uAm2[3],
                                 uint32_t duration_ms, bool enable);

/* ---- Attitude sensor board ------------------------------------------------------------- */

#define DRV_GYRO_URAD_S_PER_LSB 20     /* ASB_GYRO_X..Z factor 2e-5 rad/s */
#define DRV_QUAT_LSB_SHIFT 15          /* ASB_QUAT_Q1..Q3 factor 2^-15 */

/* One accepted gyro measurement of the attitude sensor board. */
typedef struct {
    int32_t w_bi_g_urad_s[3];   /* body rate relative to inertial, gyro frame [urad/s] */
    uint8_t sync_counter;       /* SYNC it answers */
    bool saturated;             /* an axis at the end of the gyro's range */
    uint64_t t_us;              /* receive time stamp [us, monotonic] */
} drv_gyro_sample_t;

/* One accepted star-tracker quaternion of the attitude sensor board. */
typedef struct {
    int32_t q_si[4];            /* inertial -> star-tracker frame, scalar first, q0 >= 0 [Q1.30] */
    uint8_t sync_counter;       /* SYNC it answers */
    uint64_t t_us;              /* receive time stamp [us, monotonic] */
} drv_quat_sample_t;

/* The attitude sensor board's driver (gyro and star tracker). */
typedef struct {
    drv_board_t board;          /* heartbeat, status, emergencies, configuration replies */
    drv_seq_t gyro_seq, quat_seq; /* rolling counters of the gyro / quaternion frames */
    drv_gyro_sample_t gyro;     /* last accepted gyro sample */
    drv_quat_sample_t quat;     /* last accepted quaternion */
    bool gyro_fresh, quat_fresh; /* that sample answers the current SYNC */
} drv_asb_t;

/* Clear d: no sample, every counter zero. */
void drv_asb_init(drv_asb_t *d);
/* A new SYNC was sent: the last samples are no longer fresh. */
void drv_asb_new_cycle(drv_asb_t *d);
/* Offer any frame of the attitude sensor board's node (sync_counter as drv_mag_rx). Returns
 * ADCS_OK (a sample in d->gyro or d->quat with its fresh flag set, or a board frame) or the
 * reject status, counted in d->board.cnt. */
adcs_status_t drv_asb_rx(drv_asb_t *d, const adcs_can_frame_t *f, uint8_t sync_counter);

/* floor(sqrt(v)) of a 64-bit integer (adcs/isqrt.h). */
uint32_t drv_isqrt64(uint64_t v);

/* ---- Frames of the onboard computer ---------------------------------------------------- */

/* Write the SYNC frame (DRV_ID_SYNC) carrying sync_counter (1..240) into f. */
void drv_sync_encode(adcs_can_frame_t *f, uint8_t sync_counter);
/* Write node's heartbeat frame (DRV_FC_HEARTBEAT + node) with NMT state nmt_state into f. */
void drv_heartbeat_encode(adcs_can_frame_t *f, uint8_t node, uint8_t nmt_state);

/* Command bytes of the configuration frames (the SDO expedited subset). */
#define DRV_CFG_READ 0x40u
#define DRV_CFG_WRITE 0x23u
#define DRV_CFG_READ_REPLY 0x43u
#define DRV_CFG_WRITE_ACK 0x60u
#define DRV_CFG_ABORT 0x80u
/* Write into f a configuration request to board node: cmd DRV_CFG_READ or DRV_CFG_WRITE of
 * object index:subindex (value: the value written; ignored by a read). Returns ADCS_OK,
 * ADCS_E_RANGE (node not a board, or cmd not one of the two), ADCS_E_NULL. */
adcs_status_t drv_cfg_req_encode(adcs_can_frame_t *f, uint8_t node, uint8_t cmd, uint16_t index,
                                 uint8_t subindex, int32_t value);

/* The key byte a mode command must carry (a frame without it is DRV_REJ_RANGE). */
#define DRV_MODE_CMD_KEY 0xA5u
/* Receiver of the mode command from ground. */
typedef struct {
    drv_counters_t cnt;     /* mode command frames, counted */
    drv_seq_t seq;          /* their rolling counter */
} drv_mode_cmd_t;
/* Clear d: every counter zero. */
void drv_mode_cmd_init(drv_mode_cmd_t *d);
/* Returns ADCS_OK with *mode 0..3, or the reject status (a wrong key is DRV_REJ_RANGE). */
adcs_status_t drv_mode_cmd_rx(drv_mode_cmd_t *d, const adcs_can_frame_t *f, uint8_t *mode);
/* Encode a mode command (ground side / tests). */
adcs_status_t drv_mode_cmd_encode(adcs_can_frame_t *f, uint8_t mode, uint8_t counter);

/* The onboard computer's telemetry frame: what it holds. */
typedef struct {
    uint8_t mode, counter, sync_counter; /* mode 0..3; rolling counter 0..15; SYNC counter */
    uint32_t rejected, missed, stale, transitions; /* counters of frames rejected, measurements missed, stale frames, mode transitions: saturated into the frame's field widths */
    bool mag_ok, mtq_ok, asb_ok, att_valid; /* boards alive (magnetometer, magnetorquer, attitude sensor board); attitude knowledge valid */
} drv_obc_tlm_t;
/* Write the telemetry frame of t into f (counters saturated to their fields). */
void drv_obc_tlm_encode(adcs_can_frame_t *f, const drv_obc_tlm_t *t);

#endif /* ADCS_DRV_H */
