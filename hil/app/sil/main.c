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
 * Exit status 0 when no cycle missed its command and the node stepped without error.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "adcs/fsw_node.h"
#include "hil/harness.h"
#include "hil/link.h"
#include "hil/params.h"
#include "hil/runopts.h"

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
    char path[512];
    snprintf(path, sizeof(path), "%s/bus.log", o.out_dir);
    hc.bus_log = fopen(path, "w");
    snprintf(path, sizeof(path), "%s/plant.csv", o.out_dir);
    hc.csv = fopen(path, "w");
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
    hil_harness_write_header(&h);
    if (hil_harness_start(&h, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: start-up: %s\n", err);
        return 1;
    }
    for (uint32_t k = 1u; k < hc.n_cycles; k++) {
        if (hil_harness_cycle(&h, k) != ADCS_OK) {
            fprintf(stderr, "adcs-sil: plant failed at cycle %" PRIu32 "\n", k);
            return 1;
        }
        if (!o.quiet && k % 36000u == 0u) {
            fprintf(stderr, "adcs-sil: t = %.0f s\n", (double)k * (double)hc.sc.control_period_us * 1e-6);
        }
    }
    hil_harness_finish(&h);
    if (fclose(hc.bus_log) != 0 || fclose(hc.csv) != 0) {
        fprintf(stderr, "adcs-sil: cannot write into %s\n", o.out_dir);
        return 1;
    }
    hil_harness_print(&h, stdout);
    fsw_node_report(&node, report_line, stdout);
    return (h.cnt.misses == 0u && node.cnt.step_errors == 0u) ? 0 : 1;
}
