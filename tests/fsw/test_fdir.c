/*
 * Fault management (fsw/fdir/fdir.c): persistence counts, trips, isolation to the unit (the
 * gyro when both vectors disagree), recovery after the healthy run and on probation, a test
 * switched off never trips, the coil test against the command of two cycles before, the event
 * queue, parameter validation. No files, no clock.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/fdir.h"
#include "adcs/od_gen.h"

static fdir_params_t params(void)
{
    fdir_params_t p = {OD_INIT_FDIR};
    p.mag_norm_n = 3u;
    p.nis_n = 4u;
    p.coil_n = 2u;
    p.recover_cycles = 4u;
    return p;
}

static const int32_t B[3] = {20000, 10000, -15000}; /* |B| 26926 nT */

/* A cycle with a magnetometer sample of norm b_meas against b_exp and a moving gyro. */
static fdir_input_t cycle(uint32_t k, int32_t b_meas, int32_t b_exp)
{
    static int32_t b[3], w[3];
    b[0] = B[0] + (int32_t)k;
    b[1] = B[1] - (int32_t)k;
    b[2] = B[2] + 2 * (int32_t)k;
    w[0] = 100 + (int32_t)k;
    w[1] = -50 - (int32_t)k;
    w[2] = 7 * (int32_t)k;
    fdir_input_t in = {0};
    in.b_s_nT = b;
    in.mag_judged = true;
    in.b_meas_nT = b_meas;
    in.b_exp_nT = b_exp;
    in.w_urad_s = w;
    return in;
}

static void expect_event(fdir_state_t *s, uint8_t kind, uint8_t unit, uint8_t test)
{
    fdir_event_t e;
    assert_true(fdir_pop(s, &e));
    assert_int_equal(e.kind, kind);
    assert_int_equal(e.unit, unit);
    assert_int_equal(e.test, test);
}

static void test_defaults_valid_and_each_bad_field_refused(void **state)
{
    (void)state;
    fdir_params_t p = {OD_INIT_FDIR};
    assert_int_equal(fdir_params_validate(&p), ADCS_OK);
    assert_int_equal(fdir_params_validate(NULL), ADCS_E_NULL);
    fdir_params_t q = p;
    q.mag_norm_pct = 101u;
    assert_int_equal(fdir_params_validate(&q), ADCS_E_PARAM);
    q = p;
    q.recover_cycles = 0u;
    assert_int_equal(fdir_params_validate(&q), ADCS_E_PARAM);
    q = p;
    q.coil_na_cm2 = 0u;
    assert_int_equal(fdir_params_validate(&q), ADCS_E_PARAM);
    q = p;
    q.star_urad = 1000001u;
    assert_int_equal(fdir_params_validate(&q), ADCS_E_PARAM);
}

static void test_norm_persistence_trips_isolates_and_recovers(void **state)
{
    (void)state;
    const fdir_params_t p = params();
    fdir_state_t s;
    fdir_init(&s);
    /* 10 % tolerance: 30000 against 26926 fails, 27000 passes; counts 1, 2, 1, 2, 3 */
    const int32_t seq[5] = {30000, 30000, 27000, 30000, 30000};
    for (uint32_t k = 0u; k < 5u; k++) {
        fdir_input_t in = cycle(k, seq[k], 26926);
        fdir_step(&s, &p, &in);
        assert_int_equal(fdir_excluded(&s, FDIR_U_MAG), k == 4u);
    }
    expect_event(&s, FDIR_EV_DETECT, FDIR_U_MAG, FDIR_T_MAG_NORM);
    expect_event(&s, FDIR_EV_ISOLATE, FDIR_U_MAG, FDIR_T_MAG_NORM);
    fdir_event_t e;
    assert_false(fdir_pop(&s, &e));
    assert_int_equal(e.kind, 0u);
    /* recover_cycles 4 good samples in a row, one failure restarts the run */
    for (uint32_t k = 5u; k < 8u; k++) {
        fdir_input_t in = cycle(k, 27000, 26926);
        fdir_step(&s, &p, &in);
    }
    fdir_input_t bad = cycle(8u, 30000, 26926);
    fdir_step(&s, &p, &bad);
    for (uint32_t k = 9u; k < 13u; k++) {
        assert_true(fdir_excluded(&s, FDIR_U_MAG));
        fdir_input_t in = cycle(k, 27000, 26926);
        fdir_step(&s, &p, &in);
    }
    assert_false(fdir_excluded(&s, FDIR_U_MAG));
    expect_event(&s, FDIR_EV_RECOVER, FDIR_U_MAG, FDIR_T_MAG_NORM);
    assert_int_equal(s.cnt.detections, 1u);
    assert_int_equal(s.cnt.isolations, 1u);
    assert_int_equal(s.cnt.recoveries, 1u);
}

