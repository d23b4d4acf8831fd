/* Fault specs: the strict parser of hil/include/hil/fault.h (grammar there). */
#include "hil/fault.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "sim/cli.h"


/* How many arguments each kind takes and of what sort. */
typedef enum { A_NONE, A_ID, A_ID_US, A_AXIS, A_BID_PERIOD, A_BOARD, A_AXIS_VAL } args_t;

static const struct {
    const char *name;
    hil_fault_kind_t kind;
    args_t args;
} kinds[] = {
    {"drop", HIL_FAULT_DROP, A_ID},           {"delay", HIL_FAULT_DELAY, A_ID_US},
    {"dup", HIL_FAULT_DUP, A_ID},             {"corrupt", HIL_FAULT_CORRUPT, A_ID},
    {"mag-stuck", HIL_FAULT_MAG_STUCK, A_NONE}, {"mag-silent", HIL_FAULT_MAG_SILENT, A_NONE},
    {"mag-invalid", HIL_FAULT_MAG_INVALID, A_NONE}, {"coil-dead", HIL_FAULT_COIL_DEAD, A_AXIS},
    {"time-drop", HIL_FAULT_TIME_DROP, A_NONE}, {"babble", HIL_FAULT_BABBLE, A_BID_PERIOD},
    {"busoff", HIL_FAULT_BUSOFF, A_BOARD},     {"mag-coils-on", HIL_FAULT_MAG_COILS_ON, A_NONE},
    {"asb-silent", HIL_FAULT_ASB_SILENT, A_NONE}, {"css-silent", HIL_FAULT_CSS_SILENT, A_NONE},
    {"mag-bias", HIL_FAULT_MAG_BIAS, A_AXIS_VAL}, {"mag-scale", HIL_FAULT_MAG_SCALE, A_AXIS_VAL},
    {"mag-stuck-axis", HIL_FAULT_MAG_STUCK_AXIS, A_AXIS},
    {"gyro-bias", HIL_FAULT_GYRO_BIAS, A_AXIS_VAL},
    {"gyro-stuck-axis", HIL_FAULT_GYRO_STUCK_AXIS, A_AXIS},
    {"quat-wrong", HIL_FAULT_QUAT_WRONG, A_AXIS_VAL}, {"coil-stuck", HIL_FAULT_COIL_STUCK, A_AXIS_VAL},
};

/* The size's range of each A_AXIS_VAL kind (hil/fault.h). */
static void value_range(hil_fault_kind_t k, double *lo, double *hi)
{
    switch (k) {
    case HIL_FAULT_MAG_BIAS:
        *lo = -1e5, *hi = 1e5;
        return;
    case HIL_FAULT_MAG_SCALE:
        *lo = 0.0, *hi = 10.0;
        return;
    case HIL_FAULT_GYRO_BIAS:
        *lo = -0.5, *hi = 0.5;
        return;
    case HIL_FAULT_QUAT_WRONG:
        *lo = -3.1416, *hi = 3.1416;
        return;
    default:
        *lo = -1.0, *hi = 1.0;
        return;
    }
}
#define N_KINDS (sizeof kinds / sizeof kinds[0])

/* Frames the plant's boards send (DBC senders MAG, MTQ, ASB, CSS). */
static const uint16_t board_ids[] = {
    ADCS_ICD_MAG_EMCY_FRAME_ID,      ADCS_ICD_MTQ_EMCY_FRAME_ID,      ADCS_ICD_ASB_EMCY_FRAME_ID,
    ADCS_ICD_MAG_MEAS_FRAME_ID,      ADCS_ICD_MTQ_TLM_FRAME_ID,       ADCS_ICD_ASB_GYRO_FRAME_ID,
    ADCS_ICD_MAG_STATUS_FRAME_ID,    ADCS_ICD_MTQ_STATUS_FRAME_ID,    ADCS_ICD_ASB_STATUS_FRAME_ID,
    ADCS_ICD_ASB_QUAT_FRAME_ID,      ADCS_ICD_MAG_CFG_REP_FRAME_ID,   ADCS_ICD_MTQ_CFG_REP_FRAME_ID,
    ADCS_ICD_ASB_CFG_REP_FRAME_ID,   ADCS_ICD_MAG_HEARTBEAT_FRAME_ID,
    ADCS_ICD_MTQ_HEARTBEAT_FRAME_ID, ADCS_ICD_ASB_HEARTBEAT_FRAME_ID,
    ADCS_ICD_CSS_EMCY_FRAME_ID,      ADCS_ICD_CSS_MEAS_FRAME_ID,      ADCS_ICD_CSS_STATUS_FRAME_ID,
    ADCS_ICD_CSS_CFG_REP_FRAME_ID,   ADCS_ICD_CSS_HEARTBEAT_FRAME_ID,
};

