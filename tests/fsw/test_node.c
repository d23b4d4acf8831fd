/*
 * The flight node (adcs/fsw_node.h) and its dictionary (adcs/od.h, adcs/sdo.h), driven frame by
 * frame as a bus would: the SDO server (expedited and segmented transfers, the toggle bit, the
 * timeout, CiA 301 abort codes), the commit (a whole set made active or refused, nothing
 * changed on refusal), NMT (boot-up, start, stop, pre-operational, reset), the lock-step clock
 * rule (frames held until the next HARNESS_TIME tick), the calibration wrapper around the law,
 * and the store and boot-set paths. Runs on the host and on the Cortex-M3 (static storage).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "adcs/drv.h"
#include "adcs/fsw_node.h"
#include "adcs/od.h"
#include "adcs/sdo.h"

#define OUT_CAP 64u

static fsw_node_t node;
static adcs_can_frame_t out[OUT_CAP];
static uint32_t n_out;
static uint64_t clock_us; /* the last tick sent */
/* the laws' number system: every test runs with both bindings (one dictionary, one contract) */
static const fsw_node_binding_t *binding = &fsw_node_binding_fixed;

/* ---- the bus side ------------------------------------------------------------------------- */

static void rx_frames(const adcs_can_frame_t *in, uint32_t n_in)
{
    n_out = 0u;
    assert_int_equal(fsw_node_rx(&node, clock_us, in, n_in, out, OUT_CAP, &n_out), ADCS_OK);
}

static adcs_can_frame_t tick_frame(uint64_t t_us)
{
    adcs_can_frame_t f = {0};
    const struct adcs_icd_harness_time_t ht = {.harness_time_t = t_us};
    f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    assert_true(adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data)) >= 0);
    return f;
}

static void tick(uint64_t t_us)
{
    clock_us = t_us;
    const adcs_can_frame_t f = tick_frame(t_us);
    rx_frames(&f, 1u);
}

static const adcs_can_frame_t *find(uint16_t id)
{
    for (uint32_t k = 0u; k < n_out; k++) {
        if (out[k].id == id) {
            return &out[k];
        }
    }
    return NULL;
}

static uint32_t count(uint16_t id)
{
    uint32_t c = 0u;
    for (uint32_t k = 0u; k < n_out; k++) {
        c += out[k].id == id ? 1u : 0u;
    }
    return c;
}

static void nmt_cmd(uint8_t cmd, uint8_t target)
{
    adcs_can_frame_t f = {0};
    f.id = FSW_NODE_ID_NMT;
    f.dlc = 2u;
    f.data[0] = cmd;
    f.data[1] = target;
    rx_frames(&f, 1u);
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_le32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
}

/* One SDO request; the single reply it must get (an abort frame counts as a reply). */
static adcs_can_frame_t sdo(uint8_t cs, uint16_t index, uint8_t sub, const uint8_t *d4)
{
    adcs_can_frame_t f = {0};
    f.id = SDO_RX_ID;
    f.dlc = 8u;
    f.data[0] = cs;
    f.data[1] = (uint8_t)index;
    f.data[2] = (uint8_t)(index >> 8);
    f.data[3] = sub;
    if (d4 != NULL) {
        memcpy(&f.data[4], d4, 4u);
    }
    rx_frames(&f, 1u);
    assert_int_equal(count(SDO_TX_ID), 1u);
    return *find(SDO_TX_ID);
}

static uint32_t abort_code(const adcs_can_frame_t *r)
{
    return r->data[0] == 0x80u ? le32(&r->data[4]) : 0u;
}

/* Expedited download of size bytes (1..4): 0 or the abort code. */
static uint32_t sdo_write(uint16_t index, uint8_t sub, uint32_t v, uint8_t size)
{
    uint8_t d[4];
    put_le32(d, v);
    const uint8_t cs = (uint8_t)(0x23u | (uint8_t)((4u - size) << 2));
    const adcs_can_frame_t r = sdo(cs, index, sub, d);
    if (r.data[0] == 0x80u) {
        return abort_code(&r);
    }
    assert_int_equal(r.data[0], 0x60u);
    assert_int_equal(r.data[1] | r.data[2] << 8, index);
    assert_int_equal(r.data[3], sub);
    return 0u;
}

/* Expedited upload: 0 with *v, or the abort code. */
static uint32_t sdo_read(uint16_t index, uint8_t sub, uint32_t *v)
{
    const adcs_can_frame_t r = sdo(0x40u, index, sub, NULL);
    if (r.data[0] == 0x80u) {
        return abort_code(&r);
    }
    assert_int_equal(r.data[0] & 0xE3u, 0x43u); /* expedited, size indicated */
    const uint32_t size = 4u - ((r.data[0] >> 2) & 3u);
    uint8_t d[4] = {0};
    memcpy(d, &r.data[4], size);
    *v = le32(d);
    return 0u;
}

static uint32_t commit_set(void)
{
    return sdo_write(OD_IX_COMMIT, OD_SUB_COMMIT, FSW_NODE_COMMIT_KEY, 4u);
}

/* Segmented download of buf[0..len-1] to (index, 0); toggle_fault: the segment whose toggle
 * bit is sent wrong (0: none). 0 or the abort code. */
static uint32_t sdo_write_segmented(uint16_t index, const uint8_t *buf, uint32_t len,
                                    uint32_t toggle_fault)
{
    uint8_t d[4];
    put_le32(d, len);
    adcs_can_frame_t r = sdo(0x21u, index, 0u, d);
    if (r.data[0] == 0x80u) {
        return abort_code(&r);
    }
    assert_int_equal(r.data[0], 0x60u);
    uint8_t t = 0u;
    for (uint32_t pos = 0u, seg = 1u; pos < len; seg++) {
        const uint32_t n = len - pos > 7u ? 7u : len - pos;
        const uint8_t last = pos + n == len ? 1u : 0u;
        const uint8_t tb = seg == toggle_fault ? (uint8_t)(t ^ 1u) : t;
        adcs_can_frame_t f = {0};
        f.id = SDO_RX_ID;
        f.dlc = 8u;
        f.data[0] = (uint8_t)(tb << 4 | (7u - n) << 1 | last);
        memcpy(&f.data[1], &buf[pos], n);
        rx_frames(&f, 1u);
        assert_int_equal(count(SDO_TX_ID), 1u);
        r = *find(SDO_TX_ID);
        if (r.data[0] == 0x80u) {
            return abort_code(&r);
        }
        assert_int_equal(r.data[0], (uint8_t)(0x20u | t << 4));
        t ^= 1u;
        pos += n;
    }
    return 0u;
}

/* Segmented upload of (index, 0) into buf (cap bytes): the length read, or -abort. */
static int64_t sdo_read_segmented(uint16_t index, uint8_t *buf, uint32_t cap)
{
    adcs_can_frame_t r = sdo(0x40u, index, 0u, NULL);
    if (r.data[0] == 0x80u) {
        return -(int64_t)abort_code(&r);
    }
    assert_int_equal(r.data[0], 0x41u); /* segmented, size indicated */
    const uint32_t size = le32(&r.data[4]);
    assert_true(size <= cap);
    uint32_t pos = 0u;
    for (uint8_t t = 0u;; t ^= 1u) {
        adcs_can_frame_t f = {0};
        f.id = SDO_RX_ID;
        f.dlc = 8u;
        f.data[0] = (uint8_t)(0x60u | t << 4);
        rx_frames(&f, 1u);
        r = *find(SDO_TX_ID);
        assert_int_equal(r.data[0] & 0xE0u, 0x00u);
        assert_int_equal((r.data[0] >> 4) & 1u, t);
        const uint32_t n = 7u - ((r.data[0] >> 1) & 7u);
        memcpy(&buf[pos], &r.data[1], n);
        pos += n;
        if (r.data[0] & 1u) {
            break;
        }
    }
    assert_int_equal(pos, size);
    return pos;
}

