/*
 * The figures of a run (hil_figures_t, hil/harness.h) and the summary every runner prints:
 * from the plant's truth and the flight node's telemetry as the ground sees it, never given
 * to the flight side. The engine calls these; they read the harness and write only its
 * figures.
 */
#ifndef HIL_SCORE_H
#define HIL_SCORE_H

#include <stdio.h>

#include "hil/harness_state.h"

/* The figures before the first cycle (the residual dipole the plant applies, "never" marks). */
void hil_score_init(hil_harness_t *h);

/* A frame the ground node saw: OBC_TLM (mode), OBC_ATT (the estimate), OBC_EST (the residual
 * dipole estimate); others are ignored. */
void hil_score_telemetry(hil_harness_t *h, const adcs_can_frame_t *f);

/* The figures of cycle k, from the truth at t_k and the telemetry of the cycle; m_b: the mean
 * dipole the torquer applies over the cycle [A m^2]. */
void hil_score_cycle(hil_harness_t *h, const double m_b[3]);

/* The summary lines every runner prints ("name value"). */
void hil_harness_print(const hil_harness_t *h, FILE *out);

#endif /* HIL_SCORE_H */
