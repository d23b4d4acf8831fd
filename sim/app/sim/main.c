/*
 * adcs-sim SCENARIO: runs the plant open loop with the environment the scenario switches on (no
 * controller: the coils hold the scenario's coil_dipole_b_Am2, the wheels hold their momentum,
 * no jet fires) and writes CSV telemetry, one row per
 * output period, to the scenario's output path (relative paths are taken from the current
 * directory). The header row names every column with its unit in brackets.
 * The plant is called once per control period (control_period_s), independent of its step.
 * Exit status: 0 on success, 1 on a scenario or usage error (message names the key or the
 * option), 2 on a run or write error, 128 + N when stopped by signal N (SIGINT, SIGTERM, SIGHUP).
 * The CSV is written under OUTPUT.part and renamed to OUTPUT when complete; on an error or a
 * signal the partial file is removed, so OUTPUT is either a whole run or absent. The scenario
 * passes sim_run_check (its first control period) before the file is opened.
 *
 * adcs-sim --per-stage SCENARIO evaluates every environment model at every RK4 stage instead of
 * the plant's multi-rate default (sim_plant_set_torque_per_step): the reference the default is
 * measured against (tools/bench/45-plant.sh).
 */
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim/cli.h"
#include "sim/plant.h"
#include "sim/run.h"

static volatile sig_atomic_t g_signal;

static void on_signal(int sig)
{
    g_signal = sig;
}

static void header(FILE *f)
{
    fprintf(f, "t[s],r_i_x[m],r_i_y[m],r_i_z[m],v_i_x[m/s],v_i_y[m/s],v_i_z[m/s],"
               "lat[deg],lon[deg],alt[m],"
               "q_po_0[-],q_po_1[-],q_po_2[-],q_po_3[-],"
               "q_pi_0[-],q_pi_1[-],q_pi_2[-],q_pi_3[-],"
               "w_po_p_x[rad/s],w_po_p_y[rad/s],w_po_p_z[rad/s],"
               "w_pi_p_x[rad/s],w_pi_p_y[rad/s],w_pi_p_z[rad/s],"
               "h_w_b_x[Nms],h_w_b_y[Nms],h_w_b_z[Nms],"
               "B_b_x[T],B_b_y[T],B_b_z[T]");
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        const char *n = sim_torque_name((sim_torque_src_t)s);
        fprintf(f, ",N_%s_p_x[Nm],N_%s_p_y[Nm],N_%s_p_z[Nm]", n, n, n);
    }
    fprintf(f, ",E_kin[J],E_gg[J],E_gyro[J],E_total[J]\n");
}

static void row(FILE *f, const sim_truth_t *t)
{
    const double r2d = 180.0 / M_PI;
    fprintf(f, "%.6f", (double)t->t_us * 1e-6);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.6f", t->r_i_m[k]);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.9f", t->v_i_m_s[k]);
    fprintf(f, ",%.8f,%.8f,%.3f", t->lat_rad * r2d, t->lon_rad * r2d, t->alt_m);
    for (int k = 0; k < 4; k++) fprintf(f, ",%.15f", t->q_po[k]);
    for (int k = 0; k < 4; k++) fprintf(f, ",%.15f", t->q_pi[k]);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.15e", t->w_po_p_rad_s[k]);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.15e", t->w_pi_p_rad_s[k]);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.9e", t->h_w_b_Nms[k]);
    for (int k = 0; k < 3; k++) fprintf(f, ",%.9e", t->b_b_T[k]);
    for (int s = 0; s < SIM_TQ_COUNT; s++) {
        for (int k = 0; k < 3; k++) fprintf(f, ",%.9e", t->n_p_Nm[s][k]);
    }
    fprintf(f, ",%.15e,%.15e,%.15e,%.15e\n", t->e_kin_J, t->e_gg_J, t->e_gyro_J,
            t->e_kin_J + t->e_gg_J + t->e_gyro_J);
}

