/* Control-period schedule (fsw/ctrl/sched.c): validation of each field, duty, coil windows. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/ctrl.h"
#include "adcs/qformat.h"

static void test_default_windows(void **st)
{
    (void)st;
    const ctrl_sched_t *s = &ctrl_sched_default;
    assert_int_equal(ctrl_sched_validate(s), ADCS_OK);
    /* 900 ms of 1 s: duty 0.9 in Q1.30 = floor(0.9 * 2^30). */
    assert_int_equal(ctrl_sched_duty_q30(s), 966367641);
    /* Coils off while the field decays and the magnetometer samples (0 .. 30 ms), off until the
     * command starts at 50 ms, on until 950 ms, off after. */
    assert_false(ctrl_sched_coils_on(s, 0u));
    assert_false(ctrl_sched_coils_on(s, 29999u));
    assert_false(ctrl_sched_coils_on(s, 49999u));
    assert_true(ctrl_sched_coils_on(s, 50000u));
    assert_true(ctrl_sched_coils_on(s, 949999u));
    assert_false(ctrl_sched_coils_on(s, 950000u));
    assert_false(ctrl_sched_coils_on(s, 999999u));
    /* Modulo the period. */
    assert_true(ctrl_sched_coils_on(s, 3000000u + 60000u));
    assert_false(ctrl_sched_coils_on(s, 3000000u + 10000u));
}

static void test_validation(void **st)
{
    (void)st;
    assert_int_equal(ctrl_sched_validate(NULL), ADCS_E_NULL);
    for (int f = 0; f < 8; f++) {
        ctrl_sched_t s = ctrl_sched_default;
        switch (f) {
        case 0: s.period_us = 9999u; break;
        case 1: s.period_us = 60000001u; break;
        case 2: s.sample_us = 0u; break;
        case 3: s.settle_us = 1000000u; break;
        case 4: s.act_start_us = 29999u; break; /* coils on while sampling */
        case 5: s.act_len_us = 0u; break;
        case 6: s.act_len_us = 950001u; break;  /* into the next period */
        default: s.settle_us = UINT32_MAX; s.sample_us = 2u; break; /* sums must not wrap */
        }
        assert_int_equal(ctrl_sched_validate(&s), ADCS_E_PARAM);
    }
    ctrl_sched_t full = {.period_us = 100000u, .settle_us = 0u, .sample_us = 1u,
                         .act_start_us = 1u, .act_len_us = 99999u};
    assert_int_equal(ctrl_sched_validate(&full), ADCS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_windows),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
