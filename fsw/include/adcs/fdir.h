/*
 * Fault detection, isolation and recovery (FDIR) of the ADCS application: tests on what each
 * cycle brought (the boards' samples, the MEKF's normalised innovations, the torquers'
 * currents against the commands), each with a persistence counter so that noise does not
 * alarm; a test that trips names its unit (isolation), the unit is excluded from knowledge
 * and control until it has looked healthy for recover_cycles (recovery, the hysteresis).
 *
 * Integer only (logic on integers the cycle already has): one object serves the float and the
 * fixed image, like fsw/mode. Every threshold is a dictionary parameter (0x2900, adcs_od.toml);
 * a threshold or persistence of 0 switches its test off.
 *
 * Persistence: each test keeps a count, +1 in a cycle whose evidence fails the test, -1 (not
 * below 0) in a cycle whose evidence passes; it trips when the count reaches its n. A cycle
 * without evidence (no sample, no vector offered) leaves the count. After a trip the test
 * stays active until recover_cycles cycles in a row without a failure (a unit excluded from
 * the filter gives no innovations: its NIS test then re-admits it on probation after
 * recover_cycles counted while the filter judges innovations (nis_ready), and trips again if
 * the fault is still there; GYRO_XCHK, which judges the raw samples of an excluded gyro, counts
 * only passing pairs).
 *
 * Tests (fdir_test_t) and the unit each isolates:
 *   MAG_SILENT   no magnetometer sample for silent_n cycles            -> MAG
 *   MAG_STUCK    one axis repeats its value exactly for stuck_n samples -> MAG (axis named)
 *   MAG_NORM     | |B| - |B_exp| | > mag_norm_pct % of |B_exp| (the onboard IGRF)   -> MAG
 *   MAG_NIS      the MEKF's magnetometer NIS above nis_q16 -> MAG, or GYRO when the sun
 *                NIS count is at least half its n too (both vectors disagree: the rate is wrong)
 *   SUN_NIS      the sun vector's NIS likewise -> CSS (or GYRO)
 *   ASB_SILENT   no gyro sample for silent_n cycles (attitude board outage)     -> ASB
 *   GYRO_STUCK   one gyro axis repeats exactly for stuck_n samples              -> GYRO
 *   STAR_WRONG   a star-tracker fix whose innovation against the gyro-propagated knowledge
 *                (adcs/know.h) is above star_urad                                -> STAR
 *   GYRO_XCHK    the gyro against the star tracker, at each fix after one T <= 2 s before with
 *                a gyro sample every cycle between: the rotation of the two fixes,
 *                2 vec(q_2 (x) q_1^*) (Markley and Crassidis, Fundamentals of Spacecraft
 *                Attitude Determination and Control, eq. 2.82 and 3.33 through its small-angle
 *                form), against the gyro's rates integrated over the same cycles (each held
 *                until the next sample); an axis whose difference is above xchk_urad_s T +
 *                1/32 of the gyro's angle (scale and small-angle errors) fails. Only fixes
 *                whose q0 >= xchk_q0_pm / 1000 are judged: the frame carries the vector part
 *                at 2^-15 and the driver forms q0 = sqrt(1 - |q|^2), whose error grows as
 *                1/q0 (at q0 = 0.1, 0.25 mrad rms on a pair). A fault of the tracker alone (a
 *                fixed wrong rotation) fails one pair and passes the next; a gyro bias fails
 *                every pair                                                     -> GYRO
 *   COIL         per axis: the torquer's reported current differs from the one commanded
 *                two cycles before (the telemetry reports the last completed pulse) by more
 *                than coil_tol_uA + coil_pct % of it, i = m / NA with NA = coil_na_cm2
 *                (commands the board reported LIMITED are not judged)         -> COIL_X/Y/Z
 * Reconfiguration (adcs/adcs_app.h applies fdir_excluded): MAG out: no usable sample (the mode
 * manager falls back to SAFE); ASB or GYRO out: no gyro (nor tracker) for knowledge and the
 * mode manager (DETUMBLE on the B-dot law); STAR out: fixes monitored, never taken (gyro
 * propagation, UNCERTAIN after the bridge; the monitored innovations judge the recovery); CSS out: no sun vectors (the MEKF on magnetometer and gyro); COIL out:
 * that axis commanded 0 (the laws on the other two).
 */
#ifndef ADCS_FDIR_H
#define ADCS_FDIR_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/status.h"

/** The units FDIR isolates (OBC_FDIR_UNIT). */
typedef enum {
    FDIR_U_MAG = 0,     /**< magnetometer */
    FDIR_U_ASB = 1,     /**< attitude sensor board as a whole (gyro and star tracker) */
    FDIR_U_GYRO = 2,    /**< the gyro */
    FDIR_U_STAR = 3,    /**< the star tracker's quaternion */
    FDIR_U_CSS = 4,     /**< the sun sensor board */
    FDIR_U_COIL_X = 5,  /**< torquer coil x (y, z follow) */
    FDIR_U_COIL_Y = 6,
    FDIR_U_COIL_Z = 7,
    FDIR_U_N = 8
} fdir_unit_t;

