/*
 * The ground node: an SDO client (CiA 301) of the onboard computer's object dictionary, the
 * NMT command that starts it, and the upload of a whole flight parameter set (every entry of
 * the generated dictionary, adcs/od_gen.h, then the commit 0x2F00:1). It knows frames only:
 * what carries a request and brings back its reply is the caller's transport, so the same
 * client serves the harness (hil/harness.h: requests through the bus model, in simulated
 * time) and a ground tool on a SocketCAN bus (a transport that sends on 0x601 and waits,
 * bounded, for 0x581).
 *
 * Requests (adcs/sdo.h has the layout): expedited download up to 4 bytes, segmented above
 * (initiate with the size indicated, then segments of 7 bytes with the toggle bit), and the
 * expedited upload request that asks whether a node answers at all.
 */
#ifndef HIL_SDO_CLIENT_H
#define HIL_SDO_CLIENT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/od_gen.h"
#include "adcs/status.h"

/* What a request that got no reply returns instead of an abort code. */
#define HIL_SDO_NO_REPLY 0xFFFFFFFFu

/* Sends req (0x601, dlc 8) and waits for the node's reply; true with *reply filled when one
 * came. */
typedef bool (*hil_sdo_xfer_fn)(void *ctx, const adcs_can_frame_t *req, adcs_can_frame_t *reply);

typedef struct {
    hil_sdo_xfer_fn xfer;
    void *ctx;
    uint64_t replies;           /* requests answered */
    uint64_t aborts;            /* transfers that failed (an abort or no reply) */
    uint32_t last_abort;        /* the last failure: its abort code (or HIL_SDO_NO_REPLY) ... */
    uint16_t abort_index;       /* ... and its object */
    uint8_t abort_sub;
} hil_sdo_client_t;

void hil_sdo_client_init(hil_sdo_client_t *c, hil_sdo_xfer_fn xfer, void *ctx);

/* One request and its reply. Returns 0, the abort code of an abort reply, or
 * HIL_SDO_NO_REPLY. */
uint32_t hil_sdo_request(hil_sdo_client_t *c, const uint8_t req[8], adcs_can_frame_t *reply);

/* Writes n bytes to (index, sub). ADCS_OK, ADCS_E_IO (aborted: the code in the message) or
 * ADCS_E_TIMEOUT (no reply), with a message naming the object in err. */
adcs_status_t hil_sdo_download(hil_sdo_client_t *c, uint16_t index, uint8_t sub, const uint8_t *v,
                               uint32_t n, char *err, size_t cap);

/* Does the node answer SDO at all? (an upload request of its device type, 0x1000) */
bool hil_sdo_probe(hil_sdo_client_t *c);

/* Writes every parameter of p (the records with a packed view, the uplink and the
 * calibrations, as whole sets by segmented transfer) and commits the set (0x2F00:1). ADCS_OK,
 * or the first failure as hil_sdo_download says it (the commit's refusal named). */
adcs_status_t hil_sdo_upload_params(hil_sdo_client_t *c, const fsw_params_t *p, char *err,
                                    size_t cap);

/* The NMT frame that starts node (enters OPERATIONAL). */
void hil_nmt_start_frame(adcs_can_frame_t *f, uint8_t node);

#endif /* HIL_SDO_CLIENT_H */
