/*
 * adcs-sil --law adcs | adcs-float: the ADCS application of fsw/adcs (modes, knowledge, onboard
 * orbit, B-dot and energy-based pointing) behind the flight core's hook, its ground uplink, and
 * the figures of a run taken from the plant's truth (never given to the flight side).
 */
#ifndef SIL_ADCS_H
#define SIL_ADCS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/adcs_app.h"
#include "adcs/fsw_core.h"
#include "sim/plant.h"
#include "sim/scenario.h"

typedef struct {
    bool fixed;
    double gain;        /* x the Avanzini-Giulietti B-dot gain */
    double k_point;     /* pointing gain [A m^2/(rad/s nT)], <= 0: scaled from the 3U's 5e-5 */
    double m_max_Am2;   /* per-axis dipole limit of the laws (the torquer board's) */
    uint32_t duty_ms;   /* pulse length per 100 ms cycle, 0: the core's 70 ms */
} sil_adcs_opts_t;

typedef struct {
    adcs_app_fixed_t fx;
    adcs_app_float_t fl;
    bool fixed;
    /* figures from the truth */
    double t_mode_first_s[3];   /* first entry into each mode, -1 never */
    double t_below1_s, t_below05_s; /* time from which |W_bi| stays below 1 / 0.5 deg/s */
    double t_settle10_s;        /* time from which the tilt stays below 10 deg */
    double tilt_deg, w_deg_s;   /* at the end */
    double know_err_max_deg;    /* onboard q_po vs truth, worst while knowledge valid */
    double know_err_end_deg;
    double know_err_now_deg;    /* this cycle, -1 while knowledge is not valid */
    uint32_t know_valid_cycles;
    double h_prev_J;
    bool h_prev_pointing;
    double h_max_rise_J, h_max_rise_rel;
    uint32_t h_steps, h_rises;
    uint32_t h_over_tol;        /* rises above the tolerance of the step (sil_adcs.c) */
    double h_tol_prev_J;        /* tolerance of the step that starts at the last cycle */
    double h_max_rise_over_tol; /* largest rise / tolerance */
    double m_full_Am2;          /* the torquer's full scale per axis */
    uint8_t mode_prev;
    uint32_t mode_changes;      /* seen in the core's mode, cycle by cycle */
    uint32_t tlm_frames;        /* OBC_TLM frames on the bus */
} sil_adcs_t;

/* The ground's uplink from the scenario's initial orbit (mean elements over one orbit of the
 * ground's own J2 propagator), and the parameter tables. Returns 0, or -1 with a message. */
int sil_adcs_setup(sil_adcs_t *a, const sim_scenario_t *sc, const sil_adcs_opts_t *o,
                   fsw_core_config_t *cc, FILE *err);
/* Once per cycle after the core ran (t_k, truth at t_k). */
/* m_b: the torquer's mean dipole over the cycle that starts at t_us [A m^2]. */
void sil_adcs_observe(sil_adcs_t *a, uint64_t t_us, const sim_truth_t *tr, uint8_t core_mode,
                      const double m_b[3]);
void sil_adcs_print(const sil_adcs_t *a, FILE *o);
/* The app's telemetry of the last cycle. */
const adcs_app_tlm_t *sil_adcs_tlm(const sil_adcs_t *a);

#endif /* SIL_ADCS_H */
