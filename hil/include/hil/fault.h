/*
 * Fault specs of a HIL session (`adcs-plant --fault SPEC`, `hil/session --fault SPEC`): the
 * grammar, a strict parser and the data the plant node's fault injector works on.
 *
 *   SPEC     = KIND [ "@" T0 [ "-" [ T1 ] ] ]      active in [T0, T1) simulated seconds;
 *                                                 no window: the whole run; "@T0" or "@T0-":
 *                                                 from T0 to the end of the run
 *   KIND     = "drop:" ID | "dup:" ID | "corrupt:" ID     frames ID of the plant's boards are
 *                                                 not sent / sent twice / sent one byte short
 *            | "delay:" ID ":" US                 ... sent US microseconds late, 1..1000000
 *            | "mag-stuck" | "mag-silent" | "mag-invalid"   the magnetometer's failure modes
 *            | "mag-coils-on"                     every sample flagged COILS_ACTIVE
 *            | "asb-silent"                       the attitude sensor board answers nothing
 *            | "coil-dead:" AXIS                  an open torquer coil, AXIS 0 | 1 | 2
 *            | "coil-stuck:" AXIS ":" AM2         that coil's driver stuck: every pulse drives
 *                                                 it at AM2 [A m^2] whatever the command
 *            | "mag-bias:" AXIS ":" NT            a bias step of NT [nT] on that sensor axis
 *            | "mag-scale:" AXIS ":" F            that axis reads F times the field
 *            | "mag-stuck-axis:" AXIS             that axis repeats its first value
 *            | "gyro-bias:" AXIS ":" RAD_S        a gyro bias jump of RAD_S [rad/s]
 *            | "gyro-stuck-axis:" AXIS            that gyro axis repeats its first value
 *            | "quat-wrong:" AXIS ":" RAD         the star tracker's quaternion turned by RAD
 *                                                 [rad] about that axis
 *   NT, F, RAD_S, RAD, AM2   decimal reals: |NT| <= 1e5, 0 <= F <= 10, |RAD_S| <= 0.5,
 *            |RAD| <= 3.1416, |AM2| <= 1
 *            | "time-drop"                        the harness time frames are not sent
 *            | "babble:" BID ":" PERIOD_US        a babbling node sends BID every PERIOD_US
 *            | "busoff:" ( "mag" | "mtq" | "asb" )  that board sends nothing
 *   ID       a frame identifier the boards send (the DBC's MAG, MTQ and ASB frames: 0x082-0x084,
 *            0x182-0x184, 0x282-0x284, 0x384, 0x582-0x584, 0x702-0x704); anything else would
 *            do nothing and is refused
 *   BID      any 11-bit identifier, 0x000-0x7FF (a babbler may win every arbitration)
 *   ID, BID  hexadecimal "0x" + 1-3 hex digits, or decimal digits
 *   US, PERIOD_US, AXIS   decimal integers (sim/cli.h)
 *   T0, T1   seconds, whole microseconds exactly (sim/cli.h durations), 0 .. 10 years, T0 < T1
 *   PERIOD_US at least HIL_FAULT_BABBLE_MIN_US = 111: one 8-byte frame at 1 Mbit/s is 47 + 64 =
 *            111 bit times (the bus model's count, hil/bus.h: 44 bits of frame around the data
 *            plus the 3-bit intermission, no stuff bits, so the shortest such frame), so a
 *            shorter period asks the bus for more than it can carry; at most 1 s
 * A spec is at most HIL_FAULT_SPEC_MAX - 1 characters. Every error message names what is wrong
 * and quotes it.
 */
#ifndef HIL_FAULT_H
#define HIL_FAULT_H

#include <stddef.h>
#include <stdint.h>

#include "adcs/status.h"

#define HIL_FAULT_SPEC_MAX 64
/* 8 data bytes at 1 Mbit/s: 47 + 8 x 8 bit times [us] (hil/bus.h frame time). */
#define HIL_FAULT_BABBLE_MIN_US 111u
#define HIL_FAULT_BABBLE_MAX_US 1000000u
#define HIL_FAULT_DELAY_MAX_US 1000000u
/* Latest window time: 10 Julian years [us] (the scenario's longest run). */
#define HIL_FAULT_T_MAX_US 315576000000000ull

typedef enum {
    HIL_FAULT_DROP, HIL_FAULT_DELAY, HIL_FAULT_DUP, HIL_FAULT_CORRUPT, HIL_FAULT_MAG_STUCK,
    HIL_FAULT_MAG_SILENT, HIL_FAULT_MAG_INVALID, HIL_FAULT_COIL_DEAD, HIL_FAULT_TIME_DROP,
    HIL_FAULT_BABBLE, HIL_FAULT_BUSOFF, HIL_FAULT_MAG_COILS_ON, HIL_FAULT_ASB_SILENT,
    HIL_FAULT_CSS_SILENT, HIL_FAULT_MAG_BIAS, HIL_FAULT_MAG_SCALE, HIL_FAULT_MAG_STUCK_AXIS,
    HIL_FAULT_GYRO_BIAS, HIL_FAULT_GYRO_STUCK_AXIS, HIL_FAULT_QUAT_WRONG, HIL_FAULT_COIL_STUCK,
} hil_fault_kind_t;

/* The plant node's fault_t, field for field. */
typedef struct {
    hil_fault_kind_t kind;
    uint16_t id;            /* frame identifier (drop, delay, dup, corrupt, babble), else 0 */
    uint32_t arg;           /* delay [us], axis 0..2, babble period [us], busoff node 2..4 */
    double value;           /* the axis faults' size (mag-bias nT, mag-scale factor, gyro-bias
                               rad/s, quat-wrong rad, coil-stuck A m^2), else 0 */
    uint64_t t0_us, t1_us;  /* active in [t0, t1); the whole run: 0, UINT64_MAX */
    uint64_t frames;        /* frames touched, counted by the injector; 0 after parsing */
    char spec[HIL_FAULT_SPEC_MAX]; /* the text as given */
} hil_fault_t;

/* Parses spec into *f (written only on success). Returns ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM
 * with the reason in err ("fault `drop:0x184@8-5`: T0 8 s is not before T1 5 s"). */
adcs_status_t hil_fault_parse(hil_fault_t *f, const char *spec, char *err, size_t err_len);

/* The canonical text of a parsed fault (identifiers in hex, times in seconds), which parses
 * back to the same fault. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_FULL (buffer too small). */
adcs_status_t hil_fault_format(const hil_fault_t *f, char *buf, size_t len);

/* Name of a kind as it appears in a spec ("drop", "mag-stuck", ...), NULL out of range. */
const char *hil_fault_kind_name(hil_fault_kind_t kind);

/* Whether the fault is active at simulated time t_us: t0 <= t < t1. */
static inline int hil_fault_active(const hil_fault_t *f, uint64_t t_us)
{
    return t_us >= f->t0_us && t_us < f->t1_us;
}

#endif /* HIL_FAULT_H */
