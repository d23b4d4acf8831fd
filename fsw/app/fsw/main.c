/*
 * adcs-fsw: the flight application of the Linux onboard computer. The flight core
 * (adcs/fsw_core.h) on the SocketCAN port (adcs/port.h, fsw/port/linux) with one of two clock
 * ports:
 *
 *   --clock lockstep   (default) time follows the harness time frame HARNESS_TIME (0x010,
 *                      not part of the flight ICD): each one sets the clock to its t and steps
 *                      the core, which opens a cycle with SYNC when one is due. Every other
 *                      frame is stepped at the current clock. After every step the number of
 *                      frames it sent is written to the harness's lock-step channel
 *                      (--ack-fd), so the plant knows when the flight node has answered; this
 *                      channel is a pipe of the session, never the bus.
 *   --clock monotonic  time is CLOCK_MONOTONIC since start-up (adcs_port_time_us); the core is
 *                      stepped at every received frame and at its next wake-up
 *                      (fsw_core_next_wake_us), as it would run against real boards. Harness
 *                      time frames are ignored (counted by the core). The lateness of every
 *                      SYNC against its schedule is recorded and summarised at the end.
 *
 * The control law is the B-dot law of fsw/ctrl (adcs/ctrl_law.h) of the number system this
 * image was linked with (FSW_NUM=fixed or float), exactly as adcs-sil --law bdot configures
 * it; its gain k [N m s] comes from the command line (the session runner takes it from the
 * plant, which derives it from the scenario as adcs-sil does).
 *
 * With --law adcs the core runs the ADCS application of fsw/adcs (adcs/adcs_app.h: mode
 * manager SAFE -> DETUMBLE -> POINTING, onboard orbit, attitude knowledge, B-dot and energy
 * pointing) and owns no mode itself; its tables (the ground's uplink and gains) come from
 * --tables FILE, written by adcs-plant --print-adcs-tables as adcs-sil --law adcs sets them.
 *
 * Usage: adcs-fsw [--can IF] [--clock lockstep|monotonic] [--ack-fd N] [--law none|bdot|adcs]
 *                 [--bdot-k K] [--tables FILE] [--mode safe|detumble|pointing|scripted] [--stats FILE]
 *                 [--rcvbuf BYTES]
 * Runs until SIGINT/SIGTERM (or end of input of the lock-step channel), then writes its
 * counters as "name value" lines to --stats (atomically: a temporary file renamed) and exits 0.
 */
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "adcs/adcs_app.h"
#include "adcs/adcs_icd.h"
#include "adcs/ctrl_law.h"
#include "adcs/fsw_core.h"
#include "adcs/port.h"
#include "adcs/port_linux.h"

/* The image links the flight library of one number system only: the other law is absent
 * (a weak reference left NULL by the linker). */
extern adcs_status_t ctrl_law_fixed_init(ctrl_law_fixed_t *l, const bdot_fixed_params_t *p)
    __attribute__((weak));
