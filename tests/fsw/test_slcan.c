/*
 * The slcan line codec (fsw/slcan, adcs/slcan.h), host and Cortex-M3. The expected lines are
 * those of the protocol's own documentation: the examples of Linux's slcan driver
 * (drivers/net/can/slcan/slcan-core.c, "SLCAN ENCAPSULATION FORMAT") and the two lines checked
 * through the real driver inside User-Mode Linux (tests/py/test_slcan.py: "t12381122334455667788" arrives as
 * id 0x123 with 8 bytes, a frame 0x181 [AB CD] leaves as "t1812ABCD").
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#if defined(__unix__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "adcs/slcan.h"

static slcan_line_t decode_str(const char *s)
{
    slcan_line_t l;
    (void)slcan_decode(s, strlen(s), &l);
    return l;
}

static void test_decode_documented_frames(void **state)
{
    (void)state;
    slcan_line_t l = decode_str("t12381122334455667788");
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_int_equal(l.frame.id, 0x123);
    assert_false(l.frame.ext);
    assert_false(l.frame.rtr);
    assert_int_equal(l.frame.dlc, 8);
    const uint8_t want[8] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
    assert_memory_equal(l.frame.data, want, 8);

    l = decode_str("t1230");
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_int_equal(l.frame.id, 0x123);
    assert_int_equal(l.frame.dlc, 0);

    l = decode_str("t4563112233");
    assert_int_equal(l.frame.id, 0x456);
    assert_int_equal(l.frame.dlc, 3);
    assert_int_equal(l.frame.data[0], 0x11);
    assert_int_equal(l.frame.data[2], 0x33);
    assert_int_equal(l.frame.data[3], 0); /* the rest zero */

    l = decode_str("T12ABCDEF2AA55");
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_true(l.frame.ext);
    assert_int_equal(l.frame.id, 0x12ABCDEF);
    assert_int_equal(l.frame.dlc, 2);
    assert_int_equal(l.frame.data[0], 0xAA);
    assert_int_equal(l.frame.data[1], 0x55);

    l = decode_str("r1230");
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_true(l.frame.rtr);
    l = decode_str("r1238"); /* a remote frame has a DLC but no data digits */
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_int_equal(l.frame.dlc, 8);

    l = decode_str("t1812abcd"); /* lower-case digits are accepted */
    assert_int_equal(l.frame.id, 0x181);
    assert_int_equal(l.frame.data[0], 0xAB);
    assert_int_equal(l.frame.data[1], 0xCD);

    l = decode_str("t1812ABCD1A2B"); /* with a Z1 time stamp */
    assert_int_equal(l.kind, SLCAN_LINE_FRAME);
    assert_int_equal(l.frame.dlc, 2);
}

static void test_encode_documented_frames(void **state)
{
    (void)state;
    char buf[SLCAN_FRAME_LINE_MAX];
    size_t n = 0;
    slcan_frame_t f = {.id = 0x181, .dlc = 2, .data = {0xAB, 0xCD}};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_OK);
    assert_int_equal(n, 10);
    assert_memory_equal(buf, "t1812ABCD\r", 10);

    f = (slcan_frame_t){.id = 0x12ABCDEF, .ext = true, .dlc = 2, .data = {0xAA, 0x55}};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_OK);
    assert_memory_equal(buf, "T12ABCDEF2AA55\r", 15);

    f = (slcan_frame_t){.id = 0x7FF, .rtr = true, .dlc = 4};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_OK);
    assert_memory_equal(buf, "r7FF4\r", 6);

    f = (slcan_frame_t){.id = 0x1FFFFFFF, .ext = true, .dlc = 8,
                        .data = {1, 2, 3, 4, 5, 6, 7, 0xFF}};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_OK);
    assert_int_equal(n, SLCAN_FRAME_LINE_MAX);
    assert_memory_equal(buf, "T1FFFFFFF801020304050607FF\r", SLCAN_FRAME_LINE_MAX);

    assert_int_equal(slcan_encode_frame(buf, 26, &f, &n), ADCS_E_FULL);
    assert_int_equal(n, 0);
    f.id = 0x20000000;
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_E_RANGE);
    f = (slcan_frame_t){.id = 0x800, .dlc = 0};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_E_RANGE);
    f = (slcan_frame_t){.id = 0x100, .dlc = 9};
    assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_E_RANGE);
    assert_int_equal(slcan_encode_frame(0, sizeof buf, &f, &n), ADCS_E_NULL);

    assert_int_equal(slcan_encode_flags(buf, sizeof buf, 0x08, &n), ADCS_OK);
    assert_memory_equal(buf, "F08\r", 4);
    assert_int_equal(slcan_encode_flags(buf, 3, 0x08, &n), ADCS_E_FULL);
}

