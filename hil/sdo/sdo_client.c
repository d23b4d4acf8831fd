/*
 * The ground node's SDO client (hil/sdo_client.h).
 */
#include <stdio.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"
#include "adcs/od_gen.h"
#include "hil/sdo_client.h"

void hil_sdo_client_init(hil_sdo_client_t *c, hil_sdo_xfer_fn xfer, void *ctx)
{
    memset(c, 0, sizeof(*c));
    c->xfer = xfer;
    c->ctx = ctx;
}

static uint32_t get_u32(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) | ((uint32_t)b[3] << 24);
}

static void put_le(uint8_t *b, uint64_t v, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
}

uint32_t hil_sdo_request(hil_sdo_client_t *c, const uint8_t req[8], adcs_can_frame_t *reply)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_OBC_SDO_RX_FRAME_ID;
    f.dlc = 8u;
    memcpy(f.data, req, 8u);
    if (!c->xfer(c->ctx, &f, reply)) {
        return HIL_SDO_NO_REPLY;
    }
    c->replies++;
    return reply->data[0] == 0x80u ? get_u32(&reply->data[4]) : 0u;
}

static adcs_status_t sdo_fail(hil_sdo_client_t *c, uint16_t index, uint8_t sub, uint32_t code,
                              char *err, size_t cap)
{
    c->aborts++;
    c->last_abort = code;
    c->abort_index = index;
    c->abort_sub = sub;
    if (code == HIL_SDO_NO_REPLY) {
        snprintf(err, cap, "SDO write of 0x%04X:%u: no reply from the flight node", index, sub);
        return ADCS_E_TIMEOUT;
    }
    snprintf(err, cap, "SDO write of 0x%04X:%u aborted: 0x%08X", index, sub, code);
    return ADCS_E_IO;
}

adcs_status_t hil_sdo_download(hil_sdo_client_t *c, uint16_t index, uint8_t sub, const uint8_t *v,
                               uint32_t n, char *err, size_t cap)
{
    uint8_t req[8] = {0};
    adcs_can_frame_t r;
    req[1] = (uint8_t)(index & 0xFFu);
    req[2] = (uint8_t)(index >> 8);
    req[3] = sub;
    if (n <= 4u) {
        req[0] = (uint8_t)(0x23u | ((4u - n) << 2));
        memcpy(&req[4], v, n);
        const uint32_t ab = hil_sdo_request(c, req, &r);
        return ab == 0u && r.data[0] == 0x60u ? ADCS_OK : sdo_fail(c, index, sub, ab, err, cap);
    }
    req[0] = 0x21u; /* initiate, size indicated */
    put_le(&req[4], n, 4u);
    uint32_t ab = hil_sdo_request(c, req, &r);
    if (ab != 0u || r.data[0] != 0x60u) {
        return sdo_fail(c, index, sub, ab, err, cap);
    }
    uint8_t t = 0u;
    for (uint32_t pos = 0u; pos < n;) {
        const uint32_t m = n - pos < 7u ? n - pos : 7u;
        const bool last = pos + m == n;
        memset(req, 0, sizeof(req));
        req[0] = (uint8_t)((t << 4) | ((7u - m) << 1) | (last ? 1u : 0u));
        memcpy(&req[1], &v[pos], m);
        ab = hil_sdo_request(c, req, &r);
        if (ab != 0u || r.data[0] != (uint8_t)(0x20u | (t << 4))) {
            return sdo_fail(c, index, sub, ab, err, cap);
        }
        pos += m;
        t ^= 1u;
    }
    return ADCS_OK;
}

bool hil_sdo_probe(hil_sdo_client_t *c)
{
    const uint8_t req[8] = {0x40u, 0x00u, 0x10u, 0x00u, 0u, 0u, 0u, 0u};
    adcs_can_frame_t r;
    return hil_sdo_request(c, req, &r) != HIL_SDO_NO_REPLY;
}

/* The value of a parameter entry, little-endian, from the set p. */
static uint32_t entry_bytes(const fsw_params_t *p, const od_entry_t *e, uint8_t *buf)
{
    const uint8_t *src = (const uint8_t *)p + e->ref;
    uint64_t v = 0u;
    memcpy(&v, src, e->size); /* little-endian host (x86-64, ARM) */
    put_le(buf, v, e->size);
    return e->size;
}

static bool has_packed_view(uint16_t index)
{
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        if (od_entries[k].src == OD_SRC_PACKED && od_entries[k].ref == index) {
            return true;
        }
    }
    return false;
}

/* The tilt hold's object goes up only for a flight that chooses it (its sub 1), so that a set
 * with the energy law is uploaded frame for frame as before the law existed; the flight keeps
 * its dictionary defaults for it. */
static bool tilt_object_skipped(const fsw_params_t *p, uint16_t index)
{
    return p->tilt_on == 0u && index == OD_IX_TILT_HOLD;
}

adcs_status_t hil_sdo_upload_params(hil_sdo_client_t *c, const fsw_params_t *p, char *err,
                                    size_t cap)
{
    uint8_t buf[OD_DOMAIN_MAX];
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        adcs_status_t st = ADCS_OK;
        if (tilt_object_skipped(p, e->index)) {
            continue;
        }
        if (e->src == OD_SRC_PARAM && !has_packed_view(e->index)) {
            const uint32_t n = entry_bytes(p, e, buf);
            uint8_t def[8];
            /* the fault-management record (0x2900) only where it differs from the defaults
             * the node boots with: a session with the default thresholds sends what it sent
             * before the record existed (tools/flight_digests.py) */
            if (e->index == OD_IX_FDIR && entry_bytes(&fsw_params_default, e, def) == n &&
                memcmp(def, buf, n) == 0) {
                continue;
            }
            st = hil_sdo_download(c, e->index, e->sub, buf, n, err, cap);
        } else if (e->src == OD_SRC_PACKED) {
            /* a whole record in one segmented transfer */
            uint32_t n = 0u;
            for (uint32_t j = 0u; j < OD_N_ENTRIES; j++) {
                if (od_entries[j].index == e->ref && od_entries[j].sub > 0u) {
                    n += entry_bytes(p, &od_entries[j], &buf[n]);
                }
            }
            st = hil_sdo_download(c, e->index, e->sub, buf, n, err, cap);
        }
        if (st != ADCS_OK) {
            return st;
        }
    }
    uint8_t key[4];
    put_le(key, FSW_NODE_COMMIT_KEY, 4u);
    adcs_status_t st = hil_sdo_download(c, OD_IX_COMMIT, OD_SUB_COMMIT, key, 4u, err, cap);
    if (st != ADCS_OK) {
        snprintf(err + strlen(err), cap - strlen(err),
                 " (the commit: the flight software refused the set; read 0x2F00:3)");
    }
    return st;
}

void hil_nmt_start_frame(adcs_can_frame_t *f, uint8_t node)
{
    memset(f, 0, sizeof(*f));
    f->id = ADCS_ICD_NMT_FRAME_ID;
    f->dlc = ADCS_ICD_NMT_LENGTH;
    f->data[0] = FSW_NODE_NMT_START;
    f->data[1] = node;
}