static void test_a_test_switched_off_never_trips(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.mag_norm_pct = 0u; /* the negative control of the one above */
    fdir_state_t s;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 100u; k++) {
        fdir_input_t in = cycle(k, 60000, 26926);
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.cnt.detections, 0u);
    assert_int_equal(s.excluded, 0u);
}

static void test_stuck_axis_named_and_silence(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.stuck_n = 5u;
    p.silent_n = 3u;
    fdir_state_t s;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 5u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        int32_t b[3] = {in.b_s_nT[0], 1234, in.b_s_nT[2]}; /* y stuck */
        in.b_s_nT = b;
        fdir_step(&s, &p, &in);
        assert_int_equal(s.cnt.detections, k == 4u ? 1u : 0u);
    }
    fdir_event_t e;
    assert_true(fdir_pop(&s, &e));
    assert_int_equal(e.test, FDIR_T_MAG_STUCK);
    assert_int_equal(e.axis, 1u);
    /* the gyro silent: ASB after exactly silent_n cycles */
    fdir_init(&s);
    for (uint32_t k = 0u; k < 3u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.w_urad_s = NULL;
        fdir_step(&s, &p, &in);
        assert_int_equal(fdir_excluded(&s, FDIR_U_ASB), k == 2u);
    }
}

static void test_nis_isolates_the_sensor_or_the_gyro(void **state)
{
    (void)state;
    const fdir_params_t p = params(); /* nis 25, n 4 */
    fdir_state_t s;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 8u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.nis_kind = (uint8_t)(k % 2u == 0u ? 1u : 2u);
        in.nis_q16 = in.nis_kind == 1u ? 100u << 16 : 1u << 16; /* only the field disagrees */
        fdir_step(&s, &p, &in);
    }
    assert_true(fdir_excluded(&s, FDIR_U_MAG));
    assert_false(fdir_excluded(&s, FDIR_U_GYRO));
    fdir_init(&s);
    for (uint32_t k = 0u; k < 8u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.nis_kind = (uint8_t)(k % 2u == 0u ? 1u : 2u);
        in.nis_q16 = 100u << 16; /* both disagree: the rate is wrong */
        fdir_step(&s, &p, &in);
    }
    assert_true(fdir_excluded(&s, FDIR_U_GYRO));
    /* an excluded unit gives no innovations: re-admitted on probation after recover_cycles
     * counted while the filter judges (nis_ready); cycles while it does not, never */
    for (uint32_t k = 8u; k < 20u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        fdir_step(&s, &p, &in);
    }
    assert_true(fdir_excluded(&s, FDIR_U_GYRO));
    for (uint32_t k = 20u; k < 24u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.nis_ready = true;
        fdir_step(&s, &p, &in);
    }
    assert_false(fdir_excluded(&s, FDIR_U_GYRO));
}

