/*
 * What the engine (harness.c) gives its clocks (lockstep.c, realtime.c): the model's entry
 * points and the two halves of a cycle. The engine calls a clock only through hil_clock_t
 * (hil/harness.h), never by name, so that neither clock is linked into a program that does
 * not choose it. Not a public interface.
 */
#ifndef HIL_ENGINE_H
#define HIL_ENGINE_H

#include "hil/harness.h"

/* Queues f as node's frame on the bus model (counted when the model is full). */
void hil_h_model_send(hil_harness_t *h, int node, const adcs_can_frame_t *f);
/* Delivers every queued frame of the model. */
void hil_h_drain(hil_harness_t *h);
/* A babbling node's next frame, when one is due before t_end_us. */
void hil_h_babble(hil_harness_t *h, uint64_t t_end_us);
/* A frame of a node outside the model (a ground tool, a real board): counted and classified
 * (the caller logs it). */
void hil_h_other_frame(hil_harness_t *h, const adcs_can_frame_t *f);
/* Cycle k up to its events: the truth at t_k, board faults, the boards' ticks. */
adcs_status_t hil_h_begin_cycle(hil_harness_t *h, uint32_t k);
/* The rest of the cycle: figures, plant.csv, the plant to t_k+1 with the torquer's dipole. */
adcs_status_t hil_h_end_cycle(hil_harness_t *h);

#endif /* HIL_ENGINE_H */
