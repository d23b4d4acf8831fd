/*
 * The fault specifications of a session (hil/harness.h, hil/README.md "Faults").
 *
 *   KIND[:ARG[:ARG]][@T0-T1]      T0, T1 in simulated seconds, open-ended "@T0-"
 *   drop:ID  delay:ID:US  dup:ID  corrupt:ID     a board frame dropped, delayed, doubled, cut
 *   mag-stuck  mag-silent  mag-invalid  mag-coils-on  asb-silent   a board's failure mode
 *   coil-dead:AXIS                               an open torquer coil, AXIS 0..2
 *   time-drop                                    harness time frames not sent
 *   babble:ID:PERIOD_US                          a babbling node
 *   busoff:mag|mtq|asb                           a board that sends nothing
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hil/harness.h"

/* One 8-byte frame at 1 Mbit/s: 47 + 64 bits (the bus model's count, no stuff bits) [us]. */
#define BABBLE_MIN_PERIOD_US 111u

static int fail(char *err, size_t cap, const char *spec, const char *why)
{
    snprintf(err, cap, "--fault %s: %s", spec, why);
    return -1;
}

/* Whole string, decimal or 0x hexadecimal, <= max. */
static int parse_u32(const char *s, uint32_t max, uint32_t *v)
{
    if (s == 0 || *s == '\0' || *s == '-' || *s == '+' || *s == ' ') {
        return -1;
    }
    char *end = 0;
    errno = 0;
    const unsigned long long x = strtoull(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || x > max) {
        return -1;
    }
    *v = (uint32_t)x;
    return 0;
}

/* Seconds, whole string, finite, >= 0, to whole microseconds. */
static int parse_s(const char *s, uint64_t *us)
{
    if (s == 0 || *s == '\0' || *s == ' ' || *s == '+' || *s == '-') {
        return -1;
    }
    char *end = 0;
    errno = 0;
    const double x = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(x) || x < 0.0 || x > 1e12) {
        return -1;
    }
    const double u = x * 1e6;
    if (fabs(u - nearbyint(u)) > 1e-3) {
        return -1; /* not a whole microsecond */
    }
    *us = (uint64_t)llround(u);
    return 0;
}

int hil_fault_parse(const char *spec, hil_fault_t *f, char *err, size_t cap)
{
    memset(f, 0, sizeof(*f));
    if (spec == 0 || strlen(spec) >= sizeof(f->spec)) {
        return fail(err, cap, spec != 0 ? spec : "", "empty or longer than 63 characters");
    }
    snprintf(f->spec, sizeof(f->spec), "%s", spec);
    char buf[64];
    snprintf(buf, sizeof(buf), "%s", spec);
    f->t0_us = 0u;
    f->t1_us = UINT64_MAX;
    char *at = strchr(buf, '@');
    if (at != 0) {
        *at++ = '\0';
        char *dash = strchr(at, '-');
        if (dash == 0) {
            return fail(err, cap, spec, "the window is @T0-T1 or @T0-");
        }
        *dash++ = '\0';
        if (parse_s(at, &f->t0_us) != 0) {
            return fail(err, cap, spec, "T0 is not a time in seconds (whole microseconds)");
        }
        if (*dash != '\0') {
            if (parse_s(dash, &f->t1_us) != 0) {
                return fail(err, cap, spec, "T1 is not a time in seconds (whole microseconds)");
            }
            if (f->t1_us <= f->t0_us) {
                return fail(err, cap, spec, "T1 must be after T0");
            }
        }
    }
    char *a1 = strchr(buf, ':'), *a2 = 0;
    if (a1 != 0) {
        *a1++ = '\0';
        a2 = strchr(a1, ':');
        if (a2 != 0) {
            *a2++ = '\0';
        }
    }
    static const struct {
        const char *name;
        hil_fault_kind_t kind;
        int args; /* 0 none, 1 id, 2 id + number, 3 axis, 4 board */
    } kinds[] = {
        {"drop", HIL_F_DROP, 1},           {"delay", HIL_F_DELAY, 2},
        {"dup", HIL_F_DUP, 1},             {"corrupt", HIL_F_CORRUPT, 1},
        {"mag-stuck", HIL_F_MAG_STUCK, 0}, {"mag-silent", HIL_F_MAG_SILENT, 0},
        {"mag-invalid", HIL_F_MAG_INVALID, 0}, {"mag-coils-on", HIL_F_MAG_COILS_ON, 0},
        {"asb-silent", HIL_F_ASB_SILENT, 0}, {"coil-dead", HIL_F_COIL_DEAD, 3},
        {"time-drop", HIL_F_TIME_DROP, 0}, {"babble", HIL_F_BABBLE, 2},
        {"busoff", HIL_F_BUSOFF, 4},
    };
    for (size_t i = 0; i < sizeof(kinds) / sizeof(kinds[0]); i++) {
        if (strcmp(buf, kinds[i].name) != 0) {
            continue;
        }
        f->kind = kinds[i].kind;
        const int n_args = a1 == 0 ? 0 : (a2 == 0 ? 1 : 2);
        const int want = kinds[i].args == 0 ? 0 : (kinds[i].args == 2 ? 2 : 1);
        if (n_args != want) {
            return fail(err, cap, spec, want == 0 ? "takes no argument"
                                        : want == 1 ? "takes one argument" : "takes two arguments");
        }
        uint32_t v;
        switch (kinds[i].args) {
        case 1:
        case 2:
            if (parse_u32(a1, 0x7FFu, &v) != 0) {
                return fail(err, cap, spec, "the identifier must be 0..0x7FF");
            }
            f->id = (uint16_t)v;
            if (kinds[i].args == 2) {
                if (parse_u32(a2, 10000000u, &f->arg) != 0) {
                    return fail(err, cap, spec, "the number must be 0..10000000 us");
                }
                if (f->kind == HIL_F_BABBLE && f->arg < BABBLE_MIN_PERIOD_US) {
                    return fail(err, cap, spec,
                                "a babble period below 111 us (one 8-byte frame at 1 Mbit/s)");
                }
            }
            return 0;
        case 3:
            if (parse_u32(a1, 2u, &f->arg) != 0 || strlen(a1) != 1u) {
                return fail(err, cap, spec, "the axis must be 0, 1 or 2");
            }
            return 0;
        case 4:
            f->arg = strcmp(a1, "mag") == 0 ? 2u : strcmp(a1, "mtq") == 0 ? 3u
                   : strcmp(a1, "asb") == 0 ? 4u : 0u;
            return f->arg == 0u ? fail(err, cap, spec, "the board must be mag, mtq or asb") : 0;
        default:
            return 0;
        }
    }
    return fail(err, cap, spec, "unknown fault kind");
}
