/*
 * The in-process bus: SocketCAN semantics (every other node sees every frame, in one order,
 * the sender not its own), arbitration by identifier among ready frames, transmission times
 * at 1 Mbit/s, candump -L lines.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_arbitration_and_stamps),
        cmocka_unit_test(test_equal_ids_keep_send_order_and_queue_bound),
        cmocka_unit_test(test_candump_line),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
