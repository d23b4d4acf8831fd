/*
 * The slcan (LAWICEL) line codec (adcs/slcan.h). Integer only, no I/O.
 */
#include <string.h>

#include "adcs/slcan.h"

static const char hex_upper[16] = {'0', '1', '2', '3', '4', '5', '6', '7',
                                   '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};

/* Value of one hex digit (either case), or -1. */
static int hex_val(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* n hex digits (n <= 8) at s into *v; false if one is not a hex digit. */
static bool hex_field(const char *s, uint32_t n, uint32_t *v)
{
    uint32_t x = 0u;
    for (uint32_t k = 0u; k < n; k++) {
        const int d = hex_val(s[k]);
        if (d < 0) {
            return false;
        }
        x = (x << 4) | (uint32_t)d;
    }
    *v = x;
    return true;
}

static adcs_status_t bad(slcan_line_t *out, slcan_err_t err)
{
    out->kind = SLCAN_LINE_BAD;
    out->err = err;
    return err == SLCAN_ERR_RANGE ? ADCS_E_RANGE : ADCS_E_PARAM;
}

/* t/T/r/R lines. A data frame may carry a 4-digit time stamp after its data (adapters with
 * Z1 add one); it is accepted and ignored. */
static adcs_status_t decode_frame(const char *line, size_t len, slcan_line_t *out)
{
    const char c = line[0];
    const bool ext = (c == 'T' || c == 'R');
    const bool rtr = (c == 'r' || c == 'R');
    const uint32_t id_len = ext ? 8u : 3u;
    if (len < 1u + id_len + 1u) {
        return bad(out, SLCAN_ERR_SYNTAX);
    }
    uint32_t id = 0u;
    if (!hex_field(&line[1], id_len, &id)) {
        return bad(out, SLCAN_ERR_SYNTAX);
    }
    const char dlc_c = line[1u + id_len];
    if (dlc_c < '0' || dlc_c > '9') {
        return bad(out, SLCAN_ERR_SYNTAX);
    }
    const uint32_t dlc = (uint32_t)(dlc_c - '0');
    const uint32_t n_data = rtr ? 0u : 2u * (dlc > 8u ? 8u : dlc);
    const size_t head = 1u + id_len + 1u;
    if (len != head + n_data && len != head + n_data + 4u) {
        return bad(out, SLCAN_ERR_SYNTAX);
    }
    for (size_t k = head; k < len; k++) { /* data and time stamp: hex digits only */
        if (hex_val(line[k]) < 0) {
            return bad(out, SLCAN_ERR_SYNTAX);
        }
    }
    if (dlc > 8u || id > (ext ? SLCAN_EFF_MASK : SLCAN_SFF_MASK)) {
        return bad(out, SLCAN_ERR_RANGE);
    }
    slcan_frame_t *f = &out->frame;
    f->id = id;
    f->ext = ext;
    f->rtr = rtr;
    f->dlc = (uint8_t)dlc;
    for (uint32_t k = 0u; k < n_data / 2u; k++) {
        uint32_t b = 0u;
        (void)hex_field(&line[head + 2u * k], 2u, &b); /* checked above */
        f->data[k] = (uint8_t)b;
    }
    out->kind = SLCAN_LINE_FRAME;
    return ADCS_OK;
}

adcs_status_t slcan_decode(const char *line, size_t len, slcan_line_t *out)
{
    if (out == 0 || (line == 0 && len > 0u)) {
        return ADCS_E_NULL;
    }
    memset(out, 0, sizeof *out);
    if (len == 0u) {
        out->kind = SLCAN_LINE_EMPTY;
        return ADCS_OK;
    }
    if (len > SLCAN_LINE_MAX) {
        return bad(out, SLCAN_ERR_LONG);
    }
    uint32_t v = 0u;
    switch (line[0]) {
    case 't':
    case 'T':
    case 'r':
    case 'R':
        return decode_frame(line, len, out);
    case 'O':
    case 'L':
    case 'C':
    case 'F':
    case 'V':
    case 'N':
        if (len != 1u) {
            return bad(out, SLCAN_ERR_SYNTAX);
        }
        out->kind = line[0] == 'O'   ? SLCAN_LINE_OPEN
                    : line[0] == 'L' ? SLCAN_LINE_LISTEN
                    : line[0] == 'C' ? SLCAN_LINE_CLOSE
                    : line[0] == 'F' ? SLCAN_LINE_FLAGS
                    : line[0] == 'V' ? SLCAN_LINE_VERSION
                                     : SLCAN_LINE_SERIAL;
        return ADCS_OK;
    case 'S':
    case 'Z':
        if (len != 2u || line[1] < '0' || line[1] > '9') {
            return bad(out, SLCAN_ERR_SYNTAX);
        }
        v = (uint32_t)(line[1] - '0');
        if (v > (line[0] == 'S' ? SLCAN_SPEED_MAX : 1u)) {
            return bad(out, SLCAN_ERR_RANGE);
        }
        out->kind = line[0] == 'S' ? SLCAN_LINE_SPEED : SLCAN_LINE_TIMESTAMP;
        out->arg = (uint16_t)v;
        return ADCS_OK;
    case 's':
        if (len != 5u || !hex_field(&line[1], 4u, &v)) {
            return bad(out, SLCAN_ERR_SYNTAX);
        }
        out->kind = SLCAN_LINE_BTR;
        out->arg = (uint16_t)v;
        return ADCS_OK;
    default:
        return bad(out, SLCAN_ERR_UNKNOWN);
    }
}

adcs_status_t slcan_rx_init(slcan_rx_t *rx)
{
    if (rx == 0) {
        return ADCS_E_NULL;
    }
    memset(rx, 0, sizeof *rx);
    return ADCS_OK;
}

bool slcan_rx_push(slcan_rx_t *rx, uint8_t byte, slcan_line_t *out)
{
    if (rx == 0 || out == 0) {
        return false;
    }
    if (byte == (uint8_t)SLCAN_CR || byte == (uint8_t)SLCAN_BEL) {
        const bool overlong = rx->overlong;
        const uint32_t len = rx->len;
        rx->len = 0u;
        rx->overlong = false;
        if (overlong) {
            memset(out, 0, sizeof *out);
            (void)bad(out, SLCAN_ERR_LONG);
            return true;
        }
        if (byte == (uint8_t)SLCAN_BEL && len == 0u) {
            return false;
        }
        (void)slcan_decode(rx->buf, len, out);
        return true;
    }
    if (rx->len < SLCAN_LINE_MAX) {
        rx->buf[rx->len++] = (char)byte;
    } else {
        rx->overlong = true;
    }
    return false;
}

adcs_status_t slcan_encode_frame(char *buf, size_t cap, const slcan_frame_t *f, size_t *n)
{
    if (buf == 0 || f == 0 || n == 0) {
        return ADCS_E_NULL;
    }
    *n = 0u;
    if (f->dlc > 8u || f->id > (f->ext ? SLCAN_EFF_MASK : SLCAN_SFF_MASK)) {
        return ADCS_E_RANGE;
    }
    const uint32_t id_len = f->ext ? 8u : 3u;
    const uint32_t n_data = f->rtr ? 0u : f->dlc;
    const size_t total = 1u + id_len + 1u + 2u * n_data + 1u;
    if (cap < total) {
        return ADCS_E_FULL;
    }
    size_t p = 0u;
    buf[p++] = f->rtr ? (f->ext ? 'R' : 'r') : (f->ext ? 'T' : 't');
    for (uint32_t k = 0u; k < id_len; k++) {
        buf[p++] = hex_upper[(f->id >> (4u * (id_len - 1u - k))) & 0xFu];
    }
    buf[p++] = (char)('0' + f->dlc);
    for (uint32_t k = 0u; k < n_data; k++) {
        buf[p++] = hex_upper[f->data[k] >> 4];
        buf[p++] = hex_upper[f->data[k] & 0xFu];
    }
    buf[p++] = SLCAN_CR;
    *n = p;
    return ADCS_OK;
}

adcs_status_t slcan_encode_flags(char *buf, size_t cap, uint8_t flags, size_t *n)
{
    if (buf == 0 || n == 0) {
        return ADCS_E_NULL;
    }
    *n = 0u;
    if (cap < 4u) {
        return ADCS_E_FULL;
    }
    buf[0] = 'F';
    buf[1] = hex_upper[flags >> 4];
    buf[2] = hex_upper[flags & 0xFu];
    buf[3] = SLCAN_CR;
    *n = 4u;
    return ADCS_OK;
}
