/*
 * The SDO server (adcs/sdo.h) on its own, against the dictionary (adcs/od.h) with a parameter
 * shadow: segmented upload and download of a packed record (0x2601, the orbit uplink, a DOMAIN
 * of more than 4 bytes) byte for byte, and every abort the header's protocol names: toggle
 * not alternated, too many or too few bytes, a segmented initiate without its size or with the
 * wrong one, a read-only object, an expedited write of an object longer than 4 bytes, an
 * unknown command specifier, a short frame; the client's abort; the idle timeout; a new
 * initiate ending a transfer. Each reply's command byte and abort code as CiA 301 lays them out.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/od.h"
#include "adcs/sdo.h"

static sdo_server_t srv;
static fsw_params_t shadow;
static od_ctx_t od;
static uint64_t now;

static void setup_all(void)
{
    sdo_server_init(&srv);
    shadow = fsw_params_default;
    od = (od_ctx_t){.shadow = &shadow, .preop = true};
    now = 1000000u;
}

/* One request; returns whether a reply came, in *r. */
static bool req(adcs_can_frame_t *r, uint8_t dlc, uint8_t c, uint16_t index, uint8_t sub,
                const uint8_t d4[4])
{
    adcs_can_frame_t f = {.id = SDO_RX_ID, .dlc = dlc};
    f.data[0] = c;
    f.data[1] = (uint8_t)index;
    f.data[2] = (uint8_t)(index >> 8);
    f.data[3] = sub;
    if (d4 != NULL) {
        memcpy(&f.data[4], d4, 4);
    }
    now += 1000u;
    memset(r, 0xEE, sizeof(*r));
    return sdo_server_rx(&srv, &od, &f, now, r);
}

static bool segment(adcs_can_frame_t *r, uint8_t c, const uint8_t *d, uint32_t n)
{
    adcs_can_frame_t f = {.id = SDO_RX_ID, .dlc = 8u};
    f.data[0] = c;
    if (d != NULL) {
        memcpy(&f.data[1], d, n);
    }
    now += 1000u;
    return sdo_server_rx(&srv, &od, &f, now, r);
}

static uint32_t abort_of(const adcs_can_frame_t *r)
{
    assert_int_equal(r->id, SDO_TX_ID);
    assert_int_equal(r->data[0], 0x80u);
    return (uint32_t)r->data[4] | ((uint32_t)r->data[5] << 8) | ((uint32_t)r->data[6] << 16) |
           ((uint32_t)r->data[7] << 24);
}

static const uint8_t *le32(uint32_t v)
{
    static uint8_t b[4];
    for (int i = 0; i < 4; i++) {
        b[i] = (uint8_t)(v >> (8 * i));
    }
    return b;
}

/* The whole object uploaded in segments; returns its length. */
static uint32_t upload(uint16_t index, uint8_t sub, uint8_t *out, uint32_t cap)
{
    adcs_can_frame_t r;
    assert_true(req(&r, 8u, 0x40u, index, sub, NULL));
    assert_int_equal(r.data[0], 0x41u); /* segmented, size indicated */
    assert_int_equal(r.data[1] | (r.data[2] << 8), index);
    assert_int_equal(r.data[3], sub);
    const uint32_t size = r.data[4] | ((uint32_t)r.data[5] << 8) | ((uint32_t)r.data[6] << 16) |
                          ((uint32_t)r.data[7] << 24);
    assert_true(size > 4u && size <= cap);
    uint32_t pos = 0u;
    for (uint8_t t = 0u;; t ^= 1u) {
        assert_true(segment(&r, (uint8_t)(0x60u | (t << 4)), NULL, 0u));
        assert_int_equal((r.data[0] >> 4) & 1u, t);
        const uint32_t n = 7u - ((r.data[0] >> 1) & 7u);
        memcpy(&out[pos], &r.data[1], n);
        pos += n;
        if (r.data[0] & 1u) {
            break;
        }
        assert_int_equal(n, 7u);
    }
    assert_int_equal(pos, size);
    assert_int_equal(srv.state, SDO_IDLE);
    return size;
}

