/*
 * The Linux port (fsw/port/linux) over a real SocketCAN bus. Needs vcan0 (and root for the
 * back-pressure and link-down cases, which make their own interface): run it through the
 * runner, which provides the bus natively or inside User-Mode Linux:
 *     hil/uml/vcan-run -- build/host/bin/tests/vcan/test_port_linux
 * (tests/py/test_vcan.py does). ADCS_TEST_VCAN names another interface than vcan0.
 *
 * Interface 0 sends and interface 1 receives on the same device (separate sockets; the
 * kernel loops frames back to every other socket on the device, as the bus would).
 */
#define _GNU_SOURCE

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <net/if.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include <cmocka.h>

#include "adcs/port.h"
#include "adcs/port_linux.h"

enum { TX = 0, RX = 1, AUX = 2 };

static const char *bus_name(void)
{
    const char *n = getenv("ADCS_TEST_VCAN");
    return (n != NULL && n[0] != '\0') ? n : "vcan0";
}

/* Close whatever a failed test left open. */
static int teardown(void **state)
{
    (void)state;
    for (uint32_t k = 0u; k < ADCS_PORT_CAN_MAX_IF; k++) {
        (void)adcs_port_can_close(k);
    }
    return 0;
}

static void sleep_ms(unsigned ms)
{
    struct timespec ts = {.tv_sec = (time_t)(ms / 1000u), .tv_nsec = (long)(ms % 1000u) * 1000000L};
    nanosleep(&ts, NULL);
}

/* A frame whose content follows from k: ids across the whole 11-bit range, every dlc. */
static adcs_can_frame_t pattern(uint32_t k)
{
    adcs_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = (uint16_t)((k * 0x25Bu + 1u) & ADCS_CAN_ID_MAX);
    f.dlc = (uint8_t)(k % 9u);
    for (uint32_t b = 0u; b < ADCS_CAN_DLC_MAX; b++) {
        f.data[b] = (uint8_t)(k * 31u + b * 7u + 0x5Au); /* bytes past dlc must not travel */
    }
    return f;
}

static void assert_same_frame(const adcs_can_frame_t *got, const adcs_can_frame_t *sent)
{
    assert_int_equal(got->id, sent->id);
    assert_int_equal(got->dlc, sent->dlc);
    assert_memory_equal(got->data, sent->data, sent->dlc);
    for (uint32_t b = sent->dlc; b < ADCS_CAN_DLC_MAX; b++) {
        assert_int_equal(got->data[b], 0u);
    }
}

/* Raw socket of the test's own, to put on the bus what the port must never send. */
static int raw_socket(const char *dev)
{
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    assert_true(fd >= 0);
    struct sockaddr_can a;
    memset(&a, 0, sizeof a);
    a.can_family = AF_CAN;
    a.can_ifindex = (int)if_nametoindex(dev);
    assert_true(a.can_ifindex > 0);
    assert_int_equal(bind(fd, (struct sockaddr *)&a, sizeof a), 0);
    return fd;
}

static void raw_send(int fd, canid_t id, uint8_t dlc)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = id;
    cf.can_dlc = dlc;
    assert_int_equal(write(fd, &cf, sizeof cf), (ssize_t)sizeof cf);
}

static int sh(const char *cmd)
{
    int rc = system(cmd);
    return (rc == -1 || !WIFEXITED(rc)) ? -1 : WEXITSTATUS(rc);
}

static void test_open_errors(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(TX, "nosuchcan0", NULL, 0u), ADCS_E_IO);
    assert_int_equal(adcs_port_can_open(TX, "a-name-longer-than-ifnamsiz", NULL, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_open(ADCS_PORT_CAN_MAX_IF, bus_name(), NULL, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_E_STATE);
    adcs_can_frame_t f = pattern(1u);
    f.id = 0x800u;
    assert_int_equal(adcs_port_can_send(TX, &f, 0u), ADCS_E_RANGE);
    f.id = 0x100u;
    f.dlc = 9u;
    assert_int_equal(adcs_port_can_send(TX, &f, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_can_close(TX), ADCS_OK);
    assert_int_equal(adcs_port_linux_fd(TX), -1);
    f.dlc = 8u;
    assert_int_equal(adcs_port_can_send(TX, &f, 0u), ADCS_E_STATE);
}

/* The receive buffer (adcs_port_linux_set_rcvbuf): what the kernel then reports. */
static void test_rcvbuf(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_linux_set_rcvbuf(ADCS_PORT_CAN_MAX_IF, 1u << 20), ADCS_E_RANGE);
    assert_int_equal(adcs_port_linux_set_rcvbuf(RX, 1u << 20), ADCS_E_STATE);
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_linux_set_rcvbuf(RX, 0u), ADCS_E_RANGE);
    assert_int_equal(adcs_port_linux_set_rcvbuf(RX, (1u << 30) + 1u), ADCS_E_RANGE);
    int got = 0;
    socklen_t len = sizeof got;
    assert_int_equal(adcs_port_linux_set_rcvbuf(RX, 1u << 20), ADCS_OK);
    assert_int_equal(getsockopt(adcs_port_linux_fd(RX), SOL_SOCKET, SO_RCVBUF, &got, &len), 0);
    if (geteuid() == 0) {
        assert_int_equal(got, 1 << 20); /* forced: exactly what was asked */
    } else {
        assert_true(got > 0 && got <= 1 << 20); /* capped by net.core.rmem_max */
    }
    assert_int_equal(adcs_port_linux_set_rcvbuf(RX, 1u << 18), ADCS_OK);
    assert_int_equal(getsockopt(adcs_port_linux_fd(RX), SOL_SOCKET, SO_RCVBUF, &got, &len), 0);
    if (geteuid() == 0) {
        assert_int_equal(got, 1 << 18);
    }
}

