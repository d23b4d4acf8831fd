/*
 * Every port answers a bad call alike (adcs/port.h: the common layer fsw/port/port.c checks the
 * interface index, then the pointers, then the values, then the state, before the port's own
 * code runs). The same table of bad calls, on interfaces that are not open, is made against
 * whichever port this program is linked with and must give the statuses of the contract, row
 * for row: this source is linked with the fake port (test_port_args), with the Linux port
 * (test_port_args_linux, fsw/fsw.mk: no bus needed, no call reaches the OS) and, for the
 * Cortex-M3, with the mcu port (test_port_args_mcu.elf, tests/target.mk), so the three give
 * identical statuses. Negative control: the same table against the order of checks the mcu port
 * had of its own (the pointer before the interface index) differs in the rows that tell the
 * orders apart.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "adcs/port.h"

/* The public functions of the port boundary, as a table, so the control can replace some. */
typedef struct {
    adcs_status_t (*open)(uint32_t, const char *, const adcs_can_filter_t *, uint32_t);
    adcs_status_t (*close)(uint32_t);
    adcs_status_t (*send)(uint32_t, const adcs_can_frame_t *, uint32_t);
    adcs_status_t (*recv)(uint32_t, adcs_can_frame_t *, uint32_t);
    adcs_status_t (*send_burst)(uint32_t, const adcs_can_frame_t *, uint32_t, uint32_t,
                                uint32_t *);
    adcs_status_t (*recv_burst)(uint32_t, adcs_can_frame_t *, uint32_t, uint32_t *, uint32_t);
    adcs_status_t (*counters)(uint32_t, adcs_can_counters_t *);
} port_api_t;

static const port_api_t the_port = {adcs_port_can_open,       adcs_port_can_close,
                                    adcs_port_can_send,       adcs_port_can_recv,
                                    adcs_port_can_send_burst, adcs_port_can_recv_burst,
                                    adcs_port_can_counters};

#define BAD ADCS_PORT_CAN_MAX_IF /* an interface index out of range */
#define SHUT 1u                  /* an interface in range, not open */
#define NOT_ZEROED 1             /* not a status: a burst left its count non-zero */

static const adcs_can_filter_t flt[ADCS_PORT_CAN_MAX_FILTERS + 1u];
static const adcs_can_filter_t bad_id = {0x800u, 0x7FFu};
static const adcs_can_filter_t bad_mask = {0x100u, 0x800u};
static const adcs_can_frame_t ok_frame = {0u, 0x181u, 8u, {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}};
static const adcs_can_frame_t id_frame = {0u, 0x800u, 1u, {0u}};
static const adcs_can_frame_t dlc_frame = {0u, 0x181u, 9u, {0u}};
static const adcs_can_frame_t pair_bad[2] = {{0u, 0x181u, 1u, {0u}}, {0u, 0x7FFu, 9u, {0u}}};
static const adcs_can_frame_t pair_ok[2] = {{0u, 0x181u, 1u, {0u}}, {0u, 0x182u, 2u, {0u}}};

/* What the table's calls answered, in order, beside what the contract says. */
typedef struct {
    const char *what;
    adcs_status_t want;
    adcs_status_t got;
} answer_t;

#define MAX_ROWS 40u
static answer_t answers[MAX_ROWS];
static uint32_t n_answers;

static void note(const char *what, adcs_status_t want, adcs_status_t got)
{
    assert_true(n_answers < MAX_ROWS);
    answers[n_answers++] = (answer_t){what, want, got};
}

/* A burst's status, or NOT_ZEROED if it left its count (set to 99 before) other than 0. */
static adcs_status_t zeroed(adcs_status_t st, const uint32_t *n)
{
    return *n == 0u ? st : NOT_ZEROED;
}

