/*
 * adcs-sil: software in the loop. The plant (sim/plant), the emulated boards (sim/boards) and
 * the flight core (fsw/core) in one process on the in-process bus (hil/bus), lock-step, with
 * the control-cycle schedule of DESIGN.md "Time in a HIL session":
 *
 *   1. the plant is at t_k; the harness sends the time frame (k, t_k);
 *   2. the flight node's clock port (here: this runner) steps the core at t_k: SYNC;
 *   3. the boards answer SYNC (magnetometer sample inside the quiet window, gyro, star tracker);
 *   4. the core sends the dipole command (a pulse shorter than the cycle) and its telemetry;
 *   5. the magnetorquer board applies it and reports;
 *   6. the plant integrates to t_{k+1} with the torquer's mean dipole over the cycle (the
 *      board's analytic pulse integral; the plant holds it over its RK4 step).
 * A cycle in which no command reached the torquer is a lock-step miss (counted, reported).
 *
 * Until the controllers exist the flight core runs a scripted dipole law: a square wave per
 * axis (amplitude --dipole A m^2, periods 300, 420 and 540 s) in SCRIPTED mode.
 *
 * With --law bdot (fixed point) or --law bdot-float the core starts in DETUMBLE and runs the
 * B-dot law of fsw/ctrl (adcs/ctrl_law.h) with the Avanzini-Giulietti gain of the scenario's
 * smallest principal moment and orbit rate, times --gain (default 1).
 *
 * Usage: adcs-sil SCENARIO [--seed N] [--orbits X | --duration-s S] [--out DIR]
 *                          [--dipole AM2] [--fault NAME] [--law bdot|bdot-float] [--gain X]
 *                          [--quiet]
 * Faults (board fault injection from t = 0): mag-silent, mag-invalid, mag-stuck, asb-silent,
 * coil-dead-x.
 * Writes DIR/bus.log (candump -L, simulated time), DIR/plant.csv (one row per output period of
 * the scenario), and a summary on stdout.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "adcs/adcs_icd.h"
#include "adcs/ctrl_law.h"
#include "adcs/fsw_core.h"
#include "hil/bus.h"
#include "sim/boards.h"
#include "sim/plant.h"
#include "sim/rng.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "sil_adcs.h"

typedef struct {
    sim_plant_t plant;
    sim_truth_t truth;              /* at t_k */
    double w_bi_b[3];               /* body rate, body frame */
    hil_bus_t bus;
    int node_harness, node_obc, node_mag, node_mtq, node_asb;
    fsw_core_t core;
    sim_mag_board_t mag;
    sim_mtq_board_t mtq;
    sim_asb_board_t asb;
    uint64_t t_k_us;
    uint64_t last_core_us;          /* time of the last core step */
    bool core_stepped;
    bool cmd_seen;                  /* an MTQ_CMD reached the bus this cycle */
    uint64_t misses;
    uint64_t core_errors;
    int32_t dipole_uAm2;
    ctrl_law_fixed_t law_fixed;     /* --law bdot */
    ctrl_law_float_t law_float;     /* --law bdot-float */
    sil_adcs_t app;                 /* --law adcs | adcs-float */
    bool use_app;
    uint64_t tlm_frames;            /* OBC_TLM frames the core sent */
    const char *fault_late;         /* --fault-at: fault injected at fault_at_us */
    uint64_t fault_at_us, fault_end_us;
    double mag_coil_active_nominal_mA;
} sil_t;

/* ---- truth for the boards ---- */

static void mag_truth(void *ctx, uint64_t t_us, sim_mag_truth_t *out)
{
    sil_t *s = ctx;
    /* Field at t_k carried to the sample instant by the body rotation (first order):
     * an inertially fixed field seen from the body turns as db_b/dt = -w_bi_b x b_b. */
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
    sil_t *s = ctx;
    (void)t_us;
    memcpy(out->q_bi, s->truth.q_bi, sizeof(out->q_bi));
    memcpy(out->w_bi_b, s->w_bi_b, sizeof(out->w_bi_b));
}

/* ---- bus plumbing ---- */

