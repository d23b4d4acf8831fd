/*
 * adcs-sil: software in the loop. The harness (hil/harness.h: plant, emulated boards, bus
 * model, ground node) on its lock-step clock (hil/lockstep.h) with the flight node
 * (adcs/fsw_node.h) in this process, linked in-process: the same engine, parameters, command
 * line and session loop (hil/session.h) as the HIL plant node adcs-plant, so that a HIL
 * session of a scenario reproduces this run's bus log and plant trajectory byte for byte.
 *
 * Usage: see hil/runopts.h (adcs-sil --help). Faults: the grammar of hil/README.md (e.g.
 * mag-silent@300-900); "--fault NAME --fault-at S --fault-end S" is the same as NAME@S-E.
 * Writes DIR/bus.log (candump -L, simulated time), DIR/plant.csv (hil/harness.h) and a
 * summary ("name value" lines: the harness's, then the flight node's counters) on stdout.
 * Both files are written under temporary names and renamed when the run is complete; SIGINT,
 * SIGTERM or SIGHUP end the run at the next cycle and leave no output (exit status 130).
 * Exit status 0 when no cycle missed its command and the node stepped without error.
 */
#include <inttypes.h>
#include <stdio.h>

#include "adcs/fsw_node.h"
#include "hil/harness.h"
#include "hil/link.h"
#include "hil/lockstep.h"
#include "hil/score.h"
#include "hil/session.h"
#include "hil/stop.h"

static void report_line(void *ctx, const char *name, int64_t v)
{
    fprintf((FILE *)ctx, "%s %" PRId64 "\n", name, v);
}

/* Progress every hour of simulated time (36,000 cycles of 0.1 s). */
static bool progress(void *ctx, const hil_harness_t *h, uint32_t k)
{
    const hil_session_t *s = ctx;
    if (!s->o.quiet && k % 36000u == 0u) {
        fprintf(stderr, "adcs-sil: t = %.0f s\n", (double)k * (double)h->cfg.sc.control_period_us * 1e-6);
    }
    return true;
}

int main(int argc, char **argv)
{
    static hil_session_t s; /* large: static storage */
    static hil_harness_t h;
    static hil_lockstep_t ls;
    static fsw_node_t node;
    int rc = hil_session_setup(&s, argc, argv, "adcs-sil", false);
    if (rc >= 0) {
        return rc;
    }
    char err[300];
    const fsw_node_config_t nc = {FSW_NODE_LOCKSTEP, s.binding, 0, 0u, 0, 0};
    if (fsw_node_init(&node, &nc) != ADCS_OK) {
        fprintf(stderr, "adcs-sil: flight node init failed\n");
        return 1;
    }
    if (hil_harness_init(&h, &s.hc, hil_lockstep_clock(&ls, hil_link_node(&node)), err, sizeof(err)) !=
        ADCS_OK) {
        fprintf(stderr, "adcs-sil: %s\n", err);
        return 1;
    }
    if (!s.o.quiet) {
        fprintf(stderr, "adcs-sil: law %s (%s), B-dot k = %.4g N m s, pointing k = %.3g, %u cycles\n",
                s.o.law, s.binding->name, s.p.bdot_k_Nms, s.p.point_k, (unsigned)s.hc.n_cycles);
    }
    hil_stop_on_signals();
    const hil_session_hooks_t hooks = {0, progress, &s};
    uint32_t k_end = 0u;
    rc = hil_session_run(&s, &h, &hooks, &k_end);
    if (rc == 0) {
        hil_harness_finish(&h);
    }
    /* a whole run's files under their names; an interrupted or failed run leaves none */
    const bool stopped = *hil_stop_flag() != 0;
    const bool keep = rc == 0 && !stopped;
    if (hil_out_close(&s.log, keep) != 0 || hil_out_close(&s.csv, keep) != 0) {
        fprintf(stderr, "adcs-sil: cannot write into %s\n", s.o.out_dir);
        return 1;
    }
    if (stopped) {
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
