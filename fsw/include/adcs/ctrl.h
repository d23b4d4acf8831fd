/*
 * Magnetic control: what the B-dot and pointing laws share: the dipole saturation modes.
 *
 * Frames: every control law takes its vectors in one body frame. The pointing law and the
 * energy need the principal frame p (diagonal inertia, Wisniewski section 5); the B-dot laws work in
 * any body frame. A caller whose magnetometer and coils sit in the structure frame b rotates
 * them with A(q_pb) first (or, as in the presets, has b = p).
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

/*
 * Brings the dipole m inside the per-axis limits m_max (> 0) by mode; returns whether it had
 * to. Both modes keep the sign of every component, SCALE also the direction (fixed point: one
 * factor in Q1.30, the result clamped to the limits after rounding; m and m_max in the same Q
 * format). One source: fsw/ctrl/ctrl_num.c.
 */
bool ctrl_sat_float(float m[3], const float m_max[3], ctrl_sat_t mode);
bool ctrl_sat_fixed(int32_t m[3], const int32_t m_max[3], ctrl_sat_t mode);

#endif /* ADCS_CTRL_H */
