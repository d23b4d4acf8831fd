/*
 * The state of a harness session (hil/harness.h): its configuration, the model (plant,
 * boards, bus), the clock it runs on, the figures and the counters. The engine (harness.c),
 * its clocks (lockstep.c, realtime.c), the scoring (score.c) and the plant log (plant_log.c)
 * share it; it declares no function, so that each of them can depend on it without depending
 * on another's code.
 */
#ifndef HIL_HARNESS_STATE_H
#define HIL_HARNESS_STATE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/can_frame.h"
#include "adcs/od_gen.h"
#include "adcs/status.h"
#include "hil/bus.h"
#include "hil/fault.h"
#include "hil/sdo_client.h"
#include "sim/boards.h"
#include "sim/plant.h"
#include "sim/scenario.h"

#define HIL_MAX_FAULTS 8 /* faults one run injects */

typedef struct {
    sim_scenario_t sc;              /* the scenario (seed and initial state as run) */
    fsw_params_t flight;            /* what the ground node uploads (hil/params.h) */
    uint32_t n_cycles;              /* cycle 0 (start-up) included */
    sim_mag_params_t mag;
    sim_mtq_params_t mtq;
    sim_asb_params_t asb;
    sim_css_params_t css;           /* the sun sensor board, on the bus in every run */
    hil_fault_t faults[HIL_MAX_FAULTS];
    int n_faults;
    FILE *bus_log;                  /* candump -L of the model, NULL: none */
    FILE *csv;                      /* plant.csv, NULL: none */
    uint32_t out_every;             /* a CSV row every this many cycles (>= 1) */
    const char *ifname;             /* written in the log ("vcan0") */
    uint32_t boards;                /* HIL_BOARD_* bits: the boards this harness emulates (the
                                       others are real hardware on the bus) */
    bool sdo_optional;              /* real time: a node that does not answer SDO keeps its own
                                       parameters (no upload, no NMT start) */
    bool no_grants;                 /* lock-step: the two-tick barrier, no time grants (a
                                       round trip per tick) */
} hil_harness_config_t;

/* The boards a harness can emulate (hil_harness_config_t.boards). */
#define HIL_BOARD_MAG 0x1u
#define HIL_BOARD_MTQ 0x2u
#define HIL_BOARD_ASB 0x4u
#define HIL_BOARD_CSS 0x8u
#define HIL_BOARDS_ALL (HIL_BOARD_MAG | HIL_BOARD_MTQ | HIL_BOARD_ASB | HIL_BOARD_CSS)

/* Figures of a run from the plant's truth and the flight's telemetry (never given to the
 * flight side). */
typedef struct {
    double t_mode_first_s[3];   /* first cycle reported in each mode (OBC_TLM), -1 never */
    double t_below1_s, t_below05_s; /* from which |W_pi| stays below 1 / 0.5 deg/s */
    double t_settle10_s;        /* from which the tilt stays below 10 deg */
    double tilt_deg, w_deg_s;   /* at the end */
    double know_err_now_deg;    /* this cycle (OBC_ATT against the truth), -1: no estimate */
    double know_err_max_deg, know_err_end_deg;
    uint32_t know_valid_cycles;
    double h_J, h_max_rise_J, h_max_rise_rel, h_tol_prev_J, h_max_rise_over_tol;
    bool h_prev_pointing;
    uint32_t h_steps, h_rises, h_over_tol;
    uint8_t mode;               /* last OBC_TLM mode */
    uint8_t know;               /* last OBC_ATT flag */
    double sun_frac;            /* visible fraction of the solar disc at t_k (the plant's) */
    double m_res_true_Am2[3];   /* the residual dipole the plant applies: the scenario's (when
                                   torque_residual is on) plus the torquer board's remanence */
    double m_res_est_Am2[3];    /* the last OBC_EST estimate */
    uint8_t est_filter, est_rdip, est_src; /* ... and its state */
    uint64_t est_frames;
    uint32_t mode_changes;
    uint64_t tlm_frames, att_frames;
} hil_figures_t;

