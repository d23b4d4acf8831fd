/*
 * adcs-plant: the plant node of a HIL session. The plant (sim/plant) and the three emulated
 * boards (sim/boards) as nodes on a SocketCAN bus (adcs/port.h, fsw/port/linux), time master
 * of the session, facing the flight application adcs-fsw as a separate process.
 *
 * Simulated time. The plant keeps the in-process bus model of adcs-sil (hil/bus) as its
 * account of the bus in simulated time: every frame of the session goes through it (the
 * boards', the harness's, and the flight node's and any other node's as they arrive on the
 * socket), stamped with the simulated end of its transmission, and the model's candump -L log
 * is the session's bus log (DESIGN.md: simulated timestamps). A frame reaches the real bus
 * when the model delivers it.
 *
 * Lock-step (default). The schedule of adcs-sil, cycle k (see hil/app/sil/main.c):
 *   1. the plant is at t_k, the boards tick, HARNESS_TIME (k, t_k) goes out;
 *   2..5. frames in simulated-time order; every frame the model delivers to the flight node
 *      goes out on the socket and the plant waits until the flight node has stepped on it: the
 *      flight node writes one record per step (trigger id, frames sent) to the lock-step
 *      channel (--ack-fd, a pipe of the session), and the plant reads those frames from the
 *      socket and puts them into the model ready at the step's time, as adcs-sil's flight
 *      node does (the time frame's t for a time frame, else the delivery time; OBC_TLM
 *      + FSW_CORE_TLM_DELAY_US). If the command window is still open at SYNC + the flight
 *      deadline (--fsw-deadline-us, the flight core's default), the plant moves the flight
 *      clock there with a time frame (k, t), as the core's own wake-up would in adcs-sil;
 *   6. a cycle without MTQ_CMD is a lock-step miss (counted); the plant integrates to t_k+1.
 * A record that does not come within --ack-timeout-ms (wall) is a counted timeout, and the
 * plant goes on. So, as long as no timeout happens, the plant trajectory and the bus log are
 * functions of the scenario and seed only: the same as adcs-sil's.
 *
 * Real time (--real-time). Cycle k starts at the absolute monotonic deadline start + t_k
 * (adcs_port_sleep_until_us, never "sleep dt after the work"); simulated time is monotonic
 * time since the start; the model delivers a frame when its time has come, flight frames are
 * stamped with their kernel receive time. Cycle-start lateness (p50, p99, max), SYNC period
 * jitter and deadline misses (a cycle without MTQ_CMD, a cycle started more than a cycle late)
 * are counted and written to the statistics.
 *
 * Faults (--fault SPEC, several allowed; T0/T1 in simulated seconds, default whole run):
 *   drop:ID[@T0-T1]          frames ID of the plant's boards are not sent
 *   delay:ID:US[@T0-T1]      ... sent US microseconds late
 *   dup:ID[@T0-T1]           ... sent twice
 *   corrupt:ID[@T0-T1]       ... sent one byte short (wrong DLC)
 *   mag-stuck, mag-silent, mag-invalid [@T0-T1]   the magnetometer board's failure modes
 *   coil-dead:AXIS[@T0-T1]   an open torquer coil (AXIS 0..2)
 *   time-drop[@T0-T1]        harness time frames not sent
 *   babble:ID:PERIOD_US[@T0-T1]  a babbling node sending ID every PERIOD_US
 *   busoff:mag|mtq|asb[@T0-T1]   that board sends nothing, as a bus-off controller
 * Every frame a fault touched is counted per fault ("fault_N_frames").
 *
 * Usage: adcs-plant SCENARIO [--seed N] [--orbits X | --duration-s S] [--out DIR] [--can IF]
 *                            [--ack-fd N] [--ack-timeout-ms N] [--real-time] [--fault SPEC]...
 *                            [--gain X] [--print-gain] [--progress-s S] [--fsw-deadline-us N]
 * Writes DIR/bus.log, DIR/plant.csv and DIR/plant-stats.txt (each written under a temporary
 * name and renamed when complete); SIGINT/SIGTERM end the run at the next cycle, cleanly.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "adcs/adcs_icd.h"
#include "adcs/bdot.h"
#include "adcs/fsw_core.h"
#include "adcs/port.h"
#include "adcs/port_linux.h"
#include "hil/bus.h"
#include "hil/uplink.h"
#include "sim/boards.h"
#include "sim/plant.h"
#include "sim/run.h"
#include "sim/scenario.h"

#define IFC 0u
#define MAX_FAULTS 8
#define MAX_CYCLES_STATS 131072u

typedef enum {
    F_DROP, F_DELAY, F_DUP, F_CORRUPT, F_MAG_STUCK, F_MAG_SILENT, F_MAG_INVALID, F_COIL_DEAD,
    F_TIME_DROP, F_BABBLE, F_BUSOFF,
} fault_kind_t;

typedef struct {
    fault_kind_t kind;
    uint16_t id;
    uint32_t arg;           /* delay [us], axis, babble period [us], node */
    uint64_t t0_us, t1_us;  /* active in [t0, t1) */
    uint64_t frames;        /* frames touched (dropped, delayed, duplicated, corrupted, sent) */
    char spec[64];
} fault_t;

