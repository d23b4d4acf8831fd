/*
 * What a port implements (fsw/port/<p>/): the machine's side of adcs/port.h. Called only by the
 * common layer (fsw/port/port.c), which has checked every argument and the interface's state
 * as adcs/port.h lists them: ifc < ADCS_PORT_CAN_MAX_IF, pointers not NULL, frames and filters
 * valid, the device name at most ADCS_PORT_CAN_DEVICE_MAX characters, and the interface open
 * (closed for open) as adcs_port_impl_is_open says. A port therefore checks none of that again;
 * it answers only what the machine decides (ADCS_E_IO, ADCS_E_FULL, ADCS_E_TIMEOUT).
 * adcs_port_time_us and adcs_port_sleep_until_us take no argument to check: a port defines them
 * directly.
 */
#ifndef ADCS_PORT_IMPL_H
#define ADCS_PORT_IMPL_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/port.h"

/* Is interface ifc open? */
bool adcs_port_impl_is_open(uint32_t ifc);

/* ifc closed. Returns ADCS_OK or ADCS_E_IO (the device cannot be opened). */
adcs_status_t adcs_port_impl_can_open(uint32_t ifc, const char *device,
                                      const adcs_can_filter_t *filters, uint32_t n_filters);
/* ifc open. */
void adcs_port_impl_can_close(uint32_t ifc);
adcs_status_t adcs_port_impl_can_send(uint32_t ifc, const adcs_can_frame_t *frame,
                                      uint32_t timeout_us);
adcs_status_t adcs_port_impl_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us);
/* The bursts. A port with batched I/O (Linux) defines them; for the others (the mcu, the fake)
 * fsw/port/port.c defines them frame by frame through adcs_port_impl_can_send / _recv, with the
 * same contract, as weak definitions (as the start-up's exception handlers are): a port's own
 * definition replaces them when the linker takes that port's object, which every program does
 * for adcs_port_impl_is_open. */
/* ifc open, n >= 1, every frame checked, *n_sent == 0. */
adcs_status_t adcs_port_impl_can_send_burst(uint32_t ifc, const adcs_can_frame_t *frames,
                                            uint32_t n, uint32_t timeout_us, uint32_t *n_sent);
/* ifc open, cap >= 1, *n == 0. */
adcs_status_t adcs_port_impl_can_recv_burst(uint32_t ifc, adcs_can_frame_t *frames, uint32_t cap,
                                            uint32_t *n, uint32_t timeout_us);
/* ifc in range, open or not. */
void adcs_port_impl_can_counters(uint32_t ifc, adcs_can_counters_t *out);

#endif /* ADCS_PORT_IMPL_H */
