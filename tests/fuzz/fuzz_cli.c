/*
 * libFuzzer target over the strict number parser (sim/cli.h): any bytes as the text of an
 * option. Checks for any input: no crash or undefined behaviour; refusals write nothing and
 * name the option; an accepted integer is all digits and prints back to the same text (less
 * leading zeros); an accepted real is finite and is what strtod reads; an accepted duration is
 * also a real, and its microseconds are that real times 10^6 to within the double's rounding.
 * FUZZ_MAX_LEN 128
 */
#include <float.h>
#include <inttypes.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char text[160];
    if (size >= sizeof text) {
        return 0;
    }
    memcpy(text, data, size);
    text[size] = '\0';
    char err[256];
    uint64_t u = 7u;
    if (sim_cli_u64(&u, "--n", text, 0u, UINT64_MAX, err, sizeof err) == ADCS_OK) {
        const char *p = text;
        while (*p == '0' && p[1] != '\0') {
            p++;
        }
        char back[32];
        (void)snprintf(back, sizeof back, "%" PRIu64, u);
        if (strcmp(back, p) != 0) abort();
    } else if (u != 7u || strncmp(err, "--n: ", 5) != 0) {
        abort();
    }
    double d = 7.0;
    const adcs_status_t sd = sim_cli_double(&d, "--x", text, -DBL_MAX, DBL_MAX, err, sizeof err);
    if (sd == ADCS_OK) {
        if (!isfinite(d) || d != strtod(text, NULL)) abort();
    } else if (d != 7.0 || strncmp(err, "--x: ", 5) != 0) {
        abort();
    }
    int64_t us = 7;
    if (sim_cli_duration_us(&us, "--t", text, 0, INT64_MAX, err, sizeof err) == ADCS_OK) {
        if (sd != ADCS_OK || d < 0.0) abort(); /* a duration is a real, not negative */
        const double want = d * 1e6;
        if (fabs((double)us - want) > 1e-12 * fabs(want) + 1e-9) abort();
    } else if (us != 7 || strncmp(err, "--t: ", 5) != 0) {
        abort();
    }
    return 0;
}