/** The tests (OBC_FDIR_TEST), in the order of the state's slots. */
typedef enum {
    FDIR_T_MAG_SILENT = 0,
    FDIR_T_MAG_STUCK = 1,
    FDIR_T_MAG_NORM = 2,
    FDIR_T_MAG_NIS = 3,
    FDIR_T_SUN_NIS = 4,
    FDIR_T_ASB_SILENT = 5,
    FDIR_T_GYRO_STUCK = 6,
    FDIR_T_STAR_WRONG = 7,
    FDIR_T_COIL_X = 8,
    FDIR_T_COIL_Y = 9,
    FDIR_T_COIL_Z = 10,
    FDIR_T_GYRO_XCHK = 11,
    FDIR_T_N = 12
} fdir_test_t;

/** Event kinds (OBC_FDIR_EVENT). */
typedef enum {
    FDIR_EV_DETECT = 1,     /**< a test tripped */
    FDIR_EV_ISOLATE = 2,    /**< a unit excluded */
    FDIR_EV_RECOVER = 3     /**< a unit re-admitted */
} fdir_event_kind_t;

/** Thresholds and persistences (dictionary 0x2900; 0 switches a test off). */
typedef struct {
    uint32_t silent_n;      /**< MAG_SILENT, ASB_SILENT: cycles without a sample, 0..10000 */
    uint32_t stuck_n;       /**< MAG_STUCK, GYRO_STUCK: identical samples of one axis, 0..10000 */
    uint32_t mag_norm_pct;  /**< MAG_NORM tolerance [% of |B_exp|], 0..100 */
    uint32_t mag_norm_n;    /**< MAG_NORM persistence [cycles], 0..10000 */
    uint32_t nis_q16;       /**< MAG_NIS, SUN_NIS threshold on a vector's NIS [Q16], 0..2^31 */
    uint32_t nis_n;         /**< ... persistence [vectors], 0..10000 */
    uint32_t star_urad;     /**< STAR_WRONG threshold on a fix's innovation [urad], 0..10^6 */
    uint32_t star_n;        /**< STAR_WRONG persistence [fixes], 0..10000 */
    uint32_t coil_na_cm2;   /**< coil turns x area [cm^2] (m = NA i), 1..10^7 */
    uint32_t coil_tol_uA;   /**< COIL absolute tolerance [uA], 0..10^7 (0: off) */
    uint32_t coil_pct;      /**< COIL relative tolerance [% of the expected current], 0..1000 */
    uint32_t coil_n;        /**< COIL persistence [judged cycles], 0..10000 */
    uint32_t recover_cycles; /**< cycles without a failure before recovery, 1..10^6 */
    uint32_t xchk_urad_s;   /**< GYRO_XCHK tolerance on the rate between two fixes [urad/s], 0..10^6 (0: off) */
    uint32_t xchk_n;        /**< GYRO_XCHK persistence [fix pairs], 0..10000 */
    uint32_t xchk_q0_pm;    /**< GYRO_XCHK judges fixes whose scalar part is at least this [per mille], 0..1000 */
} fdir_params_t;

/** What a cycle gives the tests (integers the application already has). */
typedef struct {
    const int32_t *b_s_nT;      /**< magnetometer sample [nT] (3), NULL: none this cycle */
    bool mag_judged;            /**< the sample was not flagged (coils on, saturated): judge its norm */
    int32_t b_meas_nT;          /**< |B| of the sample [nT] */
    int32_t b_exp_nT;           /**< |B_exp| of the onboard IGRF [nT], 0: none */
    const int32_t *w_urad_s;    /**< gyro sample [urad/s] (3), NULL: none this cycle */
    const int32_t *q_q30;       /**< star-tracker fix this cycle, ECI -> body, scalar first, q0 >= 0
                                     [Q1.30] (4), NULL: none (GYRO_XCHK) */
    uint64_t t_us;              /**< the cycle's SYNC time [us, monotonic] (GYRO_XCHK) */
    bool star_used;             /**< the tracker source is flying (STAR_WRONG judged) */
    bool star_innov;            /**< the tracker knowledge formed an innovation this cycle */
    uint32_t star_innov_urad;   /**< ... its angle [urad] */
    uint8_t nis_kind;           /**< vector the MEKF was offered (once it has converged since
                                     its start): 0 none, 1 magnetometer, 2 sun */
    uint32_t nis_q16;           /**< its NIS [Q16] */
    bool nis_ready;             /**< the MEKF judges innovations this cycle (converged since its
                                     start): MAG_NIS and SUN_NIS count probation only then */
    const int32_t *i_uA;        /**< torquer currents reported this cycle [uA] (3), NULL: none */
    bool i_limited;             /**< ... the board limited that command */
} fdir_input_t;

