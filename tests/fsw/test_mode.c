/*
 * Mode manager (fsw/mode/mode.c): transitions, dwell, hysteresis, fallbacks and recovery,
 * ground commands, counters, and parameter validation rejecting each bad field.
 * No files, no clock (runs on the emulated Cortex-M3 too).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/adcs_app.h"
#include "adcs/mode.h"

/* A small table that makes the counts easy to follow. */
static mode_params_t params(void)
{
    mode_params_t p = {
        .rate_src = MODE_RATE_SRC_GYRO,
        .filter_shift = 0u, /* no filtering: the indicator is the input */
        .rate_enter = 1000u,
        .rate_exit = 3000u,
        .enter_dwell_cycles = 5u,
        .exit_dwell_cycles = 4u,
        .safe_min_cycles = 3u,
        .mag_ok_cycles = 2u,
        .mag_loss_cycles = 6u,
        .att_ok_cycles = 2u,
        .att_loss_cycles = 7u,
    };
    return p;
}

static mode_input_t good(uint32_t rate)
{
    mode_input_t in = {.mag_fresh = true, .att_fresh = true, .rate_urad_s = rate,
                       .dbdt_nT_s = 0u, .cmd = MODE_CMD_NONE};
    return in;
}

/* Steps n cycles with the same input; returns the cycle (1-based) of the first mode change, or 0. */
static uint32_t run(mode_state_t *s, const mode_params_t *p, mode_input_t in, uint32_t n)
{
    adcs_mode_t m0 = s->mode;
    uint32_t first = 0u;
    for (uint32_t k = 1u; k <= n; k++) {
        adcs_status_t st = mode_step(s, p, &in);
        assert_true(st == ADCS_OK || st == ADCS_E_STATE);
        if (first == 0u && s->mode != m0) {
            first = k;
        }
    }
    return first;
}