static adcs_status_t tx_mag(void *ctx, const adcs_can_frame_t *f)
{
    sil_t *s = ctx;
    return hil_bus_send(&s->bus, (uint32_t)s->node_mag, f);
}

static adcs_status_t tx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    sil_t *s = ctx;
    return hil_bus_send(&s->bus, (uint32_t)s->node_mtq, f);
}

static adcs_status_t tx_asb(void *ctx, const adcs_can_frame_t *f)
{
    sil_t *s = ctx;
    return hil_bus_send(&s->bus, (uint32_t)s->node_asb, f);
}

static void core_step(sil_t *s, uint64_t now_us, const adcs_can_frame_t *in, uint32_t n_in)
{
    adcs_can_frame_t out[8];
    uint32_t n_out = 0u;
    s->last_core_us = now_us;
    s->core_stepped = true;
    if (fsw_core_step(&s->core, now_us, in, n_in, out, 8u, &n_out) != ADCS_OK) {
        s->core_errors++;
    }
    for (uint32_t k = 0u; k < n_out; k++) {
        if (out[k].id == ADCS_ICD_MTQ_CMD_FRAME_ID) {
            s->cmd_seen = true;
        }
        if (out[k].id == ADCS_ICD_OBC_TLM_FRAME_ID) {
            s->tlm_frames++;
        }
        (void)hil_bus_send(&s->bus, (uint32_t)s->node_obc, &out[k]);
    }
}

/* The flight node: its clock port consumes the harness time frame; the core gets the rest. */
static void rx_obc(void *ctx, const adcs_can_frame_t *f)
{
    sil_t *s = ctx;
    if (f->id == ADCS_ICD_HARNESS_TIME_FRAME_ID) {
        struct adcs_icd_harness_time_t t;
        (void)adcs_icd_harness_time_unpack(&t, f->data, f->dlc);
        core_step(s, t.harness_time_t, 0, 0u);
        return;
    }
    core_step(s, f->t_us, f, 1u);
}

static void rx_mag(void *ctx, const adcs_can_frame_t *f)
{
    sim_mag_rx(&((sil_t *)ctx)->mag, f);
}

static void rx_mtq(void *ctx, const adcs_can_frame_t *f)
{
    sim_mtq_rx(&((sil_t *)ctx)->mtq, f);
}

static void rx_asb(void *ctx, const adcs_can_frame_t *f)
{
    sim_asb_rx(&((sil_t *)ctx)->asb, f);
}

/* ---- the scripted law ---- */

static adcs_status_t scripted_law(void *ctx, const fsw_law_in_t *in, fsw_law_out_t *out)
{
    const sil_t *s = ctx;
    static const uint64_t period_us[3] = {300000000u, 420000000u, 540000000u};
    for (int i = 0; i < 3; i++) {
        const bool first_half = (in->t_us % period_us[i]) < period_us[i] / 2u;
        out->m_uAm2[i] = first_half ? s->dipole_uAm2 : -s->dipole_uAm2;
    }
    out->duration_ms = 0u; /* the configured pulse */
    out->enable = true;
    return ADCS_OK;
}

/* ---- faults switched during a run (--fault-at S [--fault-end S]) ---- */

static int apply_fault(sil_t *s, const char *fault, bool on)
{
    if (strcmp(fault, "mag-silent") == 0) {
        s->mag.p.fail_silent = on;
    } else if (strcmp(fault, "mag-invalid") == 0) {
        s->mag.p.fail_invalid = on;
    } else if (strcmp(fault, "mag-stuck") == 0) {
        s->mag.p.fail_stuck = on;
    } else if (strcmp(fault, "mag-coils-on") == 0) {
        /* every sample flagged COILS_ACTIVE (the flag's threshold below any current: the
         * board reports the coils on whenever it samples) */
        s->mag.p.coil_active_mA = on ? -1.0 : s->mag_coil_active_nominal_mA;
    } else if (strcmp(fault, "asb-silent") == 0) {
        s->asb.p.fail_silent = on;
    } else if (strcmp(fault, "coil-dead-x") == 0) {
        s->mtq.p.coil_dead[0] = on;
    } else {
        return -1;
    }
    return 0;
}

