/*
 * adcs-est-replay: the other number system on the same data. A lock-step session's bus log
 * (adcs-sil or hil/session, candump -L) holds every frame the flight node received: the
 * harness's time frames, the ground's parameter upload and NMT start, the boards' answers.
 * This program feeds those frames, in their order, to a flight node of the number system
 * named on the command line (adcs/fsw_node.h, lock-step clock) and compares its attitude
 * telemetry (OBC_ATT: the estimate of q_po) and estimator telemetry (OBC_EST: filter state,
 * residual dipole) cycle by cycle with what the recorded node sent. The replayed node's own
 * commands do not reach the plant (the run is open loop on the recorded data), so any
 * difference is the number systems' alone.
 *
 *   adcs-est-replay BUS_LOG fixed|float [--after-s T]
 *
 * prints "name value" lines: cycles compared, cycles with both estimates valid (OBC_ATT KNOW
 * FIX or PROPAGATED), the angle between the two estimates over those (max, RMS) [deg], cycles
 * whose OBC_EST filter states differ, and the largest residual-dipole difference [A m^2].
 * Exit status 0, 1 on a malformed log, 2 on a usage error.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"

#define MAX_CYCLES 2000000u

typedef struct {
    double q[4];
    uint8_t know;
    bool have_est;
    uint8_t filter, rdip;
    double m[3];
} att_t;

static att_t *rec, *rep;
static uint32_t n_rec, n_rep;

static bool flight_output(uint16_t id)
{
    return id == ADCS_ICD_SYNC_FRAME_ID || id == ADCS_ICD_OBC_EMCY_FRAME_ID ||
           id == ADCS_ICD_OBC_TLM_FRAME_ID || id == ADCS_ICD_OBC_ATT_FRAME_ID ||
           id == ADCS_ICD_OBC_EST_FRAME_ID || id == ADCS_ICD_MTQ_CMD_FRAME_ID ||
           id == ADCS_ICD_OBC_SDO_TX_FRAME_ID ||
           (id >= ADCS_ICD_MAG_CFG_REQ_FRAME_ID && id <= ADCS_ICD_CSS_CFG_REQ_FRAME_ID) ||
           id == ADCS_ICD_OBC_HEARTBEAT_FRAME_ID;
}

/* One candump -L line: "(s.us) if ID#HEX". */
static bool parse(const char *line, adcs_can_frame_t *f)
{
    unsigned long long s, us;
    char ifname[32], frame[64];
    if (sscanf(line, "(%llu.%6llu) %31s %63s", &s, &us, ifname, frame) != 4) {
        return false;
    }
    char *hash = strchr(frame, '#');
    if (hash == 0) {
        return false;
    }
    *hash = '\0';
    memset(f, 0, sizeof(*f));
    f->id = (uint16_t)strtoul(frame, 0, 16);
    const char *d = hash + 1;
    const size_t n = strlen(d);
    if (n % 2u != 0u || n > 16u) {
        return false;
    }
    f->dlc = (uint8_t)(n / 2u);
    for (size_t i = 0; i < f->dlc; i++) {
        char b[3] = {d[2 * i], d[2 * i + 1], 0};
        f->data[i] = (uint8_t)strtoul(b, 0, 16);
    }
    f->t_us = s * 1000000ull + us;
    return true;
}

/* q_po from OBC_ATT's smallest three (the left-out component completed, made positive). */
static void att_decode(att_t *a, const adcs_can_frame_t *f)
{
    struct adcs_icd_obc_att_t s;
    (void)adcs_icd_obc_att_unpack(&s, f->data, f->dlc);
    const double v[3] = {s.obc_att_a / 32768.0, s.obc_att_b / 32768.0, s.obc_att_c / 32768.0};
    double s3 = 0.0;
    for (int i = 0, j = 0; i < 4; i++) {
        if (i != s.obc_att_dropped) {
            a->q[i] = v[j++];
            s3 += a->q[i] * a->q[i];
        }
    }
    a->q[s.obc_att_dropped] = sqrt(fmax(0.0, 1.0 - s3));
    a->know = s.obc_att_know;
}

static void est_decode(att_t *a, const adcs_can_frame_t *f)
{
    struct adcs_icd_obc_est_t s;
    (void)adcs_icd_obc_est_unpack(&s, f->data, f->dlc);
    a->have_est = true;
    a->filter = s.obc_est_filter;
    a->rdip = s.obc_est_rdip;
    a->m[0] = s.obc_est_mx * 1e-5;
    a->m[1] = s.obc_est_my * 1e-5;
    a->m[2] = s.obc_est_mz * 1e-5;
}

/* A node's frame into its list: OBC_EST opens a cycle's entry (it comes first), OBC_ATT
 * closes it. */