/* ---- fixtures --------------------------------------------------------------------------- */

static fsw_params_t stored;
static uint32_t stores;

static adcs_status_t store_cb(void *ctx, const fsw_params_t *p)
{
    (void)ctx;
    stored = *p;
    stores++;
    return ADCS_OK;
}

static void boot_node(const fsw_params_t *boot, bool can_store)
{
    const fsw_node_config_t cfg = {
        .clock = FSW_NODE_LOCKSTEP,
        .binding = binding,
        .boot = boot,
        .serial = 0x5E71A1u,
        .store = can_store ? store_cb : NULL,
        .store_ctx = NULL,
    };
    assert_int_equal(fsw_node_init(&node, &cfg), ADCS_OK);
}

static int setup(void **state)
{
    binding = *state == NULL ? &fsw_node_binding_fixed : *state;
    memset(&stored, 0, sizeof(stored));
    stores = 0u;
    clock_us = 0u;
    boot_node(NULL, true);
    /* the node runs the binding asked for (the float runs would otherwise prove nothing) */
    assert_ptr_equal(node.cfg.binding, binding);
    tick(1000000u); /* boot-up */
    return 0;
}

/* ---- tests -------------------------------------------------------------------------------- */

static void test_boot_and_preop_heartbeat(void **state)
{
    (void)state;
    boot_node(NULL, false);
    assert_int_equal(node.nmt, FSW_NMT_BOOT);
    tick(5000000u);
    const adcs_can_frame_t *b = find((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID));
    assert_non_null(b);
    assert_int_equal(b->dlc, 1u);
    assert_int_equal(b->data[0], 0u); /* the boot-up message */
    assert_int_equal(node.nmt, FSW_NMT_PREOP);
    /* the pre-operational heartbeat every 1000 ms (0x1017), state 127; periods slept through
     * are not replayed */
    tick(5900000u);
    assert_null(find((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID)));
    tick(6000000u);
    b = find((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID));
    assert_non_null(b);
    assert_int_equal(b->data[0], 127u);
    tick(9500000u);
    assert_int_equal(count((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID)), 1u);
    tick(9600000u);
    assert_int_equal(count((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID)), 0u);
    tick(10000000u);
    assert_int_equal(count((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID)), 1u);
    /* no flight frames while pre-operational */
    assert_null(find(DRV_ID_SYNC));
}

static void test_identity_and_expedited_reads(void **state)
{
    (void)state;
    uint32_t v = 0u;
    assert_int_equal(sdo_read(0x1018u, 0u, &v), 0u);
    assert_int_equal(v, 4u);
    assert_int_equal(sdo_read(0x1018u, 2u, &v), 0u);
    assert_int_equal(v, OD_PRODUCT_NUMBER);
    assert_int_equal(sdo_read(0x1018u, 4u, &v), 0u);
    assert_int_equal(v, 0x5E71A1u);
    assert_int_equal(sdo_read(0x1017u, 0u, &v), 0u);
    assert_int_equal(v, fsw_params_default.heartbeat_ms);
    assert_int_equal(sdo_read(0x2010u, 1u, &v), 0u);
    assert_int_equal(v, fsw_params_default.cycle_us);
    /* a signed value comes back as its two's complement bits */
    assert_int_equal(sdo_write(0x2700u, 10u, (uint32_t)-1234, 4u), 0u);
    assert_int_equal(sdo_read(0x2700u, 10u, &v), 0u);
    assert_int_equal((int32_t)v, -1234);
    assert_int_equal(node.sdo.cnt.uploads, 6u);
}

/* The identity objects against the node's EDS (fsw/od/adcs_obc.eds, DefaultValue): device type
 * 0x1000 = 0, 0x1018:1 vendor 0, :2 product 0x41444353 ("ADCS"), :3 revision 0x00010000; all
 * read-only (a write is refused, the value kept). */
static void test_identity_against_eds(void **state)
{
    (void)state;
    const struct {
        uint16_t index;
        uint8_t sub;
        uint32_t eds;
    } id[4] = {{0x1000u, 0u, 0x00000000u}, {0x1018u, 1u, 0x00000000u},
               {0x1018u, 2u, 0x41444353u}, {0x1018u, 3u, 0x00010000u}};
    for (int k = 0; k < 4; k++) {
        uint32_t v = 0xDEADBEEFu;
        assert_int_equal(sdo_read(id[k].index, id[k].sub, &v), 0u);
        assert_int_equal(v, id[k].eds);
        assert_int_not_equal(sdo_write(id[k].index, id[k].sub, 0x12345678u, 4u), 0u);
        assert_int_equal(sdo_read(id[k].index, id[k].sub, &v), 0u);
        assert_int_equal(v, id[k].eds);
    }
}

static void test_abort_codes(void **state)
{
    (void)state;
    uint32_t v;
    assert_int_equal(sdo_read(0x6000u, 0u, &v), OD_ABORT_NO_OBJECT);
    assert_int_equal(sdo_read(0x2010u, 42u, &v), OD_ABORT_NO_SUB);
    assert_int_equal(sdo_read(OD_IX_COMMIT, OD_SUB_COMMIT, &v), OD_ABORT_WRITE_ONLY);
    assert_int_equal(sdo_write(0x1018u, 1u, 7u, 4u), OD_ABORT_READ_ONLY);
    assert_int_equal(sdo_write(0x1018u, 0u, 7u, 1u), OD_ABORT_READ_ONLY);
    /* ranges of 0x2010:1 are 10,000..10,000,000 us */
    assert_int_equal(sdo_write(0x2010u, 1u, 9999u, 4u), OD_ABORT_VALUE_LOW);
    assert_int_equal(sdo_write(0x2010u, 1u, 10000001u, 4u), OD_ABORT_VALUE_HIGH);
    assert_int_equal(sdo_write(0x2700u, 10u, (uint32_t)-100001, 4u), OD_ABORT_VALUE_LOW);
    /* a 4-byte object written with 2 bytes, a 1-byte object with 4 */
    assert_int_equal(sdo_write(0x2010u, 1u, 20000u, 2u), OD_ABORT_TOO_SHORT);
    assert_int_equal(sdo_write(0x2000u, 0u, 1u, 4u), OD_ABORT_TOO_LONG);
    /* wrong keys */
    assert_int_equal(sdo_write(OD_IX_COMMIT, OD_SUB_COMMIT, 0x12345678u, 4u), OD_ABORT_VALUE);
    assert_int_equal(sdo_write(OD_IX_STORE, OD_SUB_STORE, FSW_NODE_COMMIT_KEY, 4u), OD_ABORT_VALUE);
    /* block transfers and unknown specifiers */
    assert_int_equal(abort_code((adcs_can_frame_t[]){sdo(0xC0u, 0x2601u, 0u, NULL)}),
                     OD_ABORT_COMMAND);
    assert_int_equal(abort_code((adcs_can_frame_t[]){sdo(0xE0u, 0x2601u, 0u, NULL)}),
                     OD_ABORT_COMMAND);
    /* nothing changed: every refused write left the shadow as it was */
    assert_memory_equal(&node.shadow, &fsw_params_default, sizeof(fsw_params_t));
    /* a request of the wrong length cannot be parsed: aborted, counted */
    adcs_can_frame_t f = {0};
    f.id = SDO_RX_ID;
    f.dlc = 7u;
    f.data[0] = 0x40u;
    f.data[1] = 0x18u;
    f.data[2] = 0x10u;
    rx_frames(&f, 1u);
    assert_int_equal(count(SDO_TX_ID), 1u);
    assert_int_equal(abort_code(find(SDO_TX_ID)), OD_ABORT_COMMAND);
    assert_int_equal(node.sdo.cnt.bad_frames, 1u);
}