typedef struct {
    sim_plant_t plant;
    sim_truth_t truth;
    double w_bi_b[3];
    hil_bus_t bus;
    int node_harness, node_obc, node_mag, node_mtq, node_asb, node_babble;
    sim_mag_board_t mag;
    sim_mtq_board_t mtq;
    sim_asb_board_t asb;
    uint64_t t_k_us;
    uint32_t k;
    uint64_t cycle_us;
    bool realtime;
    uint64_t wall0_us;
    int ack_fd;
    uint32_t ack_timeout_ms;
    uint64_t fsw_deadline_us;
    /* what the plant knows of the flight node: only what it saw on the bus */
    bool window_open;
    uint64_t sync_t_us;
    bool wake_sent;
    bool cmd_seen;
    uint64_t next_babble_us;
    /* counters */
    uint32_t flight_credit;     /* flight frames read before the record that announces them */
    FILE *log;
    uint64_t misses, ack_timeouts, acks, flight_frames, ground_frames, tx_failed;
    uint64_t model_full, late_cycles;
    fault_t faults[MAX_FAULTS];
    int n_faults;
    /* real-time statistics */
    uint32_t late_us[MAX_CYCLES_STATS];
    uint32_t n_late;
    uint32_t sync_dev_us[MAX_CYCLES_STATS];
    uint32_t n_sync_dev;
    uint64_t last_sync_rx_us;
    bool have_sync_rx;
} plant_t;

static plant_t g; /* large: static storage */
static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static bool is_flight_id(uint16_t id)
{
    /* What the onboard computer (node 1) sends: SYNC, its emergency, telemetry, the torquer
     * command, configuration requests to the boards, its heartbeat. */
    return id == 0x080u || id == 0x081u || id == 0x181u || id == 0x203u ||
           (id >= 0x602u && id <= 0x604u) || id == 0x701u;
}

static bool fault_active(const fault_t *f, uint64_t t_us)
{
    return t_us >= f->t0_us && t_us < f->t1_us;
}

/* ---- truth for the boards (as adcs-sil) ---- */

static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    plant_t *s = ctx;
    const double dt = ((double)t_us - (double)s->t_k_us) * 1e-6;
    const double *w = s->w_bi_b, *b = s->truth.b_b_T;
    const double wxb[3] = {w[1] * b[2] - w[2] * b[1], w[2] * b[0] - w[0] * b[2],
                           w[0] * b[1] - w[1] * b[0]};
    for (int i = 0; i < 3; i++) {
        out->b_b_T[i] = b[i] - dt * wxb[i];
    }
    sim_mtq_current_A(&s->mtq, t_us, out->i_coil_A);
}

static void asb_truth(void *ctx, uint64_t t_us, sim_asb_truth_t *out)
{
    plant_t *s = ctx;
    (void)t_us;
    memcpy(out->q_bi, s->truth.q_bi, sizeof(out->q_bi));
    memcpy(out->w_bi_b, s->w_bi_b, sizeof(out->w_bi_b));
}

/* ---- sending into the model, through the fault injector ---- */

static void model_send(plant_t *s, int node, const adcs_can_frame_t *f)
{
    if (hil_bus_send(&s->bus, (uint32_t)node, f) != ADCS_OK) {
        s->model_full++;
    }
}

static void board_send(plant_t *s, int node, uint8_t board_node, const adcs_can_frame_t *f0)
{
    adcs_can_frame_t f = *f0;
    int copies = 1;
    for (int i = 0; i < s->n_faults; i++) {
        fault_t *x = &s->faults[i];
        if (!fault_active(x, f.t_us)) {
            continue;
        }
        if (x->kind == F_BUSOFF && x->arg == board_node) {
            x->frames++;
            return;
        }
        if (x->id != f.id) {
            continue;
        }
        switch (x->kind) {
        case F_DROP:
            x->frames++;
            return;
        case F_DELAY:
            f.t_us += x->arg;
            x->frames++;
            break;
        case F_DUP:
            copies = 2;
            x->frames++;
            break;
        case F_CORRUPT:
            if (f.dlc > 0u) {
                f.data[f.dlc - 1u] = 0u;
                f.dlc--;
                x->frames++;
            }
            break;
        default:
            break;
        }
    }
    for (int c = 0; c < copies; c++) {
        model_send(s, node, &f);
    }
}

static adcs_status_t tx_mag(void *ctx, const adcs_can_frame_t *f)
{
    plant_t *s = ctx;
    board_send(s, s->node_mag, 2u, f);
    return ADCS_OK;
}

static adcs_status_t tx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    plant_t *s = ctx;
    board_send(s, s->node_mtq, 3u, f);
    return ADCS_OK;
}

static adcs_status_t tx_asb(void *ctx, const adcs_can_frame_t *f)
{
    plant_t *s = ctx;
    board_send(s, s->node_asb, 4u, f);
    return ADCS_OK;
}

/* ---- frames from the socket: the flight node and any other node ---- */

static void note_flight_frame(plant_t *s, adcs_can_frame_t *f, uint64_t now_us)
{
    f->t_us = now_us;
    if (f->id == ADCS_ICD_OBC_TLM_FRAME_ID && !s->realtime) {
        f->t_us += FSW_CORE_TLM_DELAY_US;
    }
    if (f->id == ADCS_ICD_SYNC_FRAME_ID) {
        s->window_open = true;
        s->sync_t_us = now_us;
        s->wake_sent = false;
    } else if (f->id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
        s->window_open = false;
        s->cmd_seen = true;
    }
    s->flight_frames++;
    model_send(s, s->node_obc, f);
}

/* Another node's frame (python-can, a ground tool) is already on the real bus: it is logged
 * at the model's current time, not sent again. */
