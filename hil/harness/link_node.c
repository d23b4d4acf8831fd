/*
 * The in-process link (hil/link.h): the flight node in this process, as adcs-sil and the
 * tests run it. What the node sends comes back at once; a closing frame it did not send is a
 * timeout, exactly as the socket link would report after its wait.
 */
#include "hil/link.h"

static adcs_status_t node_exchange(void *ctx, const adcs_can_frame_t *burst, uint32_t n,
                                   uint16_t closing, hil_rx_t *rx, uint32_t cap, uint32_t *n_rx)
{
    fsw_node_t *node = ctx;
    adcs_can_frame_t out[64];
    uint32_t n_out = 0u;
    adcs_status_t st = fsw_node_rx(node, 0u, burst, n, out, 64u, &n_out);
    bool closed = closing == HIL_NO_CLOSING;
    uint32_t m = 0u;
    for (uint32_t k = 0u; k < n_out; k++) {
        if (m >= cap) {
            st = ADCS_E_FULL;
            break;
        }
        rx[m].f = out[k];
        rx[m].other = false;
        m++;
        closed = closed || out[k].id == closing;
    }
    *n_rx = m;
    if (st == ADCS_OK && !closed) {
        st = ADCS_E_TIMEOUT;
    }
    return st == ADCS_E_FULL ? ADCS_E_FULL : st;
}

hil_link_t hil_link_node(fsw_node_t *node)
{
    return (hil_link_t){node_exchange, node};
}
