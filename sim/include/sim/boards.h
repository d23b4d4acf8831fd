/*
 * Emulated boards (double precision): the magnetometer, magnetorquer, attitude sensor and
 * coarse sun sensor boards as state machines that consume and produce the frames of the flight ICD
 * (fsw/icd/adcs.dbc; packed with the generated adcs/adcs_icd.h, the one thing of fsw/ that
 * sim/ uses). Truth comes in through callbacks the runner provides; frames go out through a
 * transmit callback, each stamped with the simulated time the board sends it.
 *
 * Every board: a boot-up heartbeat (NMT 0) at its first tick, then OPERATIONAL (5) heartbeat
 * and a status frame every status_period_us, an emergency (0x080+node) on each fault and an
 * error-reset emergency when it clears, configuration by SDO-like request/reply
 * (0x600+node -> 0x580+node) on the board's parameter table, rejected frames counted.
 * Noise is drawn from per-source sim_rng_t streams of the board's seed.
 */
#ifndef SIM_BOARDS_H
#define SIM_BOARDS_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/status.h"
#include "sim/rng.h"

/* Transmit callback: the board hands over one frame (t_us = its send time). */
typedef adcs_status_t (*sim_tx_fn)(void *ctx, const adcs_can_frame_t *f);

typedef struct {
    sim_tx_fn fn;
    void *ctx;
} sim_tx_t;

/* Configurable parameter of a board, reachable by configuration request. */
typedef struct {
    uint16_t index;
    int32_t min, max;
    int32_t *value;
} sim_board_param_t;

#define SIM_BOARD_MAX_PARAMS 8

/* What every board has in common. */
typedef struct {
    uint8_t node;
    uint8_t nmt_state;
    bool booted;
    uint64_t next_status_us;
    uint64_t status_period_us;
    uint8_t status_counter, emcy_counter;
    uint32_t rx_rejected;           /* since the last status frame */
    uint32_t rx_rejected_total;
    uint32_t tx_frames;
    uint32_t emergencies;
    uint8_t state;                  /* status STATE: 0 BOOT 1 OK 2 DEGRADED 3 FAULT */
    uint8_t errors;                 /* status ERRORS bits */
    double temp_mean_degC, temp_amp_degC, temp_period_s;
    sim_board_param_t params[SIM_BOARD_MAX_PARAMS];
    uint32_t n_params;
    sim_tx_t tx;
} sim_board_t;

/* Board temperature at t [degC]: mean + amp sin(2 pi t / period). */
double sim_board_temp_degC(const sim_board_t *b, uint64_t t_us);

/* ---- Magnetometer board (node 2) -------------------------------------------------------- */

typedef struct {
    double b_b_T[3];    /* true field at the sensor, body frame [T] */
    double i_coil_A[3]; /* torquer coil currents at the sample instant [A] */
} sim_mag_truth_t;

/* Truth at time t_us (the sample instant). */
typedef void (*sim_mag_truth_fn)(void *ctx, uint64_t t_us, sim_mag_truth_t *out);

typedef struct {
    double c_sb[3][3];          /* body -> sensor axes, misalignment included (orthonormal or
                                   not: it is what the sensor does) */
    double scale[3];            /* scale-factor error per sensor axis (0.01 = +1 %) */
    double bias_nT[3];          /* constant bias, sensor frame [nT] */
    double drift_nT_per_degC[3];/* bias temperature coefficient [nT/degC] about temp_ref */
    double temp_ref_degC;
    double noise_density_nT;    /* white noise, one-sided density [nT/sqrt(Hz)] */
    double integration_us;      /* ADC integration time: sigma = density / sqrt(2 T) */
    double gm_sigma_nT;         /* first-order Gauss-Markov: steady-state sigma [nT] */
    double gm_tau_s;            /* its correlation time [s] */
    double full_scale_nT;       /* |B_axis| beyond this reads full scale, flagged */
    double k_nT_per_mA[3][3];   /* coil current -> field at the sensor, sensor frame [nT/mA] */
    double coil_active_mA;      /* a coil with |i| above this makes the sample flagged */
    double sample_delay_us;     /* sample start after SYNC reception [us] */
    double processing_us;       /* from sample end to frame transmission [us] */
    bool fail_invalid;          /* fault injection: send VALID 0 */
    bool fail_stuck;            /* fault injection: repeat the first sample forever */
    bool fail_silent;           /* fault injection: never answer SYNC */
    double fail_bias_nT[3];     /* fault injection: a bias step per axis [nT] (0: none) */
    double fail_scale[3];       /* fault injection: the axis reads this times the field (0: as
                                   it is) */
    bool fail_stuck_axis[3];    /* fault injection: the axis repeats its first value */
} sim_mag_params_t;

