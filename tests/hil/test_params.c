/*
 * The ground's parameter table (hil/params.h) against the flight dictionary it feeds: every
 * parameter object of fsw/od/adcs_od.toml has its row in the SI table (a parameter added to the
 * dictionary and not to the ground fails here), the builder's set passes the flight node's own
 * check in both number systems, what the builder does not choose comes back as the
 * dictionary's default bit for bit, and the validator names the field it refuses.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/fsw_node.h"
#include "adcs/od.h"
#include "hil/params.h"
#include "sim/scenario.h"

static sim_scenario_t sc;
static hil_params_t p;
static char err[256];

static int setup(void **state)
{
    (void)state;
    sim_scenario_defaults(&sc);
    hil_params_opts_t o;
    hil_params_opts_default(&o);
    err[0] = '\0';
    assert_int_equal(hil_params_build(&p, &sc, &o, err, sizeof(err)), ADCS_OK);
    return 0;
}

static void test_every_dictionary_parameter_has_a_row(void **state)
{
    (void)state;
    uint32_t n_param = 0u;
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        n_param += od_entries[k].src == OD_SRC_PARAM ? 1u : 0u;
    }
    FILE *f = tmpfile();
    assert_non_null(f);
    const int rows = hil_params_print(&p, f);
    fclose(f);
    assert_int_equal((uint32_t)rows, n_param);
}

static void test_built_set_passes_the_flight_check(void **state)
{
    (void)state;
    assert_int_equal(hil_params_validate(&p, &fsw_node_binding_fixed, err, sizeof(err)), ADCS_OK);
    assert_int_equal(hil_params_validate(&p, &fsw_node_binding_float, err, sizeof(err)), ADCS_OK);
    fsw_params_t raw;
    assert_int_equal(hil_params_to_flight(&p, &raw, err, sizeof(err)), ADCS_OK);
    uint32_t refusal = 1u;
    assert_int_equal(fsw_node_params_check(&fsw_node_binding_fixed, &raw, &refusal), ADCS_OK);
    assert_int_equal(refusal, 0u);
    assert_int_equal(raw.law, FSW_NODE_LAW_ADCS);
    assert_int_equal(raw.cycle_us, sc.control_period_us);
}

static void test_defaults_come_back_exactly(void **state)
{
    (void)state;
    fsw_params_t raw;
    assert_int_equal(hil_params_to_flight(&p, &raw, err, sizeof(err)), ADCS_OK);
    const fsw_params_t *d = &fsw_params_default;
    /* SI = flight / scale and back: the dictionary's defaults survive the double round trip */
    assert_int_equal(raw.heartbeat_ms, d->heartbeat_ms);
    assert_int_equal(raw.deadline_us, d->deadline_us);
    assert_int_equal(raw.duration_ms, d->duration_ms);
    assert_int_equal(raw.quiet_us, d->quiet_us);
    assert_int_equal(raw.board_timeout_us, d->board_timeout_us);
    assert_int_equal(raw.bdot_tau_us, d->bdot_tau_us);
    assert_int_equal(raw.bdot_deadband, d->bdot_deadband);
    assert_int_equal(raw.mode_rate_enter, d->mode_rate_enter);
    assert_int_equal(raw.mode_rate_exit, d->mode_rate_exit);
    assert_int_equal(raw.mode_enter_dwell, d->mode_enter_dwell);
    assert_int_equal(raw.mode_mag_loss, d->mode_mag_loss);
    assert_int_equal(raw.know_st_sigma_urad, d->know_st_sigma_urad);
    assert_int_equal(raw.know_gate_urad, d->know_gate_urad);
    assert_memory_equal(&raw.magcal_c11, &d->magcal_c11,
                        offsetof(fsw_params_t, mtqcal_z) + sizeof(d->mtqcal_z) -
                            offsetof(fsw_params_t, magcal_c11));
}

