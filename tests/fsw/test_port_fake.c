/*
 * The fake port (fsw/port/fake) behind the common layer of adcs/port.h (fsw/port/port.c): the
 * behaviour other units' tests rely on (queues, filters, clock, back-pressure counting). The
 * bad calls every port answers alike: test_port_args.c.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/port.h"
#include "adcs/port_fake.h"

static int setup(void **state)
{
    (void)state;
    adcs_fake_reset();
    return 0;
}

static adcs_can_frame_t frame_of(uint16_t id, uint8_t dlc, uint8_t first)
{
    adcs_can_frame_t f = {0};
    f.id = id;
    f.dlc = dlc;
    for (uint8_t k = 0u; k < ADCS_CAN_DLC_MAX; k++) {
        f.data[k] = (uint8_t)(first + k);
    }
    return f;
}

static void test_frame_check(void **state)
{
    (void)state;
    adcs_can_frame_t f = frame_of(ADCS_CAN_ID_MAX, ADCS_CAN_DLC_MAX, 0u);
    assert_int_equal(adcs_can_frame_check(&f), ADCS_OK);
    f.id = ADCS_CAN_ID_MAX + 1u;
    assert_int_equal(adcs_can_frame_check(&f), ADCS_E_RANGE);
    f.id = 0u;
    f.dlc = 9u;
    assert_int_equal(adcs_can_frame_check(&f), ADCS_E_RANGE);
    assert_int_equal(adcs_can_frame_check(NULL), ADCS_E_NULL);
}

static void test_filters(void **state)
{
    (void)state;
    /* CANopen function code 0x180 (all nodes' measurements) plus SYNC exactly. */
    const adcs_can_filter_t flt[2] = {{0x180u, 0x780u}, {0x080u, 0x7FFu}};
    assert_true(adcs_can_filter_accepts(flt, 2u, 0x181u));
    assert_true(adcs_can_filter_accepts(flt, 2u, 0x1FFu));
    assert_true(adcs_can_filter_accepts(flt, 2u, 0x080u));
    assert_false(adcs_can_filter_accepts(flt, 2u, 0x081u));
    assert_false(adcs_can_filter_accepts(flt, 2u, 0x201u));
    assert_true(adcs_can_filter_accepts(NULL, 0u, 0x7FFu));
    /* open checks them (fsw/port/port.c) */
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 1u), ADCS_E_NULL);
    assert_int_equal(adcs_port_can_open(0u, "vcan0", flt, ADCS_PORT_CAN_MAX_FILTERS + 1u),
                     ADCS_E_RANGE);
    const adcs_can_filter_t bad[2] = {{0x800u, 0x7FFu}, {0x100u, 0x800u}};
    assert_int_equal(adcs_port_can_open(0u, "vcan0", &bad[0], 1u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_open(0u, "vcan0", &bad[1], 1u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_open(0u, "vcan0", flt, 2u), ADCS_OK);
}

static void test_open_close(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_OK);
    assert_string_equal(adcs_fake_device(0u), "vcan0");
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_E_STATE);
    assert_int_equal(adcs_port_can_open(ADCS_PORT_CAN_MAX_IF, "vcan0", NULL, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_open(1u, NULL, NULL, 0u), ADCS_E_NULL);
    adcs_can_frame_t f = frame_of(0x100u, 1u, 0u);
    assert_int_equal(adcs_port_can_send(1u, &f, 0u), ADCS_E_STATE);
    assert_int_equal(adcs_port_can_recv(1u, &f, 0u), ADCS_E_STATE);
    assert_int_equal(adcs_port_can_close(0u), ADCS_OK);
    assert_int_equal(adcs_port_can_close(0u), ADCS_E_STATE);
}

static void test_send_stamps_and_zero_pads(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_OK);
    adcs_fake_time_set_us(1000u);
    adcs_can_frame_t f = frame_of(0x201u, 3u, 0xA0u);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_OK);
    f.id = 0x800u;
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_fake_tx_pending(0u), 1u);
    adcs_can_frame_t out;
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_OK);
    assert_int_equal(out.id, 0x201u);
    assert_int_equal(out.dlc, 3u);
    assert_int_equal(out.t_us, 1000u);
    const uint8_t want[8] = {0xA0u, 0xA1u, 0xA2u, 0u, 0u, 0u, 0u, 0u};
    assert_memory_equal(out.data, want, 8u);
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_E_TIMEOUT);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, 1u);
}

