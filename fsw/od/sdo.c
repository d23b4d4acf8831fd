/*
 * The SDO server (adcs/sdo.h). Integer only.
 */
#include <string.h>

#include "adcs/counter.h"
#include "adcs/sdo.h"

void sdo_server_init(sdo_server_t *s)
{
    memset(s, 0, sizeof(*s));
}

static void reply(adcs_can_frame_t *r, uint8_t cmd, uint16_t index, uint8_t sub)
{
    memset(r, 0, sizeof(*r));
    r->id = (uint16_t)SDO_TX_ID;
    r->dlc = 8u;
    r->data[0] = cmd;
    r->data[1] = (uint8_t)(index & 0xFFu);
    r->data[2] = (uint8_t)(index >> 8);
    r->data[3] = sub;
}

static bool abort_reply(sdo_server_t *s, adcs_can_frame_t *r, uint16_t index, uint8_t sub,
                        uint32_t code)
{
    reply(r, 0x80u, index, sub);
    for (uint32_t i = 0u; i < 4u; i++) {
        r->data[4u + i] = (uint8_t)(code >> (8u * i));
    }
    s->state = SDO_IDLE;
    s->e = 0;
    s->last_abort = code;
    s->cnt.aborts_sent = adcs_sat_inc_u32(s->cnt.aborts_sent);
    return true;
}

/* The entry a request names, or an abort. */
static const od_entry_t *lookup(const adcs_can_frame_t *f, uint16_t *index, uint8_t *sub,
                                uint32_t *ab)
{
    *index = (uint16_t)(f->data[1] | (f->data[2] << 8));
    *sub = f->data[3];
    const od_entry_t *e = od_find(*index, *sub);
    *ab = e == 0 ? od_missing_abort(*index) : OD_ABORT_NONE;
    return e;
}

static bool initiate_download(sdo_server_t *s, od_ctx_t *od, const adcs_can_frame_t *f,
                              adcs_can_frame_t *r)
{
    uint16_t index;
    uint8_t sub;
    uint32_t ab;
    const od_entry_t *e = lookup(f, &index, &sub, &ab);
    if (e == 0) {
        return abort_reply(s, r, index, sub, ab);
    }
    const uint8_t c = f->data[0];
    const bool expedited = (c & 0x02u) != 0u, sized = (c & 0x01u) != 0u;
    if (expedited) {
        const uint32_t n = sized ? 4u - ((c >> 2) & 0x03u) : e->size;
        if (n > 4u) {
            return abort_reply(s, r, index, sub, OD_ABORT_TOO_LONG);
        }
        ab = od_write(od, e, &f->data[4], n);
        if (ab != OD_ABORT_NONE) {
            return abort_reply(s, r, index, sub, ab);
        }
        s->cnt.downloads = adcs_sat_inc_u32(s->cnt.downloads);
        reply(r, 0x60u, index, sub);
        return true;
    }
    /* Segmented: the size must be indicated and must be the object's. */
    const uint32_t size = (uint32_t)f->data[4] | ((uint32_t)f->data[5] << 8) |
                          ((uint32_t)f->data[6] << 16) | ((uint32_t)f->data[7] << 24);
    if (!sized) {
        return abort_reply(s, r, index, sub, OD_ABORT_LENGTH);
    }
    if (size != e->size) {
        return abort_reply(s, r, index, sub,
                           size > e->size ? OD_ABORT_TOO_LONG : OD_ABORT_TOO_SHORT);
    }
    if (e->access == OD_ACC_RO || e->access == OD_ACC_CONST) {
        return abort_reply(s, r, index, sub, OD_ABORT_READ_ONLY);
    }
    s->state = SDO_DOWNLOAD;
    s->e = e;
    s->toggle = 0u;
    s->size = size;
    s->pos = 0u;
    reply(r, 0x60u, index, sub);
    return true;
}

static bool download_segment(sdo_server_t *s, od_ctx_t *od, const adcs_can_frame_t *f,
                             adcs_can_frame_t *r)
{
    const od_entry_t *e = s->e;
    const uint8_t c = f->data[0];
    const uint8_t t = (uint8_t)((c >> 4) & 1u);
    if (t != s->toggle) {
        return abort_reply(s, r, e->index, e->sub, OD_ABORT_TOGGLE);
    }
    const uint32_t n = 7u - ((c >> 1) & 0x07u);
    if (s->pos + n > s->size) {
        return abort_reply(s, r, e->index, e->sub, OD_ABORT_TOO_LONG);
    }
    memcpy(&s->buf[s->pos], &f->data[1], n);
    s->pos += n;
    reply(r, (uint8_t)(0x20u | (t << 4)), 0u, 0u);
    r->data[1] = r->data[2] = r->data[3] = 0u;
    s->toggle ^= 1u;
    if ((c & 0x01u) != 0u) { /* last segment */
        if (s->pos != s->size) {
            return abort_reply(s, r, e->index, e->sub, OD_ABORT_TOO_SHORT);
        }
        const uint32_t ab = od_write(od, e, s->buf, s->size);
        if (ab != OD_ABORT_NONE) {
            return abort_reply(s, r, e->index, e->sub, ab);
        }
        s->cnt.downloads = adcs_sat_inc_u32(s->cnt.downloads);
        s->state = SDO_IDLE;
        s->e = 0;
    }
    return true;
}