/* The table: every call on an interface out of range or not open. */
static void make_calls(const port_api_t *api)
{
    adcs_can_frame_t f;
    adcs_can_frame_t in[4];
    adcs_can_counters_t c;
    uint32_t n = 99u;
    n_answers = 0u;
    note("open: bad ifc, no device", ADCS_E_RANGE, api->open(BAD, NULL, NULL, 0u));
    note("open: bad ifc, filters NULL", ADCS_E_RANGE, api->open(BAD, "vcan0", NULL, 1u));
    note("open: no device", ADCS_E_NULL, api->open(SHUT, NULL, NULL, 0u));
    note("open: no device, too many filters", ADCS_E_NULL, api->open(SHUT, NULL, flt, 17u));
    note("open: filters NULL, too many", ADCS_E_NULL, api->open(SHUT, "vcan0", NULL, 17u));
    note("open: too many filters", ADCS_E_RANGE, api->open(SHUT, "vcan0", flt, 17u));
    note("open: filter id", ADCS_E_RANGE, api->open(SHUT, "vcan0", &bad_id, 1u));
    note("open: filter mask", ADCS_E_RANGE, api->open(SHUT, "vcan0", &bad_mask, 1u));
    note("open: device name too long", ADCS_E_RANGE,
         api->open(SHUT, "0123456789abcdef", NULL, 0u));
    note("close: bad ifc", ADCS_E_RANGE, api->close(BAD));
    note("close: not open", ADCS_E_STATE, api->close(SHUT));
    note("send: bad ifc, no frame", ADCS_E_RANGE, api->send(BAD, NULL, 0u));
    note("send: no frame", ADCS_E_NULL, api->send(SHUT, NULL, 0u));
    note("send: id, not open", ADCS_E_RANGE, api->send(SHUT, &id_frame, 0u));
    note("send: dlc, not open", ADCS_E_RANGE, api->send(SHUT, &dlc_frame, 0u));
    note("send: not open", ADCS_E_STATE, api->send(SHUT, &ok_frame, 0u));
    note("recv: bad ifc, no frame", ADCS_E_RANGE, api->recv(BAD, NULL, 0u));
    note("recv: no frame", ADCS_E_NULL, api->recv(SHUT, NULL, 0u));
    note("recv: not open", ADCS_E_STATE, api->recv(SHUT, &f, 0u));
    note("send_burst: bad ifc, no count", ADCS_E_RANGE, api->send_burst(BAD, NULL, 1u, 0u, NULL));
    note("send_burst: no count", ADCS_E_NULL, api->send_burst(SHUT, pair_ok, 2u, 0u, NULL));
    n = 99u;
    note("send_burst: no frames", ADCS_E_NULL, zeroed(api->send_burst(SHUT, NULL, 1u, 0u, &n), &n));
    n = 99u;
    note("send_burst: second frame's dlc", ADCS_E_RANGE,
         zeroed(api->send_burst(SHUT, pair_bad, 2u, 0u, &n), &n));
    n = 99u;
    note("send_burst: none, not open", ADCS_E_STATE,
         zeroed(api->send_burst(SHUT, NULL, 0u, 0u, &n), &n));
    n = 99u;
    note("send_burst: not open", ADCS_E_STATE,
         zeroed(api->send_burst(SHUT, pair_ok, 2u, 0u, &n), &n));
    note("recv_burst: bad ifc, nothing", ADCS_E_RANGE, api->recv_burst(BAD, NULL, 0u, NULL, 0u));
    n = 99u;
    note("recv_burst: no frames", ADCS_E_NULL, zeroed(api->recv_burst(SHUT, NULL, 4u, &n, 0u), &n));
    note("recv_burst: no count", ADCS_E_NULL, api->recv_burst(SHUT, in, 4u, NULL, 0u));
    n = 99u;
    note("recv_burst: cap 0, not open", ADCS_E_RANGE,
         zeroed(api->recv_burst(SHUT, in, 0u, &n, 0u), &n));
    n = 99u;
    note("recv_burst: not open", ADCS_E_STATE, zeroed(api->recv_burst(SHUT, in, 4u, &n, 0u), &n));
    note("counters: bad ifc, no out", ADCS_E_RANGE, api->counters(BAD, NULL));
    note("counters: no out", ADCS_E_NULL, api->counters(SHUT, NULL));
    note("counters: never opened", ADCS_OK, api->counters(SHUT, &c));
}

/* Makes the table's calls against api; returns how many answers differ from the contract
 * (printed when print). */
static uint32_t wrong_answers(const port_api_t *api, int print)
{
    make_calls(api);
    uint32_t wrong = 0u;
    for (uint32_t k = 0u; k < n_answers; k++) {
        const answer_t *a = &answers[k];
        if (a->got != a->want) {
            wrong++;
            if (print) {
                printf("  %s: %d, the contract %d\n", a->what, (int)a->got, (int)a->want);
            }
        }
    }
    return wrong;
}

static void test_every_bad_call_answered_as_the_contract_says(void **state)
{
    (void)state;
    assert_int_equal(wrong_answers(&the_port, 1), 0u);
    assert_int_equal(n_answers, 33u);
}

/* The order of checks the mcu port once had of its own: the pointer before the index. */
static adcs_status_t ptr_first_send(uint32_t ifc, const adcs_can_frame_t *f, uint32_t t)
{
    return f == NULL ? ADCS_E_NULL : adcs_port_can_send(ifc, f, t);
}

static adcs_status_t ptr_first_recv(uint32_t ifc, adcs_can_frame_t *f, uint32_t t)
{
    return f == NULL ? ADCS_E_NULL : adcs_port_can_recv(ifc, f, t);
}

static adcs_status_t ptr_first_counters(uint32_t ifc, adcs_can_counters_t *out)
{
    return out == NULL ? ADCS_E_NULL : adcs_port_can_counters(ifc, out);
}

/* A burst that does not zero its count when it refuses. */
static adcs_status_t unzeroed_recv_burst(uint32_t ifc, adcs_can_frame_t *fr, uint32_t cap,
                                         uint32_t *n, uint32_t t)
{
    const adcs_status_t st = adcs_port_can_recv_burst(ifc, fr, cap, n, t);
    if (st != ADCS_OK && n != NULL) {
        *n = 7u;
    }
    return st;
}

static void test_control_other_orders_are_caught(void **state)
{
    (void)state;
    port_api_t p = the_port;
    p.send = ptr_first_send;
    assert_int_equal(wrong_answers(&p, 0), 1u); /* send: bad ifc, no frame */
    p.recv = ptr_first_recv;
    p.counters = ptr_first_counters;
    assert_int_equal(wrong_answers(&p, 0), 3u);
    p = the_port;
    p.recv_burst = unzeroed_recv_burst;
    assert_int_equal(wrong_answers(&p, 0), 3u); /* the three rows that pass it a count */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_bad_call_answered_as_the_contract_says),
        cmocka_unit_test(test_control_other_orders_are_caught),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
