/*
 * Magnetic control: what the B-dot and pointing laws share: the dipole saturation modes and the
 * measurement/actuation schedule inside one control period.
 *
 * Frames: every control law takes its vectors in one body frame. The pointing law and the
 * energy need the principal frame p (diagonal inertia, seed section 5); the B-dot laws work in
 * any body frame. A caller whose magnetometer and coils sit in the structure frame b rotates
 * them with A(q_pb) first (or, as in the presets, has b = p).
 *
 * Schedule (DESIGN.md "Time in a HIL session"): one control period starts with the coils off.
 * The coils' field decays for settle_us, the magnetometer integrates for sample_us, the law
 * runs, then the coils are driven from act_start_us for act_len_us and stop by themselves
 * before the next period starts, so every magnetometer sample is taken with the coils off:
 *
 *   0        settle_us   settle_us+sample_us   act_start_us     act_start_us+act_len_us  period_us
 *   |-- coil decay --|-- mag sample --|-- compute --|==== coils on ====|-- off --|
 */
#ifndef ADCS_CTRL_H
#define ADCS_CTRL_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/status.h"

/* How a commanded dipole beyond the coils' limits is brought inside them. */
typedef enum {
    /* Clip each axis to its own limit: changes the direction of m, but keeps the sign of each
     * component, which is all the sign proofs below need. */
    CTRL_SAT_PER_AXIS = 0,
    /* Scale the whole vector by one factor in (0, 1] so that every axis is within its limit:
     * keeps the direction of m. */
    CTRL_SAT_SCALE = 1,
} ctrl_sat_t;

typedef struct {
    uint32_t period_us;    /* control period [us], 10 ms .. 60 s */
    uint32_t settle_us;    /* coils off to magnetometer sample start [us] */
    uint32_t sample_us;    /* magnetometer integration window [us] */
    uint32_t act_start_us; /* coils on from this offset [us], >= settle_us + sample_us */
    uint32_t act_len_us;   /* command duration [us], > 0; act_start_us + act_len_us <= period_us */
} ctrl_sched_t;

/* The default schedule: 1 s period, 20 ms decay, 10 ms sample, coils on 50 ms .. 950 ms. */
extern const ctrl_sched_t ctrl_sched_default;

/*
 * Checks every field of a schedule. Returns ADCS_OK, ADCS_E_NULL, or ADCS_E_PARAM when a field
 * is out of range or the windows overlap (the coils would be on while the magnetometer samples
 * or into the next period).
 */
adcs_status_t ctrl_sched_validate(const ctrl_sched_t *s);

/* Duty cycle act_len_us / period_us as Q1.30 (FX_UNIT_FRAC). The schedule must be valid. */
int32_t ctrl_sched_duty_q30(const ctrl_sched_t *s);

/*
 * Whether the coils are driven at offset t_us into a period (t_us taken modulo period_us).
 * The schedule must be valid.
 */
bool ctrl_sched_coils_on(const ctrl_sched_t *s, uint32_t t_us);

#endif /* ADCS_CTRL_H */
