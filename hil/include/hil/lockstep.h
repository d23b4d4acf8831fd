/*
 * The lock-step clock of the harness (hil/harness.h hil_clock_t; ARCHITECTURE.md "Time in a
 * session", lock-step): time is the harness's. Each cycle it sends the flight node the tick
 * (HARNESS_TIME, k, t_k), the boards answer its SYNC, then the command-phase tick at t_k +
 * command phase; the frames the model delivers to the node gather in a burst that goes over
 * the link (hil/link.h) with the tick that ends it, and the link brings back the node's
 * answer up to its closing frame. A cycle without MTQ_CMD is a lock-step miss.
 *
 * Time grants (hil/README.md "Time grants"): the command-phase tick may grant the node time up
 * to the next cycle start when the model will deliver it nothing but the boards' frames before
 * then; the node's cycle-start frames come back with the command phase's answer and go into
 * the model at the next tick. A node that answers a grant without its cycle start does not
 * take grants: two ticks a cycle from then on. --grants off: never granted.
 */
#ifndef HIL_LOCKSTEP_H
#define HIL_LOCKSTEP_H

#include <stdbool.h>
#include <stdint.h>

#include "hil/bus.h"
#include "hil/harness.h"
#include "hil/link.h"

typedef struct {
    hil_link_t link;
    /* the burst being gathered for the flight node, and where the link's answer goes */
    adcs_can_frame_t burst[HIL_BUS_QUEUE];
    uint32_t n_burst;
    bool tick_pending;          /* the burst ends with a tick: exchange when delivered */
    bool tick_grant;            /* ... a tick that grants the next cycle start */
    uint16_t closing;
    uint64_t answer_t_us;       /* the time the answer is stamped with */
    hil_rx_t rx[HIL_BUS_QUEUE];
    bool granting;              /* the exchange under way answers a granted tick */
    adcs_can_frame_t ahead[8];  /* what the node sent ahead for the granted cycle start */
    uint32_t n_ahead;
    uint64_t ahead_t_us;        /* ... and its time */
    bool have_ahead;
    bool grants_off;            /* the node refused a grant: two ticks from then on */
} hil_lockstep_t;

/* The lock-step clock over link, its state in ls (initialised here; one harness each). */
hil_clock_t hil_lockstep_clock(hil_lockstep_t *ls, hil_link_t link);

#endif /* HIL_LOCKSTEP_H */