static void test_coil_judged_against_the_command_two_cycles_before(void **state)
{
    (void)state;
    const fdir_params_t p = params(); /* NA 1.2 m^2, 10 mA + 20 %, n 2 */
    fdir_state_t s;
    fdir_init(&s);
    const int32_t m[3] = {120000, 0, -60000}; /* 0.12, 0, -0.06 A m^2: 100, 0, -50 mA */
    fdir_command(&s, m, true);
    fdir_command(&s, (const int32_t[3]){0, 0, 0}, false);
    /* the telemetry after the second command reports the first pulse */
    const int32_t good[3] = {101000, 2000, -49000};
    for (uint32_t k = 0u; k < 3u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.i_uA = good;
        fdir_step(&s, &p, &in);
        fdir_command(&s, m, true);
        fdir_command(&s, (const int32_t[3]){0, 0, 0}, false);
    }
    assert_int_equal(s.excluded, 0u);
    /* the z coil open: 0 mA for -50 mA commanded, twice */
    const int32_t open_z[3] = {101000, 2000, 0};
    for (uint32_t k = 3u; k < 5u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.i_uA = open_z;
        fdir_step(&s, &p, &in);
        fdir_command(&s, m, true);
        fdir_command(&s, (const int32_t[3]){0, 0, 0}, false);
    }
    assert_true(fdir_excluded(&s, FDIR_U_COIL_Z));
    assert_false(fdir_excluded(&s, FDIR_U_COIL_X));
    /* a limited command is not judged */
    fdir_init(&s);
    fdir_command(&s, m, true);
    fdir_command(&s, m, true);
    for (uint32_t k = 0u; k < 5u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.i_uA = open_z;
        in.i_limited = true;
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.excluded, 0u);
}

/* GYRO_XCHK: n cycles at 10 Hz of a body turning at w_true [rad/s] (body axes) from q_start, a
 * tracker fix every 5th cycle (rotated by r on the body side when r != NULL: a wrong quaternion),
 * the gyro reading w_true + bias [rad/s]. Returns the cycle of the first GYRO_XCHK detection,
 * or -1. */
static int xchk_run(fdir_state_t *s, const fdir_params_t *p, uint32_t n, const double q_start[4],
                    const double w_true[3], const double bias[3], const double r[4])
{
    const double wn = sqrt(w_true[0] * w_true[0] + w_true[1] * w_true[1] + w_true[2] * w_true[2]);
    for (uint32_t k = 0u; k < n; k++) {
        const double t = 0.1 * (double)k;
        /* q = q_start (x) exp(w t / 2), eq. (3.12); then (x) r */
        const double h = 0.5 * wn * t;
        double e[4] = {cos(h), 0.0, 0.0, 0.0};
        for (int i = 0; i < 3; i++) {
            e[i + 1] = wn > 0.0 ? w_true[i] / wn * sin(h) : 0.0;
        }
        double q[4];
        const double *a = q_start;
        for (int pass = 0; pass < 2; pass++) {
            const double *b = pass == 0 ? e : r;
            if (b == NULL) {
                break;
            }
            const double m[4] = {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                                 a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
                                 a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
                                 a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1]};
            for (int i = 0; i < 4; i++) {
                q[i] = m[i];
            }
            a = q;
        }
        const double sg = q[0] < 0.0 ? -1.0 : 1.0;
        int32_t qq[4], w[3];
        for (int i = 0; i < 4; i++) {
            qq[i] = (int32_t)lround(sg * q[i] * 1073741824.0);
        }
        for (int i = 0; i < 3; i++) {
            w[i] = (int32_t)lround((w_true[i] + bias[i]) * 1e6);
        }
        fdir_input_t in = {0};
        in.w_urad_s = w;
        in.q_q30 = k % 5u == 0u ? qq : NULL;
        in.t_us = 100000u * (uint64_t)k;
        fdir_step(s, p, &in);
        if ((s->active & (1u << FDIR_T_GYRO_XCHK)) != 0u) {
            return (int)k;
        }
    }
    return -1;
}

