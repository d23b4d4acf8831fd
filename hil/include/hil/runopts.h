/*
 * The command line of a lock-step run, shared by adcs-sil and adcs-plant so that the same
 * arguments describe the same run in both (hil/harness.h): the scenario and its overrides,
 * the flight parameters (hil/params.h), the boards, the faults. adcs-plant adds the bus side.
 *
 *   SCENARIO [--seed N] [--orbits X | --duration-s S] [--out DIR] [--quiet]
 *   [--law adcs|adcs-float|bdot|bdot-float|manual|none] [--gain X] [--kpoint K] [--mtq-max AM2]
 *   [--duty-ms MS] [--set NAME=VALUE]... [--print-params] [--w-po X Y Z] [--tumble DEG_S]
 *   [--ideal-boards] [--fault SPEC]... [--fault-at S] [--fault-end S]
 *   [--knowledge tracker|mekf]   attitude knowledge (dictionary 0x2800:1): star tracker + gyro
 *                                (the default), or magnetometer + sun sensors + gyro (MEKF)
 *   [--css-albedo] [--no-css-albedo]  Earth albedo on the sun sensor board's photodiodes:
 *                                the scenario's css_albedo key decides (the presets: ceres);
 *                                --css-albedo forces the CERES map on, --no-css-albedo off
 *   [--css-cal measured|nominal] the sun sensor calibration uploaded: the board's as measured
 *                                before flight (0.1 deg, 0.5 %; the default) or the nominal
 *                                layout
 *   adcs-plant only: [--can IF] [--link-timeout-ms N] [--real-time] [--progress-s S]
 *                    [--pace X]   lock-step at most X times real time (0: as fast as it
 *                                 goes), so that a ground tool on the bus can follow
 *                    [--node-wait-s S]  real time: how long to wait for the node (default 5)
 *                    [--sdo-optional]   real time: a node that does not answer SDO keeps its own
 *                                 parameters (an external computer without the dictionary)
 *   both: [--boards mag,mtq,asb]  the boards the harness emulates (default all; the others are
 *                                 real hardware on the bus)
 */
#ifndef HIL_RUNOPTS_H
#define HIL_RUNOPTS_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/fsw_node.h"
#include "hil/harness.h"
#include "hil/params.h"

#define HIL_RUNOPTS_MAX_SETS 32

typedef struct {
    const char *scn, *out_dir, *law;
    const char *knowledge;      /* "tracker" | "mekf" */
    bool css_albedo, no_css_albedo, css_nominal;
    double orbits, duration_s;
    uint64_t seed;
    bool have_seed, quiet, print_params, ideal;
    const char *sets[HIL_RUNOPTS_MAX_SETS];
    int n_sets;
    double w_po[3];
    bool have_w_po;
    double tumble_deg_s;
    const char *faults[HIL_MAX_FAULTS];
    int n_faults;
    double fault_at_s, fault_end_s;
    double gain, kpoint, mtq_max;
    uint32_t duty_ms;
    /* adcs-plant */
    const char *can;
    uint32_t link_timeout_ms;
    bool real_time;
    double progress_s;
    double pace;
    double node_wait_s;
    bool sdo_optional;
    bool no_grants;                 /* --grants off: the two-tick lock-step barrier */
    uint32_t boards;
} hil_runopts_t;

/* Parses argv (hil: the adcs-plant options too). Returns 0, or 2 after a message naming the
 * bad option on stderr. */
int hil_runopts_parse(hil_runopts_t *o, int argc, char **argv, const char *prog, bool hil);

/* The usage text. */
void hil_runopts_usage(const char *prog, bool hil);

/* Loads the scenario, applies the overrides, builds, sets and validates the parameters (p),
 * derives the flight set, parses the faults and sets the boards: everything of hc but the
 * output files. *binding: the number system the law names. Returns 0, or 1 (2 for a usage
 * error) with a message in err. */
int hil_runopts_config(const hil_runopts_t *o, hil_harness_config_t *hc, hil_params_t *p,
                       const fsw_node_binding_t **binding, char *err, size_t cap);

#endif /* HIL_RUNOPTS_H */