static bool initiate_upload(sdo_server_t *s, od_ctx_t *od, const adcs_can_frame_t *f,
                            adcs_can_frame_t *r)
{
    uint16_t index;
    uint8_t sub;
    uint32_t ab;
    const od_entry_t *e = lookup(f, &index, &sub, &ab);
    if (e == 0) {
        return abort_reply(s, r, index, sub, ab);
    }
    uint32_t len = 0u;
    ab = od_read(od, e, s->buf, sizeof(s->buf), &len);
    if (ab != OD_ABORT_NONE) {
        return abort_reply(s, r, index, sub, ab);
    }
    if (len <= 4u) {
        reply(r, (uint8_t)(0x43u | ((4u - len) << 2)), index, sub);
        memcpy(&r->data[4], s->buf, len);
        s->cnt.uploads = adcs_sat_inc_u32(s->cnt.uploads);
        return true;
    }
    reply(r, 0x41u, index, sub);
    for (uint32_t i = 0u; i < 4u; i++) {
        r->data[4u + i] = (uint8_t)(len >> (8u * i));
    }
    s->state = SDO_UPLOAD;
    s->e = e;
    s->toggle = 0u;
    s->size = len;
    s->pos = 0u;
    return true;
}

static bool upload_segment(sdo_server_t *s, const adcs_can_frame_t *f, adcs_can_frame_t *r)
{
    const od_entry_t *e = s->e;
    const uint8_t t = (uint8_t)((f->data[0] >> 4) & 1u);
    if (t != s->toggle) {
        return abort_reply(s, r, e->index, e->sub, OD_ABORT_TOGGLE);
    }
    const uint32_t left = s->size - s->pos;
    const uint32_t n = left < 7u ? left : 7u;
    const bool last = n == left;
    memset(r, 0, sizeof(*r));
    r->id = (uint16_t)SDO_TX_ID;
    r->dlc = 8u;
    r->data[0] = (uint8_t)((t << 4) | ((7u - n) << 1) | (last ? 1u : 0u));
    memcpy(&r->data[1], &s->buf[s->pos], n);
    s->pos += n;
    s->toggle ^= 1u;
    if (last) {
        s->cnt.uploads = adcs_sat_inc_u32(s->cnt.uploads);
        s->state = SDO_IDLE;
        s->e = 0;
    }
    return true;
}

bool sdo_server_rx(sdo_server_t *s, od_ctx_t *od, const adcs_can_frame_t *req, uint64_t now_us,
                   adcs_can_frame_t *resp)
{
    if (s == 0 || od == 0 || req == 0 || resp == 0) {
        return false;
    }
    s->cnt.requests = adcs_sat_inc_u32(s->cnt.requests);
    if (req->dlc != 8u) {
        /* CiA 301: SDO frames are 8 bytes; a short one cannot be parsed. */
        s->cnt.bad_frames = adcs_sat_inc_u32(s->cnt.bad_frames);
        const uint16_t index = req->dlc >= 3u ? (uint16_t)(req->data[1] | (req->data[2] << 8)) : 0u;
        return abort_reply(s, resp, index, req->dlc >= 4u ? req->data[3] : 0u, OD_ABORT_COMMAND);
    }
    s->t_last_us = now_us;
    const uint8_t ccs = (uint8_t)(req->data[0] >> 5);
    if (ccs == 4u) { /* the client aborts */
        s->cnt.aborts_rx = adcs_sat_inc_u32(s->cnt.aborts_rx);
        s->state = SDO_IDLE;
        s->e = 0;
        return false;
    }
    if (ccs == 0u && s->state == SDO_DOWNLOAD) {
        return download_segment(s, od, req, resp);
    }
    if (ccs == 3u && s->state == SDO_UPLOAD) {
        return upload_segment(s, req, resp);
    }
    /* A new initiate ends a transfer in progress (the client gave up on it). */
    s->state = SDO_IDLE;
    s->e = 0;
    if (ccs == 1u) {
        return initiate_download(s, od, req, resp);
    }
    if (ccs == 2u) {
        return initiate_upload(s, od, req, resp);
    }
    const uint16_t index = (uint16_t)(req->data[1] | (req->data[2] << 8));
    return abort_reply(s, resp, index, req->data[3], OD_ABORT_COMMAND);
}

bool sdo_server_poll(sdo_server_t *s, uint64_t now_us, adcs_can_frame_t *resp)
{
    if (s == 0 || resp == 0 || s->state == SDO_IDLE || now_us < s->t_last_us ||
        now_us - s->t_last_us <= SDO_TIMEOUT_US) {
        return false;
    }
    s->cnt.timeouts = adcs_sat_inc_u32(s->cnt.timeouts);
    const od_entry_t *e = s->e;
    return abort_reply(s, resp, e != 0 ? e->index : 0u, e != 0 ? e->sub : 0u, OD_ABORT_TIMEOUT);
}