/* Every frame encodes to a line that decodes to the same frame. The frames are drawn with a
 * fixed-seed generator (the same on host and target); hypothesis draws them in
 * tests/py/test_slcan.py against an independent encoder. */
static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static void test_round_trip(void **state)
{
    (void)state;
    uint32_t seed = 12345u;
    for (int k = 0; k < 5000; k++) {
        slcan_frame_t f;
        memset(&f, 0, sizeof f);
        f.ext = (lcg(&seed) & 1u) != 0u;
        f.rtr = (lcg(&seed) % 8u) == 0u;
        f.id = lcg(&seed) & (f.ext ? SLCAN_EFF_MASK : SLCAN_SFF_MASK);
        f.dlc = (uint8_t)(lcg(&seed) % 9u);
        if (!f.rtr) {
            for (uint8_t b = 0; b < f.dlc; b++) {
                f.data[b] = (uint8_t)lcg(&seed);
            }
        }
        char buf[SLCAN_FRAME_LINE_MAX];
        size_t n = 0;
        assert_int_equal(slcan_encode_frame(buf, sizeof buf, &f, &n), ADCS_OK);
        assert_int_equal(buf[n - 1], '\r');
        slcan_line_t l;
        assert_int_equal(slcan_decode(buf, n - 1u, &l), ADCS_OK);
        assert_int_equal(l.kind, SLCAN_LINE_FRAME);
        assert_memory_equal(&l.frame, &f, sizeof f);
    }
}

static void test_commands(void **state)
{
    (void)state;
    assert_int_equal(decode_str("O").kind, SLCAN_LINE_OPEN);
    assert_int_equal(decode_str("L").kind, SLCAN_LINE_LISTEN);
    assert_int_equal(decode_str("C").kind, SLCAN_LINE_CLOSE);
    assert_int_equal(decode_str("F").kind, SLCAN_LINE_FLAGS);
    assert_int_equal(decode_str("V").kind, SLCAN_LINE_VERSION);
    assert_int_equal(decode_str("N").kind, SLCAN_LINE_SERIAL);
    assert_int_equal(decode_str("").kind, SLCAN_LINE_EMPTY);
    slcan_line_t l = decode_str("S8");
    assert_int_equal(l.kind, SLCAN_LINE_SPEED);
    assert_int_equal(l.arg, 8);
    l = decode_str("S0");
    assert_int_equal(l.arg, 0);
    l = decode_str("s031C");
    assert_int_equal(l.kind, SLCAN_LINE_BTR);
    assert_int_equal(l.arg, 0x031C);
    l = decode_str("Z1");
    assert_int_equal(l.kind, SLCAN_LINE_TIMESTAMP);
    assert_int_equal(l.arg, 1);
}

static void expect_bad(const char *s, slcan_err_t err)
{
    slcan_line_t l;
    const adcs_status_t st = slcan_decode(s, strlen(s), &l);
    assert_int_equal(l.kind, SLCAN_LINE_BAD);
    assert_int_equal(l.err, err);
    assert_int_equal(st, err == SLCAN_ERR_RANGE ? ADCS_E_RANGE : ADCS_E_PARAM);
}

static void test_malformed(void **state)
{
    (void)state;
    expect_bad("S9", SLCAN_ERR_RANGE);
    expect_bad("Z2", SLCAN_ERR_RANGE);
    expect_bad("t1239", SLCAN_ERR_SYNTAX);      /* DLC 9 needs 16 digits: length wrong */
    expect_bad("t123900112233445566778899AA", SLCAN_ERR_SYNTAX);
    expect_bad("t12390011223344556677", SLCAN_ERR_RANGE); /* DLC 9, 8 bytes of data */
    expect_bad("t8000", SLCAN_ERR_RANGE);       /* 11-bit id above 0x7FF */
    expect_bad("T200000000", SLCAN_ERR_RANGE);  /* 29-bit id above 0x1FFFFFFF */
    expect_bad("t12", SLCAN_ERR_SYNTAX);
    expect_bad("t12G0", SLCAN_ERR_SYNTAX);
    expect_bad("t1232AB", SLCAN_ERR_SYNTAX);    /* one data digit short */
    expect_bad("t1231ABC", SLCAN_ERR_SYNTAX);   /* one too many */
    expect_bad("t1231AX", SLCAN_ERR_SYNTAX);
    expect_bad("t123A", SLCAN_ERR_SYNTAX);      /* DLC not a decimal digit */
    expect_bad("OO", SLCAN_ERR_SYNTAX);
    expect_bad("S", SLCAN_ERR_SYNTAX);
    expect_bad("s12", SLCAN_ERR_SYNTAX);
    expect_bad("x", SLCAN_ERR_UNKNOWN);
    expect_bad("\x80", SLCAN_ERR_UNKNOWN);
    slcan_line_t l;
    assert_int_equal(slcan_decode(0, 3, &l), ADCS_E_NULL);
    assert_int_equal(slcan_decode("O", 1, 0), ADCS_E_NULL);
    assert_int_equal(slcan_decode(0, 0, &l), ADCS_OK);
    assert_int_equal(l.kind, SLCAN_LINE_EMPTY);
}

