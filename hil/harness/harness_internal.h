/*
 * What the harness's two clocks share (hil/harness.c, lock-step; hil/harness/realtime.c, real
 * time). Not a public interface.
 */
#ifndef HIL_HARNESS_INTERNAL_H
#define HIL_HARNESS_INTERNAL_H

#include "hil/harness.h"

void hil_h_model_send(hil_harness_t *h, int node, const adcs_can_frame_t *f);
/* Delivers every queued frame of the model. */
void hil_h_drain(hil_harness_t *h);
void hil_h_babble(hil_harness_t *h, uint64_t t_end_us);
/* A frame of a node outside the model (a ground tool, a real board): counted and classified
 * (the caller logs it). */
void hil_h_other_frame(hil_harness_t *h, const adcs_can_frame_t *f);
adcs_status_t hil_h_begin_cycle(hil_harness_t *h, uint32_t k);
adcs_status_t hil_h_end_cycle(hil_harness_t *h);

/* Real time (realtime.c). */
void hil_rt_send(hil_harness_t *h, const adcs_can_frame_t *f);
/* Takes the bus's frames into the model until *flag is set or the wait bound expires. */
void hil_rt_await(hil_harness_t *h, const bool *flag);
/* The node was started: model time runs on the wall clock from here. */
void hil_rt_started(hil_harness_t *h);
adcs_status_t hil_rt_cycle(hil_harness_t *h, uint32_t k);

#endif /* HIL_HARNESS_INTERNAL_H */