static void test_nominal_sequence_with_dwell(void **st)
{
    (void)st;
    mode_params_t p = params();
    mode_state_t s;
    mode_init(&s);
    assert_int_equal(s.mode, ADCS_MODE_SAFE);
    assert_false(mode_coils_allowed(s.mode));
    /* SAFE -> DETUMBLE once 3 cycles in SAFE and 2 fresh samples: at cycle 3. */
    assert_int_equal(run(&s, &p, good(20000u), 3u), 3u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    assert_true(mode_coils_allowed(s.mode));
    /* Tumbling: stays. */
    assert_int_equal(run(&s, &p, good(20000u), 50u), 0u);
    /* Below enter for 4 cycles, then one above (breaks the dwell), then 5 below: POINTING at
     * the 5th. */
    assert_int_equal(run(&s, &p, good(900u), 4u), 0u);
    assert_int_equal(run(&s, &p, good(1500u), 1u), 0u);
    assert_int_equal(run(&s, &p, good(900u), 5u), 5u);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    /* Hysteresis: between enter and exit nothing happens. */
    assert_int_equal(run(&s, &p, good(2900u), 100u), 0u);
    /* Above exit for 4 cycles -> DETUMBLE at the 4th. */
    assert_int_equal(run(&s, &p, good(3100u), 3u), 0u);
    assert_int_equal(run(&s, &p, good(3100u), 1u), 1u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    assert_int_equal(s.transitions[ADCS_MODE_SAFE][ADCS_MODE_DETUMBLE], 1u);
    assert_int_equal(s.transitions[ADCS_MODE_DETUMBLE][ADCS_MODE_POINTING], 1u);
    assert_int_equal(s.transitions[ADCS_MODE_POINTING][ADCS_MODE_DETUMBLE], 1u);
    assert_int_equal(s.fallbacks, 0u);
}

static void test_pointing_needs_attitude(void **st)
{
    (void)st;
    mode_params_t p = params();
    p.rate_src = MODE_RATE_SRC_BDOT;
    mode_state_t s;
    mode_init(&s);
    mode_input_t in = good(0u);
    in.att_fresh = false;
    in.dbdt_nT_s = 100u;
    run(&s, &p, in, 3u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    /* Slow by |dB/dt| but no attitude: no POINTING. */
    assert_int_equal(run(&s, &p, in, 50u), 0u);
    /* Attitude arrives: 2 fresh cycles needed (dwell already satisfied). */
    in.att_fresh = true;
    assert_int_equal(run(&s, &p, in, 2u), 2u);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    assert_int_equal(mode_indicator(&s), 100u);
}

static void test_filter(void **st)
{
    (void)st;
    mode_params_t p = params();
    p.filter_shift = 2u; /* y += (x - y) / 4 */
    mode_state_t s;
    mode_init(&s);
    mode_input_t in = good(8000u);
    assert_int_equal(mode_step(&s, &p, &in), ADCS_OK);
    assert_int_equal(mode_indicator(&s), 8000u); /* seeded */
    in.rate_urad_s = 0u;
    mode_step(&s, &p, &in);
    assert_int_equal(mode_indicator(&s), 6000u);
    mode_step(&s, &p, &in);
    assert_int_equal(mode_indicator(&s), 4500u);
    /* A cycle without attitude leaves it unchanged. */
    in.att_fresh = false;
    mode_step(&s, &p, &in);
    assert_int_equal(mode_indicator(&s), 4500u);
}

static void test_mag_loss_fallback_and_recovery(void **st)
{
    (void)st;
    mode_params_t p = params();
    mode_state_t s;
    mode_init(&s);
    run(&s, &p, good(20000u), 3u);
    run(&s, &p, good(500u), 5u);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    /* Magnetometer silent: SAFE at exactly the 6th cycle without a sample. */
    mode_input_t in = good(500u);
    in.mag_fresh = false;
    assert_int_equal(run(&s, &p, in, 5u), 0u);
    assert_int_equal(run(&s, &p, in, 1u), 1u);
    assert_int_equal(s.mode, ADCS_MODE_SAFE);
    assert_int_equal(s.fallbacks, 1u);
    assert_int_equal(s.transitions[ADCS_MODE_POINTING][ADCS_MODE_SAFE], 1u);
    /* An intermittent return (one good sample then silence) does not recover. */
    assert_int_equal(run(&s, &p, good(500u), 1u), 0u);
    assert_int_equal(run(&s, &p, in, 5u), 0u);
    /* It returns for good: DETUMBLE after max(safe_min, mag_ok) = 3 cycles in SAFE with 2 good;
     * SAFE has lasted 6 cycles already, so 2 good samples suffice. */
    assert_int_equal(run(&s, &p, good(500u), 2u), 2u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    /* A single missing sample below the limit changes nothing. */
    in.rate_urad_s = 20000u;
    assert_int_equal(run(&s, &p, in, 5u), 0u);
    assert_int_equal(run(&s, &p, good(20000u), 1u), 0u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
}

static void test_att_loss_fallback_and_recovery(void **st)
{
    (void)st;
    mode_params_t p = params();
    mode_state_t s;
    mode_init(&s);
    run(&s, &p, good(20000u), 3u);
    run(&s, &p, good(500u), 5u);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    mode_input_t in = good(500u);
    in.att_fresh = false;
    /* DETUMBLE at the 7th cycle without attitude. */
    assert_int_equal(run(&s, &p, in, 6u), 0u);
    assert_int_equal(run(&s, &p, in, 1u), 1u);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    assert_int_equal(s.fallbacks, 1u);
    /* Attitude back and still slow: the dwell restarts (5 fresh cycles below enter). */
    assert_int_equal(run(&s, &p, good(500u), 5u), 5u);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    assert_int_equal(s.transitions[ADCS_MODE_POINTING][ADCS_MODE_DETUMBLE], 1u);
    assert_int_equal(s.transitions[ADCS_MODE_DETUMBLE][ADCS_MODE_POINTING], 2u);
}

static void test_commands(void **st)
{
    (void)st;
    mode_params_t p = params();
    mode_state_t s;
    mode_init(&s);
    mode_input_t in = good(500u);
    /* POINTING commanded from SAFE with both data fresh: accepted, held. */
    in.cmd = MODE_CMD_POINTING;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_OK);
    assert_int_equal(s.mode, ADCS_MODE_POINTING);
    assert_true(s.hold);
    in.cmd = MODE_CMD_NONE;
    /* Held: fast rates do not leave POINTING. */
    assert_int_equal(run(&s, &p, good(50000u), 20u), 0u);
    /* SAFE commanded: held in SAFE even with good data. */
    in.cmd = MODE_CMD_SAFE;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_OK);
    assert_int_equal(s.mode, ADCS_MODE_SAFE);
    assert_int_equal(run(&s, &p, good(50000u), 20u), 0u);
    /* DETUMBLE commanded without a fresh magnetometer: rejected. */
    in.cmd = MODE_CMD_DETUMBLE;
    in.mag_fresh = false;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_E_STATE);
    assert_int_equal(s.mode, ADCS_MODE_SAFE);
    /* POINTING without attitude: rejected. */
    in = good(500u);
    in.cmd = MODE_CMD_POINTING;
    in.att_fresh = false;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_E_STATE);
    /* An unknown command: rejected. */
    in = good(500u);
    in.cmd = (mode_cmd_t)99;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_E_STATE);
    assert_int_equal(s.cmd_rejected, 3u);
    /* AUTO releases the hold, and the automatic rule applies in the same cycle (SAFE has
     * lasted long enough with good data): SAFE -> DETUMBLE. */
    in.cmd = MODE_CMD_AUTO;
    assert_int_equal(mode_step(&s, &p, &in), ADCS_OK);
    assert_false(s.hold);
    assert_int_equal(s.mode, ADCS_MODE_DETUMBLE);
    /* A held DETUMBLE still falls back to SAFE when the magnetometer goes silent. */
    in = good(500u);
    in.cmd = MODE_CMD_DETUMBLE;
    mode_step(&s, &p, &in);
    assert_true(s.hold);
    in.cmd = MODE_CMD_NONE;
    in.mag_fresh = false;
    assert_int_equal(run(&s, &p, in, 6u), 6u);
    assert_int_equal(s.mode, ADCS_MODE_SAFE);
    assert_false(s.hold);
    assert_int_equal(s.cmd_accepted, 4u);
    uint32_t total = 0u;
    for (int a = 0; a < ADCS_MODE_COUNT; a++) {
        for (int b = 0; b < ADCS_MODE_COUNT; b++) {
            total += s.transitions[a][b];
        }
    }
    assert_int_equal(total, 4u); /* S->P, P->S, S->D, D->S */
}