static void test_error_frame_option_set(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    int fd = adcs_port_linux_fd(RX);
    assert_true(fd >= 0);
    can_err_mask_t m = 0u;
    socklen_t len = sizeof m;
    assert_int_equal(getsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, &len), 0);
    assert_int_equal(m, CAN_ERR_MASK);
    int on = 0;
    len = sizeof on;
    assert_int_equal(getsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, &len), 0);
    assert_int_equal(on, 1);
}

static void test_send_receive_exact(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    enum { N = 200 };
    for (uint32_t k = 0u; k < N; k++) {
        adcs_can_frame_t f = pattern(k);
        assert_int_equal(adcs_port_can_send(TX, &f, 1000u), ADCS_OK);
        adcs_can_frame_t g;
        assert_int_equal(adcs_port_can_recv(RX, &g, 100000u), ADCS_OK);
        assert_same_frame(&g, &f);
    }
    /* The sender does not hear itself (no CAN_RAW_RECV_OWN_MSGS). */
    adcs_can_frame_t g;
    assert_int_equal(adcs_port_can_recv(TX, &g, 0u), ADCS_E_TIMEOUT);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(TX, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, N);
    assert_int_equal(c.tx_drops + c.tx_errors + c.tx_retries, 0u);
    assert_int_equal(adcs_port_can_counters(RX, &c), ADCS_OK);
    assert_int_equal(c.rx_frames, N);
    assert_int_equal(c.rx_drops + c.rx_errors + c.err_frames, 0u);
}

static void test_filters(void **state)
{
    (void)state;
    /* Every node's measurements (function code 0x180) and SYNC exactly. */
    const adcs_can_filter_t flt[2] = {{0x180u, 0x780u}, {0x080u, 0x7FFu}};
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_open(RX, bus_name(), flt, 2u), ADCS_OK);
    const uint16_t ids[] = {0x181u, 0x201u, 0x080u, 0x081u, 0x1FFu, 0x7FFu, 0x180u, 0x000u};
    const uint16_t want[] = {0x181u, 0x080u, 0x1FFu, 0x180u};
    for (size_t k = 0u; k < sizeof ids / sizeof ids[0]; k++) {
        adcs_can_frame_t f = pattern((uint32_t)k);
        f.id = ids[k];
        assert_int_equal(adcs_port_can_send(TX, &f, 1000u), ADCS_OK);
    }
    for (size_t k = 0u; k < sizeof want / sizeof want[0]; k++) {
        adcs_can_frame_t g;
        assert_int_equal(adcs_port_can_recv(RX, &g, 100000u), ADCS_OK);
        assert_int_equal(g.id, want[k]);
    }
    adcs_can_frame_t g;
    assert_int_equal(adcs_port_can_recv(RX, &g, 20000u), ADCS_E_TIMEOUT);
}

/* ceil(ns / 1000): a stamp error bound in whole microseconds. With t_us = floor(t_ns / 1000)
 * and s_us = floor(s_ns / 1000), |t_ns - s_ns| <= e_ns gives |t_us - s_us| <= ceil(e_ns/1000). */
static uint64_t err_us(uint32_t err_ns)
{
    return ((uint64_t)err_ns + 999u) / 1000u;
}