static void test_segmented_round_trip(void **state)
{
    (void)state;
    setup_all();
    const od_entry_t *e = od_find(0x2601u, 0u);
    assert_non_null(e);
    uint8_t buf[OD_DOMAIN_MAX], ref[OD_DOMAIN_MAX];
    uint32_t len = 0u;
    assert_int_equal(od_read(&od, e, ref, sizeof ref, &len), OD_ABORT_NONE);
    const uint32_t n = upload(0x2601u, 0u, buf, sizeof buf);
    assert_int_equal(n, len);
    assert_int_equal(n, e->size);
    assert_memory_equal(buf, ref, n);
    assert_int_equal(srv.cnt.uploads, 1u);
    /* the same bytes downloaded in segments: written once, at the last segment */
    adcs_can_frame_t r;
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    assert_int_equal(r.data[0], 0x60u);
    assert_int_equal(srv.state, SDO_DOWNLOAD);
    uint32_t pos = 0u;
    for (uint8_t t = 0u; pos < n; t ^= 1u) {
        const uint32_t k = n - pos < 7u ? n - pos : 7u;
        const bool last = pos + k == n;
        assert_true(segment(&r, (uint8_t)((t << 4) | ((7u - k) << 1) | (last ? 1u : 0u)), &buf[pos], k));
        assert_int_equal(r.data[0], (uint8_t)(0x20u | (t << 4)));
        assert_int_equal(r.data[1] | r.data[2] | r.data[3], 0u); /* reserved: 0 */
        pos += k;
        assert_int_equal(srv.cnt.downloads, last ? 1u : 0u);
    }
    assert_int_equal(srv.state, SDO_IDLE);
    assert_memory_equal(&shadow, &fsw_params_default, sizeof shadow);
    assert_int_equal(srv.cnt.aborts_sent, 0u);
}

