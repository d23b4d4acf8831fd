/*
 * The common layer of every port (adcs/port.h): each public function checks its arguments and
 * the interface's state, always in the order adcs/port.h gives (interface index, pointers,
 * values, state), and only then calls the port's own implementation (port_impl.h). Part of the
 * common flight library, so every program on every port links the same checks.
 */
#include "port_impl.h"

#include <stddef.h>

/* Every function checks, in this order: the interface index, the pointers, the values, the
 * interface's state. */
static bool bad_ifc(uint32_t ifc)
{
    return ifc >= ADCS_PORT_CAN_MAX_IF;
}

static adcs_status_t check_filters(const adcs_can_filter_t *filters, uint32_t n)
{
    if (n > 0u && filters == NULL) {
        return ADCS_E_NULL;
    }
    if (n > ADCS_PORT_CAN_MAX_FILTERS) {
        return ADCS_E_RANGE;
    }
    for (uint32_t k = 0u; k < n; k++) {
        if (filters[k].id > ADCS_CAN_ID_MAX || filters[k].mask > ADCS_CAN_ID_MAX) {
            return ADCS_E_RANGE;
        }
    }
    return ADCS_OK;
}

/* Longer than ADCS_PORT_CAN_DEVICE_MAX characters? (No byte read past the NUL or the limit.) */
static bool long_device(const char *device)
{
    for (uint32_t k = 0u; k <= ADCS_PORT_CAN_DEVICE_MAX; k++) {
        if (device[k] == '\0') {
            return false;
        }
    }
    return true;
}

adcs_status_t adcs_port_can_open(uint32_t ifc, const char *device,
                                 const adcs_can_filter_t *filters, uint32_t n_filters)
{
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (device == NULL) {
        return ADCS_E_NULL;
    }
    const adcs_status_t st = check_filters(filters, n_filters);
    if (st != ADCS_OK) {
        return st;
    }
    if (long_device(device)) {
        return ADCS_E_RANGE;
    }
    if (adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    return adcs_port_impl_can_open(ifc, device, filters, n_filters);
}

adcs_status_t adcs_port_can_close(uint32_t ifc)
{
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (!adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    adcs_port_impl_can_close(ifc);
    return ADCS_OK;
}

adcs_status_t adcs_port_can_send(uint32_t ifc, const adcs_can_frame_t *frame, uint32_t timeout_us)
{
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    const adcs_status_t st = adcs_can_frame_check(frame);
    if (st != ADCS_OK) {
        return st;
    }
    if (!adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    return adcs_port_impl_can_send(ifc, frame, timeout_us);
}

adcs_status_t adcs_port_can_recv(uint32_t ifc, adcs_can_frame_t *frame, uint32_t timeout_us)
{
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (frame == NULL) {
        return ADCS_E_NULL;
    }
    if (!adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    return adcs_port_impl_can_recv(ifc, frame, timeout_us);
}

adcs_status_t adcs_port_can_send_burst(uint32_t ifc, const adcs_can_frame_t *frames, uint32_t n,
                                       uint32_t timeout_us, uint32_t *n_sent)
{
    if (n_sent != NULL) {
        *n_sent = 0u;
    }
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (n_sent == NULL || (frames == NULL && n > 0u)) {
        return ADCS_E_NULL;
    }
    for (uint32_t k = 0u; k < n; k++) {
        const adcs_status_t st = adcs_can_frame_check(&frames[k]);
        if (st != ADCS_OK) {
            return st;
        }
    }
    if (!adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    return n == 0u ? ADCS_OK : adcs_port_impl_can_send_burst(ifc, frames, n, timeout_us, n_sent);
}

adcs_status_t adcs_port_can_recv_burst(uint32_t ifc, adcs_can_frame_t *frames, uint32_t cap,
                                       uint32_t *n, uint32_t timeout_us)
{
    if (n != NULL) {
        *n = 0u;
    }
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (frames == NULL || n == NULL) {
        return ADCS_E_NULL;
    }
    if (cap == 0u) {
        return ADCS_E_RANGE;
    }
    if (!adcs_port_impl_is_open(ifc)) {
        return ADCS_E_STATE;
    }
    return adcs_port_impl_can_recv_burst(ifc, frames, cap, n, timeout_us);
}

adcs_status_t adcs_port_can_counters(uint32_t ifc, adcs_can_counters_t *out)
{
    if (bad_ifc(ifc)) {
        return ADCS_E_RANGE;
    }
    if (out == NULL) {
        return ADCS_E_NULL;
    }
    adcs_port_impl_can_counters(ifc, out);
    return ADCS_OK;
}

/* The bursts of a port without batched I/O: frame by frame (port_impl.h). */
__attribute__((weak)) adcs_status_t adcs_port_impl_can_send_burst(uint32_t ifc,
                                                                  const adcs_can_frame_t *frames,
                                                                  uint32_t n, uint32_t timeout_us,
                                                                  uint32_t *n_sent)
{
    for (uint32_t k = 0u; k < n; k++) {
        const adcs_status_t st = adcs_port_impl_can_send(ifc, &frames[k], timeout_us);
        if (st != ADCS_OK) {
            return st;
        }
        (*n_sent)++;
    }
    return ADCS_OK;
}

__attribute__((weak)) adcs_status_t adcs_port_impl_can_recv_burst(uint32_t ifc,
                                                                  adcs_can_frame_t *frames,
                                                                  uint32_t cap, uint32_t *n,
                                                                  uint32_t timeout_us)
{
    const adcs_status_t st = adcs_port_impl_can_recv(ifc, &frames[0], timeout_us);
    if (st != ADCS_OK) {
        return st;
    }
    *n = 1u;
    while (*n < cap && adcs_port_impl_can_recv(ifc, &frames[*n], 0u) == ADCS_OK) {
        (*n)++;
    }
    return ADCS_OK;
}
