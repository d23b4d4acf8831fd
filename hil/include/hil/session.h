/*
 * The session loop that adcs-sil and adcs-plant share: the command line (hil/runopts.h) to a
 * harness configuration, the output files written under temporary names (".part") and
 * renamed when complete, and the run itself (plant.csv's header, the start-up, cycles 1 ..
 * n_cycles - 1), which ends at the next cycle when the stop flag (hil/stop.h) is set. What
 * differs between the two programs (the flight node in the process or across a bus, pacing,
 * progress, the node lost) is theirs: the clock they give the harness and the hooks they give
 * the loop.
 */
#ifndef HIL_SESSION_H
#define HIL_SESSION_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/fsw_node.h"
#include "hil/harness.h"
#include "hil/params.h"
#include "hil/runopts.h"

/* An output file: written as PATH.part, renamed to PATH when the run is complete. */
typedef struct {
    FILE *f;
    char path[512];
} hil_out_t;

/* Opens DIR/NAME.part for writing; the stream, or NULL. */
FILE *hil_out_open(hil_out_t *o, const char *dir, const char *name);

/* Closes o; keep: renamed to its name, else removed. 0, or -1 when writing or renaming
 * failed. */
int hil_out_close(hil_out_t *o, bool keep);

typedef struct {
    const char *prog;                   /* "adcs-sil", "adcs-plant": messages begin with it */
    hil_runopts_t o;
    hil_params_t p;                     /* the parameters in SI units */
    const fsw_node_binding_t *binding;  /* the number system the law names */
    hil_harness_config_t hc;            /* large: a session is static storage */
    hil_out_t log, csv;                 /* DIR/bus.log, DIR/plant.csv */
} hil_session_t;

/* Parses argv (hil: adcs-plant's options too), configures the harness, answers
 * --print-params, creates the output folder and opens bus.log and plant.csv (hc.bus_log,
 * hc.csv). Returns -1 when the run goes on, else the exit status (0 after --print-params),
 * with a message on stderr. */
int hil_session_setup(hil_session_t *s, int argc, char **argv, const char *prog, bool hil);

typedef struct {
    /* before cycle k (NULL: nothing) */
    void (*before)(void *ctx, const hil_harness_t *h, uint32_t k);
    /* after cycle k: false ends the run as failed (NULL: it goes on) */
    bool (*after)(void *ctx, const hil_harness_t *h, uint32_t k);
    void *ctx;
} hil_session_hooks_t;

/* Writes plant.csv's header, runs the start-up, then cycles 1 .. n_cycles - 1 until the stop
 * flag. Returns 0, or 1 after a message on stderr (the start-up, a plant failure) or a hook
 * that ended the run. *k_end: the cycle the run stopped before (n_cycles when complete). */
int hil_session_run(hil_session_t *s, hil_harness_t *h, const hil_session_hooks_t *hooks,
                    uint32_t *k_end);

#endif /* HIL_SESSION_H */