static void note_ground_frame(plant_t *s, adcs_can_frame_t *f, uint64_t now_us)
{
    f->t_us = now_us;
    s->ground_frames++;
    if (s->log != 0) {
        hil_candump_write(s->log, "vcan0", f);
    }
}

/* Receive one frame from the socket within timeout_us; classify it. Returns 1 for a flight
 * frame, 0 for another node's, -1 for none. */
static int rx_socket(plant_t *s, uint32_t timeout_us, uint64_t now_us, bool rt_stamp)
{
    adcs_can_frame_t f;
    if (adcs_port_can_recv(IFC, &f, timeout_us) != ADCS_OK) {
        return -1;
    }
    uint64_t t = now_us;
    if (rt_stamp) {
        t = f.t_us > s->wall0_us ? f.t_us - s->wall0_us : 0u;
        if (t < now_us) {
            t = now_us;
        }
        if (f.id == ADCS_ICD_SYNC_FRAME_ID) {
            /* the first second is start-up (the flight node's clock started before the
             * plant's first cycle): not counted */
            if (s->have_sync_rx && s->n_sync_dev < MAX_CYCLES_STATS &&
                f.t_us > s->wall0_us + 1000000u) {
                const uint64_t d = f.t_us - s->last_sync_rx_us;
                const uint64_t dev = d > s->cycle_us ? d - s->cycle_us : s->cycle_us - d;
                s->sync_dev_us[s->n_sync_dev++] = dev > UINT32_MAX ? UINT32_MAX : (uint32_t)dev;
            }
            s->last_sync_rx_us = f.t_us;
            s->have_sync_rx = true;
        }
    }
    if (is_flight_id(f.id)) {
        note_flight_frame(s, &f, t);
        return 1;
    }
    note_ground_frame(s, &f, t);
    return 0;
}

static bool read_ack(plant_t *s, uint16_t *id, uint32_t *n)
{
    uint8_t rec[4];
    size_t got = 0u;
    for (int guard = 0; guard < 16 && got < sizeof rec; guard++) {
        struct pollfd p = {.fd = s->ack_fd, .events = POLLIN};
        const int r = poll(&p, 1, (int)s->ack_timeout_ms);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return false;
        }
        const ssize_t m = read(s->ack_fd, rec + got, sizeof rec - got);
        if (m <= 0) {
            return false;
        }
        got += (size_t)m;
    }
    *id = (uint16_t)(rec[0] | (rec[1] << 8));
    *n = (uint32_t)(rec[2] | (rec[3] << 8));
    return got == sizeof rec;
}

/* Lock-step: wait until the flight node has stepped on the frame trigger_id, and put what it
 * sent into the model ready at now_core. Records of steps on other nodes' frames (ground
 * commands from python-can) are served on the way. */
static void wait_flight(plant_t *s, uint16_t trigger_id, uint64_t now_core)
{
    if (s->ack_fd < 0) {
        return;
    }
    for (int rec = 0; rec < 64; rec++) {
        uint16_t id;
        uint32_t n;
        if (!read_ack(s, &id, &n)) {
            s->ack_timeouts++;
            return;
        }
        s->acks++;
        uint32_t got = n < s->flight_credit ? n : s->flight_credit;
        s->flight_credit -= got;
        for (uint32_t guard = 0u; got < n && guard < 4096u; guard++) {
            const int r = rx_socket(s, s->ack_timeout_ms * 1000u, now_core, false);
            if (r < 0) {
                s->ack_timeouts++;
                return;
            }
            if (r == 1) {
                got++;
            }
        }
        if (id == trigger_id) {
            return;
        }
    }
}

/* The flight node's view of the model: every frame it would receive goes to the socket. */
static void rx_obc(void *ctx, const adcs_can_frame_t *f)
{
    plant_t *s = ctx;
    if (adcs_port_can_send(IFC, f, 20000u) != ADCS_OK) {
        s->tx_failed++;
    }
    if (s->realtime) {
        return;
    }
    uint64_t now_core = f->t_us;
    if (f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
        struct adcs_icd_harness_time_t ht;
        if (adcs_icd_harness_time_unpack(&ht, f->data, f->dlc) == 0) {
            now_core = ht.harness_time_t;
        }
    }
    wait_flight(s, f->id, now_core);
}

static void rx_mag(void *ctx, const adcs_can_frame_t *f)
{
    sim_mag_rx(&((plant_t *)ctx)->mag, f);
}

static void rx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    sim_mtq_rx(&((plant_t *)ctx)->mtq, f);
}

static void rx_asb(void *ctx, const adcs_can_frame_t *f)
{
    sim_asb_rx(&((plant_t *)ctx)->asb, f);
}

static void send_time(plant_t *s, uint64_t t_us)
{
    for (int i = 0; i < s->n_faults; i++) {
        fault_t *x = &s->faults[i];
        if (x->kind == F_TIME_DROP && fault_active(x, t_us)) {
            x->frames++;
            return;
        }
    }
    struct adcs_icd_harness_time_t ht = {.harness_time_tick = s->k & 0xFFFFFFu,
                                         .harness_time_t = t_us};
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    f.t_us = t_us;
    (void)adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data));
    model_send(s, s->node_harness, &f);
}