static void test_timestamps(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_linux_stamp_error_ns(RX), 0u);
    enum { N = 50 };
    /* vcan: the kernel stamps the looped-back frame inside the send call (netif_rx, with
     * net.core.netdev_tstamp_prequeue = 1, the default), so it arrived in [before, after]. */
    uint64_t before_us[N];
    uint64_t after_us[N];
    for (uint32_t k = 0u; k < N; k++) {
        adcs_can_frame_t f = pattern(k);
        before_us[k] = adcs_port_time_us();
        assert_int_equal(adcs_port_can_send(TX, &f, 1000u), ADCS_OK);
        after_us[k] = adcs_port_time_us();
        if (k % 10u == 9u) {
            sleep_ms(2u);
        }
    }
    /* Read them all late: the stamps must say when they arrived, not when they were read. */
    sleep_ms(60u);
    const uint64_t read_from_us = adcs_port_time_us();
    uint64_t prev = 0u;
    uint32_t worst_ns = 0u;
    for (uint32_t k = 0u; k < N; k++) {
        adcs_can_frame_t g;
        assert_int_equal(adcs_port_can_recv(RX, &g, 100000u), ADCS_OK);
        const uint32_t e_ns = adcs_port_linux_stamp_error_ns(RX);
        assert_true(e_ns < 10000000u); /* the kernel stamped it; the sampling was not absurd */
        worst_ns = (e_ns > worst_ns) ? e_ns : worst_ns;
        /* Arrival to within the bound the port states (half its narrowest clock-offset
         * bracket), not a tolerance guessed for this machine. */
        assert_true(g.t_us + err_us(e_ns) >= before_us[k]);
        assert_true(g.t_us <= after_us[k] + err_us(e_ns));
        assert_true(g.t_us >= prev);                   /* non-decreasing */
        assert_true(g.t_us <= adcs_port_time_us());    /* not after it was read */
        assert_true(g.t_us + 50000u <= read_from_us);  /* it is the arrival time */
        prev = g.t_us;
    }
    print_message("stamp error bound: worst %u ns over %d frames\n", (unsigned)worst_ns, (int)N);
}

static void test_error_frames_counted_and_foreign_frames_kept_out(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    int fd = raw_socket(bus_name());
    /* What a controller reports when it goes bus-off, then a controller-state report. */
    raw_send(fd, CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC);
    raw_send(fd, CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC);
    raw_send(fd, CAN_EFF_FLAG | 0x18FF0001u, 8u); /* extended frame: not ours */
    raw_send(fd, CAN_RTR_FLAG | 0x181u, 0u);      /* remote frame: not ours */
    raw_send(fd, 0x181u, 2u);
    adcs_can_frame_t g;
    assert_int_equal(adcs_port_can_recv(RX, &g, 100000u), ADCS_OK);
    assert_int_equal(g.id, 0x181u);
    assert_int_equal(g.dlc, 2u);
    assert_int_equal(adcs_port_can_recv(RX, &g, 20000u), ADCS_E_TIMEOUT);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(RX, &c), ADCS_OK);
    assert_int_equal(c.err_frames, 2u);
    assert_int_equal(c.bus_off, 1u);
    assert_int_equal(c.err_class, ADCS_CAN_ERR_CTRL);
    assert_int_equal(c.rx_frames, 1u);
    assert_int_equal(c.rx_errors, 0u);
    close(fd);
}

static void test_receive_overflow_counted(void **state)
{
    (void)state;
    assert_int_equal(adcs_port_can_open(TX, bus_name(), NULL, 0u), ADCS_OK);
    assert_int_equal(adcs_port_can_open(RX, bus_name(), NULL, 0u), ADCS_OK);
    int small = 1; /* the kernel rounds up to its minimum: a few frames */
    assert_int_equal(setsockopt(adcs_port_linux_fd(RX), SOL_SOCKET, SO_RCVBUF, &small, sizeof small), 0);
    enum { N = 500 };
    for (uint32_t k = 0u; k < N; k++) {
        adcs_can_frame_t f = pattern(k);
        assert_int_equal(adcs_port_can_send(TX, &f, 10000u), ADCS_OK);
    }
    uint32_t got = 0u;
    adcs_can_frame_t g;
    while (got < N && adcs_port_can_recv(RX, &g, 20000u) == ADCS_OK) {
        got++;
    }
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(RX, &c), ADCS_OK);
    assert_int_equal(c.rx_frames, got);
    assert_true(c.rx_drops > 0u);
    /* Every frame is either delivered or counted as dropped: nothing vanishes. */
    assert_int_equal(c.rx_frames + c.rx_drops, N);
    /* A frame that gets through after the drops carries the same count (SO_RXQ_OVFL). */
    adcs_can_frame_t f = pattern(N);
    assert_int_equal(adcs_port_can_send(TX, &f, 10000u), ADCS_OK);
    assert_int_equal(adcs_port_can_recv(RX, &g, 100000u), ADCS_OK);
    adcs_can_counters_t c2;
    assert_int_equal(adcs_port_can_counters(RX, &c2), ADCS_OK);
    assert_int_equal(c2.rx_drops, c.rx_drops);
    assert_int_equal(c2.rx_frames, got + 1u);
}