/* The dictionary's range tables by width (adcs/od.h): a 64-bit signed and unsigned object from
 * od_ranges64, a 32-bit signed one sign-extended from od_ranges, at and past their bounds. */
static uint32_t od_write_u64(od_ctx_t *od, uint16_t index, uint8_t sub, uint64_t v)
{
    uint8_t b[8];
    for (uint32_t i = 0u; i < 8u; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
    const od_entry_t *e = od_find(index, sub);
    assert_non_null(e);
    return od_write(od, e, b, e->size);
}

static void test_range_tables(void **state)
{
    (void)state;
    fsw_params_t p = fsw_params_default;
    od_ctx_t od = {.shadow = &p, .preop = true};
    /* 0x2800:5 TT at clock 0, INTEGER64 in [-1,577,880,000,000,000, 3,155,760,000,000,000] us */
    assert_int_equal(od_write_u64(&od, 0x2800u, 5u, (uint64_t)-1577880000000000LL), 0u);
    assert_int_equal(od_write_u64(&od, 0x2800u, 5u, (uint64_t)-1577880000000001LL), OD_ABORT_VALUE_LOW);
    assert_int_equal(od_write_u64(&od, 0x2800u, 5u, 3155760000000000ULL), 0u);
    assert_int_equal(od_write_u64(&od, 0x2800u, 5u, 3155760000000001ULL), OD_ABORT_VALUE_HIGH);
    assert_true(p.est_tt0_us == 3155760000000000LL);
    /* 0x2600:8 epoch, INTEGER64 over its whole range */
    assert_int_equal(od_write_u64(&od, 0x2600u, 8u, (uint64_t)INT64_MIN), 0u);
    assert_true(p.up_t_epoch_us == INT64_MIN);
    /* 0x2600:2 mean motion, UNSIGNED64 over its whole range */
    assert_int_equal(od_write_u64(&od, 0x2600u, 2u, UINT64_MAX), 0u);
    assert_true(p.up_n_rev_day_q32 == UINT64_MAX);
    /* 0x2700:10 bias x, INTEGER32 in [-100,000, 100,000] nT: the 32-bit bound sign-extended */
    const od_entry_t *e = od_find(0x2700u, 10u);
    assert_non_null(e);
    const uint8_t lo[4] = {0x60u, 0x79u, 0xFEu, 0xFFu}; /* -100,000 */
    const uint8_t below[4] = {0x5Fu, 0x79u, 0xFEu, 0xFFu};
    assert_int_equal(od_write(&od, e, lo, 4u), 0u);
    assert_int_equal(od_write(&od, e, below, 4u), OD_ABORT_VALUE_LOW);
    assert_int_equal(od_params_check(&p), 0u);
}

static void test_segmented_round_trip(void **state)
{
    (void)state;
    /* the magnetometer calibration, whole: 12 int32 little-endian (48 bytes, 7 segments) */
    const int32_t cal[12] = {536870912 + 1000, -2000, 3000, 4000, 536870912 - 5000, 6000,
                             -7000, 8000, 536870912, -11, 22, -33};
    uint8_t buf[48];
    for (int i = 0; i < 12; i++) {
        put_le32(&buf[4 * i], (uint32_t)cal[i]);
    }
    assert_int_equal(sdo_write_segmented(0x2701u, buf, sizeof(buf), 0u), 0u);
    assert_int_equal(node.shadow.magcal_c11, cal[0]);
    assert_int_equal(node.shadow.magcal_c33, cal[8]);
    assert_int_equal(node.shadow.magcal_bias_z, cal[11]);
    uint8_t back[OD_DOMAIN_MAX];
    assert_int_equal(sdo_read_segmented(0x2701u, back, sizeof(back)), 48);
    assert_memory_equal(back, buf, sizeof(buf));
    /* each sub-object reads as written */
    uint32_t v;
    assert_int_equal(sdo_read(0x2700u, 12u, &v), 0u);
    assert_int_equal((int32_t)v, -33);
    /* the whole record is range-checked before anything is written */
    put_le32(&buf[4 * 9], (uint32_t)200000); /* bias x out of range */
    assert_int_equal(sdo_write_segmented(0x2701u, buf, sizeof(buf), 0u), OD_ABORT_VALUE_HIGH);
    assert_int_equal(node.shadow.magcal_bias_x, cal[9]);
    assert_int_equal(node.shadow.magcal_c11, cal[0]);
    /* a domain of the wrong size is refused when the size is announced */
    assert_int_equal(sdo_write_segmented(0x2701u, buf, 47u, 0u), OD_ABORT_TOO_SHORT);
}

static void test_toggle_and_timeout(void **state)
{
    (void)state;
    uint8_t buf[48] = {0};
    assert_int_equal(sdo_write_segmented(0x2701u, buf, sizeof(buf), 3u), OD_ABORT_TOGGLE);
    assert_int_equal(node.sdo.state, SDO_IDLE);
    assert_memory_equal(&node.shadow, &fsw_params_default, sizeof(fsw_params_t));
    /* a transfer started and left idle: aborted by the poll once SDO_TIMEOUT_US has passed */
    uint8_t d[4];
    put_le32(d, 48u);
    (void)sdo(0x21u, 0x2701u, 0u, d);
    assert_int_equal(node.sdo.state, SDO_DOWNLOAD);
    n_out = 0u;
    assert_int_equal(fsw_node_poll(&node, 0u, out, OUT_CAP, &n_out), ADCS_OK);
    assert_int_equal(n_out, 0u);
    assert_true(fsw_node_next_wake_us(&node) <= clock_us + SDO_TIMEOUT_US + 1u);
    tick(clock_us + SDO_TIMEOUT_US + 1u);
    const adcs_can_frame_t *a = find(SDO_TX_ID);
    assert_non_null(a);
    assert_int_equal(abort_code(a), OD_ABORT_TIMEOUT);
    assert_int_equal(node.sdo.cnt.timeouts, 1u);
    assert_int_equal(node.sdo.state, SDO_IDLE);
    /* a segment after the abort starts nothing */
    adcs_can_frame_t f = {0};
    f.id = SDO_RX_ID;
    f.dlc = 8u;
    f.data[0] = 0x00u;
    rx_frames(&f, 1u);
    assert_int_equal(abort_code(find(SDO_TX_ID)), OD_ABORT_COMMAND);
}

static void test_commit_and_refusal(void **state)
{
    (void)state;
    uint32_t crc0 = 0u, crc = 0u, v = 0u;
    assert_int_equal(sdo_read(OD_IX_ACTIVE_CRC, OD_SUB_ACTIVE_CRC, &crc0), 0u);
    assert_int_equal(crc0, od_crc32(0u, (const uint8_t *)&fsw_params_default,
                                    (uint32_t)sizeof(fsw_params_t)));
    /* written but not committed: nothing flies */
    assert_int_equal(sdo_write(0x2010u, 3u, 80u, 2u), 0u);
    assert_int_equal(node.active.duration_ms, fsw_params_default.duration_ms);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(node.active.duration_ms, 80u);
    assert_int_equal(sdo_read(OD_IX_COMMITS, OD_SUB_COMMITS, &v), 0u);
    assert_int_equal(v, 1u);
    assert_int_equal(sdo_read(OD_IX_ACTIVE_CRC, OD_SUB_ACTIVE_CRC, &crc), 0u);
    assert_int_equal(crc, od_crc32(0u, (const uint8_t *)&node.active, (uint32_t)sizeof(fsw_params_t)));
    assert_true(crc != crc0);
    /* each value in range, the set inconsistent: a heartbeat that is not a whole number of
     * cycles. Refused as a whole, the reason in 0x2F00:3, the active set untouched. */
    const fsw_params_t before = node.active;
    assert_int_equal(sdo_write(0x2010u, 1u, 300000u, 4u), 0u);
    assert_int_equal(sdo_write(0x1017u, 0u, 1000u, 2u), 0u);
    assert_int_equal(commit_set(), OD_ABORT_STORE);
    assert_memory_equal(&node.active, &before, sizeof(before));
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0x101700u);
    assert_int_equal(sdo_read(0x1001u, 0u, &v), 0u);
    assert_true((v & 0x80u) != 0u);
    assert_int_equal(node.cnt.commits_refused, 1u);
    /* the command phase must leave room for the quiet time: deadline + quiet < cycle */
    assert_int_equal(sdo_write(0x1017u, 0u, 900u, 2u), 0u);
    assert_int_equal(sdo_write(0x2010u, 2u, 290000u, 4u), 0u);
    assert_int_equal(commit_set(), OD_ABORT_STORE);
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0x201000u);
    /* put right, it commits and clears the error bit */
    assert_int_equal(sdo_write(0x2010u, 2u, 20000u, 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(node.active.cycle_us, 300000u);
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0u);
    assert_int_equal(sdo_read(0x1001u, 0u, &v), 0u);
    assert_int_equal(v & 0x80u, 0u);
}