static const char usage_text[] = "usage: adcs-sim [--per-stage] SCENARIO\n";
static const char help_text[] =
    "Runs the plant open loop (no controller: the coils hold the scenario's coil_dipole_b_Am2)\n"
    "and writes CSV telemetry, one row per output period, to the scenario's output path.\n"
    "  SCENARIO     the scenario file (keys: sim/scenarios/README.md)\n"
    "  --per-stage  every environment model at every RK4 stage (the reference of the\n"
    "               multi-rate default)\n"
    "  --help       this text\n"
    "Exit status: 0 done, 1 scenario or usage error, 2 run or write error, 128+N on signal N.\n";

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        return fputs(usage_text, stdout) < 0 || fputs(help_text, stdout) < 0 || fflush(stdout) != 0;
    }
    bool per_stage = false;
    const char *path = NULL;
    char err[256];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--per-stage") == 0) {
            per_stage = true;
        } else if (argv[i][0] != '-' && path == NULL) {
            path = argv[i];
        } else {
            (void)sim_cli_unknown(argv[i], err, sizeof err);
            fprintf(stderr, "adcs-sim: %s\n%s", err, usage_text);
            return 1;
        }
    }
    if (path == NULL) {
        fputs(usage_text, stderr);
        return 1;
    }
    static sim_scenario_t sc;
    if (sim_scenario_load(&sc, path, err, sizeof err) != ADCS_OK) {
        fprintf(stderr, "adcs-sim: %s: %s\n", path, err);
        return 1;
    }
    if (sim_run_check(&sc, err, sizeof err) != ADCS_OK) {
        fprintf(stderr, "adcs-sim: %s: %s\n", path, err);
        return 1;
    }
    static sim_run_t run;
    adcs_status_t st = sim_run_init(&run, &sc);
    if (st != ADCS_OK) {
        fprintf(stderr, "adcs-sim: plant init failed (%d)\n", (int)st);
        return 2;
    }
    sim_plant_t *plant = &run.plant;
    if (per_stage) {
        for (int s = 0; s < SIM_TQ_COUNT; s++) {
            (void)sim_plant_set_torque_per_step(plant, (sim_torque_src_t)s, false);
        }
        (void)sim_plant_set_drag_per_step(plant, false);
    }
    char part[SIM_SCENARIO_PATH_MAX + 8];
    (void)snprintf(part, sizeof part, "%s.part", sc.output_path);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    (void)sigemptyset(&sa.sa_mask);
    const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
    for (int k = 0; k < 3; k++) {
        if (sigaction(sigs[k], &sa, NULL) != 0) {
            fprintf(stderr, "adcs-sim: cannot install a signal handler\n");
            return 2;
        }
    }
    FILE *f = fopen(part, "w");
    if (f == NULL) {
        fprintf(stderr, "adcs-sim: output: cannot open %s\n", part);
        return 2;
    }
    header(f);
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    sim_truth_t tr;
    int64_t next_out = 0;
    int64_t t = 0;
    int rc = 0;
    /* Bounded: duration / control period iterations (sim/scenario.h limits). */
    while (g_signal == 0) {
        if (t >= next_out) {
            st = sim_plant_truth(plant, &tr);
            if (st != ADCS_OK) {
                fprintf(stderr, "adcs-sim: truth failed at t = %" PRId64 " us (%d)\n", t, (int)st);
                rc = 2;
                break;
            }
            row(f, &tr);
            if (ferror(f)) {
                fprintf(stderr, "adcs-sim: output: write error on %s\n", part);
                rc = 2;
                break;
            }
            next_out += sc.output_period_us;
        }
        if (t >= sc.duration_us) {
            break;
        }
        int64_t tn = t + sc.control_period_us;
        if (tn > next_out) {
            tn = next_out;
        }
        if (tn > sc.duration_us) {
            tn = sc.duration_us;
        }
        st = sim_plant_step_to(plant, tn);
        if (st != ADCS_OK) {
            fprintf(stderr, "adcs-sim: step failed at t = %" PRId64 " us (%d)\n", t, (int)st);
            rc = 2;
            break;
        }
        t = tn;
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    if (fclose(f) != 0 && rc == 0) {
        fprintf(stderr, "adcs-sim: output: write error on %s\n", part);
        rc = 2;
    }
    if (g_signal != 0 && rc == 0) {
        fprintf(stderr, "adcs-sim: stopped by signal %d at t = %.6f s; %s removed\n",
                (int)g_signal, (double)t * 1e-6, part);
        rc = 128 + (int)g_signal;
    }
    if (rc != 0) {
        (void)remove(part);
        return rc;
    }
    if (rename(part, sc.output_path) != 0) {
        fprintf(stderr, "adcs-sim: output: cannot rename %s to %s\n", part, sc.output_path);
        (void)remove(part);
        return 2;
    }
    double wall = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    fprintf(stderr, "adcs-sim: %.1f s simulated in %.3f s wall (%.0f x real time), %" PRIu64
                    " steps of %.3f s -> %s\n",
            (double)t * 1e-6, wall, wall > 0 ? (double)t * 1e-6 / wall : 0.0, plant->steps,
            (double)sc.step_us * 1e-6, sc.output_path);
    return rc;
}