extern adcs_status_t ctrl_law_fixed(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
    __attribute__((weak));
extern adcs_status_t ctrl_law_float_init(ctrl_law_float_t *l, const bdot_float_params_t *p)
    __attribute__((weak));
extern adcs_status_t ctrl_law_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
    __attribute__((weak));
extern adcs_status_t adcs_app_fixed_init(adcs_app_fixed_t *a, const adcs_app_fixed_params_t *p)
    __attribute__((weak));
extern adcs_status_t adcs_app_fixed(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
    __attribute__((weak));
extern adcs_status_t adcs_app_float_init(adcs_app_float_t *a, const adcs_app_float_params_t *p)
    __attribute__((weak));
extern adcs_status_t adcs_app_float(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
    __attribute__((weak));

#define IFC 0u
#define OUT_CAP 8u
#define SEND_TIMEOUT_US 20000u
#define MAX_LATE 131072u /* SYNC lateness samples kept (3.6 h at 10 Hz) */

static volatile sig_atomic_t g_stop;

/* llround for x >= 0 without libm (the flight image links none). */
static int64_t round_pos(double x)
{
    return (int64_t)(x + 0.5);
}

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct {
    fsw_core_t core;
    ctrl_law_fixed_t law_fixed;
    ctrl_law_float_t law_float;
    adcs_app_fixed_t app_fixed;
    adcs_app_float_t app_float;
    const char *law_name;
    int ack_fd;
    uint64_t steps, step_errors, tx_failed, early_frames, ack_errors;
    uint32_t late_us[MAX_LATE];
    uint32_t n_late;
    uint64_t late_over_cycle;           /* SYNCs more than one cycle late (cycles skipped) */
} fsw_app_t;

static fsw_app_t g_app; /* large: static storage */

/* The ADCS tables the ground uploads (adcs-plant --print-adcs-tables: "key value" lines). */
typedef struct {
    orb_uplink_t up;
    double k_bdot_Nms, k_point, inertia_kgm2[3], m_max_Am2;
    uint32_t have;
} adcs_tables_t;

static int read_tables(const char *path, adcs_tables_t *t)
{
    FILE *f = fopen(path, "r");
    if (f == 0) {
        return -1;
    }
    memset(t, 0, sizeof *t);
    char key[64];
    for (int line = 0; line < 64 && fscanf(f, "%63s", key) == 1; line++) {
        long long v = 0;
        int ok = 1;
        if (strcmp(key, "bdot_k_Nms") == 0) {
            ok = fscanf(f, "%lf", &t->k_bdot_Nms);
        } else if (strcmp(key, "point_k") == 0) {
            ok = fscanf(f, "%lf", &t->k_point);
        } else if (strcmp(key, "inertia_kgm2") == 0) {
            ok = fscanf(f, "%lf %lf %lf", &t->inertia_kgm2[0], &t->inertia_kgm2[1],
                        &t->inertia_kgm2[2]) == 3;
        } else if (strcmp(key, "m_max_Am2") == 0) {
            ok = fscanf(f, "%lf", &t->m_max_Am2);
        } else if (strcmp(key, "uplink_n_rev_day_q32") == 0) {
            unsigned long long n = 0;
            ok = fscanf(f, "%llu", &n);
            t->up.n_rev_day_q32 = (uint64_t)n;
        } else if (fscanf(f, "%lld", &v) == 1) {
            if (strcmp(key, "uplink_a_m") == 0) {
                t->up.a_m = (int32_t)v;
            } else if (strcmp(key, "uplink_e_q30") == 0) {
                t->up.e_q30 = (int32_t)v;
            } else if (strcmp(key, "uplink_i_q28") == 0) {
                t->up.i_q28 = (int32_t)v;
            } else if (strcmp(key, "uplink_raan_q28") == 0) {
                t->up.raan_q28 = (int32_t)v;
            } else if (strcmp(key, "uplink_argp_q28") == 0) {
                t->up.argp_q28 = (int32_t)v;
            } else if (strcmp(key, "uplink_m_q28") == 0) {
                t->up.m_q28 = (int32_t)v;
            } else if (strcmp(key, "uplink_t_epoch_us") == 0) {
                t->up.t_epoch_us = (int64_t)v;
            } else if (strcmp(key, "uplink_era0_q28") == 0) {
                t->up.era0_q28 = (int32_t)v;
            } else if (strcmp(key, "uplink_j2") == 0) {
                t->up.j2 = (uint8_t)v;
            } else if (strcmp(key, "uplink_year0_q20") == 0) {
                t->up.year0_q20 = (int32_t)v;
            } else {
                ok = 0;
            }
        } else {
            ok = 0;
        }
        if (ok != 1) {
            fclose(f);
            return -1;
        }
        t->have++;
    }
    fclose(f);
    return t->have == 15u ? 0 : -1;
}

static int parse_mode(const char *s, uint8_t *mode)
{
    static const char *const names[] = {"safe", "detumble", "pointing", "scripted"};
    for (uint8_t m = 0u; m < 4u; m++) {
        if (strcmp(s, names[m]) == 0) {
            *mode = m;
            return 0;
        }
    }
    return -1;
}

/* Sends the step's frames in order; returns how many went out. */
static uint32_t send_all(fsw_app_t *a, const adcs_can_frame_t *out, uint32_t n)
{
    uint32_t sent = 0u;
    for (uint32_t k = 0u; k < n; k++) {
        if (adcs_port_can_send(IFC, &out[k], SEND_TIMEOUT_US) == ADCS_OK) {
            sent++;
        } else {
            a->tx_failed++;
        }
    }
    return sent;
}

static void ack(fsw_app_t *a, uint16_t trigger_id, uint32_t n_sent)
{
    if (a->ack_fd < 0) {
        return;
    }
    const uint8_t rec[4] = {(uint8_t)(trigger_id & 0xFFu), (uint8_t)(trigger_id >> 8),
                            (uint8_t)(n_sent & 0xFFu), (uint8_t)(n_sent >> 8)};
    for (int tries = 0; tries < 100; tries++) {
        const ssize_t w = write(a->ack_fd, rec, sizeof rec);
        if (w == (ssize_t)sizeof rec) {
            return;
        }
        if (w < 0 && errno == EINTR) {
            continue;
        }
        break;
    }
    a->ack_errors++;
}

static uint32_t step(fsw_app_t *a, uint64_t now_us, const adcs_can_frame_t *in, uint32_t n_in)
{
    adcs_can_frame_t out[OUT_CAP];
    uint32_t n_out = 0u;
    a->steps++;
    if (fsw_core_step(&a->core, now_us, in, n_in, out, OUT_CAP, &n_out) != ADCS_OK) {
        a->step_errors++;
    }
    return send_all(a, out, n_out);
}

static int run_lockstep(fsw_app_t *a)
{
    uint64_t now_us = 0u;
    bool have_time = false;
    while (!g_stop) {
        adcs_can_frame_t f;
        const adcs_status_t st = adcs_port_can_recv(IFC, &f, 200000u);
        if (st == ADCS_E_TIMEOUT) {
            continue;
        }
        if (st != ADCS_OK) {
            continue; /* counted by the port */
        }
        uint32_t n_sent = 0u;
        if (f.id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
            struct adcs_icd_harness_time_t ht;
            if (adcs_icd_harness_time_unpack(&ht, f.data, f.dlc) == 0 &&
                (!have_time || ht.harness_time_t >= now_us)) {
                now_us = ht.harness_time_t;
                have_time = true;
                n_sent = step(a, now_us, 0, 0u);
            } else {
                a->early_frames++; /* malformed or backwards: the clock keeps its time */
            }
        } else if (have_time) {
            f.t_us = now_us;
            n_sent = step(a, now_us, &f, 1u);
        } else {
            a->early_frames++; /* before the first time frame the core has not started */
        }
        ack(a, f.id, n_sent);
    }
    return 0;
}

static int cmp_u32(const void *x, const void *y)
{
    const uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

static int run_monotonic(fsw_app_t *a)
{
    const uint64_t t0 = adcs_port_time_us();
    uint64_t now_us = 0u;
    (void)step(a, now_us, 0, 0u);
    while (!g_stop) {
        const uint64_t wake = fsw_core_next_wake_us(&a->core);
        const uint64_t t = adcs_port_time_us() - t0;
        const uint64_t wait = wake > t ? wake - t : 0u;
        adcs_can_frame_t f;
        const adcs_status_t st =
            adcs_port_can_recv(IFC, &f, (uint32_t)(wait > 200000u ? 200000u : wait));
        uint64_t t_now = adcs_port_time_us() - t0;
        now_us = t_now > now_us ? t_now : now_us;
        const uint64_t due_sync = a->core.next_sync_us;
        const bool sync_due = now_us >= due_sync;
        uint32_t before = a->core.cycles;
        if (st == ADCS_OK) {
            f.t_us = now_us;
            (void)step(a, now_us, &f, 1u);
        } else if (now_us >= wake) {
            (void)step(a, now_us, 0, 0u);
        }
        if (sync_due && a->core.cycles != before) {
            const uint64_t late = now_us - due_sync;
            if (late >= a->core.cfg.cycle_us) {
                a->late_over_cycle++;
            }
            if (a->n_late < MAX_LATE) {
                a->late_us[a->n_late++] = late > UINT32_MAX ? UINT32_MAX : (uint32_t)late;
            }
        }
    }
    return 0;
}

static void write_stats(const fsw_app_t *a, const char *path)
{
    if (path == 0) {
        return;
    }
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *o = fopen(tmp, "w");
    if (o == 0) {
        fprintf(stderr, "adcs-fsw: cannot write %s\n", tmp);
        return;
    }
    const fsw_core_t *c = &a->core;
    adcs_can_counters_t pc;
    memset(&pc, 0, sizeof pc);
    (void)adcs_port_can_counters(IFC, &pc);
    fprintf(o, "law %s\n", a->law_name);
    fprintf(o, "steps %" PRIu64 "\n", a->steps);
    fprintf(o, "step_errors %" PRIu64 "\n", a->step_errors);
    fprintf(o, "tx_failed %" PRIu64 "\n", a->tx_failed);
    fprintf(o, "early_frames %" PRIu64 "\n", a->early_frames);
    fprintf(o, "ack_errors %" PRIu64 "\n", a->ack_errors);
    fprintf(o, "cycles %" PRIu32 "\n", c->cycles);
    fprintf(o, "mode %u\n", (unsigned)c->mode);
    fprintf(o, "transitions %" PRIu32 "\n", c->transitions);
    fprintf(o, "law_errors %" PRIu32 "\n", c->law_errors);
    fprintf(o, "cmd_saturated %" PRIu32 "\n", c->cmd_saturated);
    fprintf(o, "ignored_time_frames %" PRIu32 "\n", c->ignored);
    fprintf(o, "fsw_rejected %" PRIu32 "\n", fsw_core_rejected(c));
    fprintf(o, "fsw_missed %" PRIu32 "\n", fsw_core_missed(c));
    fprintf(o, "fsw_stale %" PRIu32 "\n", fsw_core_stale(c));
    static const char *const reason[DRV_REJ_N] = {"id", "dlc", "range", "stale", "counter", "flag"};
    const struct {
        const char *name;
        const drv_counters_t *cnt;
    } drv[] = {{"mag", &c->mag.board.cnt}, {"mtq", &c->mtq.board.cnt}, {"asb", &c->asb.board.cnt},
               {"mode_cmd", &c->mode_cmd.cnt}, {"other", &c->other}};
    for (size_t d = 0; d < sizeof(drv) / sizeof(drv[0]); d++) {
        for (int r = 0; r < DRV_REJ_N; r++) {
            fprintf(o, "rejected_%s_%s %" PRIu32 "\n", drv[d].name, reason[r],
                    drv[d].cnt->rejected[r]);
        }
        fprintf(o, "missed_%s %" PRIu32 "\n", drv[d].name, drv[d].cnt->missed);
        fprintf(o, "accepted_%s %" PRIu32 "\n", drv[d].name, drv[d].cnt->accepted);
    }
    fprintf(o, "mag_flagged %" PRIu32 "\n", c->mag.board.cnt.flagged);
    const ctrl_law_counters_t *lc = 0;
    if (strcmp(a->law_name, "bdot-fixed") == 0) {
        lc = &a->law_fixed.cnt;
    } else if (strcmp(a->law_name, "bdot-float") == 0) {
        lc = &a->law_float.cnt;
    }
    if (lc != 0) {
        fprintf(o, "law_commanded %" PRIu32 "\n", lc->commanded);
        fprintf(o, "law_no_sample %" PRIu32 "\n", lc->no_sample);
        fprintf(o, "law_flagged %" PRIu32 "\n", lc->flagged);
        fprintf(o, "law_stuck %" PRIu32 "\n", lc->stuck);
        fprintf(o, "law_weak_field %" PRIu32 "\n", lc->weak_field);
    }
    fprintf(o, "port_tx_frames %" PRIu32 "\nport_rx_frames %" PRIu32 "\nport_tx_drops %" PRIu32
               "\nport_rx_drops %" PRIu32 "\nport_tx_errors %" PRIu32 "\nport_rx_errors %" PRIu32
               "\nport_err_frames %" PRIu32 "\nport_bus_off %" PRIu32 "\n",
            pc.tx_frames, pc.rx_frames, pc.tx_drops, pc.rx_drops, pc.tx_errors, pc.rx_errors,
            pc.err_frames, pc.bus_off);
    if (a->n_late > 0u) {
        static uint32_t sorted[MAX_LATE];
        memcpy(sorted, a->late_us, a->n_late * sizeof sorted[0]);
        qsort(sorted, a->n_late, sizeof sorted[0], cmp_u32);
        fprintf(o, "sync_late_n %" PRIu32 "\n", a->n_late);
        fprintf(o, "sync_late_p50_us %" PRIu32 "\n", sorted[a->n_late / 2u]);
        fprintf(o, "sync_late_p99_us %" PRIu32 "\n", sorted[(a->n_late * 99u) / 100u]);
        fprintf(o, "sync_late_max_us %" PRIu32 "\n", sorted[a->n_late - 1u]);
        fprintf(o, "sync_late_over_cycle %" PRIu64 "\n", a->late_over_cycle);
    }
    if (fclose(o) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "adcs-fsw: cannot write %s\n", path);
    }
}

static void usage(void)
{
    fprintf(stderr, "usage: adcs-fsw [--can IF] [--clock lockstep|monotonic] [--ack-fd N] "
                    "[--law none|bdot|adcs] [--bdot-k K] [--tables FILE] [--mode MODE] [--stats FILE] "
                    "[--rcvbuf BYTES]\n");
}

int main(int argc, char **argv)
{
    fsw_app_t *a = &g_app;
    const char *dev = "vcan0", *clock_name = "lockstep", *law = "bdot", *stats = 0, *tables = 0;
    double k_Nms = -1.0;
    long rcvbuf = 8388608;
    uint8_t mode = (uint8_t)FSW_MODE_DETUMBLE;
    bool mode_given = false;
    a->ack_fd = -1;
    for (int i = 1; i < argc; i++) {
        const bool more = i + 1 < argc;
        if (strcmp(argv[i], "--can") == 0 && more) {
            dev = argv[++i];
        } else if (strcmp(argv[i], "--clock") == 0 && more) {
            clock_name = argv[++i];
        } else if (strcmp(argv[i], "--ack-fd") == 0 && more) {
            a->ack_fd = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--law") == 0 && more) {
            law = argv[++i];
        } else if (strcmp(argv[i], "--bdot-k") == 0 && more) {
            k_Nms = strtod(argv[++i], 0);
        } else if (strcmp(argv[i], "--mode") == 0 && more) {
            if (parse_mode(argv[++i], &mode) != 0) {
                usage();
                return 2;
            }
            mode_given = true;
        } else if (strcmp(argv[i], "--tables") == 0 && more) {
            tables = argv[++i];
        } else if (strcmp(argv[i], "--stats") == 0 && more) {
            stats = argv[++i];
        } else if (strcmp(argv[i], "--rcvbuf") == 0 && more) {
            rcvbuf = atol(argv[++i]);
        } else {
            usage();
            return 2;
        }
    }
    const bool lockstep = strcmp(clock_name, "lockstep") == 0;
    if (!lockstep && strcmp(clock_name, "monotonic") != 0) {
        usage();
        return 2;
    }

    fsw_core_config_t cc;
    fsw_core_config_default(&cc);
    cc.need_gyro = true; /* as adcs-sil */
    a->law_name = "none";
    if (strcmp(law, "bdot") == 0) {
        /* The parameters of adcs-sil --law bdot (hil/app/sil/main.c). */
        if (!(k_Nms > 0.0 && k_Nms < 1.0)) {
            fprintf(stderr, "adcs-fsw: --law bdot needs --bdot-k in (0, 1) N m s\n");
            return 2;
        }
        const uint32_t dt_max_us = 3u * (uint32_t)cc.cycle_us;
        adcs_status_t st = ADCS_E_STATE;
        if (ctrl_law_fixed != 0 && ctrl_law_fixed_init != 0) {
            const int32_t lim_q = (int32_t)round_pos(0.2 * 16777216.0);
            const bdot_fixed_params_t xp = {
                .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE,
                .k_nNms = (uint32_t)round_pos(k_Nms * 1e9), .tau_us = 0u,
                .m_max_Am2 = {lim_q, lim_q, lim_q}, .b_min_nT = 1000, .deadband_nT_s = 0,
                .dt_max_us = dt_max_us,
            };
            st = ctrl_law_fixed_init(&a->law_fixed, &xp);
            cc.law = ctrl_law_fixed;
            cc.law_ctx = &a->law_fixed;
            a->law_name = "bdot-fixed";
        } else if (ctrl_law_float != 0 && ctrl_law_float_init != 0) {
            const float lim = 0.2f;
            const bdot_float_params_t fp = {
                .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)k_Nms,
                .tau_s = 0.0f, .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000.0f,
                .deadband_nT_s = 0.0f, .dt_max_us = dt_max_us,
            };
            st = ctrl_law_float_init(&a->law_float, &fp);
            cc.law = ctrl_law_float;
            cc.law_ctx = &a->law_float;
            a->law_name = "bdot-float";
        }
        if (st != ADCS_OK) {
            fprintf(stderr, "adcs-fsw: B-dot parameters rejected (%d)\n", (int)st);
            return 1;
        }
    } else if (strcmp(law, "adcs") == 0) {
        /* The ADCS application behind the core (modes, onboard orbit, knowledge, B-dot and
         * energy pointing), with the tables of adcs-sil --law adcs (hil/app/sil/sil_adcs.c). */
        adcs_tables_t t;
        if (tables == 0 || read_tables(tables, &t) != 0) {
            fprintf(stderr, "adcs-fsw: --law adcs needs a complete --tables FILE\n");
            return 2;
        }
        adcs_app_common_params_t cp;
        cp.mode = adcs_app_mode_params_10hz;
        cp.know = know_params_default;
        cp.mag_tol_pct = 25u;
        cp.uplink = t.up;
        adcs_status_t st = ADCS_E_STATE;
        if (adcs_app_fixed_init != 0 && adcs_app_fixed != 0) {
            static adcs_app_fixed_params_t p;
            const int32_t lim_q = (int32_t)round_pos(t.m_max_Am2 * 16777216.0);
            p.c = cp;
            p.bdot = (bdot_fixed_params_t){
                .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE,
                .k_nNms = (uint32_t)round_pos(t.k_bdot_Nms * 1e9), .tau_us = 0u,
                .m_max_Am2 = {lim_q, lim_q, lim_q}, .b_min_nT = 1000, .deadband_nT_s = 0,
                .dt_max_us = 300000u,
            };
            p.point = (pointing_fixed_params_t){
                .inertia_kgm2 = {(int32_t)round_pos(t.inertia_kgm2[0] * 1048576.0),
                                 (int32_t)round_pos(t.inertia_kgm2[1] * 1048576.0),
                                 (int32_t)round_pos(t.inertia_kgm2[2] * 1048576.0)},
                .k_Am2_per_radsnT = (int32_t)round_pos(t.k_point * 268435456.0),
                .sat = CTRL_SAT_SCALE, .m_max_Am2 = {lim_q, lim_q, lim_q},
            };
            st = adcs_app_fixed_init(&a->app_fixed, &p);
            cc.law = adcs_app_fixed;
            cc.law_ctx = &a->app_fixed;
            a->law_name = "adcs-fixed";
        } else if (adcs_app_float_init != 0 && adcs_app_float != 0) {
            static adcs_app_float_params_t p;
            const float lim = (float)t.m_max_Am2;
            p.c = cp;
            p.bdot = (bdot_float_params_t){
                .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)t.k_bdot_Nms,
                .tau_s = 0.0f, .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000.0f,
                .deadband_nT_s = 0.0f, .dt_max_us = 300000u,
            };
            p.point = (pointing_float_params_t){
                .inertia_kgm2 = {(float)t.inertia_kgm2[0], (float)t.inertia_kgm2[1],
                                 (float)t.inertia_kgm2[2]},
                .k_Am2_per_radsnT = (float)t.k_point, .sat = CTRL_SAT_SCALE,
                .m_max_Am2 = {lim, lim, lim},
            };
            st = adcs_app_float_init(&a->app_float, &p);
            cc.law = adcs_app_float;
            cc.law_ctx = &a->app_float;
            a->law_name = "adcs-float";
        }
        if (st != ADCS_OK) {
            fprintf(stderr, "adcs-fsw: ADCS tables rejected (%d)\n", (int)st);
            return 1;
        }
        cc.law_owns_mode = true;
        if (!mode_given) {
            mode = (uint8_t)FSW_MODE_SAFE;
        }
    } else if (strcmp(law, "none") != 0) {
        usage();
        return 2;
    } else if (!mode_given) {
        mode = (uint8_t)FSW_MODE_SAFE;
    }
    cc.initial_mode = mode;
    if (fsw_core_init(&a->core, &cc) != ADCS_OK) {
        fprintf(stderr, "adcs-fsw: flight core configuration rejected\n");
        return 1;
    }
    if (adcs_port_can_open(IFC, dev, 0, 0u) != ADCS_OK) {
        fprintf(stderr, "adcs-fsw: cannot open %s\n", dev);
        return 1;
    }
    if (rcvbuf > 0) {
        const int fd = adcs_port_linux_fd(IFC);
        const int size = (int)(rcvbuf / 2); /* the kernel doubles it for its bookkeeping */
        if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) != 0 &&
            setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size) != 0) {
            fprintf(stderr, "adcs-fsw: cannot set the receive buffer\n");
        }
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, 0);
    (void)sigaction(SIGTERM, &sa, 0);
    signal(SIGPIPE, SIG_IGN);
    fprintf(stderr, "adcs-fsw: ready on %s, clock %s, law %s\n", dev, clock_name, a->law_name);
    const int rc = lockstep ? run_lockstep(a) : run_monotonic(a);
    write_stats(a, stats);
    (void)adcs_port_can_close(IFC);
    return rc;
}
