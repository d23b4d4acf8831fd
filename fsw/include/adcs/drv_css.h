/*
 * Coarse sun sensor board (node 5): the driver of CSS_MEAS (0x185) and the sun vector in the
 * body frame from its photodiodes.
 *
 * The driver (drv_css_rx, integer only) validates a frame like the other boards' drivers
 * (adcs/drv.h: ID, DLC, RANGE with the re-pack check, STALE SYNC echo, COUNTER, FLAG) and counts
 * every reject by reason; channels come out in uA exactly (raw * DRV_CSS_UA_PER_LSB).
 *
 * Sun vector (css_float_sun / css_fixed_sun, one API): photodiode k of calibrated boresight
 * n_k (body frame) and gain G_k [uA at normal incidence, full Sun at 1 AU] reads
 * I_k = G_k F cos(a_k) + dark inside its field of view, F the irradiance in units of 1 AU's
 * (times the visible fraction of the disc in penumbra). With y_k = (I_k - dark) / G_k the lit
 * photodiodes (I_k - dark >= lit_min_uA) give the linear least-squares problem
 *     y_k = n_k . v,   v = F s_b:   (sum n_k n_k^T) v = sum n_k y_k
 * over the lit set L. It has a unique solution only if L holds three non-coplanar boresights:
 * det(sum n_k n_k^T) >= det_min (1 for three orthogonal ones, 0 for coplanar). Then
 * s_b = v / |v| (the normal equations' adjugate solution: the direction needs no division by
 * the determinant) and F = sum y_k (n_k . s_b) / sum (n_k . s_b)^2 (the least-squares
 * magnitude along s_b). With fewer lit photodiodes, or coplanar ones, there is no vector
 * (valid false); with none lit the sample is dark (eclipse, or the Sun outside every field of
 * view). A photodiode that sees Earth albedo biases the solution (no albedo model on board).
 */
#ifndef ADCS_DRV_CSS_H
#define ADCS_DRV_CSS_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/can_frame.h"
#include "adcs/drv.h"
#include "adcs/status.h"
#include "adcs/vec3.h"

#define DRV_CSS_MAX 6          /* photodiodes in CSS_MEAS */
#define DRV_CSS_UA_PER_LSB 4   /* CSS_MEAS_C0..C5 factor [uA] */
#define DRV_CSS_RAW_FULL 255   /* full scale (the board sets SATURATED) */

/* One accepted sun sensor measurement. */
typedef struct {
    int32_t i_uA[DRV_CSS_MAX];  /* photocurrents [uA], 0 .. 1020 */
    uint8_t sync_counter;       /* SYNC it answers */
    bool saturated;             /* a channel read full scale: that channel is not used */
    uint64_t t_us;              /* receive time stamp [us, monotonic] */
} drv_css_sample_t;

/* The sun sensor board's driver. */
typedef struct {
    drv_board_t board;          /* heartbeat, status, emergencies, configuration replies */
    drv_seq_t meas_seq;         /* rolling counter of the measurement frames */
    drv_css_sample_t sample;    /* last accepted sample */
    bool fresh;                 /* sample answers the current SYNC */
} drv_css_t;

/* Clear d: no sample, every counter zero. */
void drv_css_init(drv_css_t *d);
/* A new SYNC was sent: the last sample is no longer fresh. */
void drv_css_new_cycle(drv_css_t *d);
/* Offer any frame of the sun sensor board's node; as drv_mag_rx (adcs/drv.h). */
adcs_status_t drv_css_rx(drv_css_t *d, const adcs_can_frame_t *f, uint8_t sync_counter);

/* Calibration of the photodiodes, shared by both number systems (integer, parameters are
 * data: css_params_validate before use). */
typedef struct {
    uint32_t n_sensors;                      /* fitted, 1 .. DRV_CSS_MAX */
    int32_t normal_b_q30[DRV_CSS_MAX][3];    /* calibrated boresights, body frame, unit [Q1.30] */
    int32_t gain_uA[DRV_CSS_MAX];            /* at normal incidence, 1 AU [uA], 100 .. 1020 */
    int32_t dark_uA;                         /* dark current [uA], 0 .. 100 */
    int32_t lit_min_uA;                      /* lit above dark + this [uA], 1 .. 500 */
    int32_t det_min_q30;                     /* non-coplanarity threshold [Q1.30], 2^20 .. 2^30 */
} css_params_t;

/* The board's nominal layout: +x -x +y -y +z -z, 800 uA, 1 uA dark, lit above 40 uA (5 % of
 * the full Sun: incidence below 87 deg), det_min 0.25. */
extern const css_params_t css_params_default;

/* Unit boresights (|n| within 2^-10 of 1), ranges above. ADCS_OK, ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t css_params_validate(const css_params_t *p);

/* The sun vector of one sample, float (css_float_sun). */
typedef struct {
    vec3_fl_t s_b;      /* unit sun vector, body frame (valid only) */
    float flux;         /* F: irradiance in units of 1 AU's full Sun (valid only) */
    uint32_t n_lit;     /* lit photodiodes */
    bool valid;         /* three or more lit, non-coplanar */
    bool dark;          /* none lit */
} css_sun_float_t;

/* The sun vector of one sample, fixed point (css_fixed_sun; the fields of css_sun_float_t). */
typedef struct {
    vec3_fx_t s_b;      /* unit sun vector, body frame (valid only) [Q1.30] */
    int32_t flux_q30;   /* irradiance in units of 1 AU's full Sun (valid only) [Q1.30] */
    uint32_t n_lit;     /* lit photodiodes */
    bool valid;         /* three or more lit, non-coplanar */
    bool dark;          /* none lit */
} css_sun_fixed_t;

/* The sun vector of one sample. ADCS_OK (see valid/dark), ADCS_E_NULL, ADCS_E_PARAM. */
adcs_status_t css_float_sun(css_sun_float_t *out, const drv_css_sample_t *s,
                            const css_params_t *p);
adcs_status_t css_fixed_sun(css_sun_fixed_t *out, const drv_css_sample_t *s,
                            const css_params_t *p);

#endif /* ADCS_DRV_CSS_H */
