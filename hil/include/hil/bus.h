/*
 * An in-process CAN bus with SocketCAN's semantics, for the software-in-the-loop runner and
 * tests: every node sees every frame the other nodes send (the sender does not receive its
 * own, as a raw socket without CAN_RAW_RECV_OWN_MSGS), in one global order, each stamped with
 * the simulated time its transmission completed.
 *
 * A node sends a frame with t_us = the time it is ready to go. The bus transmits one frame at
 * a time at 1 Mbit/s: among the frames ready when the bus becomes free, the lowest identifier
 * wins arbitration (ties: first sent); a frame takes 47 + 8 dlc bit times (stuff bits not
 * modelled). So the order and the stamps are deterministic functions of what was sent.
 * Every delivered frame can be written to a candump -L log ("(s.us) ifname ID#DATA").
 * Fixed-size storage, no heap.
 */
#ifndef HIL_BUS_H
#define HIL_BUS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/can_frame.h"
#include "adcs/status.h"

#define HIL_BUS_QUEUE 256u
#define HIL_BUS_MAX_NODES 8u

typedef void (*hil_bus_rx_fn)(void *ctx, const adcs_can_frame_t *f);

typedef struct {
    adcs_can_frame_t f;
    uint64_t seq;
    uint32_t src;
} hil_bus_pending_t;

typedef struct {
    hil_bus_pending_t q[HIL_BUS_QUEUE];
    uint32_t n;
    uint64_t seq;
    uint64_t free_us;           /* the bus is idle from here on */
    uint32_t bitrate;           /* [bit/s] */
    struct {
        hil_bus_rx_fn fn;
        void *ctx;
    } node[HIL_BUS_MAX_NODES];
    uint32_t n_nodes;
    FILE *log;
    char ifname[16];
    uint64_t delivered;
    uint64_t dropped;           /* sends refused: queue full or malformed */
    uint64_t busy_us;           /* total transmission time (bus load) */
    uint32_t count_by_id[0x800];
} hil_bus_t;

/* Initialise; log may be NULL (no log), ifname is the interface name written in the log. */
void hil_bus_init(hil_bus_t *b, FILE *log, const char *ifname);
/* Attach a node; returns its index (the src of its sends), or -1 when full. */
int hil_bus_attach(hil_bus_t *b, hil_bus_rx_fn fn, void *ctx);
/* Queue a frame of node src, ready at f->t_us. Returns ADCS_OK, ADCS_E_RANGE (id/dlc/src),
 * ADCS_E_FULL (queue full: counted in dropped). */
adcs_status_t hil_bus_send(hil_bus_t *b, uint32_t src, const adcs_can_frame_t *f);
/* Completion time of the frame that would be delivered next; false when nothing is queued. */
bool hil_bus_peek_us(const hil_bus_t *b, uint64_t *t_us);
/* Transmit the next frame: stamp, log, hand to every node but its sender. False if empty. */
bool hil_bus_deliver_one(hil_bus_t *b);
/* Bit time of one frame [us] at the bus bit rate. */
uint64_t hil_bus_frame_us(const hil_bus_t *b, uint8_t dlc);
/* Write one frame as a candump -L line. */
void hil_candump_write(FILE *out, const char *ifname, const adcs_can_frame_t *f);

#endif /* HIL_BUS_H */
