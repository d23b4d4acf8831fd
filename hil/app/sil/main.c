/*
 * adcs-sil: software in the loop. The lock-step harness (hil/harness.h: plant, emulated
 * boards, bus model, ground node) with the flight node (adcs/fsw_node.h) in this process,
 * linked in-process: the same engine, parameters and command line (hil/runopts.h) as the HIL
 * plant node adcs-plant, so that a HIL session of a scenario reproduces this run's bus log and
 * plant trajectory byte for byte.
 *
 * Usage: see hil/runopts.h (adcs-sil --help). Faults: the grammar of hil/README.md (e.g.
 * mag-silent@300-900); "--fault NAME --fault-at S --fault-end S" is the same as NAME@S-E.
 * Writes DIR/bus.log (candump -L, simulated time), DIR/plant.csv (hil/harness.h) and a
 * summary ("name value" lines: the harness's, then the flight node's counters) on stdout.
 * Both files are written under temporary names and renamed when the run is complete; SIGINT,
 * SIGTERM or SIGHUP end the run at the next cycle and leave no output (exit status 130).
 * Exit status 0 when no cycle missed its command and the node stepped without error.
 */
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "adcs/fsw_node.h"
#include "hil/harness.h"
#include "hil/link.h"
#include "hil/params.h"
#include "hil/runopts.h"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* Output under a temporary name, renamed when complete (removed if the run did not finish). */
static FILE *open_part(const char *dir, const char *name, char *final, size_t cap)
{
    snprintf(final, cap, "%s/%s", dir, name);
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", final);
    return fopen(tmp, "w");
}

static int close_part(FILE *f, const char *final, bool keep)
{
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", final);
    const bool ok = fclose(f) == 0;
    if (!keep) {
        (void)remove(tmp);
        return ok ? 0 : -1;
    }
    return ok && rename(tmp, final) == 0 ? 0 : -1;
}

static void report_line(void *ctx, const char *name, int64_t v)
{
    fprintf((FILE *)ctx, "%s %" PRId64 "\n", name, v);
}

int main(int argc, char **argv)
{
    static hil_harness_config_t hc; /* large: static storage */
    static hil_harness_t h;
    static fsw_node_t node;
    hil_runopts_t o;
    int rc = hil_runopts_parse(&o, argc, argv, "adcs-sil", false);
    if (rc != 0) {
        return rc;
    }
    hil_params_t p;
    const fsw_node_binding_t *binding;
    char err[300];
    rc = hil_runopts_config(&o, &hc, &p, &binding, err, sizeof(err));
    if (rc != 0) {
        fprintf(stderr, "adcs-sil: %s\n", err);
        return rc;
    }
    if (o.print_params) {
        (void)hil_params_print(&p, stdout);
        return 0;
    }
    if (mkdir(o.out_dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "adcs-sil: cannot create %s\n", o.out_dir);
        return 1;
    }
    char log_path[512], csv_path[512];
    hc.bus_log = open_part(o.out_dir, "bus.log", log_path, sizeof log_path);
    hc.csv = open_part(o.out_dir, "plant.csv", csv_path, sizeof csv_path);
    if (hc.bus_log == 0 || hc.csv == 0) {
        fprintf(stderr, "adcs-sil: cannot write into %s\n", o.out_dir);
        return 1;
    }
    const fsw_node_config_t nc = {FSW_NODE_LOCKSTEP, binding, 0, 0u, 0, 0};
    if (fsw_node_init(&node, &nc) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: flight node init failed\n");
        return 1;
    }
    if (hil_harness_init(&h, &hc, hil_link_node(&node), err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: %s\n", err);
        return 1;
    }
    if (!o.quiet) {
        fprintf(stderr, "adcs-sil: law %s (%s), B-dot k = %.4g N m s, pointing k = %.3g, %u cycles\n",
                o.law, binding->name, p.bdot_k_Nms, p.point_k, (unsigned)hc.n_cycles);
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, 0);
    (void)sigaction(SIGTERM, &sa, 0);
    (void)sigaction(SIGHUP, &sa, 0);
    hil_harness_write_header(&h);
    rc = 0;
    if (hil_harness_start(&h, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: start-up: %s\n", err);
        rc = 1;
    }
    for (uint32_t k = 1u; rc == 0 && k < hc.n_cycles && !g_stop; k++) {
        if (hil_harness_cycle(&h, k) != ADCS_OK) {
            fprintf(stderr, "adcs-sil: plant failed at cycle %" PRIu32 "\n", k);
            rc = 1;
        }
        if (!o.quiet && k % 36000u == 0u) {
            fprintf(stderr, "adcs-sil: t = %.0f s\n", (double)k * (double)hc.sc.control_period_us * 1e-6);
        }
    }
    if (rc == 0) {
        hil_harness_finish(&h);
    }
    /* a whole run's files under their names; an interrupted or failed run leaves none */
    const bool keep = rc == 0 && !g_stop;
    if (close_part(hc.bus_log, log_path, keep) != 0 || close_part(hc.csv, csv_path, keep) != 0) {
        fprintf(stderr, "adcs-sil: cannot write into %s\n", o.out_dir);
        return 1;
    }
    if (g_stop) {
        fprintf(stderr, "adcs-sil: interrupted: no output kept\n");
        return 130;
    }
    if (rc != 0) {
        return rc;
    }
    hil_harness_print(&h, stdout);
    fsw_node_report(&node, report_line, stdout);
    return (h.cnt.misses == 0u && node.cnt.step_errors == 0u) ? 0 : 1;
}