static void test_gyro_cross_check_against_the_tracker(void **state)
{
    (void)state;
    fdir_params_t p = {OD_INIT_FDIR};
    p.silent_n = 0u; /* no magnetometer here, and a constant rate repeats exactly */
    p.stuck_n = 0u;
    const double q_start[4] = {0.8, 0.36, -0.48, 0.0}; /* unit: 0.64 + 0.1296 + 0.2304 */
    const double w_orb[3] = {0.0, -0.0011, 0.0};       /* pointing: the orbit rate */
    const double w_tumble[3] = {0.05, -0.03, 0.04};    /* a slow tumble, 0.071 rad/s */
    const double none[3] = {0.0, 0.0, 0.0};
    const double bias_x[3] = {0.01, 0.0, 0.0};
    const double bias_al[3] = {0.01, -0.006, 0.008};   /* along the tumble, 0.014 rad/s */
    const double small[3] = {0.0002, -0.0002, 0.0001}; /* within the gyro's bias bound */
    const double r[4] = {0.9732, 0.2298, 0.0, 0.0};    /* the tracker 0.465 rad off about x */
    fdir_state_t s;
    /* consistent: never; a bias within the bound: never; a tracker frame rotated by 0.465 rad
     * while tumbling: never (the angle is kept, only its axis turns) */
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &p, 400u, q_start, w_orb, none, NULL), -1);
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &p, 400u, q_start, w_tumble, small, NULL), -1);
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &p, 400u, q_start, w_tumble, none, r), -1);
    /* a bias of 0.01 rad/s across the orbit rate, 0.014 rad/s along a tumble: tripped on the xchk_n-th pair
     * (fixes at cycles 0, 5, ...: the n-th failing pair ends at cycle 5 n), the gyro isolated */
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &p, 400u, q_start, w_orb, bias_x, NULL), 5 * (int)p.xchk_n);
    expect_event(&s, FDIR_EV_DETECT, FDIR_U_GYRO, FDIR_T_GYRO_XCHK);
    expect_event(&s, FDIR_EV_ISOLATE, FDIR_U_GYRO, FDIR_T_GYRO_XCHK);
    assert_true(fdir_excluded(&s, FDIR_U_GYRO));
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &p, 400u, q_start, w_tumble, bias_al, NULL), 5 * (int)p.xchk_n);
    /* negative controls: the test off, or every fix below the scalar floor, misses the bias */
    fdir_params_t off = p;
    off.xchk_urad_s = 0u;
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &off, 400u, q_start, w_orb, bias_x, NULL), -1);
    off = p;
    off.xchk_q0_pm = 900u; /* q0 = 0.8 at the start, turning slowly away */
    fdir_init(&s);
    assert_int_equal(xchk_run(&s, &off, 400u, q_start, w_orb, bias_x, NULL), -1);
    /* recovery needs recover_cycles passing pairs, not cycles without evidence: a fix-less
     * stretch keeps the gyro out, then the healthy pairs re-admit it */
    p.recover_cycles = 3u;
    fdir_init(&s);
    assert_true(xchk_run(&s, &p, 400u, q_start, w_orb, bias_x, NULL) > 0);
    int32_t w[3] = {0, -1100, 0};
    for (uint32_t k = 0u; k < 50u; k++) { /* 5 s of gyro without fixes */
        fdir_input_t in = {0};
        in.w_urad_s = w;
        in.t_us = 100000000u + 100000u * (uint64_t)k;
        fdir_step(&s, &p, &in);
    }
    assert_true(fdir_excluded(&s, FDIR_U_GYRO));
}

static void test_queue_full_counts_lost_events(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.silent_n = 1u;
    p.recover_cycles = 1u;
    fdir_state_t s;
    fdir_init(&s);
    /* the magnetometer on and off every cycle: DETECT + ISOLATE, then RECOVER, never popped */
    for (uint32_t k = 0u; k < 20u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        if (k % 2u == 0u) {
            in.b_s_nT = NULL;
        }
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.q_n, FDIR_QUEUE);
    assert_true(s.cnt.lost > 0u);
    assert_int_equal(s.cnt.detections + s.cnt.isolations + s.cnt.recoveries,
                     FDIR_QUEUE + s.cnt.lost);
}

/* STAR_WRONG: a fix whose innovation is above star_urad counts only while the tracker is flying
 * and formed an innovation; star_n such fixes isolate the star tracker (its angle at the
 * threshold passes); star_urad 0 switches the test off. */