static void start_manual(int32_t m_x_q24)
{
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_MANUAL, 1u), 0u);
    assert_int_equal(sdo_write(0x2001u, 0u, FSW_MODE_DETUMBLE, 1u), 0u);
    assert_int_equal(sdo_write(0x2010u, 6u, 0u, 1u), 0u);
    assert_int_equal(sdo_write(0x2020u, 1u, (uint32_t)m_x_q24, 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    assert_int_equal(node.nmt, FSW_NMT_OPERATIONAL);
}

/* The command of the cycle whose SYNC tick is at t: the dipole x [uA m^2]. */
static int32_t cycle_dipole_x(uint64_t t)
{
    tick(t);
    assert_non_null(find(DRV_ID_SYNC));
    tick(t + node.active.deadline_us);
    const adcs_can_frame_t *c = find(ADCS_ICD_MTQ_CMD_FRAME_ID);
    assert_non_null(c);
    assert_non_null(find(ADCS_ICD_OBC_TLM_FRAME_ID));
    assert_non_null(find(ADCS_ICD_OBC_ATT_FRAME_ID));
    /* OBC_ATT closes the command phase's answer (the lock-step barrier) */
    assert_int_equal(out[n_out - 1u].id, ADCS_ICD_OBC_ATT_FRAME_ID);
    struct adcs_icd_mtq_cmd_t m;
    assert_int_equal(adcs_icd_mtq_cmd_unpack(&m, c->data, c->dlc), 0);
    return (int32_t)m.mtq_cmd_x * 500; /* 0.5 mA m^2 per count */
}

static void test_nmt_and_operational_commit(void **state)
{
    (void)state;
    /* flight frames before the start are dropped (and counted) */
    adcs_can_frame_t mode = {0};
    mode.id = ADCS_ICD_OBC_MODE_CMD_FRAME_ID;
    mode.dlc = 2u;
    rx_frames(&mode, 1u);
    assert_int_equal(node.cnt.preop_frames, 1u);
    start_manual(1 << 24); /* 1 A m^2 */
    assert_int_equal(cycle_dipole_x(2000000u), 1000000);
    /* while operational: an OD_WHEN_ANY value changes the next command at once ... */
    assert_int_equal(sdo_write(0x2020u, 1u, (uint32_t)-(1 << 23), 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(cycle_dipole_x(2100000u), -500000);
    /* ... a pre-operational-only one is refused on write ... */
    assert_int_equal(sdo_write(0x2010u, 1u, 200000u, 4u), OD_ABORT_STATE);
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_BDOT, 1u), OD_ABORT_STATE);
    /* ... and one written before the start but never committed cannot fly now */
    nmt_cmd(FSW_NODE_NMT_PREOP, 0u); /* broadcast */
    assert_int_equal(node.nmt, FSW_NMT_PREOP);
    assert_int_equal(sdo_write(0x2010u, 3u, 50u, 2u), 0u);
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_NONE, 1u), 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    uint32_t v = 0u;
    assert_int_equal(commit_set(), OD_ABORT_STATE);
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0x200000u);
    assert_int_equal(node.active.law, FSW_NODE_LAW_MANUAL);
    assert_int_equal(node.active.duration_ms, fsw_params_default.duration_ms);
    /* pre-operational: the coils get no more commands */
    nmt_cmd(FSW_NODE_NMT_PREOP, OD_NODE_ID);
    tick(2200000u);
    tick(2220000u);
    assert_null(find(ADCS_ICD_MTQ_CMD_FRAME_ID));
    assert_null(find(DRV_ID_SYNC));
    /* another node's NMT command, and a malformed one, change nothing */
    nmt_cmd(FSW_NODE_NMT_START, 5u);
    assert_int_equal(node.nmt, FSW_NMT_PREOP);
    adcs_can_frame_t bad = {0};
    bad.id = FSW_NODE_ID_NMT;
    bad.dlc = 1u;
    bad.data[0] = FSW_NODE_NMT_START;
    rx_frames(&bad, 1u);
    assert_int_equal(node.nmt, FSW_NMT_PREOP);
    nmt_cmd(0x55u, OD_NODE_ID);
    assert_int_equal(node.cnt.nmt_rejected, 2u);
    /* stopped: no SDO answers at all */
    nmt_cmd(FSW_NODE_NMT_STOP, OD_NODE_ID);
    adcs_can_frame_t rq = {0};
    rq.id = SDO_RX_ID;
    rq.dlc = 8u;
    rq.data[0] = 0x40u;
    rq.data[1] = 0x18u;
    rq.data[2] = 0x10u;
    rx_frames(&rq, 1u);
    assert_int_equal(n_out, 0u);
    /* reset node: the boot set again (the shadow's writes gone), a new boot-up message */
    nmt_cmd(FSW_NODE_NMT_RESET, OD_NODE_ID);
    assert_int_equal(node.nmt, FSW_NMT_BOOT);
    assert_memory_equal(&node.shadow, &fsw_params_default, sizeof(fsw_params_t));
    assert_memory_equal(&node.active, &fsw_params_default, sizeof(fsw_params_t));
    tick(2300000u);
    const adcs_can_frame_t *b = find((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID));
    assert_non_null(b);
    assert_int_equal(b->data[0], 0u);
}