static void test_aborts(void **state)
{
    (void)state;
    setup_all();
    adcs_can_frame_t r;
    const od_entry_t *e = od_find(0x2601u, 0u);
    const uint32_t n = e->size;
    uint8_t seven[7] = {0};
    /* segmented initiate without the size, or with another size */
    assert_true(req(&r, 8u, 0x20u, 0x2601u, 0u, le32(n)));
    assert_int_equal(abort_of(&r), OD_ABORT_LENGTH);
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n + 1u)));
    assert_int_equal(abort_of(&r), OD_ABORT_TOO_LONG);
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n - 1u)));
    assert_int_equal(abort_of(&r), OD_ABORT_TOO_SHORT);
    /* a constant object (0x1000 device type) written segmented */
    assert_true(req(&r, 8u, 0x21u, 0x1000u, 0u, le32(4u)));
    assert_int_equal(abort_of(&r), OD_ABORT_READ_ONLY);
    /* an expedited write of an object longer than 4 bytes (size not indicated) */
    assert_true(req(&r, 8u, 0x22u, 0x2601u, 0u, le32(0u)));
    assert_int_equal(abort_of(&r), OD_ABORT_TOO_LONG);
    /* an object that does not exist */
    assert_true(req(&r, 8u, 0x40u, 0x5FFFu, 0u, NULL));
    assert_int_equal(abort_of(&r), OD_ABORT_NO_OBJECT);
    /* a download initiate while an upload is in progress ends the upload and starts the
     * download (it is not taken for an upload segment) */
    assert_true(req(&r, 8u, 0x40u, 0x2601u, 0u, NULL));
    assert_int_equal(srv.state, SDO_UPLOAD);
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    assert_int_equal(r.data[0], 0x60u);
    assert_int_equal(srv.state, SDO_DOWNLOAD);
    assert_true(req(&r, 8u, 0x40u, 0x1017u, 0u, NULL)); /* and back to idle */
    assert_true(req(&r, 8u, 0x23u, 0x5FFFu, 0u, le32(1u)));
    assert_int_equal(abort_of(&r), OD_ABORT_NO_OBJECT);
    /* a download segment with the toggle bit not alternated (the first must carry 0) */
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    assert_true(segment(&r, 0x10u, seven, 7u));
    assert_int_equal(abort_of(&r), OD_ABORT_TOGGLE);
    /* more bytes than announced */
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    uint8_t t = 0u;
    uint32_t pos = 0u;
    for (; pos + 7u <= n; pos += 7u, t ^= 1u) {
        assert_true(segment(&r, (uint8_t)(t << 4), seven, 7u));
    }
    assert_true(segment(&r, (uint8_t)(t << 4), seven, 7u)); /* 7 > what is left */
    assert_int_equal(abort_of(&r), OD_ABORT_TOO_LONG);
    assert_int_equal(srv.state, SDO_IDLE);
    /* the last segment before the object is complete */
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    assert_true(segment(&r, 0x01u, seven, 7u));
    assert_int_equal(abort_of(&r), OD_ABORT_TOO_SHORT);
    assert_memory_equal(&shadow, &fsw_params_default, sizeof shadow); /* nothing half written */
    /* an upload segment with the wrong toggle */
    assert_true(req(&r, 8u, 0x40u, 0x2601u, 0u, NULL));
    assert_true(segment(&r, 0x70u, NULL, 0u));
    assert_int_equal(abort_of(&r), OD_ABORT_TOGGLE);
    /* command specifiers 5..7, and a segment with no transfer, are not valid */
    for (uint8_t ccs = 5u; ccs <= 7u; ccs++) {
        assert_true(req(&r, 8u, (uint8_t)(ccs << 5), 0x2601u, 0u, NULL));
        assert_int_equal(abort_of(&r), OD_ABORT_COMMAND);
    }
    assert_true(segment(&r, 0x00u, seven, 7u));
    assert_int_equal(abort_of(&r), OD_ABORT_COMMAND);
    assert_true(segment(&r, 0x60u, NULL, 0u));
    assert_int_equal(abort_of(&r), OD_ABORT_COMMAND);
    /* a short frame: the index and sub-index it has are named */
    assert_true(req(&r, 3u, 0x40u, 0x2601u, 0u, NULL));
    assert_int_equal(abort_of(&r), OD_ABORT_COMMAND);
    assert_int_equal(r.data[1] | (r.data[2] << 8), 0x2601);
    assert_int_equal(r.data[3], 0u); /* no sub-index in 3 bytes */
    assert_true(req(&r, 7u, 0x40u, 0x2601u, 0x05u, NULL));
    assert_int_equal(abort_of(&r), OD_ABORT_COMMAND);
    assert_int_equal(r.data[3], 0x05u); /* its sub-index, not its command byte */
    assert_true(req(&r, 2u, 0x40u, 0x2601u, 0u, NULL));
    assert_int_equal(r.data[1] | (r.data[2] << 8), 0);
    assert_int_equal(srv.cnt.bad_frames, 3u);
    assert_int_equal(srv.last_abort, OD_ABORT_COMMAND);
    assert_int_equal(srv.cnt.downloads, 0u);
    assert_int_equal(srv.cnt.uploads, 1u); /* the expedited read of 0x1017 only */
}

static void test_client_abort_timeout_and_restart(void **state)
{
    (void)state;
    setup_all();
    adcs_can_frame_t r;
    const uint32_t n = od_find(0x2601u, 0u)->size;
    /* the client aborts: no reply, the transfer ends */
    assert_true(req(&r, 8u, 0x40u, 0x2601u, 0u, NULL));
    assert_false(req(&r, 8u, 0x80u, 0x2601u, 0u, le32(OD_ABORT_GENERAL)));
    assert_int_equal(srv.state, SDO_IDLE);
    assert_int_equal(srv.cnt.aborts_rx, 1u);
    /* idle past SDO_TIMEOUT_US: aborted once by the poll, not before */
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    const uint64_t t0 = now;
    assert_false(sdo_server_poll(&srv, t0 + SDO_TIMEOUT_US, &r));
    assert_false(sdo_server_poll(&srv, t0 - 1u, &r)); /* a clock before the last request */
    assert_true(sdo_server_poll(&srv, t0 + SDO_TIMEOUT_US + 1u, &r));
    assert_int_equal(abort_of(&r), OD_ABORT_TIMEOUT);
    assert_int_equal(r.data[1] | (r.data[2] << 8), 0x2601);
    assert_int_equal(srv.cnt.timeouts, 1u);
    assert_false(sdo_server_poll(&srv, t0 + 2u * SDO_TIMEOUT_US, &r)); /* idle now */
    /* a new initiate ends a transfer in progress: an expedited read answers */
    assert_true(req(&r, 8u, 0x21u, 0x2601u, 0u, le32(n)));
    assert_true(req(&r, 8u, 0x40u, 0x1017u, 0u, NULL));
    assert_int_equal(r.data[0], 0x4Bu); /* expedited, 2 bytes: the heartbeat [ms] */
    assert_int_equal(r.data[4] | (r.data[5] << 8), fsw_params_default.heartbeat_ms);
    assert_int_equal(srv.state, SDO_IDLE);
    /* NULL arguments: no reply */
    adcs_can_frame_t f = {.id = SDO_RX_ID, .dlc = 8u};
    assert_false(sdo_server_rx(NULL, &od, &f, now, &r));
    assert_false(sdo_server_rx(&srv, NULL, &f, now, &r));
    assert_false(sdo_server_rx(&srv, &od, NULL, now, &r));
    assert_false(sdo_server_rx(&srv, &od, &f, now, NULL));
    assert_false(sdo_server_poll(NULL, now, &r));
    assert_false(sdo_server_poll(&srv, now, NULL));
}

