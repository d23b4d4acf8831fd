/*
 * adcs-numparse: the strict number parser (sim/cli.h) as a line filter, for the property tests
 * that hold it against Python's own parsers (tests/py/test_cli.py).
 *
 *   stdin:  KIND MIN MAX HEX     KIND u64 | double | duration; MIN and MAX the closed range
 *                                (u64 and duration: decimal integers [us for a duration];
 *                                double: any strtod form, e.g. Python's float.hex()); HEX the
 *                                text to parse, as hexadecimal bytes ("-" for the empty text)
 *   stdout: "ok VALUE" (u64 and duration in decimal, double in C99 %a) or "err STATUS MESSAGE",
 *           one line per input line, flushed.
 * Exit status 0, or 2 for an input line that is not of this form.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/cli.h"

#define LINE_CHARS 65536

static int unhex(const char *h, char *out, size_t cap)
{
    if (strcmp(h, "-") == 0) {
        out[0] = '\0';
        return 0;
    }
    size_t n = strlen(h);
    if (n % 2u != 0u || n / 2u >= cap) {
        return -1;
    }
    for (size_t i = 0; i < n / 2u; i++) {
        unsigned b;
        if (sscanf(h + 2u * i, "%2x", &b) != 1) {
            return -1;
        }
        out[i] = (char)b;
    }
    out[n / 2u] = '\0';
    return strlen(out) == n / 2u ? 0 : -1; /* a NUL byte cannot reach a C string */
}

static const char help_text[] =
    "usage: adcs-numparse < LINES\n"
    "The strict number parser of every host command line and scenario file as a line filter.\n"
    "  stdin:  KIND MIN MAX HEX   KIND u64 | double | duration; MIN and MAX the closed range;\n"
    "                             HEX the text to parse as hexadecimal bytes (\"-\": empty)\n"
    "  stdout: \"ok VALUE\" or \"err STATUS MESSAGE\", one line per input line\n"
    "  --help  this text\n"
    "Exit status 0, or 2 for an input line that is not of this form.\n";

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        return fputs(help_text, stdout) < 0 || fflush(stdout) != 0;
    }
    if (argc != 1) {
        fputs(help_text, stderr);
        return 2;
    }
    static char line[LINE_CHARS];
    static char text[LINE_CHARS / 2];
    while (fgets(line, sizeof line, stdin) != NULL) {
        char kind[16], lo[64], hi[64];
        static char hex[LINE_CHARS];
        if (sscanf(line, "%15s %63s %63s %65535s", kind, lo, hi, hex) != 4 ||
            unhex(hex, text, sizeof text) != 0) {
            fprintf(stderr, "adcs-numparse: bad input line\n");
            return 2;
        }
        char err[256] = "";
        adcs_status_t st;
        if (strcmp(kind, "u64") == 0) {
            uint64_t v = 0;
            st = sim_cli_u64(&v, "--x", text, strtoull(lo, NULL, 10), strtoull(hi, NULL, 10), err,
                             sizeof err);
            if (st == ADCS_OK) {
                printf("ok %" PRIu64 "\n", v);
            }
        } else if (strcmp(kind, "double") == 0) {
            double v = 0.0;
            st = sim_cli_double(&v, "--x", text, strtod(lo, NULL), strtod(hi, NULL), err,
                                sizeof err);
            if (st == ADCS_OK) {
                printf("ok %a\n", v);
            }
        } else if (strcmp(kind, "duration") == 0) {
            int64_t v = 0;
            st = sim_cli_duration_us(&v, "--x", text, strtoll(lo, NULL, 10),
                                     strtoll(hi, NULL, 10), err, sizeof err);
            if (st == ADCS_OK) {
                printf("ok %" PRId64 "\n", v);
            }
        } else {
            fprintf(stderr, "adcs-numparse: unknown kind %s\n", kind);
            return 2;
        }
        if (st != ADCS_OK) {
            printf("err %d %s\n", (int)st, err);
        }
        if (fflush(stdout) != 0) {
            return 1;
        }
    }
    return 0;
}