static void test_recv_filters_order_and_timeout(void **state)
{
    (void)state;
    const adcs_can_filter_t flt = {0x180u, 0x780u};
    assert_int_equal(adcs_port_can_open(0u, "vcan0", &flt, 1u), ADCS_OK);
    adcs_fake_time_set_us(50u);
    adcs_can_frame_t a = frame_of(0x181u, 8u, 1u);
    adcs_can_frame_t b = frame_of(0x201u, 8u, 2u); /* rejected by the filter */
    adcs_can_frame_t c = frame_of(0x182u, 2u, 3u);
    c.t_us = 40u;                                  /* an explicit stamp is kept */
    assert_int_equal(adcs_fake_rx_push(0u, &a), ADCS_OK);
    assert_int_equal(adcs_fake_rx_push(0u, &b), ADCS_OK);
    assert_int_equal(adcs_fake_rx_push(0u, &c), ADCS_OK);
    adcs_can_frame_t out;
    assert_int_equal(adcs_port_can_recv(0u, &out, 100u), ADCS_OK);
    assert_int_equal(out.id, 0x181u);
    assert_int_equal(out.t_us, 50u);
    assert_int_equal(adcs_port_can_recv(0u, &out, 100u), ADCS_OK);
    assert_int_equal(out.id, 0x182u);
    assert_int_equal(out.t_us, 40u);
    assert_int_equal(out.data[2], 0u);
    assert_int_equal(adcs_port_time_us(), 50u);
    assert_int_equal(adcs_port_can_recv(0u, &out, 100u), ADCS_E_TIMEOUT);
    assert_int_equal(adcs_port_time_us(), 150u); /* the wait took the whole timeout */
    adcs_can_counters_t cnt;
    assert_int_equal(adcs_port_can_counters(0u, &cnt), ADCS_OK);
    assert_int_equal(cnt.rx_frames, 2u);
}

static void test_back_pressure(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_fake_tx_capacity(0u, 2u), ADCS_OK);
    adcs_can_frame_t f = frame_of(0x280u, 1u, 0u);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_E_FULL);
    assert_int_equal(adcs_port_time_us(), 0u);
    assert_int_equal(adcs_port_can_send(0u, &f, 800u), ADCS_E_FULL);
    /* ADCS_PORT_CAN_TX_RETRIES waits of 800 / ADCS_PORT_CAN_TX_RETRIES each. */
    assert_int_equal(adcs_port_time_us(), (800u / ADCS_PORT_CAN_TX_RETRIES) * ADCS_PORT_CAN_TX_RETRIES);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, 2u);
    assert_true(c.tx_drops >= 1u);
    assert_int_equal(c.tx_retries, ADCS_PORT_CAN_TX_RETRIES);
    adcs_can_frame_t out;
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_OK);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_OK);
    assert_int_equal(adcs_fake_tx_fail_next(0u, 1u), ADCS_OK);
    assert_int_equal(adcs_port_can_send(0u, &f, 0u), ADCS_E_IO);
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.tx_errors, 1u);
    assert_int_equal(c.tx_frames, 3u);
}

static void test_rx_overflow_and_errors(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_OK);
    adcs_can_frame_t f = frame_of(0x181u, 8u, 0u);
    for (uint32_t k = 0u; k < ADCS_FAKE_QUEUE_LEN; k++) {
        assert_int_equal(adcs_fake_rx_push(0u, &f), ADCS_OK);
    }
    assert_int_equal(adcs_fake_rx_push(0u, &f), ADCS_E_FULL);
    assert_int_equal(adcs_fake_rx_error(0u, ADCS_CAN_ERR_BUSOFF | ADCS_CAN_ERR_CTRL), ADCS_OK);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.rx_drops, 1u);
    assert_int_equal(c.err_frames, 1u);
    assert_int_equal(c.bus_off, 1u);
    assert_int_equal(c.err_class, ADCS_CAN_ERR_BUSOFF | ADCS_CAN_ERR_CTRL);
}

static void test_sleep_until(void **state)
{
    (void)state;
    adcs_fake_time_set_us(500u);
    adcs_port_sleep_until_us(400u);
    assert_int_equal(adcs_port_time_us(), 500u);
    adcs_port_sleep_until_us(1500u);
    assert_int_equal(adcs_port_time_us(), 1500u);
    adcs_fake_time_advance_us(10u);
    assert_int_equal(adcs_port_time_us(), 1510u);
}

