/*
 * The slcan (LAWICEL) line codec: CAN frames and adapter commands as ASCII lines, the protocol
 * of Linux's slcan line discipline (drivers/net/can/slcan) and of LAWICEL CANUSB adapters.
 * A pure unit: bytes in, decoded lines out, frames in, bytes out; no I/O, no heap, no clock.
 * The Cortex-M3 port (fsw/port/mcu) runs it over a UART; nothing else needs to know.
 *
 * Lines end with CR (0x0D). Linux's driver also ends a line at BEL (0x07), the adapter's error
 * answer, so the assembler does too. The lines of the protocol, host to adapter:
 *   tIIIL<dd>..   11-bit data frame: III 3 hex digits, L the DLC '0'..'8', 2L hex digits
 *   TIIIIIIIIL..  29-bit data frame (8 hex digits)
 *   rIIIL, RIIIIIIIIL  remote frames (no data digits)
 *   Sn            bit rate n = 0..8 (10, 20, 50, 100, 125, 250, 500, 800, 1000 kbit/s)
 *   sBBBB         bit timing registers (BTR0 BTR1, hex)
 *   O / L / C     open (normal) / open listen-only / close the channel
 *   F             read the status flags, answered "Fxx" + CR
 *   V / N         version "Vhhss" / serial number "Nxxxx"
 *   Zn            time stamps off (0) / on (1)
 *   (empty line)  a CR alone: answered with CR (used to flush the adapter's line buffer)
 * An accepted command is answered with CR, a refused one with BEL. The adapter sends received
 * frames as t/T/r/R lines. Hex digits are accepted in either case and written in upper case,
 * as Linux writes them.
 */
#ifndef ADCS_SLCAN_H
#define ADCS_SLCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/status.h"

/* Longest line the assembler keeps, without its CR: "T" + 8 id + DLC + 16 data digits + 4 time
 * stamp digits = 30. A longer line is discarded up to its end and reported too long. */
#define SLCAN_LINE_MAX 30u
/* Longest line the encoder writes, CR included ("T" + 8 + 1 + 16 + CR). */
#define SLCAN_FRAME_LINE_MAX 27u

/* The line ends: CR ends every line and answers an accepted command, BEL a refused one. */
#define SLCAN_CR '\r'
#define SLCAN_BEL '\a'

/* The identifier widths: 11-bit (t, r) and 29-bit (T, R). */
#define SLCAN_SFF_MASK 0x7FFu
#define SLCAN_EFF_MASK 0x1FFFFFFFu
#define SLCAN_SPEED_MAX 8u /* S8: 1 Mbit/s */

/* What a decoded line is. */
typedef enum {
    SLCAN_LINE_FRAME = 0, /* t, T, r, R: frame below */
    SLCAN_LINE_EMPTY,     /* a CR alone */
    SLCAN_LINE_OPEN,      /* O */
    SLCAN_LINE_LISTEN,    /* L */
    SLCAN_LINE_CLOSE,     /* C */
    SLCAN_LINE_SPEED,     /* Sn: arg = n */
    SLCAN_LINE_BTR,       /* sBBBB: arg = BTR0 << 8 | BTR1 */
    SLCAN_LINE_FLAGS,     /* F */
    SLCAN_LINE_VERSION,   /* V */
    SLCAN_LINE_SERIAL,    /* N */
    SLCAN_LINE_TIMESTAMP, /* Zn: arg = n */
    SLCAN_LINE_BAD,       /* not a valid line: err below */
} slcan_kind_t;

/* Why a line is SLCAN_LINE_BAD. */
typedef enum {
    SLCAN_ERR_NONE = 0, /* a valid line */
    SLCAN_ERR_UNKNOWN, /* first character names no command */
    SLCAN_ERR_SYNTAX,  /* a non-hex digit, or the wrong number of characters */
    SLCAN_ERR_RANGE,   /* DLC above 8, identifier above its width, S above 8, Z not 0/1 */
    SLCAN_ERR_LONG,    /* longer than SLCAN_LINE_MAX: discarded */
} slcan_err_t;

/* A CAN frame as a t, T, r or R line carries it. */
typedef struct {
    uint32_t id;  /* 11-bit (ext false) or 29-bit (ext true) identifier */
    bool ext;     /* 29-bit identifier (T, R) */
    bool rtr;     /* remote frame (r, R): no data bytes */
    uint8_t dlc;  /* 0..8 */
    uint8_t data[8]; /* data[0..dlc-1] of a data frame, the rest zero */
} slcan_frame_t;

/* One decoded line. */
typedef struct {
    slcan_kind_t kind;   /* what the line is */
    slcan_err_t err;     /* SLCAN_LINE_BAD only */
    uint16_t arg;        /* SPEED, BTR, TIMESTAMP */
    slcan_frame_t frame; /* FRAME only */
} slcan_line_t;

/* The line assembler: bytes in, one complete line at a time out. */
typedef struct {
    char buf[SLCAN_LINE_MAX]; /* the current line's characters so far */
    uint32_t len;             /* how many */
    bool overlong; /* the current line ran past SLCAN_LINE_MAX: discarded at its end */
} slcan_rx_t;

/* Empties the assembler. Returns ADCS_OK or ADCS_E_NULL. */
adcs_status_t slcan_rx_init(slcan_rx_t *rx);

/*
 * Feeds one byte. Returns true when the byte (CR or BEL) ended a line, which is then decoded
 * into *out (SLCAN_LINE_BAD with err SLCAN_ERR_LONG for an over-long one); false otherwise
 * (*out untouched). A BEL ending an empty line is not a line (it is an adapter's answer).
 * NULL rx or out: false, nothing done.
 */
bool slcan_rx_push(slcan_rx_t *rx, uint8_t byte, slcan_line_t *out);

/*
 * Decodes one line of len characters without its CR (line may be NULL when len is 0).
 * Always writes *out (SLCAN_LINE_BAD for an invalid line). Returns ADCS_OK for a valid line,
 * ADCS_E_RANGE (err SLCAN_ERR_RANGE) or ADCS_E_PARAM (unknown command, syntax, too long) for
 * an invalid one, ADCS_E_NULL (out NULL, or line NULL with len > 0).
 */
adcs_status_t slcan_decode(const char *line, size_t len, slcan_line_t *out);

/*
 * Encodes a frame as its line, CR included, into buf[0..*n-1] (not NUL-terminated).
 * Returns ADCS_OK; ADCS_E_NULL; ADCS_E_RANGE (id above its width, dlc above 8);
 * ADCS_E_FULL (cap too small: nothing written, *n 0).
 */
adcs_status_t slcan_encode_frame(char *buf, size_t cap, const slcan_frame_t *f, size_t *n);

/* Status flags answer "Fxx" + CR (4 bytes). Same returns as slcan_encode_frame. */
adcs_status_t slcan_encode_flags(char *buf, size_t cap, uint8_t flags, size_t *n);

/* Status flag bits of the F answer (LAWICEL CANUSB manual). */
enum {
    SLCAN_FLAG_RX_FIFO_FULL = 0x01,
    SLCAN_FLAG_TX_FIFO_FULL = 0x02,
    SLCAN_FLAG_ERR_WARNING = 0x04,
    SLCAN_FLAG_DATA_OVERRUN = 0x08,
    SLCAN_FLAG_ERR_PASSIVE = 0x20,
    SLCAN_FLAG_ARB_LOST = 0x40,
    SLCAN_FLAG_BUS_ERROR = 0x80,
};

#endif /* ADCS_SLCAN_H */