static void take(att_t *list, uint32_t *n, const adcs_can_frame_t *f)
{
    if (*n >= MAX_CYCLES) {
        return;
    }
    if (f->id == ADCS_ICD_OBC_EST_FRAME_ID) {
        memset(&list[*n], 0, sizeof(list[*n]));
        est_decode(&list[*n], f);
    } else if (f->id == ADCS_ICD_OBC_ATT_FRAME_ID) {
        att_decode(&list[*n], f);
        (*n)++;
    }
}

/* The angle between two attitudes [deg]: 2 atan2(|vec(a* b)|, |scalar|). */
static double angle_deg(const double a[4], const double b[4])
{
    const double e0 = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const double e1 = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
    const double e2 = a[0] * b[2] - a[2] * b[0] - a[3] * b[1] + a[1] * b[3];
    const double e3 = a[0] * b[3] - a[3] * b[0] - a[1] * b[2] + a[2] * b[1];
    return 2.0 * atan2(sqrt(e1 * e1 + e2 * e2 + e3 * e3), fabs(e0)) * 180.0 / M_PI;
}

int main(int argc, char **argv)
{
    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: adcs-est-replay BUS_LOG fixed|float [--after-s T]\n");
        return 2;
    }
    const fsw_node_binding_t *b = strcmp(argv[2], "fixed") == 0   ? &fsw_node_binding_fixed
                                  : strcmp(argv[2], "float") == 0 ? &fsw_node_binding_float
                                                                  : 0;
    double after_s = 0.0;
    if (b == 0 || (argc == 5 && (strcmp(argv[3], "--after-s") != 0 || sscanf(argv[4], "%lf", &after_s) != 1))) {
        fprintf(stderr, "adcs-est-replay: bad arguments (fixed|float, --after-s T)\n");
        return 2;
    }
    FILE *in = fopen(argv[1], "r");
    rec = calloc(MAX_CYCLES, sizeof(*rec));
    rep = calloc(MAX_CYCLES, sizeof(*rep));
    static fsw_node_t node;
    const fsw_node_config_t nc = {FSW_NODE_LOCKSTEP, b, 0, 0u, 0, 0};
    if (in == 0 || rec == 0 || rep == 0 || fsw_node_init(&node, &nc) != ADCS_OK) {
        fprintf(stderr, "adcs-est-replay: cannot open %s or start the node\n", argv[1]);
        return 1;
    }
    char line[256];
    uint64_t lines = 0u;
    while (fgets(line, sizeof(line), in) != 0) {
        adcs_can_frame_t f, out[64];
        if (!parse(line, &f)) {
            fprintf(stderr, "adcs-est-replay: line %" PRIu64 " is not candump -L\n", lines + 1u);
            return 1;
        }
        lines++;
        if (flight_output(f.id)) {
            take(rec, &n_rec, &f);
            continue;
        }
        uint32_t n = 0u;
        (void)fsw_node_rx(&node, f.t_us, &f, 1u, out, 64u, &n);
        for (uint32_t k = 0u; k < n; k++) {
            take(rep, &n_rep, &out[k]);
        }
    }
    fclose(in);
    const uint32_t n = n_rec < n_rep ? n_rec : n_rep;
    const uint32_t skip = (uint32_t)(after_s / 0.1);
    uint32_t both = 0u, flag_diff = 0u;
    double max_deg = 0.0, sum2 = 0.0, max_m = 0.0;
    for (uint32_t k = skip; k < n; k++) {
        const att_t *a = &rec[k], *r = &rep[k];
        flag_diff += a->filter != r->filter;
        if (a->rdip != 0u && r->rdip != 0u) {
            for (int i = 0; i < 3; i++) {
                max_m = fmax(max_m, fabs(a->m[i] - r->m[i]));
            }
        }
        if ((a->know == 1u || a->know == 2u) && (r->know == 1u || r->know == 2u)) {
            const double d = angle_deg(a->q, r->q);
            both++;
            max_deg = fmax(max_deg, d);
            sum2 += d * d;
        }
    }
    printf("lines %" PRIu64 "\ncycles_recorded %" PRIu32 "\ncycles_replayed %" PRIu32 "\n", lines, n_rec, n_rep);
    printf("cycles_compared %" PRIu32 "\nboth_valid %" PRIu32 "\n", n > skip ? n - skip : 0u, both);
    printf("angle_max_deg %.5f\nangle_rms_deg %.5f\n", max_deg, both > 0u ? sqrt(sum2 / both) : 0.0);
    printf("filter_state_differs %" PRIu32 "\nrdip_max_diff_Am2 %.6f\n", flag_diff, max_m);
    return 0;
}