void sim_mag_params_default(sim_mag_params_t *p);
/* Returns ADCS_OK or ADCS_E_PARAM (a field out of range or non-finite). */
adcs_status_t sim_mag_params_check(const sim_mag_params_t *p);

typedef struct {
    sim_board_t base;
    sim_mag_params_t p;
    sim_mag_truth_fn truth;
    void *truth_ctx;
    sim_rng_t rng_white, rng_gm;
    double gm_nT[3];
    uint64_t gm_t_us;
    bool gm_started;
    uint8_t counter;
    uint32_t samples;
    int16_t stuck_raw[3];
    bool have_stuck;
    int16_t axis_stuck_raw[3];
    bool have_axis_stuck[3];
    bool was_saturated;
    int32_t cfg_sample_delay_us;    /* parameter table values (0x2001, 0x2002) */
    int32_t cfg_integration_us;
    /* Last sample, for tests: the value before quantisation and what was sent. */
    double last_true_s_nT[3];       /* c_sb * B_b without any error [nT] */
    double last_analog_nT[3];       /* everything but quantisation and saturation */
    uint64_t last_sample_us;
} sim_mag_board_t;

adcs_status_t sim_mag_init(sim_mag_board_t *m, const sim_mag_params_t *p, uint64_t seed,
                           sim_mag_truth_fn truth, void *truth_ctx, sim_tx_t tx);
/* A frame seen on the bus at f->t_us. */
void sim_mag_rx(sim_mag_board_t *m, const adcs_can_frame_t *f);
/* The board's own clock at now_us: heartbeat and status when due. */
void sim_mag_tick(sim_mag_board_t *m, uint64_t now_us);

/* ---- Magnetorquer board (node 3) -------------------------------------------------------- */

typedef struct {
    double na_m2[3];            /* turns x area per coil: m = NA i [m^2] */
    double r_ohm[3];            /* coil resistance [ohm] */
    double l_H[3];              /* coil inductance [H]: time constant L/R */
    double v_supply;            /* drive voltage at 100 % duty [V] */
    double i_max_A;             /* current limit per coil [A] */
    double m_max_Am2;           /* dipole limit per coil [A m^2] */
    int pwm_bits;               /* duty resolution: 2^bits - 1 steps each sign */
    double residual_Am2[3];     /* remanent dipole of the cores, always present [A m^2] */
    double scale[3];            /* strength error per coil: the dipole is (1 + scale) NA i
                                   while the board drives the current by na_m2 (0: as
                                   calibrated) */
    double misalign_rad[3];     /* coil axes: the body axes turned by this rotation vector,
                                   m_b = A(q)^T m_coils with q of Wisniewski eq. (3.26) (0: aligned) */
    double processing_us;       /* command reception -> coils switched, telemetry sent [us] */
    double timeout_us;          /* no command for this long: TIMEOUT (coils are already off
                                   since every pulse has a duration) [us] */
    bool coil_dead[3];          /* fault injection: open coil */
    bool coil_stuck[3];         /* fault injection: the coil's driver stuck, every pulse at */
    double coil_stuck_Am2[3];   /* ... this dipole [A m^2] whatever the command */
} sim_mtq_params_t;

void sim_mtq_params_default(sim_mtq_params_t *p);
adcs_status_t sim_mtq_params_check(const sim_mtq_params_t *p);

/* One pulse: from t0 the current moves from i0 towards i_ss until t_end, then decays to 0. */
typedef struct {
    uint64_t t0_us, t_end_us;
    double i0_A[3], iss_A[3];
} sim_mtq_segment_t;

#define SIM_MTQ_HISTORY 8

typedef struct {
    sim_board_t base;
    sim_mtq_params_t p;
    sim_mtq_segment_t seg[SIM_MTQ_HISTORY];    /* ring of pulses, newest at seg[seg_head] */
    uint32_t seg_head, seg_n;
    uint8_t counter;                /* telemetry counter */
    uint8_t last_cmd_counter;
    bool have_cmd_counter;
    uint8_t sync_counter;           /* last SYNC seen */
    uint64_t last_cmd_us;
    bool timed_out, limited;
    bool got_cmd_this_cycle, cmd_in_prev_cycle;
    uint32_t commands, limited_commands;
    int32_t cfg_timeout_ms;         /* 0x2001 */
    int32_t cfg_m_max_mAm2;         /* 0x2002 */
    double c_cb[3][3];              /* body -> coil axes, A(q) of p.misalign_rad */
} sim_mtq_board_t;

