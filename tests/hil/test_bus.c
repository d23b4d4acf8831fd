/*
 * The in-process bus: SocketCAN semantics (every other node sees every frame, in one order,
 * the sender not its own), arbitration by identifier among ready frames, transmission times
 * at 1 Mbit/s, candump -L lines.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hil/bus.h"

typedef struct {
    adcs_can_frame_t f[32];
    uint32_t n;
} rx_t;

static void rx(void *ctx, const adcs_can_frame_t *f)
{
    rx_t *r = ctx;
    if (r->n < 32) {
        r->f[r->n++] = *f;
    }
}

static adcs_can_frame_t fr(uint16_t id, uint8_t dlc, uint64_t t)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = id;
    f.dlc = dlc;
    f.t_us = t;
    for (uint8_t k = 0; k < 8; k++) {
        f.data[k] = (uint8_t)(0xA0 + k);
    }
    return f;
}

static void test_order_arbitration_and_stamps(void **state)
{
    (void)state;
    static hil_bus_t b;
    hil_bus_init(&b, 0, "vcan0");
    rx_t r0 = {0}, r1 = {0}, r2 = {0};
    const int n0 = hil_bus_attach(&b, rx, &r0);
    const int n1 = hil_bus_attach(&b, rx, &r1);
    const int n2 = hil_bus_attach(&b, rx, &r2);
    /* three frames ready at t = 1000: 0x203 sent first, then 0x080, then 0x181 */
    adcs_can_frame_t f = fr(0x203, 8, 1000);
    assert_int_equal(hil_bus_send(&b, (uint32_t)n0, &f), ADCS_OK);
    f = fr(0x080, 1, 1000);
    assert_int_equal(hil_bus_send(&b, (uint32_t)n1, &f), ADCS_OK);
    f = fr(0x181, 8, 1000);
    assert_int_equal(hil_bus_send(&b, (uint32_t)n2, &f), ADCS_OK);
    /* one ready later than the bus is busy, with a lower id: it waits for its ready time */
    f = fr(0x010, 8, 5000);
    assert_int_equal(hil_bus_send(&b, (uint32_t)n0, &f), ADCS_OK);
    uint64_t t;
    assert_true(hil_bus_peek_us(&b, &t));
    assert_int_equal(t, 1000 + 55);         /* SYNC: 47 + 8 bits at 1 Mbit/s */
    while (hil_bus_deliver_one(&b)) {
    }
    /* node 0 sees everything except its own two frames, in arbitration order */
    assert_int_equal(r0.n, 2);
    assert_int_equal(r0.f[0].id, 0x080);
    assert_int_equal(r0.f[1].id, 0x181);
    assert_int_equal(r1.n, 3);
    assert_int_equal(r1.f[0].id, 0x181);
    assert_int_equal(r1.f[1].id, 0x203);
    assert_int_equal(r1.f[2].id, 0x010);
    /* stamps: end of transmission, back to back while the bus is busy */
    assert_int_equal(r1.f[0].t_us, 1000 + 55 + 111);
    assert_int_equal(r1.f[1].t_us, 1000 + 55 + 111 + 111);
    assert_int_equal(r1.f[2].t_us, 5000 + 111);
    assert_int_equal(b.delivered, 4);
    assert_int_equal(b.count_by_id[0x203], 1);
    /* bytes beyond the DLC never reach a receiver */
    assert_int_equal(r0.f[0].data[1], 0);
    assert_int_equal(r0.f[0].data[0], 0xA0);
    /* malformed sends are refused and counted */
    f = fr(0x800, 1, 0);
    assert_int_equal(hil_bus_send(&b, 0, &f), ADCS_E_RANGE);
    f = fr(0x100, 9, 0);
    assert_int_equal(hil_bus_send(&b, 0, &f), ADCS_E_RANGE);
    assert_int_equal(b.dropped, 2);
    assert_false(hil_bus_deliver_one(&b));
}

static void test_equal_ids_keep_send_order_and_queue_bound(void **state)
{
    (void)state;
    static hil_bus_t b;
    hil_bus_init(&b, 0, "vcan0");
    rx_t r = {0};
    (void)hil_bus_attach(&b, 0, 0);
    (void)hil_bus_attach(&b, rx, &r);
    for (uint8_t k = 0; k < 5; k++) {
        adcs_can_frame_t f = fr(0x182, 1, 0);
        f.data[0] = k;
        assert_int_equal(hil_bus_send(&b, 0, &f), ADCS_OK);
    }
    while (hil_bus_deliver_one(&b)) {
    }
    for (uint8_t k = 0; k < 5; k++) {
        assert_int_equal(r.f[k].data[0], k);
    }
    for (uint32_t k = 0; k < HIL_BUS_QUEUE; k++) {
        adcs_can_frame_t f = fr(0x100, 0, 0);
        assert_int_equal(hil_bus_send(&b, 0, &f), ADCS_OK);
    }
    adcs_can_frame_t f = fr(0x100, 0, 0);
    assert_int_equal(hil_bus_send(&b, 0, &f), ADCS_E_FULL);
}