static void test_star_wrong_judged_only_when_flying(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.star_n = 3u;
    fdir_state_t s;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 5u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.star_innov = true;
        in.star_innov_urad = p.star_urad + 1u;
        in.star_used = (k & 1u) == 0u; /* flying at 0, 2, 4 */
        if (k == 1u || k == 3u) {      /* flying, no innovation */
            in.star_used = true;
            in.star_innov = false;
        }
        fdir_step(&s, &p, &in);
        assert_int_equal(fdir_excluded(&s, FDIR_U_STAR), k == 4u);
    }
    assert_int_equal(s.count[FDIR_T_STAR_WRONG], 3u);
    expect_event(&s, FDIR_EV_DETECT, FDIR_U_STAR, FDIR_T_STAR_WRONG);
    expect_event(&s, FDIR_EV_ISOLATE, FDIR_U_STAR, FDIR_T_STAR_WRONG);
    /* not flying: the same innovations are no evidence; recovery after recover_cycles */
    for (uint32_t k = 5u; k < 5u + p.recover_cycles; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.star_innov = true;
        in.star_innov_urad = p.star_urad + 1u;
        fdir_step(&s, &p, &in);
    }
    assert_false(fdir_excluded(&s, FDIR_U_STAR));
    expect_event(&s, FDIR_EV_RECOVER, FDIR_U_STAR, FDIR_T_STAR_WRONG);
    /* at the threshold: passes */
    fdir_init(&s);
    for (uint32_t k = 0u; k < 6u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.star_used = in.star_innov = true;
        in.star_innov_urad = p.star_urad;
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.excluded, 0u);
    assert_int_equal(s.count[FDIR_T_STAR_WRONG], 0u);
    /* off */
    p.star_urad = 0u;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 6u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.star_used = in.star_innov = true;
        in.star_innov_urad = 1000000u;
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.excluded, 0u);
}

/* MAG_NORM judges only a sample marked judged: a wrong norm on samples the application
 * flagged (coils on, saturated) never trips. */
static void test_norm_not_judged_on_flagged_samples(void **state)
{
    (void)state;
    const fdir_params_t p = params();
    fdir_state_t s;
    fdir_init(&s);
    for (uint32_t k = 0u; k < 10u; k++) {
        fdir_input_t in = cycle(k, 40000, 26926);
        in.mag_judged = false;
        fdir_step(&s, &p, &in);
    }
    assert_int_equal(s.count[FDIR_T_MAG_NORM], 0u);
    assert_int_equal(s.excluded, 0u);
}

/* Stuck on every axis at once: the first axis (x) is named; a magnetometer stuck and the gyro
 * stuck in the same cycle isolate both units (each event its own). */
static void test_stuck_ties_and_two_units_at_once(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.stuck_n = 3u;
    fdir_state_t s;
    fdir_init(&s);
    const int32_t b[3] = {20000, 10000, -15000}, w[3] = {100, -50, 7};
    for (uint32_t k = 0u; k < 3u; k++) {
        fdir_input_t in = cycle(k, 26926, 26926);
        in.b_s_nT = b;
        in.w_urad_s = w;
        fdir_step(&s, &p, &in);
    }
    assert_true(fdir_excluded(&s, FDIR_U_MAG));
    assert_true(fdir_excluded(&s, FDIR_U_GYRO));
    fdir_event_t e;
    uint32_t isolated = 0u;
    while (fdir_pop(&s, &e)) {
        if (e.kind == FDIR_EV_DETECT) {
            assert_int_equal(e.axis, 0u);
        }
        isolated |= e.kind == FDIR_EV_ISOLATE ? 1u << e.unit : 0u;
    }
    assert_int_equal(isolated, (1u << FDIR_U_MAG) | (1u << FDIR_U_GYRO));
}

/* COIL at the smallest NA (1 cm^2), tolerance 1 uA and no relative part, persistence 1: two
 * cycles after two commands m (on or off) and one more, the currents i0 then i1 reported; the
 * exclusions after the first (returned) and in s after the second. */
static uint16_t coil_smallest_two_cycles(fdir_state_t *s, const int32_t m[3], bool on, const int32_t i0[3],
                                         const int32_t i1[3])
{
    fdir_params_t p = params();
    p.coil_n = 1u;
    p.coil_na_cm2 = OD_MIN_FDIR_COIL_NA_CM2;
    p.coil_tol_uA = 1u;
    p.coil_pct = 0u;
    fdir_init(s);
    fdir_command(s, m, on);
    fdir_command(s, m, on);
    fdir_input_t in = cycle(0u, 26926, 26926);
    in.i_uA = i0;
    fdir_step(s, &p, &in);
    const uint16_t first = s->excluded;
    fdir_command(s, m, on);
    in = cycle(1u, 26926, 26926);
    in.i_uA = i1;
    fdir_step(s, &p, &in);
    return first;
}

