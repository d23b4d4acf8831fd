/*
 * The session loop of adcs-sil and adcs-plant (hil/session.h).
 */
#include <errno.h>
#include <inttypes.h>
#include <string.h>
#include <sys/stat.h>

#include "hil/plant_log.h"
#include "hil/session.h"
#include "hil/stop.h"

FILE *hil_out_open(hil_out_t *o, const char *dir, const char *name)
{
    snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", o->path);
    o->f = fopen(tmp, "w");
    return o->f;
}

int hil_out_close(hil_out_t *o, bool keep)
{
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.part", o->path);
    const bool ok = fclose(o->f) == 0;
    o->f = 0;
    if (!keep) {
        (void)remove(tmp);
        return ok ? 0 : -1;
    }
    return ok && rename(tmp, o->path) == 0 ? 0 : -1;
}

int hil_session_setup(hil_session_t *s, int argc, char **argv, const char *prog, bool hil)
{
    s->prog = prog;
    int rc = hil_runopts_parse(&s->o, argc, argv, prog, hil);
    if (rc != 0) {
        return rc;
    }
    char err[300];
    rc = hil_runopts_config(&s->o, &s->hc, &s->p, &s->binding, err, sizeof(err));
    if (rc != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        return rc;
    }
    if (s->o.print_params) {
        (void)hil_params_print(&s->p, stdout);
        return 0;
    }
    if (mkdir(s->o.out_dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: cannot create %s\n", prog, s->o.out_dir);
        return 1;
    }
    s->hc.bus_log = hil_out_open(&s->log, s->o.out_dir, "bus.log");
    s->hc.csv = hil_out_open(&s->csv, s->o.out_dir, "plant.csv");
    if (s->hc.bus_log == 0 || s->hc.csv == 0) {
        fprintf(stderr, "%s: cannot write into %s\n", prog, s->o.out_dir);
        return 1;
    }
    return -1;
}

int hil_session_run(hil_session_t *s, hil_harness_t *h, const hil_session_hooks_t *hooks,
                    uint32_t *k_end)
{
    if (h->cfg.csv != 0) {
        hil_plant_log_header(h->cfg.csv);
    }
    char err[300];
    int rc = 0;
    if (hil_harness_start(h, err, sizeof(err)) != ADCS_OK) {
        fprintf(stderr, "%s: start-up: %s\n", s->prog, err);
        rc = 1;
    }
    uint32_t k = 1u;
    volatile const sig_atomic_t *stop = hil_stop_flag();
    for (; rc == 0 && k < h->cfg.n_cycles && *stop == 0; k++) {
        if (hooks->before != 0) {
            hooks->before(hooks->ctx, h, k);
        }
        if (hil_harness_cycle(h, k) != ADCS_OK) {
            fprintf(stderr, "%s: plant failed at cycle %" PRIu32 "\n", s->prog, k);
            rc = 1;
            break;
        }
        if (hooks->after != 0 && !hooks->after(hooks->ctx, h, k)) {
            rc = 1;
            k++;
            break;
        }
    }
    *k_end = k;
    return rc;
}