static void test_set_by_name(void **state)
{
    (void)state;
    assert_int_equal(hil_params_set(&p, "pulse_s", "0.05", err, sizeof(err)), ADCS_OK);
    fsw_params_t raw;
    assert_int_equal(hil_params_to_flight(&p, &raw, err, sizeof(err)), ADCS_OK);
    assert_int_equal(raw.duration_ms, 50u);
    assert_int_equal(hil_params_set(&p, "magcal.bias_q_nT", "-250", err, sizeof(err)),
                     ADCS_E_PARAM); /* not a name of the table */
    assert_non_null(strstr(err, "no such parameter"));
    assert_int_equal(hil_params_set(&p, "pulse_s", "0.05s", err, sizeof(err)), ADCS_E_PARAM);
    assert_non_null(strstr(err, "not a finite number"));
    assert_int_equal(hil_params_set(&p, "pulse_s", "nan", err, sizeof(err)), ADCS_E_PARAM);
    assert_int_equal(hil_params_set(&p, "uplink.j2", "2", err, sizeof(err)), ADCS_E_PARAM);
    assert_int_equal(hil_params_set(&p, "uplink.j2", "0", err, sizeof(err)), ADCS_OK);
    assert_false(p.uplink.j2);
}

static void test_validator_names_what_it_refuses(void **state)
{
    (void)state;
    /* out of its SI range */
    assert_int_equal(hil_params_set(&p, "pulse_s", "0.3", err, sizeof(err)), ADCS_OK);
    assert_int_equal(hil_params_validate(&p, NULL, err, sizeof(err)), ADCS_E_PARAM);
    assert_non_null(strstr(err, "pulse_s"));
    assert_int_equal(hil_params_set(&p, "pulse_s", "0.065", err, sizeof(err)), ADCS_OK);
    /* each value in range, the set refused by the flight node: a heartbeat of 1.05 s is not
     * a whole number of 0.1 s cycles */
    assert_int_equal(hil_params_set(&p, "heartbeat_s", "1.05", err, sizeof(err)), ADCS_OK);
    assert_int_equal(hil_params_validate(&p, NULL, err, sizeof(err)), ADCS_E_PARAM);
    assert_non_null(strstr(err, "heartbeat_s"));
    assert_non_null(strstr(err, "0x1017"));
    /* ... with the rule it broke and what to change, in words (fsw/od/adcs_od.toml [[refusal]]) */
    const char *fix = 0;
    const char *rule = hil_params_refusal_rule(0x101700u, &fix);
    assert_non_null(rule);
    assert_non_null(fix);
    assert_non_null(strstr(err, rule));
    assert_non_null(strstr(err, fix));
    assert_non_null(strstr(err, "whole number of control cycles"));
    assert_true(strlen(err) + 1u < sizeof(err));      /* not cut off */
    /* a code without a record rule (a parameter out of its range) has none */
    assert_null(hil_params_refusal_rule(0x101701u, &fix));
    assert_null(fix);
    assert_non_null(hil_params_refusal_rule(0x220000u, 0));
    assert_int_equal(hil_params_set(&p, "heartbeat_s", "1", err, sizeof(err)), ADCS_OK);
    /* the uplink's two elements must agree (Kepler's third law) */
    p.uplink.a_m *= 1.05;
    assert_int_equal(hil_params_validate(&p, NULL, err, sizeof(err)), ADCS_E_PARAM);
    assert_non_null(strstr(err, "uplink.n_rad_s"));
    p.uplink.a_m /= 1.05;
    assert_int_equal(hil_params_validate(&p, NULL, err, sizeof(err)), ADCS_OK);
    /* a value that does not fit its flight format at all */
    assert_int_equal(hil_params_set(&p, "cycle_s", "1e12", err, sizeof(err)), ADCS_OK);
    fsw_params_t raw;
    assert_int_equal(hil_params_to_flight(&p, &raw, err, sizeof(err)), ADCS_E_RANGE);
    assert_non_null(strstr(err, "cycle_s"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_every_dictionary_parameter_has_a_row, setup),
        cmocka_unit_test_setup(test_built_set_passes_the_flight_check, setup),
        cmocka_unit_test_setup(test_defaults_come_back_exactly, setup),
        cmocka_unit_test_setup(test_set_by_name, setup),
        cmocka_unit_test_setup(test_validator_names_what_it_refuses, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
