/*
 * One synthetic MEKF run shared by tests/fsw/test_mekf.c and test_mekf_mc.c: the float and
 * fixed flight filters (adcs/mekf.h) and the double-precision reference (ref_mekf.h) driven in
 * lock step by the same synthetic truth and the same measurements.
 */
#ifndef TESTS_MEKF_RUN_H
#define TESTS_MEKF_RUN_H

#include <stdint.h>

#include "adcs/mekf.h"
#include "ref_mekf.h"

#define MEKF_RUN_MAX_EPOCHS 1200

typedef struct {
    uint64_t seed;
    double span_s;
    uint32_t dt_us;             /* propagation step */
    uint32_t meas_every;        /* a magnetometer (and, when lit, sun) vector every N steps */
    double sigma_mag_rad, sigma_sun_rad;
    double rate_rad_s;          /* scale of the true body rate */
    double epoch_s;             /* statistics every epoch_s */
    bool run_fixed, run_float, run_ref;
} mekf_run_cfg_t;

typedef struct {
    long epochs;
    /* per epoch: NEES of each filter against the truth (6 states), and the mean NIS of the
     * vectors offered since the previous epoch */
    double nees_fl[MEKF_RUN_MAX_EPOCHS], nees_fx[MEKF_RUN_MAX_EPOCHS], nees_ref[MEKF_RUN_MAX_EPOCHS];
    double nis_fl[MEKF_RUN_MAX_EPOCHS], nis_fx[MEKF_RUN_MAX_EPOCHS];
    double err_fl_deg[MEKF_RUN_MAX_EPOCHS], err_fx_deg[MEKF_RUN_MAX_EPOCHS];
    double err_ref_deg[MEKF_RUN_MAX_EPOCHS];
    double max_fl_ref_deg, max_fx_ref_deg, max_fx_fl_deg;   /* after the first epoch */
    double max_bias_fx_fl;      /* |b_fixed - b_float| max [rad/s] */
    long bad_status;
    long vectors, gated_fl, gated_fx, gated_ref;
    mekf_flag_t flag_fl, flag_fx;
    mekf_counters_t cnt_fx;
} mekf_run_out_t;

/* The parameters the run gives both flight filters (and the same numbers to the reference). */
void mekf_run_params(mekf_params_t *p, const mekf_run_cfg_t *c);
void mekf_run(mekf_run_out_t *o, const mekf_run_cfg_t *c);

#endif