/* Board failure modes switched by time. */
static void apply_board_faults(plant_t *s, uint64_t t_us)
{
    for (int i = 0; i < s->n_faults; i++) {
        fault_t *x = &s->faults[i];
        const bool on = fault_active(x, t_us);
        switch (x->kind) {
        case F_MAG_STUCK:
            if (s->mag.p.fail_stuck != on) {
                s->mag.have_stuck = false;
            }
            s->mag.p.fail_stuck = on;
            break;
        case F_MAG_SILENT:
            s->mag.p.fail_silent = on;
            break;
        case F_MAG_INVALID:
            s->mag.p.fail_invalid = on;
            break;
        case F_COIL_DEAD:
            s->mtq.p.coil_dead[x->arg] = on;
            break;
        default:
            break;
        }
        if (on && (x->kind == F_MAG_STUCK || x->kind == F_MAG_SILENT ||
                   x->kind == F_MAG_INVALID || x->kind == F_COIL_DEAD)) {
            x->frames++; /* cycles with the failure on */
        }
    }
}

static void babble(plant_t *s, uint64_t t_end_us)
{
    for (int i = 0; i < s->n_faults; i++) {
        fault_t *x = &s->faults[i];
        if (x->kind != F_BABBLE) {
            continue;
        }
        if (s->next_babble_us < x->t0_us) {
            s->next_babble_us = x->t0_us;
        }
        for (uint32_t guard = 0u; guard < 100000u && s->next_babble_us < t_end_us &&
                                  s->next_babble_us < x->t1_us;
             guard++) {
            adcs_can_frame_t f;
            memset(&f, 0, sizeof f);
            f.id = x->id;
            f.dlc = 8u;
            f.t_us = s->next_babble_us;
            memset(f.data, 0xA5, 8u);
            model_send(s, s->node_babble, &f);
            x->frames++;
            s->next_babble_us += x->arg;
        }
    }
}

/* ---- one cycle ---- */

static int begin_cycle(plant_t *s, uint32_t k)
{
    s->k = k;
    s->t_k_us = (uint64_t)k * s->cycle_us;
    if (sim_plant_truth(&s->plant, &s->truth) != ADCS_OK) {
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        s->w_bi_b[i] = 0.0;
        for (int j = 0; j < 3; j++) {
            s->w_bi_b[i] += s->plant.a_bp[i][j] * s->truth.w_pi_p_rad_s[j];
        }
    }
    s->cmd_seen = false;
    apply_board_faults(s, s->t_k_us);
    sim_mag_tick(&s->mag, s->t_k_us);
    sim_mtq_tick(&s->mtq, s->t_k_us);
    sim_asb_tick(&s->asb, s->t_k_us);
    send_time(s, s->t_k_us);
    return 0;
}

static int end_cycle(plant_t *s)
{
    const uint64_t t_next = s->t_k_us + s->cycle_us;
    if (!s->cmd_seen) {
        s->misses++;
    }
    double m_b[3];
    sim_mtq_dipole_mean_Am2(&s->mtq, s->t_k_us, t_next, m_b);
    if (sim_plant_set_coil_dipole(&s->plant, m_b) != ADCS_OK ||
        sim_plant_step_to(&s->plant, (int64_t)t_next) != ADCS_OK) {
        return -1;
    }
    return 0;
}

/* Lock-step: frames of other nodes (python-can) that arrived while the plant was not waiting
 * are logged now; a flight frame met here is kept as credit for the record announcing it. */
static void drain_socket(plant_t *s, uint64_t now_us, uint32_t timeout_us)
{
    for (uint32_t guard = 0u; guard < 4096u; guard++) {
        const int r = rx_socket(s, timeout_us, now_us, false);
        if (r < 0) {
            return;
        }
        if (r == 1) {
            s->flight_credit++;
        }
    }
}

static void run_cycle_lockstep(plant_t *s)
{
    const uint64_t t_next = s->t_k_us + s->cycle_us;
    babble(s, t_next);
    for (uint32_t guard = 0u; guard < 200000u; guard++) {
        uint64_t t_frame = UINT64_MAX;
        const bool have_frame = hil_bus_peek_us(&s->bus, &t_frame);
        const uint64_t t_wake = s->sync_t_us + s->fsw_deadline_us;
        const bool wake_due = s->window_open && !s->wake_sent && t_wake < t_next;
        if (have_frame && t_frame < t_next && (!wake_due || t_frame <= t_wake)) {
            (void)hil_bus_deliver_one(&s->bus);
        } else if (wake_due) {
            s->wake_sent = true;
            send_time(s, t_wake);
        } else {
            break;
        }
    }
    drain_socket(s, t_next > 1u ? t_next - 1u : 0u, 0u);
}

static void run_cycle_realtime(plant_t *s)
{
    const uint64_t t_next = s->t_k_us + s->cycle_us;
    babble(s, t_next);
    for (uint32_t guard = 0u; guard < 200000u && !g_stop; guard++) {
        uint64_t t_frame = UINT64_MAX;
        const bool have_frame = hil_bus_peek_us(&s->bus, &t_frame);
        const uint64_t target = (have_frame && t_frame < t_next) ? t_frame : t_next;
        const uint64_t now = adcs_port_time_us() - s->wall0_us;
        if (now < target) {
            const uint64_t wait = target - now;
            (void)rx_socket(s, (uint32_t)(wait > 100000u ? 100000u : wait), now, true);
            continue;
        }
        if (have_frame && t_frame < t_next) {
            (void)hil_bus_deliver_one(&s->bus);
        } else {
            break;
        }
    }
}

/* ---- output ---- */