/* ---- one cycle ---- */

static int run_cycle(sil_t *s, uint32_t k, uint64_t cycle_us)
{
    const uint64_t t_k = (uint64_t)k * cycle_us, t_next = t_k + cycle_us;
    s->t_k_us = t_k;
    if (s->fault_late != 0) {
        const bool on = t_k >= s->fault_at_us && t_k < s->fault_end_us;
        apply_fault(s, s->fault_late, on);
    }
    if (sim_plant_truth(&s->plant, &s->truth) != ADCS_OK) {
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        /* w_bi_b = A(q_bp) w_pi_p */
        s->w_bi_b[i] = 0.0;
        for (int j = 0; j < 3; j++) {
            s->w_bi_b[i] += s->plant.a_bp[i][j] * s->truth.w_pi_p_rad_s[j];
        }
    }
    s->cmd_seen = false;
    sim_mag_tick(&s->mag, t_k);
    sim_mtq_tick(&s->mtq, t_k);
    sim_asb_tick(&s->asb, t_k);

    struct adcs_icd_harness_time_t ht = {.harness_time_tick = k & 0xFFFFFFu, .harness_time_t = t_k};
    adcs_can_frame_t f;
    memset(&f, 0, sizeof(f));
    f.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    f.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    f.t_us = t_k;
    (void)adcs_icd_harness_time_pack(f.data, &ht, sizeof(f.data));
    (void)hil_bus_send(&s->bus, (uint32_t)s->node_harness, &f);

    /* Events in time order until the cycle ends; every loop is bounded. */
    for (uint32_t guard = 0u; guard < 10000u; guard++) {
        uint64_t t_frame = UINT64_MAX;
        const bool have_frame = hil_bus_peek_us(&s->bus, &t_frame);
        const uint64_t t_wake = fsw_core_next_wake_us(&s->core);
        const bool wake_due = s->core_stepped && t_wake > s->last_core_us && t_wake < t_next;
        if (have_frame && t_frame < t_next && (!wake_due || t_frame <= t_wake)) {
            (void)hil_bus_deliver_one(&s->bus);
        } else if (wake_due) {
            core_step(s, t_wake, 0, 0u);
        } else {
            break;
        }
    }
    if (!s->cmd_seen) {
        s->misses++;
    }
    double m_b[3];
    sim_mtq_dipole_mean_Am2(&s->mtq, t_k, t_next, m_b);
    if (s->use_app) {
        sil_adcs_observe(&s->app, t_k, &s->truth, s->core.mode, m_b);
    }
    if (sim_plant_set_coil_dipole(&s->plant, m_b) != ADCS_OK ||
        sim_plant_step_to(&s->plant, (int64_t)t_next) != ADCS_OK) {
        return -1;
    }
    return 0;
}

static void csv_header(FILE *o, bool with_app)
{
    fprintf(o, "t_s,k,b_true_s_x_nT,b_true_s_y_nT,b_true_s_z_nT,b_meas_x_nT,b_meas_y_nT,"
               "b_meas_z_nT,mag_fresh,m_mean_x_Am2,m_mean_y_Am2,m_mean_z_Am2,"
               "w_bi_b_x_rad_s,w_bi_b_y_rad_s,w_bi_b_z_rad_s,q_bi_0,q_bi_1,q_bi_2,q_bi_3,"
               "alt_m,mode,rejected,missed%s\n",
            with_app ? ",know_flag,know_unc_urad,know_err_deg,tilt_deg,w_deg_s,b_exp_nT,h_J" : "");
}