/* A commit while operational gives the running ADCS application the new set and keeps its
 * state (fsw_node_binding_t.set_params): the mode manager's count of cycles in its mode runs
 * on across the commit instead of starting again, and the new B-dot gain is the law's. */
static void test_operational_commit_keeps_the_application_state(void **state)
{
    (void)state;
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_ADCS, 1u), 0u);
    assert_int_equal(commit_set(), 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    assert_int_equal(node.nmt, FSW_NMT_OPERATIONAL);
    uint64_t t = 2000000u;
    for (int k = 0; k < 5; k++, t += 100000u) {
        tick(t);
        tick(t + node.active.deadline_us);
    }
    assert_non_null(node.law.app);
    const adcs_mode_t mode = node.law.app->mode.mode;
    const uint32_t in_mode = node.law.app->mode.cycles_in_mode;
    assert_true(in_mode >= 4u);
    const uint32_t k_new = fsw_params_default.bdot_k_nNms / 2u;
    assert_int_equal(sdo_write(0x2100u, 3u, k_new, 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(node.active.bdot_k_nNms, k_new);
    if (binding == &fsw_node_binding_float) /* the dictionary's nN m s read as N m s */
        assert_float_equal(node.laws.fl.app.p.bdot.k_Nms, (float)k_new * 1e-9f, 0.0f);
    else
        assert_int_equal(node.laws.fx.app.p.bdot.k_nNms, k_new);
    tick(t);
    tick(t + node.active.deadline_us);
    assert_int_equal(node.law.app->mode.mode, mode);
    assert_int_equal(node.law.app->mode.cycles_in_mode, in_mode + 1u);
}

static void test_lockstep_rule(void **state)
{
    (void)state;
    /* a node that has not seen a tick drops what it receives */
    boot_node(NULL, false);
    adcs_can_frame_t mode = {0};
    mode.id = ADCS_ICD_OBC_MODE_CMD_FRAME_ID;
    mode.dlc = 2u;
    rx_frames(&mode, 1u);
    assert_int_equal(node.cnt.early_frames, 1u);
    tick(1000000u);
    start_manual(1 << 24);
    (void)cycle_dipole_x(2000000u);
    /* frames between ticks are held, stamped with the clock as it read (the last tick) and
     * stepped at the next tick: nothing goes out before it */
    adcs_can_frame_t held[3] = {mode, mode, mode};
    rx_frames(held, 3u);
    assert_int_equal(n_out, 0u);
    assert_int_equal(node.n_pending, 3u);
    assert_true(node.pending[0].t_us == 2020000u);
    tick(2100000u);
    assert_int_equal(node.n_pending, 0u);
    assert_non_null(find(DRV_ID_SYNC));
    /* a tick going backwards, and a malformed one, are dropped and counted */
    const uint32_t ticks = node.cnt.ticks;
    tick(2050000u);
    adcs_can_frame_t bad = tick_frame(2200000u);
    bad.dlc = 4u;
    rx_frames(&bad, 1u);
    assert_int_equal(node.cnt.bad_ticks, 2u);
    assert_int_equal(node.cnt.ticks, ticks);
    assert_true(node.now_us == 2100000u);
    /* more frames than the node holds: the core steps early once, counted */
    static adcs_can_frame_t flood[FSW_NODE_PENDING_MAX + 1u];
    for (uint32_t k = 0u; k < FSW_NODE_PENDING_MAX + 1u; k++) {
        flood[k] = mode;
    }
    rx_frames(flood, FSW_NODE_PENDING_MAX + 1u);
    assert_int_equal(node.cnt.pending_overflows, 1u);
    assert_int_equal(node.n_pending, 1u);
    /* own clock: HARNESS_TIME frames are not the node's clock */
    const fsw_node_config_t own = {.clock = FSW_NODE_OWN_CLOCK,
                                   .binding = binding};
    assert_int_equal(fsw_node_init(&node, &own), ADCS_OK);
    n_out = 0u;
    assert_int_equal(fsw_node_poll(&node, 3000000u, out, OUT_CAP, &n_out), ADCS_OK);
    assert_non_null(find((uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID)));
    assert_int_equal(fsw_node_next_wake_us(&node), 4000000u);
}

/* ---- time grants (adcs/fsw_node.h) --------------------------------------------------------- */

#define GRANT_CYCLES 25u
/* room for every frame of the run (it sends about 7 a cycle); the log must not fill (asserted):
 * the two logs are static, and on lm3s6965evb (64 KiB of RAM, 32 KiB of it stack) their size is
 * what the image leaves cmocka's heap */
#define GRANT_LOG 256u

/* 25 cycles of the manual law, a board frame before every cycle-start tick: the command-phase
 * ticks granted or not; every frame the node sends, in order, into log. */
static uint32_t grant_run(bool grants, adcs_can_frame_t *log)
{
    uint32_t n = 0u;
    boot_node(NULL, false);
    tick(1000000u);
    start_manual(1 << 24);
    adcs_can_frame_t board = {0};
    board.id = ADCS_ICD_MTQ_TLM_FRAME_ID; /* a torquer telemetry frame (rejected: its length) */
    board.dlc = 3u;
    for (uint32_t c = 0u; c < GRANT_CYCLES; c++) {
        const uint64_t t = 2000000u + (uint64_t)c * 100000u;
        adcs_can_frame_t in[2] = {board, tick_frame(t)};
        clock_us = t;
        rx_frames(in, 2u);
        for (uint32_t k = 0u; k < n_out && n < GRANT_LOG; k++) {
            log[n++] = out[k];
        }
        adcs_can_frame_t cmd = tick_frame(t + node.active.deadline_us);
        struct adcs_icd_harness_time_t ht;
        assert_int_equal(adcs_icd_harness_time_unpack(&ht, cmd.data, cmd.dlc), 0);
        ht.harness_time_grant = grants && c + 1u < GRANT_CYCLES ? 1u : 0u; /* none past the end */
        assert_true(adcs_icd_harness_time_pack(cmd.data, &ht, sizeof(cmd.data)) >= 0);
        clock_us = t + node.active.deadline_us;
        rx_frames(&cmd, 1u);
        if (grants && c + 1u < GRANT_CYCLES) {
            /* the answer to a granted tick closes with the next cycle start's SYNC */
            assert_int_equal(out[n_out - 1u].id, DRV_ID_SYNC);
            assert_true(out[n_out - 1u].t_us == t + 100000u);
        }
        for (uint32_t k = 0u; k < n_out && n < GRANT_LOG; k++) {
            log[n++] = out[k];
        }
    }
    return n;
}

static void test_time_grant(void **state)
{
    (void)state;
    static adcs_can_frame_t two[GRANT_LOG], granted[GRANT_LOG];
    const uint32_t n2 = grant_run(false, two);
    assert_int_equal(node.cnt.grants, 0u);
    const uint32_t ng = grant_run(true, granted);
    /* the same frames in the same order with the same stamps: the cycle starts only earlier in
     * wall time (each within the answer to the grant before it) */
    assert_int_equal(ng, n2);
    assert_true(n2 < GRANT_LOG); /* the log held them all */
    for (uint32_t k = 0u; k < n2; k++) {
        assert_int_equal(granted[k].id, two[k].id);
        assert_int_equal(granted[k].dlc, two[k].dlc);
        assert_true(granted[k].t_us == two[k].t_us);
        assert_memory_equal(granted[k].data, two[k].data, two[k].dlc);
    }
    assert_int_equal(node.cnt.grants, GRANT_CYCLES - 1u);
    assert_int_equal(node.cnt.grant_mismatches, 0u);
    assert_false(node.have_ahead);
    /* the heartbeat went ahead with its SYNC too (every heartbeat_cycles) */
    uint32_t hb = 0u;
    for (uint32_t k = 0u; k < ng; k++) {
        hb += granted[k].id == (uint16_t)(DRV_FC_HEARTBEAT + OD_NODE_ID) ? 1u : 0u;
    }
    assert_true(hb >= 2u);
    /* a wrong grant is counted: after the granted tick the node is set pre-operational, so
     * its cycle start does not come although its SYNC went ahead */
    const uint64_t t_last = 2000000u + (uint64_t)GRANT_CYCLES * 100000u;
    tick(t_last);
    adcs_can_frame_t g = tick_frame(t_last + 20000u);
    g.data[2] |= 0x80u; /* HARNESS_TIME_GRANT (bit 23) */
    clock_us = t_last + 20000u;
    rx_frames(&g, 1u);
    assert_int_equal(out[n_out - 1u].id, DRV_ID_SYNC);
    assert_true(node.have_ahead);
    const uint64_t t_next = node.ahead_t_us;
    assert_true(t_next == t_last + 100000u);
    nmt_cmd(FSW_NODE_NMT_PREOP, OD_NODE_ID);
    tick(t_next);
    assert_null(find(DRV_ID_SYNC)); /* (its pre-operational heartbeat may go) */
    assert_int_equal(node.cnt.grant_mismatches, 1u);
    assert_false(node.have_ahead);
    /* a grant is not taken while not operational */
    g = tick_frame(t_next + 20000u);
    g.data[2] |= 0x80u;
    clock_us = t_next + 20000u;
    rx_frames(&g, 1u);
    assert_null(find(DRV_ID_SYNC));
    assert_int_equal(node.cnt.grants, GRANT_CYCLES);
}

static void test_calibration_wrapper(void **state)
{
    (void)state;
    /* the torquer scale: x by 3/4 (Q2.29), on the manual dipole of 2 A m^2 */
    assert_int_equal(sdo_write(0x2710u, 1u, 402653184u, 4u), 0u);
    start_manual(2 << 24);
    assert_int_equal(cycle_dipole_x(2000000u), 1500000);
    /* the magnetometer: b_b = C (b_s - bias), applied before the law sees the sample */
    nmt_cmd(FSW_NODE_NMT_PREOP, OD_NODE_ID);
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_NONE, 1u), 0u);
    const int32_t one = 536870912;
    assert_int_equal(sdo_write(0x2700u, 1u, 0u, 4u), 0u);           /* C = [0 1 0; -1 0 0; 0 0 1/2] */
    assert_int_equal(sdo_write(0x2700u, 2u, (uint32_t)one, 4u), 0u);
    assert_int_equal(sdo_write(0x2700u, 4u, (uint32_t)-one, 4u), 0u);
    assert_int_equal(sdo_write(0x2700u, 5u, 0u, 4u), 0u);
    assert_int_equal(sdo_write(0x2700u, 9u, (uint32_t)(one / 2), 4u), 0u);
    assert_int_equal(sdo_write(0x2700u, 10u, 100u, 4u), 0u);        /* bias (100, -200, 300) */
    assert_int_equal(sdo_write(0x2700u, 11u, (uint32_t)-200, 4u), 0u);
    assert_int_equal(sdo_write(0x2700u, 12u, 300u, 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    drv_mag_sample_t s;
    memset(&s, 0, sizeof(s));
    s.b_s_nT[0] = 20100;
    s.b_s_nT[1] = -30200;
    s.b_s_nT[2] = 40301;
    const fsw_law_in_t in = {.t_us = 0u, .mag = &s, .mode_cmd = FSW_MODE_CMD_NONE};
    fsw_law_out_t lo;
    memset(&lo, 0, sizeof(lo));
    assert_int_equal(node.core.cfg.law(node.core.cfg.law_ctx, &in, &lo), ADCS_OK);
    assert_false(lo.enable); /* law none: coils off */
    assert_int_equal(node.mag_cal.b_s_nT[0], -30000);
    assert_int_equal(node.mag_cal.b_s_nT[1], -20000);
    assert_int_equal(node.mag_cal.b_s_nT[2], 20001); /* 40001 / 2, rounded half up */
}

static void test_store_and_boot_set(void **state)
{
    (void)state;
    /* store: the active set (not the shadow) goes to the port's store */
    assert_int_equal(sdo_write(0x2010u, 3u, 70u, 2u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(sdo_write(0x2010u, 3u, 90u, 2u), 0u);
    uint32_t v = 0u;
    assert_int_equal(sdo_read(OD_IX_STORE, OD_SUB_STORE, &v), 0u);
    assert_int_equal(v, 1u);
    assert_int_equal(sdo_write(OD_IX_STORE, OD_SUB_STORE, FSW_NODE_STORE_KEY, 4u), 0u);
    assert_int_equal(stores, 1u);
    assert_int_equal(stored.duration_ms, 70u);
    /* boot from the stored set */
    const fsw_params_t set = stored;
    boot_node(&set, false);
    assert_int_equal(node.active.duration_ms, 70u);
    assert_int_equal(node.shadow.duration_ms, 70u);
    tick(1000000u);
    assert_int_equal(sdo_read(OD_IX_STORE, OD_SUB_STORE, &v), 0u);
    assert_int_equal(v, 0u); /* this port cannot store */
    assert_int_equal(sdo_write(OD_IX_STORE, OD_SUB_STORE, FSW_NODE_STORE_KEY, 4u), OD_ABORT_STORE);
    assert_int_equal(node.cnt.stores_failed, 1u);
    /* a stored set that fails validation: the defaults, error register 0x81 */
    fsw_params_t bad = set;
    bad.cycle_us = 5u;
    boot_node(&bad, false);
    assert_memory_equal(&node.active, &fsw_params_default, sizeof(fsw_params_t));
    tick(1000000u);
    assert_int_equal(sdo_read(0x1001u, 0u, &v), 0u);
    assert_int_equal(v, 0x81u);
}

static void test_arguments_and_output_room(void **state)
{
    (void)state;
    assert_int_equal(fsw_node_init(NULL, NULL), ADCS_E_NULL);
    const fsw_node_config_t nob = {.clock = FSW_NODE_LOCKSTEP, .binding = NULL};
    assert_int_equal(fsw_node_init(&node, &nob), ADCS_E_NULL);
    boot_node(NULL, false);
    uint32_t n = 0u;
    assert_int_equal(fsw_node_rx(&node, 0u, NULL, 1u, out, OUT_CAP, &n), ADCS_E_NULL);
    assert_int_equal(fsw_node_rx(&node, 0u, NULL, 0u, out, FSW_NODE_MIN_OUT - 1u, &n),
                     ADCS_E_RANGE);
    /* a batch whose answers do not fit: the extra ones dropped and counted, ADCS_E_FULL */
    static adcs_can_frame_t batch[FSW_NODE_MIN_OUT + 4u];
    batch[0] = tick_frame(1000000u);
    for (uint32_t k = 1u; k < FSW_NODE_MIN_OUT + 4u; k++) {
        adcs_can_frame_t *f = &batch[k];
        memset(f, 0, sizeof(*f));
        f->id = SDO_RX_ID;
        f->dlc = 8u;
        f->data[0] = 0x40u;
        f->data[1] = 0x18u;
        f->data[2] = 0x10u;
        f->data[3] = 0x02u;
    }
    n = 0u;
    assert_int_equal(fsw_node_rx(&node, 0u, batch, FSW_NODE_MIN_OUT + 4u, out, FSW_NODE_MIN_OUT,
                                 &n),
                     ADCS_E_FULL);
    assert_int_equal(n, FSW_NODE_MIN_OUT);
    assert_int_equal(node.cnt.out_overflows, 4u); /* boot-up + 3 + MIN_OUT answers */
}

/*
 * The binding's own check and the laws it binds (fsw_node_binding_t, adcs/fsw_node.h; the
 * refused record fsw/od/README.md): pointing inertias each in range but I_z > I_x (adcs/
 * pointing.h wants I_y >= I_x >= I_z > 0) refuse the commit with 0x2F00:3 = 0x220000 and leave
 * the active set; the B-dot law alone binds its counters and no mode, application or
 * knowledge; an operational commit of a new B-dot gain keeps that law bound; the law itself
 * changes only in pre-operational (OD_ABORT_STATE while operational); law NONE binds nothing
 * (coils off).
 */
static void test_law_binding(void **state)
{
    (void)state;
    uint32_t v = 0u;
    const fsw_params_t before = node.active;
    assert_int_equal(sdo_write(0x2200u, 3u, 50000u, 4u), 0u); /* I_z above I_x = 43516 */
    assert_int_equal(commit_set(), OD_ABORT_STORE);
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0x220000u);
    assert_memory_equal(&node.active, &before, sizeof(before));
    assert_int_equal(sdo_write(0x2200u, 3u, 43516u, 4u), 0u); /* I_z = I_x: allowed */
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_BDOT, 1u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(sdo_read(OD_IX_REFUSAL, OD_SUB_REFUSAL, &v), 0u);
    assert_int_equal(v, 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    assert_int_equal(node.nmt, FSW_NMT_OPERATIONAL);
    const ctrl_law_counters_t *bdot_cnt =
        binding == &fsw_node_binding_float ? &node.laws.fl.bdot.cnt : &node.laws.fx.bdot.cnt;
    assert_ptr_equal(node.law.bdot, bdot_cnt);
    assert_null(node.law.app);
    assert_null(node.law.know);
    assert_false(node.law.owns_mode);
    assert_non_null(node.law.fn);
    uint64_t t = 2000000u;
    for (int k = 0; k < 3; k++, t += 100000u) {
        tick(t);
        tick(t + node.active.deadline_us);
    }
    const uint32_t k_new = fsw_params_default.bdot_k_nNms / 2u;
    assert_int_equal(sdo_write(0x2100u, 3u, k_new, 4u), 0u);
    assert_int_equal(commit_set(), 0u);
    assert_int_equal(node.active.bdot_k_nNms, k_new);
    assert_ptr_equal(node.law.bdot, bdot_cnt);
    assert_int_equal(commit_set(), 0u); /* the same table again */
    assert_ptr_equal(node.law.bdot, bdot_cnt);
    /* the law is a pre-operational-only value: refused while operational, then in PREOP */
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_NONE, 1u), OD_ABORT_STATE);
    assert_ptr_equal(node.law.bdot, bdot_cnt);
    nmt_cmd(FSW_NODE_NMT_PREOP, OD_NODE_ID);
    assert_int_equal(sdo_write(0x2000u, 0u, FSW_NODE_LAW_NONE, 1u), 0u);
    assert_int_equal(commit_set(), 0u);
    nmt_cmd(FSW_NODE_NMT_START, OD_NODE_ID);
    assert_int_equal(node.nmt, FSW_NMT_OPERATIONAL);
    assert_null(node.law.fn);
    assert_null(node.law.bdot);
    tick(t);
    tick(t + node.active.deadline_us);
    const adcs_can_frame_t *c = find(ADCS_ICD_MTQ_CMD_FRAME_ID);
    assert_non_null(c);
    struct adcs_icd_mtq_cmd_t m;
    assert_int_equal(adcs_icd_mtq_cmd_unpack(&m, c->data, c->dlc), 0);
    assert_int_equal(m.mtq_cmd_enable, 0u); /* no law: coils off */
}

/* ---- the counters' report ------------------------------------------------------------------ */

/* On the stack of test_report (lm3s6965evb's static RAM is nearly all taken). */
#define REPORT_MAX 160u
typedef struct {
    struct {
        char name[32];
        int64_t value;
    } e[REPORT_MAX];
    uint32_t n, bad;
} report_t;
static report_t *rp;
#define rep (rp->e)
#define n_rep (rp->n)
#define rep_bad (rp->bad)

static void collect(void *ctx, const char *name, int64_t value)
{
    (void)ctx;
    if (n_rep >= REPORT_MAX || name == NULL || strlen(name) >= sizeof(rep[0].name)) {
        rep_bad++;
        return;
    }
    strcpy(rep[n_rep].name, name);
    rep[n_rep].value = value;
    n_rep++;
}

static void report(void)
{
    n_rep = 0u;
    rep_bad = 0u;
    fsw_node_report(&node, collect, NULL);
    assert_int_equal(rep_bad, 0u);
}

/* the value reported under name; fails the test when it is not there exactly once */
static int64_t reported(const char *name)
{
    uint32_t seen = 0u;
    int64_t v = 0;
    for (uint32_t i = 0; i < n_rep; i++) {
        if (strcmp(rep[i].name, name) == 0) {
            seen++;
            v = rep[i].value;
        }
    }
    if (seen != 1u) fail_msg("\"%s\" reported %u times", name, (unsigned)seen);
    return v;
}

static uint32_t count_prefix(const char *prefix)
{
    uint32_t c = 0u;
    for (uint32_t i = 0; i < n_rep; i++) c += strncmp(rep[i].name, prefix, strlen(prefix)) == 0;
    return c;
}

/* names a "name value" line can carry: printable ASCII without blanks, each once */
static uint32_t bad_names(void)
{
    uint32_t bad = 0u;
    for (uint32_t i = 0; i < n_rep; i++) {
        const char *p = rep[i].name;
        bad += *p == '\0';
        for (; *p != '\0'; p++)
            bad += !(*p > ' ' && *p < 0x7f); /* one whitespace-free field */
        for (uint32_t j = i + 1u; j < n_rep; j++) {
            if (strcmp(rep[i].name, rep[j].name) == 0) {
                print_message("\"%s\" reported twice\n", rep[i].name);
                bad++;
            }
        }
    }
    return bad;
}


/*
 * fsw_node_report (adcs/fsw_node.h): every counter under the name the runners read
 * (tests/py/test_faults_sil.py, hil/py/pil.py: "rejected_<board>_<reason>", "missed_<board>",
 * "fsw_cycles", ...), the value read from the counter that name says, each name once; the law's,
 * the application's and the knowledge's counters only when the bound law has them.
 */
static void test_report(void **state)
{
    (void)state;
    report_t r;
    ctrl_law_counters_t rep_bdot;
    adcs_app_common_t rep_app;
    know_common_t rep_know;
    rp = &r;
    fsw_node_law_t saved = node.law;
    node.cnt.ticks = 101u;
    node.cnt.grants = 102u;
    node.cnt.commits = 103u;
    node.sdo.cnt.uploads = 104u;
    node.core.cycles = 105u;
    node.core.mag.board.cnt.rejected[DRV_REJ_DLC] = 106u;
    node.core.mag.board.cnt.rejected[DRV_REJ_STALE] = 107u;
    node.core.mag.board.cnt.rejected[DRV_REJ_COUNTER] = 108u;
    node.core.mag.board.cnt.missed = 109u;
    node.core.css.board.cnt.accepted = 110u;
    node.core.other.rejected[DRV_REJ_ID] = 111u;
    node.core.mode_cmd.cnt.flagged = 112u;
    node.core.asb.board.cnt.rejected[DRV_REJ_FLAG] = 113u;
    node.core.mtq.board.cnt.rejected[DRV_REJ_RANGE] = 114u;
    memset(&rep_bdot, 0, sizeof(rep_bdot));
    memset(&rep_app, 0, sizeof(rep_app));
    memset(&rep_know, 0, sizeof(rep_know));
    rep_bdot.commanded = 201u;
    rep_bdot.stuck = 202u;
    rep_app.mode.transitions[1][2] = 203u; /* DETUMBLE -> POINTING */
    rep_app.mode.transitions[2][0] = 204u; /* POINTING -> SAFE */
    rep_app.cnt.mag_used = 205u;
    rep_app.est_cnt.rdip_solves = 206u;
    rep_know.cnt.fixes = 207u;
    rep_know.cnt.rejected_fixes = 208u;
    node.law.bdot = &rep_bdot;
    node.law.app = &rep_app;
    node.law.know = &rep_know;

    report();
    assert_int_equal(bad_names(), 0u);
    assert_int_equal(reported("nmt_state"), node.nmt);
    assert_int_equal(reported("node_ticks"), 101);
    assert_int_equal(reported("node_grants"), 102);
    assert_int_equal(reported("node_commits"), 103);
    assert_int_equal(reported("sdo_uploads"), 104);
    assert_int_equal(reported("fsw_cycles"), 105);
    assert_int_equal(reported("rejected_mag_dlc"), 106);
    assert_int_equal(reported("rejected_mag_stale"), 107);
    assert_int_equal(reported("rejected_mag_counter"), 108);
    assert_int_equal(reported("missed_mag"), 109);
    assert_int_equal(reported("accepted_css"), 110);
    assert_int_equal(reported("rejected_other_id"), 111);
    assert_int_equal(reported("flagged_mode_cmd"), 112);
    assert_int_equal(reported("rejected_asb_flag"), 113);
    assert_int_equal(reported("rejected_mtq_range"), 114);
    assert_int_equal(reported("rejected_css_dlc"), 0);
    assert_int_equal(reported("law_commanded"), 201);
    assert_int_equal(reported("law_stuck"), 202);
    assert_int_equal(reported("transitions_detumble_pointing"), 203);
    assert_int_equal(reported("transitions_pointing_safe"), 204);
    assert_int_equal(reported("transitions_safe_detumble"), 0);
    assert_int_equal(reported("app_mag_used"), 205);
    assert_int_equal(reported("est_rdip_solves"), 206);
    assert_int_equal(reported("know_fixes"), 207);
    assert_int_equal(reported("know_rejected_fixes"), 208);
    /* six boards' worth of driver counters: 6 reasons + missed/accepted/flagged each */
    assert_int_equal(count_prefix("rejected_"), 6u * DRV_REJ_N);
    assert_int_equal(count_prefix("transitions_"), 6u); /* 3 modes, no self-transition */
    const uint32_t with_law = n_rep;

    /* the counters are read at the call, not kept */
    node.cnt.ticks = 999u;
    report();
    assert_int_equal(reported("node_ticks"), 999);

    /* no law's counters: none of law_, transitions_, app_, est_, know_ */
    node.law.bdot = NULL;
    node.law.app = NULL;
    node.law.know = NULL;
    report();
    assert_int_equal(bad_names(), 0u);
    assert_int_equal(count_prefix("law_commanded") + count_prefix("law_stuck"), 0u);
    assert_int_equal(count_prefix("transitions_") + count_prefix("app_"), 0u);
    assert_int_equal(count_prefix("est_") + count_prefix("know_"), 0u);
    assert_int_equal(reported("fsw_cycles"), 105);
    assert_true(n_rep < with_law);
    node.law.know = &rep_know; /* one of them alone */
    report();
    assert_int_equal(reported("know_fixes"), 207);
    assert_int_equal(count_prefix("app_") + count_prefix("law_stuck"), 0u);

    /* negative controls of the checks: a repeated name and a bad character are caught */
    report();
    strcpy(rep[n_rep - 1u].name, rep[0].name);
    assert_int_equal(bad_names(), 1u);
    strcpy(rep[1].name, "Know fixes");
    assert_int_equal(bad_names(), 2u);
    node.law = saved;
    rp = NULL;
}
#undef rep
#undef n_rep
#undef rep_bad

/* the same test with the single-precision binding (setup reads it from the initial state) */
#define FLOAT_TEST(f) {#f " (float)", f, setup, NULL, (void *)&fsw_node_binding_float}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_boot_and_preop_heartbeat, setup),
        cmocka_unit_test_setup(test_identity_and_expedited_reads, setup),
        cmocka_unit_test_setup(test_abort_codes, setup),
        cmocka_unit_test(test_range_tables),
        cmocka_unit_test_setup(test_segmented_round_trip, setup),
        cmocka_unit_test_setup(test_toggle_and_timeout, setup),
        cmocka_unit_test_setup(test_commit_and_refusal, setup),
        cmocka_unit_test_setup(test_nmt_and_operational_commit, setup),
        cmocka_unit_test_setup(test_operational_commit_keeps_the_application_state, setup),
        cmocka_unit_test_setup(test_lockstep_rule, setup),
        cmocka_unit_test_setup(test_time_grant, setup),
        cmocka_unit_test_setup(test_calibration_wrapper, setup),
        cmocka_unit_test_setup(test_store_and_boot_set, setup),
        cmocka_unit_test_setup(test_arguments_and_output_room, setup),
        cmocka_unit_test_setup(test_report, setup),
        cmocka_unit_test_setup(test_law_binding, setup),
        cmocka_unit_test_setup(test_identity_against_eds, setup),
        FLOAT_TEST(test_boot_and_preop_heartbeat),
        FLOAT_TEST(test_identity_and_expedited_reads),
        FLOAT_TEST(test_abort_codes),
        FLOAT_TEST(test_segmented_round_trip),
        FLOAT_TEST(test_toggle_and_timeout),
        FLOAT_TEST(test_commit_and_refusal),
        FLOAT_TEST(test_nmt_and_operational_commit),
        FLOAT_TEST(test_operational_commit_keeps_the_application_state),
        FLOAT_TEST(test_lockstep_rule),
        FLOAT_TEST(test_time_grant),
        FLOAT_TEST(test_calibration_wrapper),
        FLOAT_TEST(test_store_and_boot_set),
        FLOAT_TEST(test_arguments_and_output_room),
        FLOAT_TEST(test_report),
        FLOAT_TEST(test_law_binding),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