adcs_status_t sim_mtq_init(sim_mtq_board_t *q, const sim_mtq_params_t *p, sim_tx_t tx);
void sim_mtq_rx(sim_mtq_board_t *q, const adcs_can_frame_t *f);
void sim_mtq_tick(sim_mtq_board_t *q, uint64_t now_us);
/* Coil currents at t_us [A] (t_us not older than the history holds: the oldest pulse kept). */
void sim_mtq_current_A(const sim_mtq_board_t *q, uint64_t t_us, double i_A[3]);
/* Mean dipole over [t0_us, t1_us] in the body frame, residual included [A m^2] (analytic
 * integral; the coil misalignment turns the coils' part). */
void sim_mtq_dipole_mean_Am2(const sim_mtq_board_t *q, uint64_t t0_us, uint64_t t1_us,
                             double m_Am2[3]);

/* ---- Attitude sensor board (node 4) ----------------------------------------------------- */

typedef struct {
    double q_bi[4];     /* inertial -> body, scalar first (fsw/README.md conventions) */
    double w_bi_b[3];   /* body rate relative to inertial, in body [rad/s] */
} sim_asb_truth_t;

typedef void (*sim_asb_truth_fn)(void *ctx, uint64_t t_us, sim_asb_truth_t *out);

typedef struct {
    /* star tracker (sensor frame = body frame) */
    uint32_t st_period_syncs;   /* one quaternion every N SYNCs (5: 2 Hz at 10 Hz) */
    double st_sigma_rad;        /* per-axis small-angle noise [rad] */
    double st_outage_prob;      /* probability that an outage starts at a sample */
    uint32_t st_outage_samples; /* outage length [samples] */
    /* rate gyro (gyro frame = body frame) */
    double arw_rad_sqrt_s;      /* angle random walk [rad/sqrt(s)] */
    double bias_rad_s[3];       /* turn-on bias [rad/s] */
    double bias_sigma_rad_s;    /* bias instability: Gauss-Markov steady-state sigma [rad/s] */
    double bias_tau_s;          /* and its correlation time [s] */
    double full_scale_rad_s;
    double sample_delay_us;     /* SYNC -> gyro frame [us] */
    double st_delay_us;         /* SYNC -> star-tracker frame [us] */
    double misalign_rad[3];     /* gyro axes: the body axes turned by this rotation vector,
                                   w_g = A(q) w_b with q of Wisniewski eq. (3.26) (0: aligned) */
    bool fail_silent;
    double fail_bias_rad_s[3];  /* fault injection: a gyro bias jump per axis [rad/s] */
    bool fail_stuck_axis[3];    /* fault injection: the gyro axis repeats its first value */
    double fail_quat_rad[3];    /* fault injection: the star tracker's quaternion turned by this
                                   rotation vector [rad] (0: none) */
} sim_asb_params_t;

void sim_asb_params_default(sim_asb_params_t *p);
adcs_status_t sim_asb_params_check(const sim_asb_params_t *p);

typedef struct {
    sim_board_t base;
    sim_asb_params_t p;
    sim_asb_truth_fn truth;
    void *truth_ctx;
    sim_rng_t rng_st, rng_outage, rng_arw, rng_bias;
    double bias_gm[3];
    int16_t axis_stuck_raw[3];  /* fault injection: the stuck gyro axes' value */
    bool have_axis_stuck[3];
    uint64_t last_sync_us;
    bool have_sync;
    uint32_t syncs;
    uint32_t outage_left;
    bool in_outage_reported;
    uint8_t gyro_counter, quat_counter;
    int32_t cfg_st_period;          /* 0x2001 */
    double last_gyro_analog[3];     /* for tests: rate before quantisation [rad/s] */
    double c_gb[3][3];              /* body -> gyro axes, A(q) of p.misalign_rad */
} sim_asb_board_t;

adcs_status_t sim_asb_init(sim_asb_board_t *a, const sim_asb_params_t *p, uint64_t seed,
                           sim_asb_truth_fn truth, void *truth_ctx, sim_tx_t tx);
void sim_asb_rx(sim_asb_board_t *a, const adcs_can_frame_t *f);
void sim_asb_tick(sim_asb_board_t *a, uint64_t now_us);

/* ---- Coarse sun sensor board (node 5) --------------------------------------------------- */

#define SIM_CSS_MAX 6           /* photodiodes the CSS_MEAS frame carries */
#define SIM_CSS_UA_PER_LSB 4.0  /* CSS_MEAS_C0..C5 factor [uA] */
#define SIM_CSS_RAW_MAX 255     /* full scale: flagged SATURATED */