/* COIL judged at the smallest NA (1 cm^2) and the smallest tolerance (1 uA) of the dictionary:
 * neither switches the test off (only tol 0 does). */
static void test_coil_at_the_smallest_na_and_tolerance(void **state)
{
    (void)state;
    const int32_t m[3] = {1, 0, 0}; /* 1 uA m^2 at NA 1 cm^2: want 10,000 uA */
    fdir_state_t s;
    const uint16_t first = coil_smallest_two_cycles(&s, m, true, (const int32_t[3]){10000, 0, 0},
                                                    (const int32_t[3]){10002, 0, 0});
    assert_int_equal(first, 0u);
    assert_true(fdir_excluded(&s, FDIR_U_COIL_X));
}

/* COIL against a command that was off (fdir_command's on false): the coil was commanded no
 * current, so 0 uA passes and 2 uA fails, whatever dipole the off command carried (the judge
 * is live, as the 2 uA shows). */
static void test_coil_off_command_wants_zero(void **state)
{
    (void)state;
    const int32_t m[3] = {120000, -60000, 1}; /* carried by the off commands, not applied */
    fdir_state_t s;
    const uint16_t first = coil_smallest_two_cycles(&s, m, false, (const int32_t[3]){0, 0, 0},
                                                    (const int32_t[3]){2, 0, -2});
    assert_int_equal(first, 0u);
    assert_true(fdir_excluded(&s, FDIR_U_COIL_X));
    assert_false(fdir_excluded(&s, FDIR_U_COIL_Y));
    assert_true(fdir_excluded(&s, FDIR_U_COIL_Z));
}

/* COIL at its tolerance exactly (|i - want| = tol + |want| pct): passes; one uA beyond, fails. */
static void test_coil_at_its_tolerance(void **state)
{
    (void)state;
    fdir_params_t p = params();
    p.coil_n = 1u;
    const int32_t m[3] = {120000, 0, 0}; /* want 120000 * 10^4 / NA uA */
    const int64_t want = (int64_t)m[0] * 10000 / (int64_t)p.coil_na_cm2;
    assert_int_equal((int64_t)m[0] * 10000 % (int64_t)p.coil_na_cm2, 0);
    assert_int_equal(want * (int64_t)p.coil_pct % 100, 0);
    const int64_t tol = (int64_t)p.coil_tol_uA + want * (int64_t)p.coil_pct / 100;
    for (int beyond = 0; beyond < 2; beyond++) {
        fdir_state_t s;
        fdir_init(&s);
        fdir_command(&s, m, true);
        fdir_command(&s, m, true);
        const int32_t i_uA[3] = {(int32_t)(want + tol + beyond), 0, 0};
        fdir_input_t in = cycle(0u, 26926, 26926);
        in.i_uA = i_uA;
        fdir_step(&s, &p, &in);
        assert_int_equal(fdir_excluded(&s, FDIR_U_COIL_X), beyond == 1);
    }
}

/* Every field of fdir_params_t at both ends of its range in the dictionary (OD_MIN_/OD_MAX_
 * of fsw/od/adcs_od.toml, object 0x2900) is accepted, and one step outside either end refused. */
