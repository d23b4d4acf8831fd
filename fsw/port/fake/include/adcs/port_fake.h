/*
 * The fake port's controls, for host tests (lwIP style: the test owns the clock and the bus).
 * Link fsw/port/fake (libadcs_port_fake.a) instead of a real port; the functions of adcs/port.h
 * then work on per-interface frame queues and a clock variable:
 *
 *  - adcs_port_time_us() returns the fake clock; only the test (and the waits below) move it.
 *  - adcs_port_can_recv() takes the oldest frame of the interface's receive queue that passes
 *    its filters (frames that do not pass are discarded, as a controller's filter would). With
 *    the queue empty it advances the clock by timeout_us (time passes while it waits) and
 *    returns ADCS_E_TIMEOUT.
 *  - adcs_port_can_send() appends to the interface's transmit queue, stamping t_us with the
 *    fake clock. If the queue holds its capacity (back-pressure), each retry advances the
 *    clock by timeout_us / ADCS_PORT_CAN_TX_RETRIES; nobody drains it meanwhile, so the send
 *    ends in ADCS_E_FULL with the counters of the Linux port.
 *  - adcs_port_sleep_until_us(t) sets the clock to t if t is later.
 *
 * Everything is static storage; adcs_fake_reset() returns it to the start-up state (clock 0,
 * all interfaces closed, queues empty, capacities ADCS_FAKE_QUEUE_LEN, counters zero).
 */
#ifndef ADCS_PORT_FAKE_H
#define ADCS_PORT_FAKE_H

#include <stdint.h>

#include "adcs/port.h"
#include "adcs/status.h"

/* Frames one queue (receive or transmit, per interface) holds. */
#ifndef ADCS_FAKE_QUEUE_LEN
#define ADCS_FAKE_QUEUE_LEN 64u
#endif

void adcs_fake_reset(void);

void adcs_fake_time_set_us(uint64_t t_us);
void adcs_fake_time_advance_us(uint64_t dt_us);

/* Put a frame on interface ifc's receive queue, as the bus would deliver it. Its t_us is kept
 * if non-zero, else set to the fake clock. The interface need not be open.
 * Returns ADCS_OK; ADCS_E_NULL; ADCS_E_RANGE (ifc, id, dlc); ADCS_E_FULL (queue full: the frame
 * is lost and counted in rx_drops, as a controller's overrun would be). */
adcs_status_t adcs_fake_rx_push(uint32_t ifc, const adcs_can_frame_t *frame);

/* Report an error frame with ADCS_CAN_ERR_* bits err_class on interface ifc, as the controller
 * would: counted at once (err_frames, err_class, bus_off). Returns ADCS_OK; ADCS_E_RANGE (ifc). */
adcs_status_t adcs_fake_rx_error(uint32_t ifc, uint32_t err_class);

/* Take the oldest frame the code sent on interface ifc.
 * Returns ADCS_OK; ADCS_E_NULL; ADCS_E_RANGE (ifc); ADCS_E_TIMEOUT (nothing was sent). */
adcs_status_t adcs_fake_tx_pop(uint32_t ifc, adcs_can_frame_t *frame);

/* Number of frames waiting in interface ifc's transmit queue (0 for a bad ifc). */
uint32_t adcs_fake_tx_pending(uint32_t ifc);

/* Limit interface ifc's transmit queue to capacity frames (0..ADCS_FAKE_QUEUE_LEN), to provoke
 * back-pressure. Returns ADCS_OK; ADCS_E_RANGE. */
adcs_status_t adcs_fake_tx_capacity(uint32_t ifc, uint32_t capacity);

/* Make the next n sends on interface ifc fail as the OS would (ADCS_E_IO, tx_errors). */
adcs_status_t adcs_fake_tx_fail_next(uint32_t ifc, uint32_t n);

/* The device name interface ifc was opened with ("" if never opened, NULL for a bad ifc). */
const char *adcs_fake_device(uint32_t ifc);

#endif /* ADCS_PORT_FAKE_H */
