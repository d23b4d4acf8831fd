/*
 * The socket link (hil/link.h): the burst in one batched send, the answer in batched
 * receives until the closing frame. Frames of identifiers the onboard computer does not send
 * come from another node on the bus (a ground tool): they are returned marked as such.
 */
#include "adcs/port.h"
#include "hil/harness.h"
#include "hil/link.h"

#define RX_BATCH 64u
#define MAX_WAITS 64u /* receives per exchange before the wait counts as expired */

static adcs_status_t socket_exchange(void *ctx, const adcs_can_frame_t *burst, uint32_t n,
                                     uint16_t closing, hil_rx_t *rx, uint32_t cap, uint32_t *n_rx)
{
    hil_link_socket_t *s = ctx;
    *n_rx = 0u;
    uint32_t sent = 0u;
    adcs_status_t st = ADCS_OK;
    if (n > 0u) {
        st = adcs_port_can_send_burst(s->ifc, burst, n, 20000u, &sent);
        s->send_calls++;
        s->sent += sent;
        s->send_failures += n - sent;
        if (st != ADCS_OK) {
            return ADCS_E_IO;
        }
    }
    /* Without a closing frame: what is there now, no wait. */
    const bool wait = closing != HIL_NO_CLOSING;
    uint64_t deadline = 0u;
    for (uint32_t w = 0u; w < MAX_WAITS; w++) {
        adcs_can_frame_t f[RX_BATCH];
        uint32_t m = 0u;
        uint32_t timeout = wait ? s->timeout_us : 0u;
        if (wait && w > 0u) {
            /* a second wait in one exchange: bound the whole by the wall clock (the first
             * needs no clock read: its own timeout bounds it) */
            const uint64_t now = adcs_port_time_us();
            if (deadline == 0u) {
                deadline = now + s->timeout_us;
            }
            if (now >= deadline) {
                return ADCS_E_TIMEOUT;
            }
            timeout = (uint32_t)(deadline - now);
        }
        const uint32_t room = cap - *n_rx < RX_BATCH ? cap - *n_rx : RX_BATCH;
        if (room == 0u) {
            return ADCS_E_FULL;
        }
        st = adcs_port_can_recv_burst(s->ifc, f, room, &m, timeout);
        s->recv_calls++;
        if (st == ADCS_E_TIMEOUT) {
            return wait ? ADCS_E_TIMEOUT : ADCS_OK;
        }
        if (st != ADCS_OK) {
            return ADCS_E_IO;
        }
        bool closed = false;
        for (uint32_t k = 0u; k < m; k++) {
            rx[*n_rx].f = f[k];
            rx[*n_rx].other = !hil_is_flight_id(f[k].id);
            closed = closed || (f[k].id == closing && !rx[*n_rx].other);
            (*n_rx)++;
        }
        s->received += m;
        if (!wait || closed) {
            return ADCS_OK;
        }
    }
    return ADCS_E_TIMEOUT;
}

hil_link_t hil_link_socket(hil_link_socket_t *s)
{
    return (hil_link_t){socket_exchange, s};
}