static void csv_row(FILE *o, const sil_t *s, uint32_t k, uint64_t cycle_us)
{
    const uint64_t t_k = (uint64_t)k * cycle_us;
    double m_b[3];
    sim_mtq_dipole_mean_Am2(&s->mtq, t_k, t_k + cycle_us, m_b);
    const drv_mag_sample_t *ms = &s->core.mag.sample;
    fprintf(o, "%.6f,%" PRIu32 ",%.3f,%.3f,%.3f,%" PRId32 ",%" PRId32 ",%" PRId32 ",%d,"
               "%.6e,%.6e,%.6e,%.9e,%.9e,%.9e,%.12f,%.12f,%.12f,%.12f,%.1f,%u,%" PRIu32
               ",%" PRIu32,
            (double)t_k * 1e-6, k, s->mag.last_true_s_nT[0], s->mag.last_true_s_nT[1],
            s->mag.last_true_s_nT[2], ms->b_s_nT[0], ms->b_s_nT[1], ms->b_s_nT[2],
            s->core.mag.fresh ? 1 : 0, m_b[0], m_b[1], m_b[2], s->w_bi_b[0], s->w_bi_b[1],
            s->w_bi_b[2], s->truth.q_bi[0], s->truth.q_bi[1], s->truth.q_bi[2],
            s->truth.q_bi[3], s->truth.alt_m, (unsigned)s->core.mode, fsw_core_rejected(&s->core),
            fsw_core_missed(&s->core));
    if (s->use_app) {
        const adcs_app_tlm_t *m = sil_adcs_tlm(&s->app);
        fprintf(o, ",%d,%u,%.5f,%.4f,%.5f,%d,%.6e\n", (int)m->know, m->unc_urad,
                s->app.know_err_now_deg, s->app.tilt_deg, s->app.w_deg_s, (int)m->b_exp_nT,
                s->app.h_prev_J);
    } else {
        fputc('\n', o);
    }
}

static void usage(void)
{
    fprintf(stderr, "usage: adcs-sil SCENARIO [--seed N] [--orbits X | --duration-s S] "
                    "[--out DIR] [--dipole AM2] [--fault NAME] [--law bdot|bdot-float] "
                    "[--gain X] [--quiet]\n"
                    "       ADCS app: --law adcs|adcs-float [--kpoint K] [--mtq-max AM2] "
                    "[--duty-ms MS] [--w-po X Y Z] [--tumble DEG_S] [--fault NAME --fault-at S "
                    "[--fault-end S]]; faults also mag-coils-on\n");
}

