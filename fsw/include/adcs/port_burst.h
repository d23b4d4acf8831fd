/*
 * The burst functions of adcs/port.h for a port without batched I/O (the host fakes, the
 * microcontroller): frame by frame through the port's own single-frame functions, with the
 * same contract. A port includes this in the one file that defines its burst functions.
 */
#ifndef ADCS_PORT_BURST_H
#define ADCS_PORT_BURST_H

#include "adcs/port.h"

static inline adcs_status_t adcs_port_burst_send_each(uint32_t ifc, const adcs_can_frame_t *frames,
                                                      uint32_t n, uint32_t timeout_us,
                                                      uint32_t *n_sent)
{
    if (n_sent == 0 || (frames == 0 && n > 0u)) {
        return ADCS_E_NULL;
    }
    *n_sent = 0u;
    for (uint32_t k = 0u; k < n; k++) {
        const adcs_status_t st = adcs_can_frame_check(&frames[k]);
        if (st != ADCS_OK) {
            return st;
        }
    }
    for (uint32_t k = 0u; k < n; k++) {
        const adcs_status_t st = adcs_port_can_send(ifc, &frames[k], timeout_us);
        if (st != ADCS_OK) {
            return st;
        }
        (*n_sent)++;
    }
    return ADCS_OK;
}

static inline adcs_status_t adcs_port_burst_recv_each(uint32_t ifc, adcs_can_frame_t *frames,
                                                      uint32_t cap, uint32_t *n,
                                                      uint32_t timeout_us)
{
    if (n == 0 || frames == 0) {
        return ADCS_E_NULL;
    }
    *n = 0u;
    if (cap == 0u) {
        return ADCS_E_RANGE;
    }
    adcs_status_t st = adcs_port_can_recv(ifc, &frames[0], timeout_us);
    if (st != ADCS_OK) {
        return st;
    }
    *n = 1u;
    while (*n < cap && adcs_port_can_recv(ifc, &frames[*n], 0u) == ADCS_OK) {
        (*n)++;
    }
    return ADCS_OK;
}

#endif /* ADCS_PORT_BURST_H */