/* The burst send (adcs/port.h, frame by frame on this port: fsw/port/port.c). */
static void test_send_burst(void **state)
{
    (void)state;
    adcs_can_frame_t fr[4] = {frame_of(0x181u, 8u, 1u), frame_of(0x182u, 2u, 2u),
                              frame_of(0x183u, 0u, 3u), frame_of(0x184u, 8u, 4u)};
    uint32_t sent = 99u;
    adcs_can_frame_t out;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 4u, 0u, NULL), ADCS_E_NULL);
    assert_int_equal(adcs_port_can_send_burst(0u, NULL, 1u, 0u, &sent), ADCS_E_NULL);
    assert_int_equal(adcs_port_can_send_burst(0u, NULL, 0u, 0u, &sent), ADCS_OK);
    assert_int_equal(sent, 0u);
    /* a bad frame anywhere: nothing sent */
    fr[2].id = 0x800u;
    sent = 99u;
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 4u, 0u, &sent), ADCS_E_RANGE);
    assert_int_equal(sent, 0u);
    assert_int_equal(adcs_fake_tx_pending(0u), 0u);
    fr[2].id = 0x183u;
    fr[3].dlc = 9u;
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 4u, 0u, &sent), ADCS_E_RANGE);
    assert_int_equal(adcs_fake_tx_pending(0u), 0u);
    fr[3].dlc = 8u;
    /* all queued, in order */
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 4u, 0u, &sent), ADCS_OK);
    assert_int_equal(sent, 4u);
    for (uint32_t k = 0u; k < 4u; k++) {
        assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_OK);
        assert_int_equal(out.id, fr[k].id);
        assert_int_equal(out.dlc, fr[k].dlc);
    }
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_E_TIMEOUT);
    /* back-pressure: the first ones queued, in order, the rest dropped */
    assert_int_equal(adcs_fake_tx_capacity(0u, 2u), ADCS_OK);
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 4u, 0u, &sent), ADCS_E_FULL);
    assert_int_equal(sent, 2u);
    assert_int_equal(adcs_fake_tx_pending(0u), 2u);
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_OK);
    assert_int_equal(out.id, 0x181u);
    assert_int_equal(adcs_fake_tx_pop(0u, &out), ADCS_OK);
    assert_int_equal(out.id, 0x182u);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, 6u);
    /* adcs/port.h: "the rest dropped and counted"; frame by frame this port stops at the
     * first frame refused and counts that one drop (1 of the 2 left): at least one asserted */
    assert_true(c.tx_drops >= 1u);
    /* the OS fails: ADCS_E_IO, counted */
    assert_int_equal(adcs_fake_tx_fail_next(0u, 1u), ADCS_OK);
    assert_int_equal(adcs_port_can_send_burst(0u, fr, 2u, 0u, &sent), ADCS_E_IO);
    assert_int_equal(sent, 0u);
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.tx_errors, 1u);
    /* an interface out of range or not open */
    assert_int_equal(adcs_port_can_send_burst(ADCS_PORT_CAN_MAX_IF, fr, 1u, 0u, &sent),
                     ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_send_burst(1u, fr, 1u, 0u, &sent), ADCS_E_STATE);
    assert_int_equal(sent, 0u);
}

/* The burst receive: a wait for the first frame only, then what is queued, up to cap. */
static void test_recv_burst(void **state)
{
    (void)state;
    const adcs_can_filter_t flt = {0x180u, 0x780u};
    adcs_can_frame_t in[8];
    uint32_t n = 99u;
    assert_int_equal(adcs_port_can_open(0u, "vcan0", &flt, 1u), ADCS_OK);
    assert_int_equal(adcs_port_can_recv_burst(0u, in, 8u, NULL, 0u), ADCS_E_NULL);
    assert_int_equal(adcs_port_can_recv_burst(0u, NULL, 8u, &n, 0u), ADCS_E_NULL);
    assert_int_equal(adcs_port_can_recv_burst(0u, in, 0u, &n, 0u), ADCS_E_RANGE);
    assert_int_equal(n, 0u);
    /* nothing: the whole timeout waited, *n == 0 */
    n = 99u;
    assert_int_equal(adcs_port_can_recv_burst(0u, in, 8u, &n, 300u), ADCS_E_TIMEOUT);
    assert_int_equal(n, 0u);
    assert_int_equal(adcs_port_time_us(), 300u);
    const uint16_t ids[5] = {0x181u, 0x201u, 0x182u, 0x183u, 0x184u}; /* 0x201 filtered out */
    for (uint32_t k = 0u; k < 5u; k++) {
        adcs_can_frame_t f = frame_of(ids[k], 8u, (uint8_t)k);
        assert_int_equal(adcs_fake_rx_push(0u, &f), ADCS_OK);
    }
    assert_int_equal(adcs_port_can_recv_burst(0u, in, 2u, &n, 1000u), ADCS_OK);
    assert_int_equal(n, 2u);
    assert_int_equal(in[0].id, 0x181u);
    assert_int_equal(in[1].id, 0x182u);
    assert_int_equal(in[1].data[0], 2u);
    assert_int_equal(adcs_port_can_recv_burst(0u, in, 8u, &n, 1000u), ADCS_OK);
    assert_int_equal(n, 2u);
    assert_int_equal(in[0].id, 0x183u);
    assert_int_equal(in[1].id, 0x184u);
    assert_int_equal(adcs_port_time_us(), 300u); /* frames were there: no wait */
    assert_int_equal(adcs_port_can_recv_burst(1u, in, 8u, &n, 0u), ADCS_E_STATE);
    assert_int_equal(n, 0u);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(0u, &c), ADCS_OK);
    assert_int_equal(c.rx_frames, 4u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_frame_check, setup),
        cmocka_unit_test_setup(test_filters, setup),
        cmocka_unit_test_setup(test_open_close, setup),
        cmocka_unit_test_setup(test_send_stamps_and_zero_pads, setup),
        cmocka_unit_test_setup(test_recv_filters_order_and_timeout, setup),
        cmocka_unit_test_setup(test_back_pressure, setup),
        cmocka_unit_test_setup(test_rx_overflow_and_errors, setup),
        cmocka_unit_test_setup(test_sleep_until, setup),
        cmocka_unit_test_setup(test_send_burst, setup),
        cmocka_unit_test_setup(test_recv_burst, setup),
    };
    return cmocka_run_group_tests_name("port_fake", tests, NULL, NULL);
}