/* Back-pressure on an interface of the test's own, whose queue a plug qdisc holds. */
static void test_back_pressure(void **state)
{
    (void)state;
    char dev[IFNAMSIZ];
    char cmd[256];
    snprintf(dev, sizeof dev, "adcsbp%d", (int)(getpid() % 10000));
    snprintf(cmd, sizeof cmd,
             "ip link add dev %s type vcan && ip link set %s up && "
             "tc qdisc add dev %s root plug limit 64 && tc qdisc change dev %s root plug block",
             dev, dev, dev, dev);
    if (sh(cmd) != 0) {
        snprintf(cmd, sizeof cmd, "ip link delete %s 2>/dev/null", dev);
        (void)sh(cmd);
        print_message("back-pressure needs root, ip and tc with the plug qdisc\n");
        skip();
    }
    assert_int_equal(adcs_port_can_open(AUX, dev, NULL, 0u), ADCS_OK);
    /* The plug holds 64 bytes: four 16-byte frames, then the device queue is full (ENOBUFS). */
    adcs_can_frame_t f = pattern(3u);
    uint32_t ok = 0u;
    adcs_status_t st = ADCS_OK;
    for (uint32_t k = 0u; k < 32u && st == ADCS_OK; k++) {
        st = adcs_port_can_send(AUX, &f, 0u);
        ok += (st == ADCS_OK);
    }
    assert_int_equal(st, ADCS_E_FULL);
    assert_int_equal(ok, 4u);
    const uint64_t t0 = adcs_port_time_us();
    assert_int_equal(adcs_port_can_send(AUX, &f, 40000u), ADCS_E_FULL); /* bounded wait */
    const uint64_t waited = adcs_port_time_us() - t0;
    assert_true(waited >= 35000u && waited < 400000u);
    adcs_can_counters_t c;
    assert_int_equal(adcs_port_can_counters(AUX, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, 4u);
    assert_int_equal(c.tx_drops, 2u);
    assert_int_equal(c.tx_retries, ADCS_PORT_CAN_TX_RETRIES);

    /* Unplugged while a send is waiting: the retry gets through. */
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        sleep_ms(30u);
        snprintf(cmd, sizeof cmd, "tc qdisc change dev %s root plug release_indefinite", dev);
        _exit(sh(cmd) == 0 ? 0 : 1);
    }
    assert_int_equal(adcs_port_can_send(AUX, &f, 800000u), ADCS_OK);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_int_equal(adcs_port_can_counters(AUX, &c), ADCS_OK);
    assert_int_equal(c.tx_frames, 5u);
    assert_true(c.tx_retries > ADCS_PORT_CAN_TX_RETRIES);

    /* A link that is down is an error, not back-pressure. */
    snprintf(cmd, sizeof cmd, "ip link set %s down", dev);
    assert_int_equal(sh(cmd), 0);
    assert_int_equal(adcs_port_can_send(AUX, &f, 10000u), ADCS_E_IO);
    assert_int_equal(adcs_port_can_counters(AUX, &c), ADCS_OK);
    assert_int_equal(c.tx_errors, 1u);
    assert_int_equal(adcs_port_can_close(AUX), ADCS_OK);
    snprintf(cmd, sizeof cmd, "ip link delete %s", dev);
    assert_int_equal(sh(cmd), 0);
}

static void test_time_and_sleep_until(void **state)
{
    (void)state;
    const uint64_t t0 = adcs_port_time_us();
    adcs_port_sleep_until_us(t0 + 20000u);
    const uint64_t t1 = adcs_port_time_us();
    assert_true(t1 >= t0 + 20000u);
    assert_true(t1 < t0 + 500000u);
    adcs_port_sleep_until_us(t0); /* in the past: returns at once */
    assert_true(adcs_port_time_us() - t1 < 100000u);
}

int main(void)
{
    if (if_nametoindex(bus_name()) == 0u) {
        fprintf(stderr, "test_port_linux: no CAN interface %s; run through hil/uml/vcan-run\n",
                bus_name());
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_open_errors, teardown),
        cmocka_unit_test_teardown(test_rcvbuf, teardown),
        cmocka_unit_test_teardown(test_error_frame_option_set, teardown),
        cmocka_unit_test_teardown(test_send_receive_exact, teardown),
        cmocka_unit_test_teardown(test_filters, teardown),
        cmocka_unit_test_teardown(test_timestamps, teardown),
        cmocka_unit_test_teardown(test_error_frames_counted_and_foreign_frames_kept_out, teardown),
        cmocka_unit_test_teardown(test_receive_overflow_counted, teardown),
        cmocka_unit_test_teardown(test_back_pressure, teardown),
        cmocka_unit_test_teardown(test_time_and_sleep_until, teardown),
    };
    return cmocka_run_group_tests_name("port_linux", tests, NULL, NULL);
}