/** One event (OBC_FDIR). */
typedef struct {
    uint8_t kind;           /**< fdir_event_kind_t, 0: none */
    uint8_t unit;           /**< fdir_unit_t */
    uint8_t test;           /**< fdir_test_t (DETECT), else the test that isolated the unit */
    uint8_t axis;           /**< 0..2, 3: none */
} fdir_event_t;

/** Events the state holds until the core sends them (one a cycle). */
#define FDIR_QUEUE 8u

/** Counters (housekeeping; OBC_FDIR carries them). Saturating. */
typedef struct {
    uint32_t detections;    /**< tests tripped */
    uint32_t isolations;    /**< units excluded */
    uint32_t recoveries;    /**< units re-admitted */
    uint32_t lost;          /**< events not queued (queue full) */
} fdir_counters_t;

/** State: per test its count, active flag, axis and healthy run; per unit the exclusion. */
typedef struct {
    uint16_t count[FDIR_T_N];   /**< persistence count per test */
    uint32_t ok_run[FDIR_T_N];  /**< cycles without a failure since the trip */
    uint8_t unit[FDIR_T_N];     /**< the unit an active test isolated */
    uint8_t axis[FDIR_T_N];     /**< the axis it named (3: none) */
    uint16_t active;            /**< bit per test */
    uint16_t excluded;          /**< bit per unit (fdir_unit_t) */
    uint8_t iso_test[FDIR_U_N]; /**< the test that isolated each unit */
    uint32_t mag_miss;          /**< cycles without a magnetometer sample */
    uint32_t gyro_miss;         /**< cycles without a gyro sample */
    int32_t mag_last[3];        /**< last magnetometer sample [nT] */
    int32_t gyro_last[3];       /**< last gyro sample [urad/s] */
    uint16_t mag_same[3];       /**< repeats of each magnetometer axis */
    uint16_t gyro_same[3];      /**< repeats of each gyro axis */
    bool have_mag;              /**< mag_last holds a sample */
    bool have_gyro;             /**< gyro_last holds a sample */
    int32_t xq_last[4];         /**< GYRO_XCHK: the last fix [Q1.30] */
    uint64_t xq_t_us;           /**< ... its cycle's time [us] */
    int64_t xg_acc[3];          /**< ... the gyro's angle since that fix [urad us / s] */
    int32_t xg_w[3];            /**< ... the last gyro rate [urad/s], held until the next sample */
    uint64_t xg_t_us;           /**< ... its cycle's time [us] */
    bool xq_have;               /**< an unbroken chain of gyro samples since xq_last */
    int32_t m_cmd_uAm2[2][3];   /**< the last two commands (0: last) [uA m^2], for the coil test */
    bool cmd_on[2];             /**< ... whether the coils were driven */
    fdir_event_t q[FDIR_QUEUE]; /**< events not yet sent (a ring) */
    uint8_t q_head;             /**< the oldest */
    uint8_t q_n;                /**< how many */
    fdir_counters_t cnt;        /**< the counts */
} fdir_state_t;

/** The thresholds the node boots with: the dictionary's defaults of object 0x2900 (OD_INIT_FDIR). */
extern const fdir_params_t fdir_params_default;

/** Checks every field's range. @param p the table @return ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM */
adcs_status_t fdir_params_validate(const fdir_params_t *p);

/** Starts with nothing excluded. @param s the state (zeroed) */
void fdir_init(fdir_state_t *s);

/**
 * One cycle's tests, isolation and recovery; events queued.
 * @param s the state @param p the thresholds (validated) @param in the cycle's evidence
 */
void fdir_step(fdir_state_t *s, const fdir_params_t *p, const fdir_input_t *in);

/**
 * The command sent this cycle (the coil test judges it two cycles later).
 * @param s the state @param m_uAm2 dipole per coil [uA m^2] @param on the coils were enabled
 */
void fdir_command(fdir_state_t *s, const int32_t m_uAm2[3], bool on);

/** @param s the state @param u the unit @return whether the unit is excluded */
static inline bool fdir_excluded(const fdir_state_t *s, fdir_unit_t u)
{
    return (s->excluded & (uint16_t)(1u << (unsigned)u)) != 0u;
}

/**
 * The oldest queued event, removed from the queue.
 * @param s the state @param e the event (kind 0 when none) @return whether there was one
 */
bool fdir_pop(fdir_state_t *s, fdir_event_t *e);

#endif /* ADCS_FDIR_H */