static void test_validation(void **st)
{
    (void)st;
    mode_params_t g = params();
    assert_int_equal(mode_params_validate(&g), ADCS_OK);
    assert_int_equal(mode_params_validate(&adcs_app_mode_params_10hz), ADCS_OK); /* the one table */
    assert_int_equal(mode_params_validate(NULL), ADCS_E_NULL);
    for (int f = 0; f < 14; f++) {
        mode_params_t p = g;
        switch (f) {
        case 0: p.rate_src = (mode_rate_src_t)2; break;
        case 1: p.filter_shift = 11u; break;
        case 2: p.rate_enter = 0u; break;
        case 3: p.rate_enter = 10000001u; p.rate_exit = 20000000u; break;
        case 4: p.rate_exit = p.rate_enter; break; /* no hysteresis */
        case 5: p.rate_exit = 100000001u; break;
        case 6: p.enter_dwell_cycles = 0u; break;
        case 7: p.exit_dwell_cycles = 1000001u; break;
        case 8: p.safe_min_cycles = 1000001u; break;
        case 9: p.mag_ok_cycles = 0u; break;
        case 10: p.mag_loss_cycles = 10001u; break;
        case 11: p.att_ok_cycles = 0u; break;
        case 12: p.att_loss_cycles = 0u; break;
        default: p.exit_dwell_cycles = 0u; break;
        }
        assert_int_equal(mode_params_validate(&p), ADCS_E_PARAM);
        /* A step with a bad table changes nothing. */
        mode_state_t s;
        mode_init(&s);
        mode_input_t in = good(0u);
        assert_int_equal(mode_step(&s, &p, &in), ADCS_E_PARAM);
        assert_int_equal(s.mode, ADCS_MODE_SAFE);
        assert_int_equal(s.mag_ok_run, 0u);
    }
    mode_state_t s;
    mode_init(&s);
    mode_input_t in = good(0u);
    assert_int_equal(mode_step(NULL, &g, &in), ADCS_E_NULL);
    assert_int_equal(mode_step(&s, NULL, &in), ADCS_E_NULL);
    assert_int_equal(mode_step(&s, &g, NULL), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal_sequence_with_dwell),
        cmocka_unit_test(test_pointing_needs_attitude),
        cmocka_unit_test(test_filter),
        cmocka_unit_test(test_mag_loss_fallback_and_recovery),
        cmocka_unit_test(test_att_loss_fallback_and_recovery),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