static void test_candump_line(void **state)
{
    (void)state;
    char buf[128];
    FILE *m = fmemopen(buf, sizeof(buf), "w");
    assert_non_null(m);
    adcs_can_frame_t f = fr(0x182, 8, 12345678901ull);
    hil_candump_write(m, "vcan0", &f);
    f = fr(0x080, 0, 7);
    hil_candump_write(m, "vcan0", &f);
    fclose(m);
    assert_string_equal(buf, "(12345.678901) vcan0 182#A0A1A2A3A4A5A6A7\n(0.000007) vcan0 080#\n");
}

/* The line by hand against the printf format it replaced, over drawn frames and the edges:
 * how many of them differ with the format `fmt` (the right one: none). */
#define REF_FMT "(%" PRIu64 ".%06" PRIu64 ") %s %03X#%s\n"
static uint64_t draw(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static unsigned candump_mismatches(const char *fmt, uint64_t seed, unsigned n_drawn, bool show)
{
    static const char *const names[] = {"vcan0", "can0", "c", "vcan1234567890ab",
                                        "an-interface-name-longer-than-thirty-two-characters"};
    static const uint64_t t_edge[] = {0u, 1u, 999999u, 1000000u, 12345678901ull, UINT64_MAX};
    static const uint16_t id_edge[] = {0u, 0xFu, 0x80u, 0x7FFu, 0xFFFu, 0x1000u, 0xFFFFu};
    unsigned bad = 0u;
    uint64_t s = seed;
    for (unsigned i = 0u; i < n_drawn; i++) {
        adcs_can_frame_t f;
        memset(&f, 0, sizeof f);
        const uint64_t r = draw(&s);
        f.t_us = i < 6u ? t_edge[i] : (draw(&s) >> (r % 64u));
        f.id = i < 7u ? id_edge[i] : (uint16_t)(r >> 8);
        f.dlc = (uint8_t)(i < 16u ? i : (r >> 24) % 16u); /* 9..15: eight bytes written */
        for (unsigned k = 0u; k < 8u; k++) {
            f.data[k] = (uint8_t)(draw(&s) >> 56);
        }
        const char *name = names[i % 5u];
        char got[256], want[256], data[17];
        FILE *m = fmemopen(got, sizeof got, "w");
        assert_non_null(m);
        hil_candump_write(m, name, &f);
        assert_int_equal(fclose(m), 0);
        unsigned nd = f.dlc > 8u ? 8u : f.dlc;
        for (unsigned k = 0u; k < nd; k++) {
            (void)snprintf(&data[2u * k], 3u, "%02X", f.data[k]);
        }
        data[2u * nd] = '\0';
        (void)snprintf(want, sizeof want, fmt, f.t_us / 1000000u, f.t_us % 1000000u, name,
                       (unsigned)f.id, data);
        if (show && i >= 16u && i < 20u) {
            printf("drawn (seed %" PRIu64 "): %s", seed, got);
        }
        bad += strcmp(got, want) != 0;
    }
    return bad;
}

static void test_candump_line_equals_printf(void **state)
{
    (void)state;
    const uint64_t seed = 0x9E3779B97F4A7C15ull;
    assert_int_equal(candump_mismatches(REF_FMT, seed, 100000u, true), 0);
    /* negative controls: a format one character off is caught on the drawn frames */
    assert_true(candump_mismatches("(%" PRIu64 ".%05" PRIu64 ") %s %03X#%s\n", seed, 1000u, false) > 0u);
    assert_true(candump_mismatches("(%" PRIu64 ".%06" PRIu64 ") %s %03x#%s\n", seed, 1000u, false) > 0u);
    assert_true(candump_mismatches("(%" PRIu64 ".%06" PRIu64 ") %s %04X#%s\n", seed, 1000u, false) > 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_arbitration_and_stamps),
        cmocka_unit_test(test_equal_ids_keep_send_order_and_queue_bound),
        cmocka_unit_test(test_candump_line),
        cmocka_unit_test(test_candump_line_equals_printf),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
