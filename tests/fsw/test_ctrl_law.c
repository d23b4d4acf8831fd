/*
 * The B-dot law behind the flight core's hook (fsw/ctrl/law_*.c): mode gating, missing and
 * flagged samples, the first sample, a hand-computed command in uA m^2, and the stuck-sensor
 * watch, float and fixed.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/ctrl_law.h"
#include "adcs/qformat.h"

static const bdot_float_params_t fp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_Nms = 1e-4f, .tau_s = 0.0f,
    .m_max_Am2 = {0.2f, 0.2f, 0.2f}, .b_min_nT = 1000.0f, .deadband_nT_s = 0.0f,
    .dt_max_us = 1000000u,
};
static const bdot_fixed_params_t xp = {
    .law = BDOT_LAW_DERIV, .sat = CTRL_SAT_SCALE, .k_nNms = 100000u, .tau_us = 0u,
    .m_max_Am2 = {3355443, 3355443, 3355443}, .b_min_nT = 1000, .deadband_nT_s = 0,
    .dt_max_us = 1000000u,
};

typedef adcs_status_t (*law_t)(void *, const fsw_law_in_t *, fsw_law_out_t *);

static void run_sequence(law_t law, void *ctx, const ctrl_law_counters_t *cnt)
{
    drv_mag_sample_t ms = {.b_s_nT = {20000, 0, 0}, .sync_counter = 1, .coils_active = false,
                           .saturated = false, .t_us = 0u};
    fsw_law_in_t in = {.t_us = 1000000u, .cycle = 10u, .mode = (uint8_t)FSW_MODE_SAFE,
                       .mag = &ms, .gyro = NULL, .quat = NULL, .mtq = NULL};
    fsw_law_out_t out;
    /* Not DETUMBLE: off. */
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    in.mode = (uint8_t)FSW_MODE_POINTING;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    assert_int_equal(cnt->other_mode, 2u);
    /* DETUMBLE, first sample: no derivative yet, off. */
    in.mode = (uint8_t)FSW_MODE_DETUMBLE;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    assert_int_equal(cnt->no_derivative, 1u);
    /* Flagged sample: off, not fed. */
    ms.b_s_nT[0] = 99999;
    ms.coils_active = true;
    in.t_us = 1050000u;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    /* Missing sample: off. */
    in.mag = NULL;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    assert_int_equal(cnt->no_sample, 2u);
    assert_int_equal(cnt->flagged, 1u);
    /* 0.1 s after the first sample: dB/dt = (100, -50, 30) nT/s, |B|^2 = 20010^2 + 34;
     * m = -k 1e9 dB/dt / |B|^2 with k = 1e-4 N m s. */
    ms = (drv_mag_sample_t){.b_s_nT = {20010, -5, 3}, .sync_counter = 2, .coils_active = false};
    in.mag = &ms;
    in.t_us = 1100000u;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_true(out.enable);
    assert_int_equal(out.duration_ms, 0u);
    const double b2 = 20010.0 * 20010.0 + 34.0;
    const double want[3] = {-1e5 * 100.0 / b2, 1e5 * 50.0 / b2, -1e5 * 30.0 / b2};
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(out.m_uAm2[i] - want[i] * 1e6) <= 1.0);
    }
    assert_int_equal(cnt->commanded, 1u);
    /* The same counts again and again: commanded while fewer than CTRL_LAW_STUCK_CYCLES equal
     * samples in a row (dB/dt = 0 then: a zero dipole, enabled), off from the 10th on. */
    for (uint32_t k = 1u; k < 2u * CTRL_LAW_STUCK_CYCLES; k++) {
        in.t_us += 100000u;
        assert_int_equal(law(ctx, &in, &out), ADCS_OK);
        bool stuck = k + 1u >= CTRL_LAW_STUCK_CYCLES;
        assert_int_equal(out.enable, !stuck);
        if (!stuck) {
            assert_int_equal(out.m_uAm2[0], 0);
        }
    }
    assert_int_equal(cnt->stuck, CTRL_LAW_STUCK_CYCLES + 1u);
    /* The sample moves: the derivative restarts (one cycle without), then commands again. */
    ms.b_s_nT[0] += 4;
    in.t_us += 100000u;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_false(out.enable);
    ms.b_s_nT[0] += 4;
    in.t_us += 100000u;
    assert_int_equal(law(ctx, &in, &out), ADCS_OK);
    assert_true(out.enable);
    assert_true(out.m_uAm2[0] < 0);
}

static void test_float(void **st)
{
    (void)st;
    static ctrl_law_float_t l;
    assert_int_equal(ctrl_law_float_init(&l, &fp), ADCS_OK);
    run_sequence(ctrl_law_float, &l, &l.cnt);
    bdot_float_params_t bad = fp;
    bad.k_Nms = -1.0f;
    assert_int_equal(ctrl_law_float_init(&l, &bad), ADCS_E_PARAM);
    assert_int_equal(ctrl_law_float(NULL, NULL, NULL), ADCS_E_NULL);
}

static void test_fixed(void **st)
{
    (void)st;
    static ctrl_law_fixed_t l;
    assert_int_equal(ctrl_law_fixed_init(&l, &xp), ADCS_OK);
    run_sequence(ctrl_law_fixed, &l, &l.cnt);
    bdot_fixed_params_t bad = xp;
    bad.dt_max_us = 0u;
    assert_int_equal(ctrl_law_fixed_init(&l, &bad), ADCS_E_PARAM);
    assert_int_equal(ctrl_law_fixed(NULL, NULL, NULL), ADCS_E_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_float),
        cmocka_unit_test(test_fixed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