static void csv_header(FILE *o)
{
    fprintf(o, "t_s,k,b_true_s_x_nT,b_true_s_y_nT,b_true_s_z_nT,m_mean_x_Am2,m_mean_y_Am2,"
               "m_mean_z_Am2,w_bi_b_x_rad_s,w_bi_b_y_rad_s,w_bi_b_z_rad_s,q_bi_0,q_bi_1,"
               "q_bi_2,q_bi_3,q_po_0,q_po_1,q_po_2,q_po_3,w_po_p_x_rad_s,w_po_p_y_rad_s,"
               "w_po_p_z_rad_s,e_kin_J,e_gg_J,e_gyro_J,alt_m\n");
}

static void csv_row(FILE *o, const plant_t *s)
{
    double m_b[3];
    sim_mtq_dipole_mean_Am2(&s->mtq, s->t_k_us, s->t_k_us + s->cycle_us, m_b);
    const sim_truth_t *t = &s->truth;
    fprintf(o, "%.6f,%" PRIu32 ",%.3f,%.3f,%.3f,%.6e,%.6e,%.6e,%.9e,%.9e,%.9e,%.12f,%.12f,"
               "%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.1f\n",
            (double)s->t_k_us * 1e-6, s->k, s->mag.last_true_s_nT[0], s->mag.last_true_s_nT[1],
            s->mag.last_true_s_nT[2], m_b[0], m_b[1], m_b[2], s->w_bi_b[0], s->w_bi_b[1],
            s->w_bi_b[2], t->q_bi[0], t->q_bi[1], t->q_bi[2], t->q_bi[3], t->q_po[0], t->q_po[1],
            t->q_po[2], t->q_po[3], t->w_po_p_rad_s[0], t->w_po_p_rad_s[1], t->w_po_p_rad_s[2],
            t->e_kin_J, t->e_gg_J, t->e_gyro_J, t->alt_m);
}

static int cmp_u32(const void *x, const void *y)
{
    const uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

static void print_pct(FILE *o, const char *name, uint32_t *v, uint32_t n)
{
    if (n == 0u) {
        return;
    }
    qsort(v, n, sizeof v[0], cmp_u32);
    fprintf(o, "%s_n %" PRIu32 "\n%s_p50_us %" PRIu32 "\n%s_p99_us %" PRIu32
               "\n%s_max_us %" PRIu32 "\n",
            name, n, name, v[n / 2u], name, v[(n * 99u) / 100u], name, v[n - 1u]);
}

static int parse_fault(const char *spec, fault_t *f)
{
    memset(f, 0, sizeof *f);
    snprintf(f->spec, sizeof f->spec, "%s", spec);
    char buf[64];
    snprintf(buf, sizeof buf, "%s", spec);
    f->t0_us = 0u;
    f->t1_us = UINT64_MAX;
    char *at = strchr(buf, '@');
    if (at != 0) {
        *at++ = '\0';
        char *dash = strchr(at, '-');
        f->t0_us = (uint64_t)llround(atof(at) * 1e6);
        if (dash != 0 && dash[1] != '\0') {
            f->t1_us = (uint64_t)llround(atof(dash + 1) * 1e6);
        }
    }
    char *arg1 = strchr(buf, ':');
    char *arg2 = 0;
    if (arg1 != 0) {
        *arg1++ = '\0';
        arg2 = strchr(arg1, ':');
        if (arg2 != 0) {
            *arg2++ = '\0';
        }
    }
    static const struct {
        const char *name;
        fault_kind_t kind;
        int args; /* 0 none, 1 id, 2 id + number, 3 axis, 4 node */
    } kinds[] = {
        {"drop", F_DROP, 1},           {"delay", F_DELAY, 2},
        {"dup", F_DUP, 1},             {"corrupt", F_CORRUPT, 1},
        {"mag-stuck", F_MAG_STUCK, 0}, {"mag-silent", F_MAG_SILENT, 0},
        {"mag-invalid", F_MAG_INVALID, 0}, {"coil-dead", F_COIL_DEAD, 3},
        {"time-drop", F_TIME_DROP, 0}, {"babble", F_BABBLE, 2},
        {"busoff", F_BUSOFF, 4},
    };
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        if (strcmp(buf, kinds[i].name) != 0) {
            continue;
        }
        f->kind = kinds[i].kind;
        switch (kinds[i].args) {
        case 0:
            return arg1 == 0 ? 0 : -1;
        case 1:
        case 2:
            if (arg1 == 0) {
                return -1;
            }
            f->id = (uint16_t)strtoul(arg1, 0, 0);
            if (f->id > 0x7FFu || (kinds[i].args == 2) != (arg2 != 0)) {
                return -1;
            }
            if (arg2 != 0) {
                f->arg = (uint32_t)strtoul(arg2, 0, 0);
                if (f->kind == F_BABBLE && f->arg < 60u) {
                    return -1; /* faster than the bus can carry */
                }
            }
            return 0;
        case 3:
            if (arg1 == 0 || arg1[0] < '0' || arg1[0] > '2' || arg1[1] != '\0') {
                return -1;
            }
            f->arg = (uint32_t)(arg1[0] - '0');
            return 0;
        default:
            if (arg1 == 0) {
                return -1;
            }
            f->arg = strcmp(arg1, "mag") == 0 ? 2u : strcmp(arg1, "mtq") == 0 ? 3u
                   : strcmp(arg1, "asb") == 0 ? 4u : 0u;
            return f->arg == 0u ? -1 : 0;
        }
    }
    return -1;
}

static FILE *open_part(const char *dir, const char *name, char *final, size_t cap)
{
    snprintf(final, cap, "%s/%s", dir, name);
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", final);
    return fopen(tmp, "w");
}

static int close_part(FILE *f, const char *final)
{
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", final);
    if (fclose(f) != 0 || rename(tmp, final) != 0) {
        return -1;
    }
    return 0;
}

