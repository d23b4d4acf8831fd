/*
 * The ground node's SDO client (hil/sdo_client.h) against the flight node's own SDO server
 * (adcs/fsw_node.h, in this process, as a ground tool's transport would reach it on a bus):
 * the ground's whole parameter set uploaded (expedited objects, the records by segmented
 * transfer) and committed makes every parameter entry of the active set the ground's, byte for
 * byte, and NMT start then makes the node operational; a refused object comes back as its
 * CiA 301 abort code with the object named; a node that never answers is a timeout, named, and
 * the probe says it does not answer.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "adcs/adcs_icd.h"
#include "adcs/fsw_node.h"
#include "adcs/od.h"
#include "hil/params.h"
#include "hil/sdo_client.h"
#include "sim/scenario.h"

static fsw_node_t node;
static adcs_can_frame_t out[64];
static uint32_t n_out;
static uint32_t requests;
static char err[256];

static void rx(const adcs_can_frame_t *f)
{
    n_out = 0u;
    assert_int_equal(fsw_node_rx(&node, 0u, f, 1u, out, 64u, &n_out), ADCS_OK);
}

/* The transport: the request into the node, its SDO reply back. */
static bool node_xfer(void *ctx, const adcs_can_frame_t *req, adcs_can_frame_t *reply)
{
    (void)ctx;
    requests++;
    assert_int_equal(req->id, ADCS_ICD_OBC_SDO_RX_FRAME_ID);
    rx(req);
    for (uint32_t k = 0u; k < n_out; k++) {
        if (out[k].id == ADCS_ICD_OBC_SDO_TX_FRAME_ID) {
            *reply = out[k];
            return true;
        }
    }
    return false;
}

/* A node that never answers. */
static bool silent_xfer(void *ctx, const adcs_can_frame_t *req, adcs_can_frame_t *reply)
{
    (void)ctx;
    (void)req;
    (void)reply;
    requests++;
    return false;
}

static int setup(void **state)
{
    (void)state;
    const fsw_node_config_t cfg = {FSW_NODE_LOCKSTEP, &fsw_node_binding_fixed, 0, 0u, 0, 0};
    assert_int_equal(fsw_node_init(&node, &cfg), ADCS_OK);
    adcs_can_frame_t t = {0};
    const struct adcs_icd_harness_time_t ht = {.harness_time_t = 0u};
    t.id = ADCS_ICD_HARNESS_TIME_FRAME_ID;
    t.dlc = ADCS_ICD_HARNESS_TIME_LENGTH;
    assert_true(adcs_icd_harness_time_pack(t.data, &ht, sizeof(t.data)) >= 0);
    rx(&t); /* boot-up */
    requests = 0u;
    err[0] = '\0';
    return 0;
}

/* Parameter entries of a whose bytes differ from b's. */
static uint32_t entries_differing(const fsw_params_t *a, const fsw_params_t *b)
{
    uint32_t n = 0u;
    for (uint32_t k = 0u; k < OD_N_ENTRIES; k++) {
        const od_entry_t *e = &od_entries[k];
        if (e->src == OD_SRC_PARAM &&
            memcmp((const uint8_t *)a + e->ref, (const uint8_t *)b + e->ref, e->size) != 0) {
            n++;
        }
    }
    return n;
}

static void test_upload_makes_the_ground_set_active(void **state)
{
    (void)state;
    static sim_scenario_t sc;
    sim_scenario_defaults(&sc);
    hil_params_opts_t o;
    hil_params_opts_default(&o);
    o.bdot_gain = 3.0; /* not the dictionary's default gain */
    hil_params_t p;
    assert_int_equal(hil_params_build(&p, &sc, &o, err, sizeof(err)), ADCS_OK);
    static fsw_params_t flight;
    assert_int_equal(hil_params_to_flight(&p, &flight, err, sizeof(err)), ADCS_OK);
    assert_true(entries_differing(&node.active, &flight) > 0u); /* the upload has work to do */

    hil_sdo_client_t c;
    hil_sdo_client_init(&c, node_xfer, 0);
    assert_int_equal(hil_sdo_upload_params(&c, &flight, err, sizeof(err)), ADCS_OK);
    assert_int_equal(entries_differing(&node.active, &flight), 0u);
    assert_int_equal(node.cnt.commits, 1u);
    assert_int_equal(c.aborts, 0u);
    assert_true(c.replies == requests && requests > OD_N_ENTRIES / 2u);

    adcs_can_frame_t nmt;
    hil_nmt_start_frame(&nmt, OD_NODE_ID);
    assert_int_equal(nmt.id, ADCS_ICD_NMT_FRAME_ID);
    rx(&nmt);
    assert_int_equal(node.nmt, FSW_NMT_OPERATIONAL);
}

static void test_a_refused_object_is_named_with_its_abort_code(void **state)
{
    (void)state;
    hil_sdo_client_t c;
    hil_sdo_client_init(&c, node_xfer, 0);
    const uint8_t v[2] = {1u, 2u};
    assert_int_equal(hil_sdo_download(&c, 0x5FFFu, 7u, v, 2u, err, sizeof(err)), ADCS_E_IO);
    assert_non_null(strstr(err, "0x5FFF:7"));
    assert_non_null(strstr(err, "0x06020000"));
    assert_int_equal(c.last_abort, OD_ABORT_NO_OBJECT);
    assert_int_equal(c.abort_index, 0x5FFFu);
    assert_int_equal(c.aborts, 1u);
    assert_true(hil_sdo_probe(&c)); /* the node answers SDO */
}

static void test_a_silent_node_is_a_named_timeout(void **state)
{
    (void)state;
    hil_sdo_client_t c;
    hil_sdo_client_init(&c, silent_xfer, 0);
    static fsw_params_t flight;
    memset(&flight, 0, sizeof(flight));
    assert_int_equal(hil_sdo_upload_params(&c, &flight, err, sizeof(err)), ADCS_E_TIMEOUT);
    assert_non_null(strstr(err, "no reply from the flight node"));
    assert_int_equal(requests, 1u); /* the first object, then it gives up */
    assert_int_equal(c.last_abort, HIL_SDO_NO_REPLY);
    assert_int_equal(c.replies, 0u);
    assert_false(hil_sdo_probe(&c));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_upload_makes_the_ground_set_active, setup),
        cmocka_unit_test_setup(test_a_refused_object_is_named_with_its_abort_code, setup),
        cmocka_unit_test_setup(test_a_silent_node_is_a_named_timeout, setup),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