/* The first entry of a source with an access other than WO (NULL if none). */
static const od_entry_t *first_of(unsigned src, bool writable)
{
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        if (e->src == src && e->access != OD_ACC_WO && (!writable || e->access == OD_ACC_RW)) {
            return e;
        }
    }
    return NULL;
}

/* The dictionary's functions called directly with what the SDO server never passes: each
 * missing argument, a buffer below the entry, a variable without its callbacks. */
static void test_od_direct_arguments(void **state)
{
    (void)state;
    setup_all();
    const od_entry_t *e = od_find(0x2601u, 0u);
    assert_non_null(e);
    uint8_t buf[OD_DOMAIN_MAX];
    uint32_t len = 0xABCDu;
    assert_int_equal(od_read(NULL, e, buf, sizeof buf, &len), OD_ABORT_GENERAL);
    assert_int_equal(od_read(&od, NULL, buf, sizeof buf, &len), OD_ABORT_GENERAL);
    assert_int_equal(od_read(&od, e, NULL, sizeof buf, &len), OD_ABORT_GENERAL);
    assert_int_equal(od_read(&od, e, buf, sizeof buf, NULL), OD_ABORT_GENERAL);
    assert_int_equal(od_read(&od, e, buf, e->size - 1u, &len), OD_ABORT_GENERAL);
    assert_int_equal(len, 0xABCDu);
    assert_int_equal(od_write(NULL, e, buf, e->size), OD_ABORT_GENERAL);
    assert_int_equal(od_write(&od, NULL, buf, e->size), OD_ABORT_GENERAL);
    assert_int_equal(od_write(&od, e, NULL, e->size), OD_ABORT_GENERAL);
    /* no buffer and no bytes: the length check answers, nothing written */
    const fsw_params_t before = shadow;
    assert_int_equal(od_write(&od, e, NULL, 0u), OD_ABORT_TOO_SHORT);
    assert_memory_equal(&shadow, &before, sizeof shadow);
    assert_int_equal(od_params_check(NULL), 0xFFFFFFFFu);
    /* a node variable with no callbacks: refused both ways */
    const od_entry_t *v = first_of(OD_SRC_VALUE, false);
    assert_non_null(v);
    assert_int_equal(od_read(&od, v, buf, sizeof buf, &len), OD_ABORT_GENERAL);
    const od_entry_t *vw = first_of(OD_SRC_VALUE, true);
    if (vw != NULL) {
        memset(buf, 0, sizeof buf);
        assert_int_equal(od_write(&od, vw, buf, vw->size), OD_ABORT_GENERAL);
    }
    /* a packed record read into a buffer shorter than its sub-objects */
    const od_entry_t *r = first_of(OD_SRC_PACKED, false);
    assert_non_null(r);
    assert_true(r->size > 1u);
    len = 0xABCDu;
    assert_int_equal(od_read(&od, r, buf, r->size - 1u, &len), OD_ABORT_GENERAL);
    assert_int_equal(len, 0xABCDu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segmented_round_trip),
        cmocka_unit_test(test_aborts),
        cmocka_unit_test(test_client_abort_timeout_and_restart),
        cmocka_unit_test(test_od_direct_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
