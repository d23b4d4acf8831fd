/*
 * libFuzzer target over the slcan line codec (fsw/slcan, adcs/slcan.h), the part of the
 * Cortex-M3 port that parses whatever arrives on its UART. Checks what must hold for any input:
 * no crash or undefined behaviour (ASan + UBSan); every decoded frame is within range and
 * re-encodes to a line that decodes to the same frame; decoding a line is independent of how
 * the bytes were split (the assembler gives the same lines as decoding each CR-terminated
 * piece); the first 13 bytes, read as a frame, either encode or are refused, never overrun.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/slcan.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_frame(const slcan_frame_t *f)
{
    if (f->dlc > 8u || f->id > (f->ext ? SLCAN_EFF_MASK : SLCAN_SFF_MASK)) {
        abort();
    }
    char buf[SLCAN_FRAME_LINE_MAX];
    size_t n = 0u;
    if (slcan_encode_frame(buf, sizeof buf, f, &n) != ADCS_OK || n < 6u || buf[n - 1u] != '\r') {
        abort();
    }
    slcan_line_t back;
    if (slcan_decode(buf, n - 1u, &back) != ADCS_OK || back.kind != SLCAN_LINE_FRAME ||
        back.frame.id != f->id || back.frame.ext != f->ext || back.frame.rtr != f->rtr ||
        back.frame.dlc != f->dlc ||
        (!f->rtr && memcmp(back.frame.data, f->data, f->dlc) != 0)) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* 1. The byte stream through the assembler, as the port feeds it. */
    slcan_rx_t rx;
    (void)slcan_rx_init(&rx);
    size_t start = 0u;
    for (size_t k = 0u; k < size; k++) {
        slcan_line_t l;
        const bool ended = slcan_rx_push(&rx, data[k], &l);
        const bool is_end = data[k] == '\r' || data[k] == '\a';
        if (ended != (is_end && !(data[k] == '\a' && k == start))) {
            abort(); /* a line ends exactly at CR, and at BEL unless the line is empty */
        }
        if (ended) {
            /* 2. The same line decoded directly. */
            slcan_line_t direct;
            const size_t len = k - start;
            (void)slcan_decode((const char *)&data[start], len, &direct);
            if (len > SLCAN_LINE_MAX) {
                if (l.kind != SLCAN_LINE_BAD || l.err != SLCAN_ERR_LONG) {
                    abort();
                }
            } else if (l.kind != direct.kind || l.err != direct.err || l.arg != direct.arg ||
                       memcmp(&l.frame, &direct.frame, sizeof l.frame) != 0) {
                abort();
            }
            if (l.kind == SLCAN_LINE_FRAME) {
                check_frame(&l.frame);
            }
            if (l.kind == SLCAN_LINE_BAD && l.err == SLCAN_ERR_NONE) {
                abort();
            }
        }
        if (is_end) {
            start = k + 1u;
        }
    }
    /* 3. Bytes as a frame for the encoder. */
    if (size >= 13u) {
        slcan_frame_t f;
        memset(&f, 0, sizeof f);
        f.id = (uint32_t)data[0] | (uint32_t)data[1] << 8 | (uint32_t)data[2] << 16 |
               (uint32_t)data[3] << 24;
        f.ext = (data[4] & 1u) != 0u;
        f.rtr = (data[4] & 2u) != 0u;
        f.dlc = data[4] >> 4;
        memcpy(f.data, &data[5], 8u);
        char buf[SLCAN_FRAME_LINE_MAX];
        size_t n = 0u;
        const size_t cap = data[4] & 4u ? (size_t)(data[5] % (SLCAN_FRAME_LINE_MAX + 1u)) : sizeof buf;
        const adcs_status_t st = slcan_encode_frame(buf, cap, &f, &n);
        const bool valid = f.dlc <= 8u && f.id <= (f.ext ? SLCAN_EFF_MASK : SLCAN_SFF_MASK);
        if (!valid && st != ADCS_E_RANGE) {
            abort();
        }
        if (st == ADCS_OK) {
            if (!f.rtr) {
                check_frame(&f);
            }
            if (n > cap) {
                abort();
            }
        } else if (n != 0u) {
            abort();
        }
    }
    return 0;
}