#define FDIR_FIELD(member, NAME) {offsetof(fdir_params_t, member), OD_MIN_FDIR_##NAME, OD_MAX_FDIR_##NAME, #member}
static void test_every_field_at_its_dictionary_edges(void **state)
{
    (void)state;
    static const struct {
        size_t off;
        uint32_t lo, hi;
        const char *name;
    } f[] = {
        FDIR_FIELD(silent_n, SILENT_N),       FDIR_FIELD(stuck_n, STUCK_N),
        FDIR_FIELD(mag_norm_pct, MAG_NORM_PCT), FDIR_FIELD(mag_norm_n, MAG_NORM_N),
        FDIR_FIELD(nis_q16, NIS_Q16),         FDIR_FIELD(nis_n, NIS_N),
        FDIR_FIELD(star_urad, STAR_URAD),     FDIR_FIELD(star_n, STAR_N),
        FDIR_FIELD(coil_na_cm2, COIL_NA_CM2), FDIR_FIELD(coil_tol_uA, COIL_TOL_UA),
        FDIR_FIELD(coil_pct, COIL_PCT),       FDIR_FIELD(coil_n, COIL_N),
        FDIR_FIELD(recover_cycles, RECOVER_CYCLES), FDIR_FIELD(xchk_urad_s, XCHK_URAD_S),
        FDIR_FIELD(xchk_n, XCHK_N),           FDIR_FIELD(xchk_q0_pm, XCHK_Q0_PM),
    };
    /* every field of the structure is in the table (16 uint32_t) */
    assert_int_equal(sizeof(fdir_params_t), sizeof f / sizeof f[0] * sizeof(uint32_t));
    const fdir_params_t p = {OD_INIT_FDIR};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        const uint32_t edge[2] = {f[i].lo, f[i].hi};
        for (int k = 0; k < 2; k++) {
            fdir_params_t q = p;
            memcpy((char *)&q + f[i].off, &edge[k], sizeof edge[k]);
            if (fdir_params_validate(&q) != ADCS_OK) {
                fail_msg("%s = %u (an end of its range) refused", f[i].name, (unsigned)edge[k]);
            }
        }
        fdir_params_t q = p;
        const uint32_t above = f[i].hi + 1u;
        memcpy((char *)&q + f[i].off, &above, sizeof above);
        if (fdir_params_validate(&q) != ADCS_E_PARAM) {
            fail_msg("%s = %u (above its range) accepted", f[i].name, (unsigned)above);
        }
        if (f[i].lo > 0u) {
            q = p;
            const uint32_t below = f[i].lo - 1u;
            memcpy((char *)&q + f[i].off, &below, sizeof below);
            if (fdir_params_validate(&q) != ADCS_E_PARAM) {
                fail_msg("%s = %u (below its range) accepted", f[i].name, (unsigned)below);
            }
        }
    }
}

/* NULL arguments: nothing written, nothing counted. */
static void test_null_arguments(void **state)
{
    (void)state;
    const fdir_params_t p = params();
    fdir_state_t s, before;
    fdir_init(&s);
    fdir_init(NULL);
    fdir_input_t in = cycle(0u, 26926, 26926);
    fdir_step(&s, &p, &in);
    memcpy(&before, &s, sizeof s);
    fdir_step(NULL, &p, &in);
    fdir_step(&s, NULL, &in);
    fdir_step(&s, &p, NULL);
    const int32_t m[3] = {1000, -2000, 3000};
    fdir_command(NULL, m, true);
    fdir_command(&s, NULL, true);
    assert_memory_equal(&s, &before, sizeof s);
    fdir_event_t e = {1u, 2u, 3u, 4u};
    assert_false(fdir_pop(NULL, &e));
    assert_int_equal(e.kind, 0u);
    assert_int_equal(e.unit, 0u);
    assert_int_equal(e.test, 0u);
    assert_int_equal(e.axis, 0u);
    assert_false(fdir_pop(&s, NULL));
    assert_memory_equal(&s, &before, sizeof s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid_and_each_bad_field_refused),
        cmocka_unit_test(test_norm_persistence_trips_isolates_and_recovers),
        cmocka_unit_test(test_a_test_switched_off_never_trips),
        cmocka_unit_test(test_stuck_axis_named_and_silence),
        cmocka_unit_test(test_nis_isolates_the_sensor_or_the_gyro),
        cmocka_unit_test(test_coil_judged_against_the_command_two_cycles_before),
        cmocka_unit_test(test_gyro_cross_check_against_the_tracker),
        cmocka_unit_test(test_queue_full_counts_lost_events),
        cmocka_unit_test(test_every_field_at_its_dictionary_edges),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_star_wrong_judged_only_when_flying),
        cmocka_unit_test(test_norm_not_judged_on_flagged_samples),
        cmocka_unit_test(test_coil_at_its_tolerance),
        cmocka_unit_test(test_coil_off_command_wants_zero),
        cmocka_unit_test(test_stuck_ties_and_two_units_at_once),
        cmocka_unit_test(test_coil_at_the_smallest_na_and_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
