/*
 * The SDO server of the onboard computer (CiA 301): requests on 0x600 + node (0x601), replies
 * on 0x580 + node (0x581), one transfer at a time. Expedited and segmented download (write)
 * and upload (read); block transfers are answered with OD_ABORT_COMMAND. A segmented
 * download is buffered and written when its last segment has come, so an object is never
 * half written; a transfer idle for longer than SDO_TIMEOUT_US is aborted (OD_ABORT_TIMEOUT).
 *
 * Frame layout (byte 0 the command specifier; index little-endian in bytes 1-2, sub-index in
 * byte 3 for initiate and abort frames):
 *   client initiate download  001 0 nn e s   data (expedited, 4 - nn bytes) or size (s = 1)
 *   client download segment   000 t nnn c    7 - nnn data bytes, c: last
 *   client initiate upload    010 00000
 *   client upload segment     011 t 0000
 *   abort (either side)       100 00000      abort code, little-endian, bytes 4-7
 *   server initiate download  011 00000
 *   server download segment   001 t 0000
 *   server initiate upload    010 0 nn e s   expedited data, or the size (s = 1, e = 0)
 *   server upload segment     000 t nnn c
 */
#ifndef ADCS_SDO_H
#define ADCS_SDO_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/od.h"
#include "adcs/can_frame.h"

#define SDO_RX_ID (0x600u + OD_NODE_ID)
#define SDO_TX_ID (0x580u + OD_NODE_ID)

/* A segmented transfer idle this long is aborted [us]. */
#ifndef SDO_TIMEOUT_US
#define SDO_TIMEOUT_US 1000000u
#endif

typedef enum {
    SDO_IDLE = 0,
    SDO_DOWNLOAD = 1,   /* segmented download in progress */
    SDO_UPLOAD = 2,     /* segmented upload in progress */
} sdo_state_t;

typedef struct {
    uint32_t requests;      /* request frames taken */
    uint32_t downloads;     /* objects written */
    uint32_t uploads;       /* objects read */
    uint32_t aborts_sent;   /* transfers this server aborted */
    uint32_t aborts_rx;     /* transfers the client aborted */
    uint32_t timeouts;      /* ... of them for idling */
    uint32_t bad_frames;    /* requests of the wrong length */
} sdo_counters_t;

typedef struct {
    sdo_state_t state;
    const od_entry_t *e;
    uint8_t toggle;             /* the toggle bit the next segment must carry */
    uint32_t size, pos;
    uint8_t buf[OD_DOMAIN_MAX];
    uint64_t t_last_us;
    uint32_t last_abort;        /* the last abort code sent */
    sdo_counters_t cnt;         /* saturating */
} sdo_server_t;

void sdo_server_init(sdo_server_t *s);

/* Takes one request frame (id SDO_RX_ID) at now_us. Returns true with *resp filled (id
 * SDO_TX_ID, dlc 8) when a reply is due: every request gets one, except a client's abort. */
bool sdo_server_rx(sdo_server_t *s, od_ctx_t *od, const adcs_can_frame_t *req, uint64_t now_us,
                   adcs_can_frame_t *resp);

/* Aborts a transfer idle since before now_us - SDO_TIMEOUT_US. Returns true with *resp filled
 * when an abort frame is due. */
bool sdo_server_poll(sdo_server_t *s, uint64_t now_us, adcs_can_frame_t *resp);

#endif /* ADCS_SDO_H */