int main(int argc, char **argv)
{
    static sil_t s; /* large: static storage */
    const char *scn = 0, *out_dir = "sil-out";
    double orbits = -1.0, duration_s = -1.0, dipole = 0.1;
    bool have_seed = false, quiet = false;
    const char *fault = 0, *law = 0;
    double gain = 1.0, fault_at_s = -1.0, fault_end_s = -1.0, kpoint = 0.0, mtq_max = 0.2;
    uint32_t duty_ms = 0u;
    double w_po[3] = {0, 0, 0}, tumble_deg_s = -1.0;
    bool have_w_po = false, ideal_boards = false;
    uint64_t seed = 0u;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--seed") == 0 && a + 1 < argc) {
            seed = strtoull(argv[++a], 0, 0);
            have_seed = true;
        } else if (strcmp(argv[a], "--orbits") == 0 && a + 1 < argc) {
            orbits = atof(argv[++a]);
        } else if (strcmp(argv[a], "--duration-s") == 0 && a + 1 < argc) {
            duration_s = atof(argv[++a]);
        } else if (strcmp(argv[a], "--out") == 0 && a + 1 < argc) {
            out_dir = argv[++a];
        } else if (strcmp(argv[a], "--dipole") == 0 && a + 1 < argc) {
            dipole = atof(argv[++a]);
        } else if (strcmp(argv[a], "--fault") == 0 && a + 1 < argc) {
            fault = argv[++a];
        } else if (strcmp(argv[a], "--law") == 0 && a + 1 < argc) {
            law = argv[++a];
        } else if (strcmp(argv[a], "--gain") == 0 && a + 1 < argc) {
            gain = atof(argv[++a]);
        } else if (strcmp(argv[a], "--fault-at") == 0 && a + 1 < argc) {
            fault_at_s = atof(argv[++a]);
        } else if (strcmp(argv[a], "--fault-end") == 0 && a + 1 < argc) {
            fault_end_s = atof(argv[++a]);
        } else if (strcmp(argv[a], "--kpoint") == 0 && a + 1 < argc) {
            kpoint = atof(argv[++a]);
        } else if (strcmp(argv[a], "--mtq-max") == 0 && a + 1 < argc) {
            mtq_max = atof(argv[++a]);
        } else if (strcmp(argv[a], "--duty-ms") == 0 && a + 1 < argc) {
            duty_ms = (uint32_t)atoi(argv[++a]);
        } else if (strcmp(argv[a], "--w-po") == 0 && a + 3 < argc) {
            for (int i = 0; i < 3; i++) {
                w_po[i] = atof(argv[++a]);
            }
            have_w_po = true;
        } else if (strcmp(argv[a], "--ideal-boards") == 0) {
            ideal_boards = true;
        } else if (strcmp(argv[a], "--tumble") == 0 && a + 1 < argc) {
            tumble_deg_s = atof(argv[++a]);
        } else if (strcmp(argv[a], "--quiet") == 0) {
            quiet = true;
        } else if (argv[a][0] != '-' && scn == 0) {
            scn = argv[a];
        } else {
            usage();
            return 2;
        }
    }
    if (scn == 0 || !(dipole >= 0.0 && dipole <= 16.0)) {
        usage();
        return 2;
    }
    sim_scenario_t sc;
    char err[256];
    if (sim_scenario_load(&sc, scn, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: %s: %s\n", scn, err);
        return 1;
    }
    if (have_seed) {
        sc.seed = seed;
    }
    if (have_w_po) {
        /* initial W_po [rad/s, principal frame] instead of the scenario's */
        memcpy(sc.w_po0_p_rad_s, w_po, sizeof(w_po));
    }
    if (tumble_deg_s > 0.0) {
        /* random tumble from the seed: attitude uniform on SO(3) (normalised 4-D Gaussian),
         * rate direction uniform, magnitude uniform in [0, tumble] deg/s */
        sim_rng_t r;
        sim_rng_seed(&r, sc.seed, 0x7475u);
        double q[4], nq = 0.0, w[3], nw = 0.0;
        for (int i = 0; i < 4; i++) {
            q[i] = sim_rng_normal(&r);
            nq += q[i] * q[i];
        }
        for (int i = 0; i < 3; i++) {
            w[i] = sim_rng_normal(&r);
            nw += w[i] * w[i];
        }
        const double mag = sim_rng_uniform(&r) * tumble_deg_s * M_PI / 180.0;
        for (int i = 0; i < 4; i++) {
            sc.q_po0[i] = q[i] / sqrt(nq);
        }
        for (int i = 0; i < 3; i++) {
            sc.w_po0_p_rad_s[i] = w[i] / sqrt(nw) * mag;
        }
    }
    if (sim_plant_init(&s.plant, &sc) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: plant init failed\n");
        return 1;
    }
    /* The environment models the scenario switches on (sim/run.h); the plant refuses to run
     * a switched-on term with nothing behind it. */
    static env_plant_ctx_t env;
    if (sim_scenario_needs_env(&sc) && (sim_run_env_from_scenario(&env, &sc) != ADCS_OK ||
                                        env_plant_install(&s.plant, &env) != ADCS_OK)) {
        fprintf(stderr, "adcs-sil: environment models failed\n");
        return 1;
    }
    const uint64_t cycle_us = (uint64_t)sc.control_period_us;
    if (cycle_us != 100000u) {
        fprintf(stderr, "adcs-sil: control_period_s must be the ICD's 0.1 s\n");
        return 1;
    }
    double dur = (double)sc.duration_us * 1e-6;
    if (duration_s > 0.0) {
        dur = duration_s;
    } else if (orbits > 0.0) {
        const double a = sc.kepler.a_m > 0.0 ? sc.kepler.a_m : 6878137.0;
        dur = orbits * 2.0 * M_PI * sqrt(a * a * a / 3.986004418e14);
    }
    const uint32_t n_cycles = (uint32_t)floor(dur * 1e6 / (double)cycle_us);

    if (mkdir(out_dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "adcs-sil: cannot create %s\n", out_dir);
        return 1;
    }
    char path[512];
    snprintf(path, sizeof(path), "%s/bus.log", out_dir);
    FILE *log = fopen(path, "w");
    snprintf(path, sizeof(path), "%s/plant.csv", out_dir);
    FILE *csv = fopen(path, "w");
    if (log == 0 || csv == 0) {
        fprintf(stderr, "adcs-sil: cannot write into %s\n", out_dir);
        return 1;
    }
    hil_bus_init(&s.bus, log, "vcan0");
    s.node_harness = hil_bus_attach(&s.bus, 0, 0);
    s.node_obc = hil_bus_attach(&s.bus, rx_obc, &s);
    s.node_mag = hil_bus_attach(&s.bus, rx_mag, &s);
    s.node_mtq = hil_bus_attach(&s.bus, rx_mtq, &s);
    s.node_asb = hil_bus_attach(&s.bus, rx_asb, &s);
    s.dipole_uAm2 = (int32_t)lround(dipole * 1e6);

    sim_mag_params_t mp;
    sim_mtq_params_t qp;
    sim_asb_params_t ap;
    sim_mag_params_default(&mp);
    sim_mtq_params_default(&qp);
    sim_asb_params_default(&ap);
    if (!(mtq_max > 0.0 && mtq_max <= 16.0) || duty_ms > 80u) {
        usage();
        return 2;
    }
    if (ideal_boards) {
        /* every sensor and actuator error off but the ICD's quantisation (2 nT, 2e-5 rad/s,
         * 2^-15 quaternion LSB, 8-bit PWM): the law's own behaviour, for the H check */
        for (int i = 0; i < 3; i++) {
            mp.scale[i] = 0.0;
            mp.bias_nT[i] = 0.0;
            mp.drift_nT_per_degC[i] = 0.0;
            ap.bias_rad_s[i] = 0.0;
            qp.residual_Am2[i] = 0.0;
        }
        mp.noise_density_nT = 0.0;
        mp.gm_sigma_nT = 0.0;
        ap.st_sigma_rad = 0.0;
        ap.st_outage_prob = 0.0;
        ap.arw_rad_sqrt_s = 0.0;
        ap.bias_sigma_rad_s = 0.0;
    }
    for (int i = 0; i < 3; i++) {
        qp.na_m2[i] *= mtq_max / 0.2; /* a larger torquer: more turns x area, same drive */
    }
    qp.m_max_Am2 = mtq_max;
    s.mag_coil_active_nominal_mA = mp.coil_active_mA;
    if (fault != 0 && fault_at_s >= 0.0) {
        s.fault_late = fault;
        s.fault_at_us = (uint64_t)llround(fault_at_s * 1e6);
        s.fault_end_us = fault_end_s > fault_at_s ? (uint64_t)llround(fault_end_s * 1e6) : UINT64_MAX;
    } else if (fault != 0 && strcmp(fault, "mag-coils-on") == 0) {
        s.fault_late = fault;
        s.fault_at_us = 0u;
        s.fault_end_us = UINT64_MAX;
    } else if (fault != 0) {
        if (strcmp(fault, "mag-silent") == 0) {
            mp.fail_silent = true;
        } else if (strcmp(fault, "mag-invalid") == 0) {
            mp.fail_invalid = true;
        } else if (strcmp(fault, "mag-stuck") == 0) {
            mp.fail_stuck = true;
        } else if (strcmp(fault, "asb-silent") == 0) {
            ap.fail_silent = true;
        } else if (strcmp(fault, "coil-dead-x") == 0) {
            qp.coil_dead[0] = true;
        } else {
            fprintf(stderr, "adcs-sil: unknown fault %s\n", fault);
            return 2;
        }
    }
    if (sim_mag_init(&s.mag, &mp, sc.seed, mag_truth, &s, (sim_tx_t){tx_mag, &s}) != ADCS_OK ||
        sim_mtq_init(&s.mtq, &qp, (sim_tx_t){tx_mtq, &s}) != ADCS_OK ||
        sim_asb_init(&s.asb, &ap, sc.seed, asb_truth, &s, (sim_tx_t){tx_asb, &s}) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: board init failed\n");
        return 1;
    }
    fsw_core_config_t cc;
    fsw_core_config_default(&cc);
    cc.initial_mode = (uint8_t)FSW_MODE_SCRIPTED;
    cc.need_gyro = true;
    cc.law = scripted_law;
    cc.law_ctx = &s;
    if (law != 0 && (strcmp(law, "adcs") == 0 || strcmp(law, "adcs-float") == 0)) {
        const sil_adcs_opts_t ao = {.fixed = strcmp(law, "adcs") == 0, .gain = gain,
                                    .k_point = kpoint, .m_max_Am2 = fmin(mtq_max, 0.192 * mtq_max / 0.2),
                                    .duty_ms = duty_ms};
        if (sil_adcs_setup(&s.app, &sc, &ao, &cc, quiet ? fopen("/dev/null", "w") : stderr) != 0) {
            return 1;
        }
        s.use_app = true;
    } else if (law != 0) {
        /* B-dot of fsw/ctrl with k = gain x 2 n (1 + sin xi_m) J_min; xi_m taken as the orbit
         * inclination folded into [0, 90] deg (see hil/ctrlloop/ctrlloop.c). */
        const double *in = sc.inertia_p_kgm2;
        const double jmin = fmin(in[0], fmin(in[1], in[2]));
        const double a_m = sc.kepler.a_m > 0.0 ? sc.kepler.a_m : 6878137.0;
        const double n = sqrt(3.986004418e14 / (a_m * a_m * a_m));
        double xi = sc.kepler.i_rad;
        xi = xi > M_PI / 2.0 ? M_PI - xi : xi;
        float k_ag;
        if (!(gain > 0.0 && gain <= 100.0) ||
            bdot_float_gain_ag((float)n, (float)xi, (float)jmin, &k_ag) != ADCS_OK) {
            fprintf(stderr, "adcs-sil: bad --gain or scenario for the B-dot gain\n");
            return 2;
        }
        const double k = gain * (double)k_ag;
        const float lim = 0.2f; /* the torquer board's default limit per axis [A m^2] */
        const bdot_float_params_t fp = {
            .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = (float)k, .tau_s = 0.0f,
            .m_max_Am2 = {lim, lim, lim}, .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f,
            .dt_max_us = 3u * (uint32_t)cycle_us,
        };
        const int32_t lim_q = (int32_t)lround(0.2 * 16777216.0);
        const bdot_fixed_params_t xp = {
            .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = (uint32_t)llround(k * 1e9),
            .tau_us = 0u, .m_max_Am2 = {lim_q, lim_q, lim_q}, .b_min_nT = 1000,
            .deadband_nT_s = 0, .dt_max_us = 3u * (uint32_t)cycle_us,
        };
        adcs_status_t lst;
        if (strcmp(law, "bdot") == 0) {
            lst = ctrl_law_fixed_init(&s.law_fixed, &xp);
            cc.law = ctrl_law_fixed;
            cc.law_ctx = &s.law_fixed;
        } else if (strcmp(law, "bdot-float") == 0) {
            lst = ctrl_law_float_init(&s.law_float, &fp);
            cc.law = ctrl_law_float;
            cc.law_ctx = &s.law_float;
        } else {
            fprintf(stderr, "adcs-sil: unknown law %s\n", law);
            return 2;
        }
        if (lst != ADCS_OK) {
            fprintf(stderr, "adcs-sil: law parameters rejected\n");
            return 1;
        }
        cc.initial_mode = (uint8_t)FSW_MODE_DETUMBLE;
        if (!quiet) {
            fprintf(stderr, "adcs-sil: law %s, k = %.4g N m s (%.2f x A-G)\n", law, k, gain);
        }
    }
    if (fsw_core_init(&s.core, &cc) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: flight core init failed\n");
        return 1;
    }
    csv_header(csv, s.use_app);
    const uint64_t out_every = sc.output_period_us > 0 ? (uint64_t)sc.output_period_us / cycle_us : 1u;
    for (uint32_t k = 0u; k < n_cycles; k++) {
        if (run_cycle(&s, k, cycle_us) != 0) {
            fprintf(stderr, "adcs-sil: plant failed at cycle %" PRIu32 "\n", k);
            return 1;
        }
        if (out_every == 0u || k % out_every == 0u) {
            csv_row(csv, &s, k, cycle_us);
        }
        if (!quiet && k % 36000u == 0u) {
            fprintf(stderr, "adcs-sil: t = %.0f s\n", (double)k * (double)cycle_us * 1e-6);
        }
    }
    /* Drain what is still on the bus (frames of the last cycle). */
    while (hil_bus_deliver_one(&s.bus)) {
    }
    fclose(log);
    fclose(csv);
    const fsw_core_t *c = &s.core;
    printf("cycles %" PRIu32 "\n", n_cycles);
    printf("frames %" PRIu64 "\n", s.bus.delivered);
    printf("bus_load %.4f\n", (double)s.bus.busy_us / ((double)n_cycles * (double)cycle_us));
    printf("lockstep_misses %" PRIu64 "\n", s.misses);
    printf("core_errors %" PRIu64 "\n", s.core_errors);
    printf("fsw_rejected %" PRIu32 "\n", fsw_core_rejected(c));
    printf("fsw_missed %" PRIu32 "\n", fsw_core_missed(c));
    printf("fsw_stale %" PRIu32 "\n", fsw_core_stale(c));
    static const char *const reason[DRV_REJ_N] = {"id", "dlc", "range", "stale", "counter", "flag"};
    const struct {
        const char *name;
        const drv_counters_t *cnt;
    } drv[] = {{"mag", &c->mag.board.cnt}, {"mtq", &c->mtq.board.cnt}, {"asb", &c->asb.board.cnt},
               {"mode_cmd", &c->mode_cmd.cnt}, {"other", &c->other}};
    for (size_t d = 0; d < sizeof(drv) / sizeof(drv[0]); d++) {
        for (int r = 0; r < DRV_REJ_N; r++) {
            if (drv[d].cnt->rejected[r] != 0u) {
                printf("rejected_%s_%s %" PRIu32 "\n", drv[d].name, reason[r], drv[d].cnt->rejected[r]);
            }
        }
        if (drv[d].cnt->missed != 0u) {
            printf("missed_%s %" PRIu32 "\n", drv[d].name, drv[d].cnt->missed);
        }
    }
    printf("mag_accepted %" PRIu32 "\n", c->mag.board.cnt.accepted);
    printf("mag_flagged %" PRIu32 "\n", c->mag.board.cnt.flagged);
    printf("asb_accepted %" PRIu32 "\n", c->asb.board.cnt.accepted);
    printf("mtq_accepted %" PRIu32 "\n", c->mtq.board.cnt.accepted);
    printf("mtq_commands %" PRIu32 "\n", s.mtq.commands);
    if (s.use_app) {
        printf("tlm_frames %" PRIu64 "\n", s.tlm_frames);
        printf("fsw_transitions %" PRIu32 "\n", c->transitions);
        printf("fsw_mode_end %u\n", (unsigned)c->mode);
        sil_adcs_print(&s.app, stdout);
    } else if (law != 0) {
        const ctrl_law_counters_t *lc = (strcmp(law, "bdot") == 0) ? &s.law_fixed.cnt : &s.law_float.cnt;
        printf("law_commanded %" PRIu32 "\n", lc->commanded);
        printf("law_no_sample %" PRIu32 "\n", lc->no_sample);
        printf("law_flagged %" PRIu32 "\n", lc->flagged);
        printf("law_no_derivative %" PRIu32 "\n", lc->no_derivative);
        printf("law_weak_field %" PRIu32 "\n", lc->weak_field);
        printf("law_stuck %" PRIu32 "\n", lc->stuck);
        const double *w = s.w_bi_b;
        printf("w_end_deg_s %.4f\n", sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * 180.0 / M_PI);
    }
    printf("board_rejected %" PRIu32 "\n",
           s.mag.base.rx_rejected_total + s.mtq.base.rx_rejected_total + s.asb.base.rx_rejected_total);
    printf("emergencies %" PRIu32 "\n",
           s.mag.base.emergencies + s.mtq.base.emergencies + s.asb.base.emergencies);
    return (s.misses == 0u && s.core_errors == 0u) ? 0 : 1;
}