/* Truth at the sample instant, every vector in the body frame. */
typedef struct {
    double s_b[3];      /* unit vector to the Sun (from the spacecraft) */
    double flux_au2;    /* (1 AU / distance to the Sun)^2: irradiance in units of 1 AU's */
    double nu;          /* visible fraction of the solar disc, 0 (umbra) .. 1 (lit): the
                           plant's conical shadow (sim/env, env_shadow_fraction) */
    double nadir_b[3];  /* unit vector to the Earth's centre */
    double r_m;         /* distance from the Earth's centre [m] (albedo only) */
    double ecef_b[3][3];/* row j: ECEF axis j (TIRS, sim/frames.h) in the body frame, unit (the
                           albedo map's latitude and longitude only) */
} sim_css_truth_t;

typedef void (*sim_css_truth_fn)(void *ctx, uint64_t t_us, sim_css_truth_t *out);

typedef struct {
    uint32_t n_sensors;                 /* photodiodes fitted, 1..SIM_CSS_MAX (the rest read 0) */
    double normal_b[SIM_CSS_MAX][3];    /* true boresight of each, body frame (misalignment
                                           included: it is what the sensor does); unit */
    double gain_uA[SIM_CSS_MAX];        /* true current at normal incidence, 1 AU, full Sun [uA] */
    double fov_half_rad;                /* no response beyond this incidence angle, (0, pi/2] */
    double noise_uA;                    /* white noise per sample, 1 sigma [uA] */
    double dark_uA;                     /* dark current, every channel [uA] */
    bool albedo;                        /* Earth albedo on the photodiodes (see css_board.c) */
    double albedo_coef;                 /* uniform Bond albedo of the Lambertian Earth, 0..1 */
    bool albedo_map;                    /* true: the CERES reflectivity map (sim/env_albedo.h)
                                           instead of albedo_coef */
    double sample_delay_us;             /* sample after SYNC reception [us] */
    double processing_us;               /* sample -> frame transmission [us] */
    bool fail_invalid;                  /* fault injection: send VALID 0 */
    bool fail_silent;                   /* fault injection: never answer SYNC */
} sim_css_params_t;

/* Six photodiodes on the faces +x -x +y -y +z -z, each tilted by a fixed misalignment of
 * 0.5-1 deg, gains 800 uA within +-2 %, FOV 80 deg half-angle, 3 uA noise, 1 uA dark
 * current, albedo off (coefficient 0.30 when switched on). */
void sim_css_params_default(sim_css_params_t *p);
adcs_status_t sim_css_params_check(const sim_css_params_t *p);

typedef struct {
    sim_board_t base;
    sim_css_params_t p;
    sim_css_truth_fn truth;
    void *truth_ctx;
    sim_rng_t rng_noise;
    uint8_t counter;
    uint32_t samples;
    int32_t cfg_sample_delay_us;        /* parameter 0x2001 */
    int32_t cfg_albedo;                 /* parameter 0x2002: 0 off, 1 on */
    /* Last sample, for tests: each channel before noise and quantisation [uA], of which the
     * albedo part. */
    double last_analog_uA[SIM_CSS_MAX];
    double last_albedo_uA[SIM_CSS_MAX];
    uint64_t last_sample_us;
} sim_css_board_t;

adcs_status_t sim_css_init(sim_css_board_t *c, const sim_css_params_t *p, uint64_t seed,
                           sim_css_truth_fn truth, void *truth_ctx, sim_tx_t tx);
void sim_css_rx(sim_css_board_t *c, const adcs_can_frame_t *f);
void sim_css_tick(sim_css_board_t *c, uint64_t now_us);

/* Irradiance of the sunlit Earth on a flat photodiode, in units of the direct Sun at 1 AU
 * (multiply by the gain): the uniform-albedo Lambertian Earth of css_board.c, integrated over
 * the visible cap. n_b: photodiode boresight; the rest as sim_css_truth_t. */
double sim_css_albedo_irradiance(const double n_b[3], double fov_half_rad,
                                 const sim_css_truth_t *tr, double albedo_coef);

/** The Earth's albedo irradiance on each fitted photodiode, one pass over the Earth's elements
 * for all of them, by the model p selects: uniform albedo_coef or the reflectivity map
 * (albedo_map, the element's cell through tr->ecef_b).
 * @param p the board's parameters (boresights in the body frame, field of view, model)
 * @param tr the truth at the sample instant (body frame)
 * @param e out: irradiance of photodiode k in units of the direct Sun at 1 AU (multiply by
 *          the gain), 0 beyond p->n_sensors */
void sim_css_albedo_all(const sim_css_params_t *p, const sim_css_truth_t *tr,
                        double e[SIM_CSS_MAX]);

#endif /* SIM_BOARDS_H */
