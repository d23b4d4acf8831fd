/*
 * The links of the lock-step harness to the flight node (hil/harness.h):
 *  - hil_link_node: the flight node in this process (adcs-sil, tests);
 *  - hil_link_socket: the flight node across a SocketCAN bus (adcs-plant): one batched send of
 *    the burst, then batched receives until the closing frame or a bounded wait (the wall
 *    clock: a lock-step miss when it expires).
 */
#ifndef HIL_LINK_H
#define HIL_LINK_H

#include "adcs/fsw_node.h"
#include "hil/harness.h"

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