static void usage(void)
{
    fprintf(stderr, "usage: adcs-plant SCENARIO [--seed N] [--orbits X | --duration-s S] "
                    "[--out DIR] [--can IF] [--ack-fd N] [--ack-timeout-ms N] [--real-time] "
                    "[--fault SPEC]... [--gain X] [--print-gain] [--progress-s S] "
                    "[--fsw-deadline-us N]\n");
}

int main(int argc, char **argv)
{
    plant_t *s = &g;
    const char *scn = 0, *out_dir = "plant-out", *dev = "vcan0";
    double orbits = -1.0, duration_s = -1.0, gain = 1.0, progress_s = 60.0;
    bool have_seed = false, print_gain = false, print_tables = false;
    uint64_t seed = 0u;
    s->ack_fd = -1;
    s->ack_timeout_ms = 2000u;
    s->fsw_deadline_us = 20000u;
    for (int a = 1; a < argc; a++) {
        const bool more = a + 1 < argc;
        if (strcmp(argv[a], "--seed") == 0 && more) {
            seed = strtoull(argv[++a], 0, 0);
            have_seed = true;
        } else if (strcmp(argv[a], "--orbits") == 0 && more) {
            orbits = atof(argv[++a]);
        } else if (strcmp(argv[a], "--duration-s") == 0 && more) {
            duration_s = atof(argv[++a]);
        } else if (strcmp(argv[a], "--out") == 0 && more) {
            out_dir = argv[++a];
        } else if (strcmp(argv[a], "--can") == 0 && more) {
            dev = argv[++a];
        } else if (strcmp(argv[a], "--ack-fd") == 0 && more) {
            s->ack_fd = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--ack-timeout-ms") == 0 && more) {
            s->ack_timeout_ms = (uint32_t)strtoul(argv[++a], 0, 0);
        } else if (strcmp(argv[a], "--fsw-deadline-us") == 0 && more) {
            s->fsw_deadline_us = strtoull(argv[++a], 0, 0);
        } else if (strcmp(argv[a], "--real-time") == 0) {
            s->realtime = true;
        } else if (strcmp(argv[a], "--fault") == 0 && more) {
            if (s->n_faults >= MAX_FAULTS || parse_fault(argv[++a], &s->faults[s->n_faults]) != 0) {
                fprintf(stderr, "adcs-plant: bad or too many --fault %s\n", argv[a]);
                return 2;
            }
            s->n_faults++;
        } else if (strcmp(argv[a], "--gain") == 0 && more) {
            gain = atof(argv[++a]);
        } else if (strcmp(argv[a], "--print-gain") == 0) {
            print_gain = true;
        } else if (strcmp(argv[a], "--print-adcs-tables") == 0) {
            print_tables = true;
        } else if (strcmp(argv[a], "--progress-s") == 0 && more) {
            progress_s = atof(argv[++a]);
        } else if (argv[a][0] != '-' && scn == 0) {
            scn = argv[a];
        } else {
            usage();
            return 2;
        }
    }
    if (scn == 0 || s->ack_timeout_ms == 0u || s->ack_timeout_ms > 60000u) {
        usage();
        return 2;
    }
    sim_scenario_t sc;
    char err[256];
    if (sim_scenario_load(&sc, scn, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: %s: %s\n", scn, err);
        return 1;
    }
    if (have_seed) {
        sc.seed = seed;
    }
    const double a_m = sc.kepler.a_m > 0.0 ? sc.kepler.a_m : 6878137.0;
    if (print_gain) {
        /* The B-dot gain of adcs-sil --law bdot: gain x 2 n (1 + sin xi_m) J_min. */
        const double *in = sc.inertia_p_kgm2;
        const double jmin = fmin(in[0], fmin(in[1], in[2]));
        const double n = sqrt(3.986004418e14 / (a_m * a_m * a_m));
        double xi = sc.kepler.i_rad;
        xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
        float k_ag;
        if (!(gain > 0.0 && gain <= 100.0) ||
            bdot_float_gain_ag((float)n, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
            fprintf(stderr, "adcs-plant: bad --gain or scenario for the B-dot gain\n");
            return 2;
        }
        printf("%.17g\n", gain * (double)k_ag);
        return 0;
    }
    if (print_tables) {
        /* What the ground uploads to the ADCS application (adcs/adcs_app.h) for this scenario,
         * computed as adcs-sil --law adcs does (hil/app/sil/sil_adcs.c, default options): the
         * mean-element uplink (hil/uplink), the B-dot gain (Avanzini-Giulietti with the
         * uplink's semi-major axis), the pointing gain scaled from the 3U's 5e-5, the inertia,
         * the laws' dipole limit. adcs-fsw --law adcs --tables FILE reads it. */
        orb_uplink_t u;
        if (hil_uplink_from_scenario(&u, &sc) != ADCS_OK) {
            fprintf(stderr, "adcs-plant: no uplink for this orbit\n");
            return 1;
        }
        const double *in = sc.inertia_p_kgm2;
        const double jmin = fmin(in[0], fmin(in[1], in[2]));
        const double ua = (double)u.a_m;
        const double n = sqrt(3.986004418e14 / (ua * ua * ua));
        double xi = sc.kepler.i_rad;
        xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
        float k_ag;
        if (!(gain > 0.0 && gain <= 100.0) ||
            bdot_float_gain_ag((float)n, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
            fprintf(stderr, "adcs-plant: bad --gain or scenario for the B-dot gain\n");
            return 2;
        }
        const double mtq_max = 0.2; /* the torquer board's default limit [A m^2] */
        printf("uplink_a_m %" PRId32 "\nuplink_n_rev_day_q32 %" PRIu64 "\nuplink_e_q30 %" PRId32
               "\nuplink_i_q28 %" PRId32 "\nuplink_raan_q28 %" PRId32 "\nuplink_argp_q28 %" PRId32
               "\nuplink_m_q28 %" PRId32 "\nuplink_t_epoch_us %" PRId64 "\nuplink_era0_q28 %" PRId32
               "\nuplink_j2 %u\nuplink_year0_q20 %" PRId32 "\n",
               u.a_m, u.n_rev_day_q32, u.e_q30, u.i_q28, u.raan_q28, u.argp_q28, u.m_q28,
               u.t_epoch_us, u.era0_q28, (unsigned)u.j2, u.year0_q20);
        printf("bdot_k_Nms %.17g\n", gain * (double)k_ag);
        printf("point_k %.17g\n", fmin(5e-5 * in[1] / 0.0425, 7.0));
        printf("inertia_kgm2 %.17g %.17g %.17g\n", in[0], in[1], in[2]);
        printf("m_max_Am2 %.17g\n", fmin(mtq_max, 0.192 * mtq_max / 0.2));
        return 0;
    }
    if (sim_plant_init(&s->plant, &sc) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: plant init failed\n");
        return 1;
    }
    /* The environment models the scenario switches on, as adcs-sil installs them. */
    static env_plant_ctx_t env;
    if (sim_scenario_needs_env(&sc) && (sim_run_env_from_scenario(&env, &sc) != ADCS_OK ||
                                        env_plant_install(&s->plant, &env) != ADCS_OK)) {
        fprintf(stderr, "adcs-plant: environment models failed\n");
        return 1;
    }
    s->cycle_us = (uint64_t)sc.control_period_us;
    if (s->cycle_us != 100000u) {
        fprintf(stderr, "adcs-plant: control_period_s must be the ICD's 0.1 s\n");
        return 1;
    }
    double dur = (double)sc.duration_us * 1e-6;
    if (duration_s > 0.0) {
        dur = duration_s;
    } else if (orbits > 0.0) {
        dur = orbits * 2.0 * M_PI * sqrt(a_m * a_m * a_m / 3.986004418e14);
    }
    const uint32_t n_cycles = (uint32_t)floor(dur * 1e6 / (double)s->cycle_us);
    if (mkdir(out_dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "adcs-plant: cannot create %s\n", out_dir);
        return 1;
    }
    char log_path[512], csv_path[512], stats_path[512];
    FILE *log = open_part(out_dir, "bus.log", log_path, sizeof log_path);
    FILE *csv = open_part(out_dir, "plant.csv", csv_path, sizeof csv_path);
    if (log == 0 || csv == 0) {
        fprintf(stderr, "adcs-plant: cannot write into %s\n", out_dir);
        return 1;
    }
    if (adcs_port_can_open(IFC, dev, 0, 0u) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: cannot open %s\n", dev);
        return 1;
    }
    {
        const int fd = adcs_port_linux_fd(IFC);
        const int size = 4194304; /* 8 MiB after the kernel doubles it */
        if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) != 0) {
            (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
        }
    }
    hil_bus_init(&s->bus, log, "vcan0");
    s->log = log;
    /* Attach order as adcs-sil (arbitration ties go to the first sent, not the node). */
    s->node_harness = hil_bus_attach(&s->bus, 0, 0);
    s->node_obc = hil_bus_attach(&s->bus, rx_obc, s);
    s->node_mag = hil_bus_attach(&s->bus, rx_mag, s);
    s->node_mtq = hil_bus_attach(&s->bus, rx_mtq, s);
    s->node_asb = hil_bus_attach(&s->bus, rx_asb, s);
    s->node_babble = hil_bus_attach(&s->bus, 0, 0);

    sim_mag_params_t mp;
    sim_mtq_params_t qp;
    sim_asb_params_t ap;
    sim_mag_params_default(&mp);
    sim_mtq_params_default(&qp);
    sim_asb_params_default(&ap);
    if (sim_mag_init(&s->mag, &mp, sc.seed, mag_truth, s, (sim_tx_t){tx_mag, s}) != ADCS_OK ||
        sim_mtq_init(&s->mtq, &qp, (sim_tx_t){tx_mtq, s}) != ADCS_OK ||
        sim_asb_init(&s->asb, &ap, sc.seed, asb_truth, s, (sim_tx_t){tx_asb, s}) != ADCS_OK) {
        fprintf(stderr, "adcs-plant: board init failed\n");
        return 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, 0);
    (void)sigaction(SIGTERM, &sa, 0);
    signal(SIGPIPE, SIG_IGN);

    csv_header(csv);
    const uint64_t out_every =
        sc.output_period_us > 0 ? (uint64_t)sc.output_period_us / s->cycle_us : 1u;
    const uint64_t prog_every = progress_s > 0.0 ? (uint64_t)(progress_s * 10.0) : 0u;
    const uint64_t w_start = adcs_port_time_us();
    s->wall0_us = w_start + 300000u; /* real time: the first cycle 300 ms from now, when the
                                        flight node (started after the plant) is up */
    uint32_t k = 0u;
    int rc = 0;
    for (; k < n_cycles && !g_stop; k++) {
        if (s->realtime) {
            const uint64_t due = s->wall0_us + (uint64_t)k * s->cycle_us;
            adcs_port_sleep_until_us(due);
            const uint64_t late = adcs_port_time_us() - due;
            if (late >= s->cycle_us) {
                s->late_cycles++;
            }
            if (s->n_late < MAX_CYCLES_STATS) {
                s->late_us[s->n_late++] = late > UINT32_MAX ? UINT32_MAX : (uint32_t)late;
            }
        }
        if (begin_cycle(s, k) != 0) {
            rc = 1;
            break;
        }
        if (s->realtime) {
            run_cycle_realtime(s);
        } else {
            run_cycle_lockstep(s);
        }
        if (out_every == 0u || k % out_every == 0u) {
            csv_row(csv, s);
        }
        if (end_cycle(s) != 0) {
            fprintf(stderr, "adcs-plant: plant failed at cycle %" PRIu32 "\n", k);
            rc = 1;
            break;
        }
        if (prog_every != 0u && (k + 1u) % prog_every == 0u) {
            const double wall = (double)(adcs_port_time_us() - w_start) * 1e-6;
            const double sim = (double)(k + 1u) * 0.1;
            fprintf(stderr, "adcs-plant: t = %.0f / %.0f s simulated, %.1f s wall, %.1fx real time, "
                            "%" PRIu64 " frames, %" PRIu64 " misses\n",
                    sim, dur, wall, wall > 0.0 ? sim / wall : 0.0, s->bus.delivered, s->misses);
        }
    }
    /* Real time: the flight node runs on its own clock and goes on sending; the plant keeps
     * listening (and logging) until the runner, having stopped the flight node, stops it. */
    if (s->realtime && !g_stop) {
        fprintf(stderr, "adcs-plant: cycles done, listening until stopped\n");
        const uint64_t t_end = (uint64_t)k * s->cycle_us;
        for (uint32_t guard = 0u; guard < 600u && !g_stop; guard++) {
            (void)rx_socket(s, 100000u, t_end, true);
        }
        for (uint32_t guard = 0u; guard < 4096u && rx_socket(s, 0u, t_end, true) >= 0; guard++) {
        }
    }
    /* What is still on the bus: the frames of the last cycle, and late ones of other nodes. */
    if (!s->realtime) {
        drain_socket(s, (uint64_t)k * s->cycle_us, 50000u);
    }
    for (uint32_t guard = 0u; guard < 100000u && hil_bus_deliver_one(&s->bus); guard++) {
    }
    const double wall_s = (double)(adcs_port_time_us() - w_start) * 1e-6;
    FILE *st = open_part(out_dir, "plant-stats.txt", stats_path, sizeof stats_path);
    if (st != 0) {
        adcs_can_counters_t pc;
        memset(&pc, 0, sizeof pc);
        (void)adcs_port_can_counters(IFC, &pc);
        fprintf(st, "mode %s\n", s->realtime ? "real-time" : "lock-step");
        fprintf(st, "interrupted %d\n", (g_stop && k < n_cycles) ? 1 : 0);
        fprintf(st, "cycles %" PRIu32 "\n", k);
        fprintf(st, "sim_s %.1f\n", (double)k * 0.1);
        fprintf(st, "wall_s %.3f\n", wall_s);
        fprintf(st, "frames %" PRIu64 "\n", s->bus.delivered);
        fprintf(st, "bus_load %.4f\n",
                k > 0u ? (double)s->bus.busy_us / ((double)k * (double)s->cycle_us) : 0.0);
        fprintf(st, "lockstep_misses %" PRIu64 "\n", s->misses);
        fprintf(st, "ack_timeouts %" PRIu64 "\n", s->ack_timeouts);
        fprintf(st, "acks %" PRIu64 "\n", s->acks);
        fprintf(st, "flight_frames %" PRIu64 "\n", s->flight_frames);
        fprintf(st, "ground_frames %" PRIu64 "\n", s->ground_frames);
        fprintf(st, "model_full %" PRIu64 "\n", s->model_full);
        fprintf(st, "tx_failed %" PRIu64 "\n", s->tx_failed);
        fprintf(st, "late_cycles %" PRIu64 "\n", s->late_cycles);
        fprintf(st, "port_rx_drops %" PRIu32 "\nport_tx_drops %" PRIu32 "\n", pc.rx_drops,
                pc.tx_drops);
        fprintf(st, "board_rejected %" PRIu32 "\n", s->mag.base.rx_rejected_total +
                                                         s->mtq.base.rx_rejected_total +
                                                         s->asb.base.rx_rejected_total);
        fprintf(st, "mtq_commands %" PRIu32 "\n", s->mtq.commands);
        fprintf(st, "w_end_deg_s %.4f\n",
                sqrt(s->w_bi_b[0] * s->w_bi_b[0] + s->w_bi_b[1] * s->w_bi_b[1] +
                     s->w_bi_b[2] * s->w_bi_b[2]) * 180.0 / M_PI);
        for (int i = 0; i < s->n_faults; i++) {
            fprintf(st, "fault_%d %s\nfault_%d_frames %" PRIu64 "\n", i, s->faults[i].spec, i,
                    s->faults[i].frames);
        }
        print_pct(st, "cycle_late", s->late_us, s->n_late);
        print_pct(st, "sync_period_dev", s->sync_dev_us, s->n_sync_dev);
        if (close_part(st, stats_path) != 0) {
            rc = 1;
        }
    }
    if (close_part(log, log_path) != 0 || close_part(csv, csv_path) != 0) {
        rc = 1;
    }
    (void)adcs_port_can_close(IFC);
    return rc;
}
