/*
 * The links of the lock-step clock (hil/lockstep.h) to the flight node:
 *  - hil_link_node: the flight node in this process (adcs-sil, tests);
 *  - hil_link_socket: the flight node across a SocketCAN bus (adcs-plant): one batched send of
 *    the burst, then batched receives until the closing frame or a bounded wait (the wall
 *    clock: a lock-step miss when it expires).
 * The two live in separate objects, so that a program that links only the node link links
 * nothing of the SocketCAN port.
 */
#ifndef HIL_LINK_H
#define HIL_LINK_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/fsw_node.h"
#include "adcs/status.h"

#define HIL_NO_CLOSING 0xFFFFu

/* A frame the link brought back; other: sent by a node outside the model (HIL: a python-can
 * client, a ground tool) and already on the real bus. */
typedef struct {
    adcs_can_frame_t f;
    bool other;
} hil_rx_t;

typedef struct {
    /* Sends burst[0..n-1] to the flight node in that order, then collects frames until one
     * with identifier closing has come (HIL_NO_CLOSING: collect what is there and return).
     * Returns ADCS_OK, ADCS_E_TIMEOUT (the closing frame did not come within the link's bound),
     * ADCS_E_FULL (rx too small: the rest dropped), ADCS_E_IO. */
    adcs_status_t (*exchange)(void *ctx, const adcs_can_frame_t *burst, uint32_t n,
                              uint16_t closing, hil_rx_t *rx, uint32_t cap, uint32_t *n_rx);
    void *ctx;
} hil_link_t;

hil_link_t hil_link_node(fsw_node_t *node);

typedef struct {
    uint32_t ifc;               /* the port interface (adcs/port.h), open */
    uint32_t timeout_us;        /* the bounded wait for a closing frame [us, wall] */
    uint64_t sent, received;    /* frames */
    uint64_t send_failures;     /* frames the port refused */
    uint64_t recv_calls, send_calls;
} hil_link_socket_t;

hil_link_t hil_link_socket(hil_link_socket_t *s);

#endif /* HIL_LINK_H */