typedef struct {
    uint64_t cycles_run;
    uint64_t misses;            /* operational cycles without MTQ_CMD */
    uint64_t link_timeouts;
    uint32_t timeouts_in_row;   /* link timeouts since the last answer */
    uint64_t link_errors;
    uint64_t exchanges;
    uint64_t exchanges_startup; /* ... of them before the node was started: the boot and the
                                   parameters' SDO upload, one round trip a request */
    uint64_t grants;            /* command-phase ticks that granted the next cycle start */
    uint64_t grants_shortened;  /* ... that could not: the model had something due first */
    uint64_t grants_refused;    /* 1: the node answered a grant without its cycle start (it
                                   does not take grants): none were given after that */
    uint64_t flight_frames, other_frames;
    uint64_t model_full;        /* frames the bus model could not queue */
    uint64_t unexpected;        /* frames of the flight node's identifiers from nowhere else */
} hil_harness_counters_t;

typedef struct hil_harness hil_harness_t;

/* The clock of a session, a strategy the engine calls and never names: lock-step
 * (hil/lockstep.h: time is the harness's, the node answers each tick through a link) or real
 * time (hil/realtime.h: the wall clock paces the plant, the node runs on its own). */
typedef struct {
    bool paced;                 /* real time: no ticks, no grants, no lock-step misses */
    void *ctx;
    /* the model delivers f to the flight node */
    void (*to_node)(void *ctx, hil_harness_t *h, const adcs_can_frame_t *f);
    /* start-up: the node boots (h->booted, h->node_seen say whether it did) */
    void (*boot)(void *ctx, hil_harness_t *h);
    /* start-up, after the model ran idle: waits, bounded, until *flag (an SDO reply) */
    void (*await)(void *ctx, hil_harness_t *h, const bool *flag);
    /* the node was started (NMT) */
    void (*started)(void *ctx, hil_harness_t *h);
    /* cycle k (hil_h_begin_cycle .. hil_h_end_cycle, engine.h) */
    adcs_status_t (*cycle)(void *ctx, hil_harness_t *h, uint32_t k);
    /* after the last cycle: what is still on the bus model */
    void (*finish)(void *ctx, hil_harness_t *h);
} hil_clock_t;

struct hil_harness {
    hil_harness_config_t cfg;
    hil_clock_t clock;
    sim_plant_t plant;
    sim_truth_t truth;
    double w_bi_b[3];
    hil_bus_t bus;
    int node_harness, node_obc, node_mag, node_mtq, node_asb, node_css, node_babble, node_ground;
    sim_mag_board_t mag;
    sim_mtq_board_t mtq;
    sim_asb_board_t asb;
    sim_css_board_t css;
    double sun_i_m[3];          /* the Sun at t_k, ECI [m] */
    uint64_t cycle_us, cmd_phase_us;
    uint64_t t_k_us;
    uint32_t k;
    bool started;               /* the node was started (NMT) */
    bool cmd_seen;
    uint64_t next_babble_us;
    uint32_t other_k;           /* the last cycle a frame from outside the model came + 1 */
    adcs_can_frame_t last_mag;  /* the last MAG_MEAS the board sent (plant.csv) */
    int16_t att_q15[3];         /* the last OBC_ATT estimate of q_po, smallest three [2^-15] */
    uint8_t att_dropped;        /* ... the component left out */
    hil_sdo_client_t ground;    /* the ground node's SDO client (hil/sdo_client.h) */
    adcs_can_frame_t sdo_reply; /* the last SDO reply the ground node saw */
    bool sdo_reply_have;
    bool booted;                /* the node's boot-up frame was seen */
    bool node_seen;             /* ... or any heartbeat of it */
    uint32_t foreign_sdo;       /* SDO requests another node sent, not yet answered */
    double ext_coil_A[3];       /* a real torquer board: the currents of its last MTQ_TLM [A] */
    bool sdo_skipped;           /* the node did not answer SDO: its own parameters fly */
    hil_figures_t fig;
    hil_harness_counters_t cnt;
};

#endif /* HIL_HARNESS_STATE_H */