static const char *const boards[3] = {"mag", "mtq", "asb"};

const char *hil_fault_kind_name(hil_fault_kind_t kind)
{
    for (size_t i = 0u; i < N_KINDS; i++) {
        if (kinds[i].kind == kind) {
            return kinds[i].name;
        }
    }
    return NULL;
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* An 11-bit identifier: 0x + 1..4 hex digits, or decimal. */
static adcs_status_t parse_id(uint16_t *id, const char *what, const char *t, char *err,
                              size_t len)
{
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    uint64_t v = 0u;
    if (t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
        size_t n = 0u;
        for (const char *p = t + 2; *p != '\0'; p++, n++) {
            const int d = hex_digit(*p);
            if (d < 0 || n == 4u) {
                sim_cli_errf(err, len, "%s `%s` is not an identifier (0x + 1-4 hex digits, or decimal)",
                     what, sim_cli_quote(q, sizeof q, t));
                return ADCS_E_PARAM;
            }
            v = v * 16u + (uint64_t)d;
        }
        if (n == 0u) {
            sim_cli_errf(err, len, "%s `%s` is not an identifier (0x + 1-4 hex digits, or decimal)", what,
                 sim_cli_quote(q, sizeof q, t));
            return ADCS_E_PARAM;
        }
    } else {
        char e[192];
        if (sim_cli_u64(&v, what, t, 0u, UINT64_MAX, e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "%s `%s` is not an identifier (0x + 1-4 hex digits, or decimal)", what,
                 sim_cli_quote(q, sizeof q, t));
            return ADCS_E_PARAM;
        }
    }
    if (v > 0x7FFu) {
        sim_cli_errf(err, len, "%s `%s` is above 0x7FF (11-bit identifiers)", what,
             sim_cli_quote(q, sizeof q, t));
        return ADCS_E_PARAM;
    }
    *id = (uint16_t)v;
    return ADCS_OK;
}

/* "12.5" for 12500000 us. */
static void us_text(char *buf, size_t len, uint64_t us)
{
    if (us % 1000000u == 0u) {
        (void)snprintf(buf, len, "%llu", (unsigned long long)(us / 1000000u));
        return;
    }
    (void)snprintf(buf, len, "%llu.%06llu", (unsigned long long)(us / 1000000u),
                   (unsigned long long)(us % 1000000u));
    size_t n = strlen(buf);
    while (n > 0u && buf[n - 1u] == '0') {
        buf[--n] = '\0';
    }
}

adcs_status_t hil_fault_parse(hil_fault_t *out, const char *spec, char *err, size_t len)
{
    if (out == NULL || spec == NULL) {
        sim_cli_errf(err, len, "fault: no spec");
        return ADCS_E_NULL;
    }
    char q[4u * SIM_CLI_QUOTE_MAX + 8u];
    const size_t n = strlen(spec);
    if (n == 0u) {
        sim_cli_errf(err, len, "fault: empty spec");
        return ADCS_E_PARAM;
    }
    if (n >= HIL_FAULT_SPEC_MAX) {
        sim_cli_errf(err, len, "fault `%s`: longer than %d characters", sim_cli_quote(q, sizeof q, spec),
             HIL_FAULT_SPEC_MAX - 1);
        return ADCS_E_PARAM;
    }
    hil_fault_t f;
    memset(&f, 0, sizeof f);
    memcpy(f.spec, spec, n + 1u);
    f.t0_us = 0u;
    f.t1_us = UINT64_MAX;
    char buf[HIL_FAULT_SPEC_MAX];
    memcpy(buf, spec, n + 1u);
    char e[192];
    char *at = strchr(buf, '@');
    if (at != NULL) {
        *at++ = '\0';
        /* The separator is the first '-' that is not an exponent's sign (@1e-3-2e-3). */
        char *dash = NULL;
        for (char *p = at; *p != '\0' && dash == NULL; p++) {
            if (*p == '-' && !(p > at && (p[-1] == 'e' || p[-1] == 'E'))) {
                dash = p;
            }
        }
        if (dash != NULL) {
            *dash++ = '\0';
        }
        int64_t t0 = 0;
        if (sim_cli_duration_us(&t0, "T0", at, 0, (int64_t)HIL_FAULT_T_MAX_US, e, sizeof e) !=
            ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        f.t0_us = (uint64_t)t0;
        if (dash != NULL && dash[0] != '\0') {
            int64_t t1 = 0;
            if (sim_cli_duration_us(&t1, "T1", dash, 0, (int64_t)HIL_FAULT_T_MAX_US, e,
                                    sizeof e) != ADCS_OK) {
                sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
                return ADCS_E_PARAM;
            }
            f.t1_us = (uint64_t)t1;
            if (f.t0_us >= f.t1_us) {
                sim_cli_errf(err, len, "fault `%s`: T0 %s s is not before T1 %s s",
                     sim_cli_quote(q, sizeof q, spec), at, dash);
                return ADCS_E_PARAM;
            }
        }
    }
    char *arg[3] = {buf, NULL, NULL};
    int nargs = 0;
    for (char *p = strchr(buf, ':'); p != NULL; p = strchr(p, ':')) {
        *p++ = '\0';
        if (nargs == 2) {
            sim_cli_errf(err, len, "fault `%s`: too many `:` fields", sim_cli_quote(q, sizeof q, spec));
            return ADCS_E_PARAM;
        }
        arg[++nargs] = p;
    }
    size_t k = 0u;
    while (k < N_KINDS && strcmp(buf, kinds[k].name) != 0) {
        k++;
    }
    if (k == N_KINDS) {
        sim_cli_errf(err, len, "fault `%s`: unknown kind `%s` (drop, delay, dup, corrupt, mag-stuck, "
             "mag-silent, mag-invalid, mag-coils-on, asb-silent, css-silent, coil-dead, time-drop, babble, "
             "busoff, mag-bias, mag-scale, mag-stuck-axis, gyro-bias, gyro-stuck-axis, quat-wrong, "
             "coil-stuck)",
             sim_cli_quote(q, sizeof q, spec), buf);
        return ADCS_E_PARAM;
    }
    f.kind = kinds[k].kind;
    static const int want[] = {[A_NONE] = 0, [A_ID] = 1, [A_ID_US] = 2, [A_AXIS] = 1,
                               [A_BID_PERIOD] = 2, [A_BOARD] = 1, [A_AXIS_VAL] = 2};
    static const char *const form[] = {
        [A_NONE] = "no argument", [A_ID] = "ID", [A_ID_US] = "ID:US", [A_AXIS] = "AXIS",
        [A_BID_PERIOD] = "ID:PERIOD_US", [A_BOARD] = "mag, mtq or asb",
        [A_AXIS_VAL] = "AXIS:VALUE"};
    const args_t a = kinds[k].args;
    if (nargs != want[a]) {
        sim_cli_errf(err, len, "fault `%s`: %s takes %s", sim_cli_quote(q, sizeof q, spec),
             kinds[k].name, form[a]);
        return ADCS_E_PARAM;
    }
    for (int i = 1; i <= nargs; i++) {
        if (arg[i][0] == '\0') {
            sim_cli_errf(err, len, "fault `%s`: empty argument (%s takes %s)",
                 sim_cli_quote(q, sizeof q, spec), kinds[k].name, form[a]);
            return ADCS_E_PARAM;
        }
    }
    uint64_t v = 0u;
    switch (a) {
    case A_NONE:
        break;
    case A_ID:
    case A_ID_US: {
        if (parse_id(&f.id, "ID", arg[1], e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        bool board = false;
        for (size_t i = 0u; i < sizeof board_ids / sizeof board_ids[0]; i++) {
            board = board || board_ids[i] == f.id;
        }
        if (!board) {
            sim_cli_errf(err, len, "fault `%s`: ID 0x%03X is not a frame of the plant's boards (MAG, "
                 "MTQ, ASB in fsw/icd/adcs.dbc)", sim_cli_quote(q, sizeof q, spec),
                 (unsigned)f.id);
            return ADCS_E_PARAM;
        }
        if (a == A_ID_US) {
            if (sim_cli_u64(&v, "US", arg[2], 1u, HIL_FAULT_DELAY_MAX_US, e, sizeof e) !=
                ADCS_OK) {
                sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
                return ADCS_E_PARAM;
            }
            f.arg = (uint32_t)v;
        }
        break;
    }
    case A_AXIS:
    case A_AXIS_VAL:
        if (sim_cli_u64(&v, "AXIS", arg[1], 0u, 2u, e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        f.arg = (uint32_t)v;
        if (a == A_AXIS_VAL) {
            double lo, hi;
            value_range(f.kind, &lo, &hi);
            if (sim_cli_double(&f.value, "VALUE", arg[2], lo, hi, e, sizeof e) != ADCS_OK) {
                sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
                return ADCS_E_PARAM;
            }
        }
        break;
    case A_BID_PERIOD:
        if (parse_id(&f.id, "ID", arg[1], e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        if (sim_cli_u64(&v, "PERIOD_US", arg[2], 0u, UINT64_MAX, e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        if (v < HIL_FAULT_BABBLE_MIN_US || v > HIL_FAULT_BABBLE_MAX_US) {
            sim_cli_errf(err, len, "fault `%s`: PERIOD_US %s is outside [%u, %u] (an 8-byte frame takes "
                 "%u us at 1 Mbit/s)", sim_cli_quote(q, sizeof q, spec), arg[2],
                 HIL_FAULT_BABBLE_MIN_US, HIL_FAULT_BABBLE_MAX_US, HIL_FAULT_BABBLE_MIN_US);
            return ADCS_E_PARAM;
        }
        f.arg = (uint32_t)v;
        break;
    case A_BOARD: {
        size_t b = 0u;
        if (sim_cli_choice(&b, "board", arg[1], boards, 3u, e, sizeof e) != ADCS_OK) {
            sim_cli_errf(err, len, "fault `%s`: unknown %s", sim_cli_quote(q, sizeof q, spec), e);
            return ADCS_E_PARAM;
        }
        f.arg = (uint32_t)b + 2u; /* node 2 mag, 3 mtq, 4 asb */
        break;
    }
    }
    *out = f;
    return ADCS_OK;
}

adcs_status_t hil_fault_format(const hil_fault_t *f, char *buf, size_t len)
{
    if (f == NULL || buf == NULL || len == 0u) {
        return ADCS_E_NULL;
    }
    const char *name = hil_fault_kind_name(f->kind);
    if (name == NULL) {
        return ADCS_E_PARAM;
    }
    char args[48] = "";
    switch (f->kind) {
    case HIL_FAULT_DROP:
    case HIL_FAULT_DUP:
    case HIL_FAULT_CORRUPT:
        (void)snprintf(args, sizeof args, ":0x%03X", (unsigned)f->id);
        break;
    case HIL_FAULT_DELAY:
    case HIL_FAULT_BABBLE:
        (void)snprintf(args, sizeof args, ":0x%03X:%lu", (unsigned)f->id, (unsigned long)f->arg);
        break;
    case HIL_FAULT_COIL_DEAD:
    case HIL_FAULT_MAG_STUCK_AXIS:
    case HIL_FAULT_GYRO_STUCK_AXIS:
        (void)snprintf(args, sizeof args, ":%lu", (unsigned long)f->arg);
        break;
    case HIL_FAULT_MAG_BIAS:
    case HIL_FAULT_MAG_SCALE:
    case HIL_FAULT_GYRO_BIAS:
    case HIL_FAULT_QUAT_WRONG:
    case HIL_FAULT_COIL_STUCK:
    {
        /* the shortest text that reads back as the same double */
        char v[32] = "";
        for (int prec = 1; prec <= 17; prec++) {
            (void)snprintf(v, sizeof v, "%.*g", prec, f->value);
            if (strtod(v, NULL) == f->value) {
                break;
            }
        }
        (void)snprintf(args, sizeof args, ":%lu:%s", (unsigned long)f->arg, v);
        break;
    }
    case HIL_FAULT_BUSOFF:
        (void)snprintf(args, sizeof args, ":%s",
                       f->arg >= 2u && f->arg <= 4u ? boards[f->arg - 2u] : "?");
        break;
    default:
        break;
    }
    char t0[32] = "";
    char t1[32] = "";
    char win[72] = "";
    if (f->t0_us != 0u || f->t1_us != UINT64_MAX) {
        us_text(t0, sizeof t0, f->t0_us);
        if (f->t1_us != UINT64_MAX) {
            us_text(t1, sizeof t1, f->t1_us);
        }
        (void)snprintf(win, sizeof win, "@%s-%s", t0, t1);
    }
    const int w = snprintf(buf, len, "%s%s%s", name, args, win);
    return (w < 0 || (size_t)w >= len) ? ADCS_E_FULL : ADCS_OK;
}
