/*
 * The harness engine: one engine for software in the loop (adcs-sil: the flight node in this
 * process) and hardware in the loop (adcs-plant: the flight node across a SocketCAN bus), so
 * that the two runs of a scenario are the same run: same bus log, same plant trajectory, byte
 * for byte (ARCHITECTURE.md "Time in a session").
 *
 * It owns the plant (sim/plant), the emulated boards (sim/boards), the bus model in simulated
 * time (hil/bus.h: every frame of the session passes through it and its candump -L log is
 * the session's bus.log), the fault injector, the ground node that uploads the flight
 * parameters over SDO (hil/sdo_client.h), and the cycle. Time is its clock's (hil_clock_t,
 * below): lock-step (hil/lockstep.h) reaches the flight node through a link (hil/link.h): a
 * burst of the frames the model delivered to it, ended by a clock tick (HARNESS_TIME) or an
 * SDO request, goes out in one piece, and the link brings back what the node sent until the
 * frame that closes its answer (adcs/fsw_node.h: SYNC after a cycle-start tick, OBC_ATT after
 * a command-phase tick, the SDO reply after a request, the boot-up frame after the first
 * tick). That is the whole barrier: bus frames only. Real time is hil/realtime.h. The figures
 * of a run are hil/score.h's, plant.csv hil/plant_log.h's, the runners' loop hil/session.h's.
 *
 * A session, in simulated time:
 *   cycle 0 (start-up): tick HARNESS_TIME(0): the node boots (0x701 #00); the ground node
 *     writes every parameter (the uplink and the magnetometer calibration as whole sets, by
 *     segmented transfer), commits (0x2F00:1) and starts the node (NMT 0x01); the plant runs
 *     0 -> t_1 with the coils off;
 *   cycle k >= 1: the plant is at t_k, the boards tick; tick (k, t_k): the node's SYNC opens
 *     the cycle, the boards answer (magnetometer, attitude sensor, sun sensor); tick (k, t_k +
 *     command phase): MTQ_CMD, OBC_EST, OBC_TLM, OBC_ATT;
 *     the torquer applies the command; the plant integrates to t_k+1 with its mean dipole.
 * The flight node's frames enter the model stamped at the tick's time (OBC_EST +100 us,
 * OBC_TLM +200 us, OBC_ATT +400 us: the delays the node itself uses), so the model's order and
 * stamps depend
 * on what the node sent, never on when the link delivered it. A cycle without MTQ_CMD is a
 * lock-step miss; a link that gives up waiting is a counted timeout (and a miss).
 */
#ifndef HIL_HARNESS_H
#define HIL_HARNESS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hil/harness_state.h"

/* Initialises plant, boards and bus from cfg (copied), run by clock. ADCS_OK, or
 * ADCS_E_PARAM with a message in err. */
adcs_status_t hil_harness_init(hil_harness_t *h, const hil_harness_config_t *cfg,
                               hil_clock_t clock, char *err, size_t cap);

/* Start-up (cycle 0): boot tick, the upload, commit, NMT start, then the plant to t_1.
 * ADCS_OK, or an error with a message in err (the node did not boot, an SDO abort named with
 * its object, the commit refused). */
adcs_status_t hil_harness_start(hil_harness_t *h, char *err, size_t cap);

/* Cycle k (1 .. n_cycles - 1). ADCS_OK, or the plant's error. */
adcs_status_t hil_harness_cycle(hil_harness_t *h, uint32_t k);

/* After the last cycle: the frames still on the bus model. */
void hil_harness_finish(hil_harness_t *h);

/* Is id one the onboard computer (node 1) sends? */
bool hil_is_flight_id(uint16_t id);

#endif /* HIL_HARNESS_H */
