/*
 * adcs-pil-replay: the reference for the processor-in-the-loop test (tests/py/test_pil.py).
 * The host build of the flight image's application (fsw/port/mcu/image/image_fixed.c: the
 * flight core with the fixed-point B-dot law, the image's parameters) fed a recorded frame
 * sequence under the lock-step clock rule of the image (image_loop.h), written here on its
 * own, from the rule's statement:
 *
 *   frames are buffered; each HARNESS_TIME(t) steps the core at t with the frames received
 *   since the previous one, each stamped t, in their order; a malformed or backward
 *   HARNESS_TIME steps nothing; frames before the first HARNESS_TIME are dropped; at most 32
 *   frames are buffered (more are dropped).
 *
 * Input: candump -L lines "(SECONDS) IFACE ID#HEX" on standard input (other lines, and the
 * time stamps, are ignored: only the order counts). Output: the frames the core returns, in
 * order, as "(SECONDS) pil ID#HEX" with the step's time; exit status 0, 1 on a read error,
 * 2 on bad usage.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_core.h"
#include "image_app.h"

#define IN_CAP 32u
#define OUT_CAP 8u

static int hexval(char c)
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

/* "(...) IFACE ID#HEX": 0 and *f on success. */
static int parse(const char *line, adcs_can_frame_t *f)
{
    const char *p = strchr(line, ')');
    if (p == 0) {
        return -1;
    }
    p = strchr(p, ' ');
    if (p == 0) {
        return -1;
    }
    p = strchr(p + 1, ' ');
    if (p == 0) {
        return -1;
    }
    p++;
    char *end = 0;
    const unsigned long id = strtoul(p, &end, 16);
    if (end == p || *end != '#' || id > ADCS_CAN_ID_MAX) {
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->id = (uint16_t)id;
    p = end + 1;
    while (hexval(p[0]) >= 0 && hexval(p[1]) >= 0) {
        if (f->dlc >= ADCS_CAN_DLC_MAX) {
            return -1;
        }
        f->data[f->dlc++] = (uint8_t)(hexval(p[0]) << 4 | hexval(p[1]));
        p += 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    (void)argv;
    if (argc != 1) {
        fprintf(stderr, "usage: adcs-pil-replay < INPUT.log > OUTPUT.log\n");
        return 2;
    }
    static fsw_core_t core;
    if (image_app_init(&core) != ADCS_OK) {
        fprintf(stderr, "adcs-pil-replay: image_app_init failed\n");
        return 1;
    }
    adcs_can_frame_t in[IN_CAP];
    uint32_t n_in = 0u, dropped = 0u, steps = 0u, step_errors = 0u;
    uint64_t now_us = 0u;
    int have_time = 0;
    char line[256];
    while (fgets(line, sizeof line, stdin) != 0) {
        adcs_can_frame_t f;
        if (parse(line, &f) != 0) {
            continue;
        }
        if (f.id != ADCS_ICD_HARNESS_TIME_FRAME_ID) {
            if (have_time && n_in < IN_CAP) {
                in[n_in++] = f;
            } else {
                dropped++;
            }
            continue;
        }
        struct adcs_icd_harness_time_t ht;
        if (adcs_icd_harness_time_unpack(&ht, f.data, f.dlc) != 0 ||
            (have_time && ht.harness_time_t < now_us)) {
            continue;
        }
        now_us = ht.harness_time_t;
        have_time = 1;
        for (uint32_t k = 0u; k < n_in; k++) {
            in[k].t_us = now_us;
        }
        adcs_can_frame_t out[OUT_CAP];
        uint32_t n_out = 0u;
        if (fsw_core_step(&core, now_us, in, n_in, out, OUT_CAP, &n_out) != ADCS_OK) {
            step_errors++; /* as the image counts them (image_loop_stats.step_errors) */
        }
        n_in = 0u;
        steps++;
        for (uint32_t k = 0u; k < n_out; k++) {
            printf("(%" PRIu64 ".%06" PRIu64 ") pil %03X#", now_us / 1000000u, now_us % 1000000u,
                   (unsigned)out[k].id);
            for (uint32_t b = 0u; b < out[k].dlc; b++) {
                printf("%02X", out[k].data[b]);
            }
            printf("\n");
        }
    }
    fprintf(stderr, "adcs-pil-replay: %s, %" PRIu32 " steps (%" PRIu32 " with an error), %" PRIu32
            " frames dropped\n", image_app_law_name, steps, step_errors, dropped);
    return ferror(stdin) ? 1 : 0;
}