static int push_str(slcan_rx_t *rx, const char *s, slcan_line_t *lines, int cap)
{
    int n = 0;
    for (const char *p = s; *p != '\0'; p++) {
        if (slcan_rx_push(rx, (uint8_t)*p, &lines[n]) && n + 1 < cap) {
            n++;
        }
    }
    return n;
}

static void test_assembler(void **state)
{
    (void)state;
    slcan_rx_t rx;
    assert_int_equal(slcan_rx_init(&rx), ADCS_OK);
    slcan_line_t lines[8];
    /* Linux's open sequence, then a frame split anywhere, then an empty line. */
    int n = push_str(&rx, "C\rS8\rO\rt1812AB", lines, 8);
    assert_int_equal(n, 3);
    assert_int_equal(lines[0].kind, SLCAN_LINE_CLOSE);
    assert_int_equal(lines[1].kind, SLCAN_LINE_SPEED);
    assert_int_equal(lines[2].kind, SLCAN_LINE_OPEN);
    n = push_str(&rx, "CD\r\r", lines, 8);
    assert_int_equal(n, 2);
    assert_int_equal(lines[0].kind, SLCAN_LINE_FRAME);
    assert_int_equal(lines[0].frame.data[1], 0xCD);
    assert_int_equal(lines[1].kind, SLCAN_LINE_EMPTY);
    /* BEL ends a line as CR does; a BEL alone is an answer, not a line. */
    n = push_str(&rx, "\a\aO\a", lines, 8);
    assert_int_equal(n, 1);
    assert_int_equal(lines[0].kind, SLCAN_LINE_OPEN);
    /* An over-long line is discarded up to its end, the next one is whole. */
    n = push_str(&rx, "t123800112233445566778899AABBCCDDEEFF\rt1230\r", lines, 8);
    assert_int_equal(n, 2);
    assert_int_equal(lines[0].kind, SLCAN_LINE_BAD);
    assert_int_equal(lines[0].err, SLCAN_ERR_LONG);
    assert_int_equal(lines[1].kind, SLCAN_LINE_FRAME);
    assert_int_equal(lines[1].frame.id, 0x123);
    /* Exactly SLCAN_LINE_MAX characters is still a line. */
    n = push_str(&rx, "T1FFFFFFF8001122334455667712AB\r", lines, 8);
    assert_int_equal(n, 1);
    assert_int_equal(lines[0].kind, SLCAN_LINE_FRAME);
    assert_false(slcan_rx_push(0, '\r', &lines[0]));
    assert_false(slcan_rx_push(&rx, '\r', 0));
    assert_int_equal(slcan_rx_init(0), ADCS_E_NULL);
}

#if defined(__unix__)
/* The decoder reads line[0..len-1] and nothing after it: every prefix of well-formed and
 * malformed lines is decoded from the very end of a page whose next page is inaccessible, so a
 * read one byte past the line faults (SIGSEGV fails the test, with or without ASan). Host only:
 * the Cortex-M3 images have no memory protection to place the line against. */
static void test_decode_reads_only_the_line(void **state)
{
    (void)state;
    const long page = sysconf(_SC_PAGESIZE);
    assert_true(page > 64);
    char *map = mmap(0, 2u * (size_t)page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    assert_true(map != MAP_FAILED);
    assert_int_equal(mprotect(map + page, (size_t)page, PROT_NONE), 0);
    static const char *const lines[] = {
        "t12381122334455667788", "T1FFFFFFF8001122334455667712AB", "t1230", "r1238", "R12345678" "0",
        "t12300000", "S8", "O", "C", "t8000", "t1232AB",
    };
    size_t decoded = 0u;
    for (size_t i = 0u; i < sizeof(lines) / sizeof(lines[0]); i++) {
        const size_t n = strlen(lines[i]);
        for (size_t k = 0u; k <= n; k++) {
            char *at = map + page - k;
            memcpy(at, lines[i], k);
            slcan_line_t l;
            (void)slcan_decode(at, k, &l);
            decoded++;
        }
    }
    assert_true(decoded > 100u);
    assert_int_equal(munmap(map, 2u * (size_t)page), 0);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decode_documented_frames),
        cmocka_unit_test(test_encode_documented_frames),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_assembler),
#if defined(__unix__)
        cmocka_unit_test(test_decode_reads_only_the_line),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
