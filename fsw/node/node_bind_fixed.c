/*
 * The node's laws in fixed point (adcs/fsw_node.h): the dictionary's values are the fixed-point
 * build's own formats, taken as they are.
 */
#include <string.h>

#include "adcs/qformat.h"
#include "node_bind.h"

static void bdot_params(const fsw_params_t *p, bdot_fixed_params_t *b)
{
    *b = (bdot_fixed_params_t){
        .law = (bdot_law_t)p->bdot_law,
        .sat = (ctrl_sat_t)p->bdot_sat,
        .k_nNms = p->bdot_k_nNms,
        .tau_us = p->bdot_tau_us,
        .m_max_Am2 = {p->bdot_m_max_x, p->bdot_m_max_y, p->bdot_m_max_z},
        .b_min_nT = p->bdot_b_min_nT,
        .deadband_nT_s = p->bdot_deadband,
        .dt_max_us = p->bdot_dt_max_us,
    };
}

static void point_params(const fsw_params_t *p, pointing_fixed_params_t *q)
{
    *q = (pointing_fixed_params_t){
        .inertia_kgm2 = {p->point_inertia_x, p->point_inertia_y, p->point_inertia_z},
        .k_Am2_per_radsnT = p->point_k,
        .sat = (ctrl_sat_t)p->point_sat,
        .m_max_Am2 = {p->point_m_max_x, p->point_m_max_y, p->point_m_max_z},
    };
}

static adcs_status_t check(const fsw_params_t *p, uint32_t *refusal)
{
    bdot_fixed_params_t b;
    pointing_fixed_params_t q;
    adcs_app_common_params_t c;
    bdot_params(p, &b);
    point_params(p, &q);
    node_bind_common(p, &c);
    if (bdot_fixed_params_validate(&b) != ADCS_OK) {
        *refusal = 0x210000u;
        return ADCS_E_PARAM;
    }
    if (pointing_fixed_params_validate(&q) != ADCS_OK) {
        *refusal = 0x220000u;
        return ADCS_E_PARAM;
    }
    return node_bind_check_common(&c, refusal);
}

static void att(const void *ctx, fsw_node_att_t *out)
{
    node_bind_att(&((const adcs_app_fixed_t *)ctx)->c, out);
}

static adcs_status_t bind(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                          uint32_t *refusal)
{
    adcs_status_t st = check(p, refusal);
    if (st != ADCS_OK) {
        return st;
    }
    if (p->law == (uint8_t)FSW_NODE_LAW_BDOT) {
        bdot_fixed_params_t b;
        bdot_params(p, &b);
        st = ctrl_law_fixed_init(&laws->fx.bdot, &b);
        *out = (fsw_node_law_t){ctrl_law_fixed, &laws->fx.bdot, false, 0, &laws->fx.bdot.cnt, 0, 0};
    } else if (p->law == (uint8_t)FSW_NODE_LAW_ADCS) {
        adcs_app_fixed_params_t a;
        node_bind_common(p, &a.c);
        bdot_params(p, &a.bdot);
        point_params(p, &a.point);
        st = adcs_app_fixed_init(&laws->fx.app, &a);
        *out = (fsw_node_law_t){adcs_app_fixed, &laws->fx.app, true, att, &laws->fx.app.bdot.cnt,
                                &laws->fx.app.c, &laws->fx.app.know.c};
    } else {
        *out = (fsw_node_law_t){0, 0, false, 0, 0, 0, 0};
    }
    if (st != ADCS_OK) {
        *refusal = 0x200000u;
    }
    return st;
}

/* The running law takes p (adcs/fsw_node.h): the application keeps its mode and knowledge,
 * the B-dot law alone its filter unless its table changed. */
static adcs_status_t set_params(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                                uint32_t *refusal)
{
    adcs_status_t st = check(p, refusal);
    if (st != ADCS_OK) {
        return st;
    }
    if (p->law == (uint8_t)FSW_NODE_LAW_ADCS) {
        adcs_app_fixed_params_t a;
        node_bind_common(p, &a.c);
        bdot_params(p, &a.bdot);
        point_params(p, &a.point);
        st = adcs_app_fixed_set_params(&laws->fx.app, &a);
        *out = (fsw_node_law_t){adcs_app_fixed, &laws->fx.app, true, att, &laws->fx.app.bdot.cnt,
                                &laws->fx.app.c, &laws->fx.app.know.c};
    } else if (p->law == (uint8_t)FSW_NODE_LAW_BDOT) {
        bdot_fixed_params_t b;
        bdot_params(p, &b);
        if (memcmp(&b, &laws->fx.bdot.p, sizeof(b)) != 0) {
            const ctrl_law_counters_t cnt = laws->fx.bdot.cnt;
            st = ctrl_law_fixed_init(&laws->fx.bdot, &b);
            laws->fx.bdot.cnt = cnt;
        }
        *out = (fsw_node_law_t){ctrl_law_fixed, &laws->fx.bdot, false, 0, &laws->fx.bdot.cnt, 0, 0};
    } else {
        return bind(laws, p, out, refusal);
    }
    if (st != ADCS_OK) {
        *refusal = 0x200000u;
    }
    return st;
}

const fsw_node_binding_t fsw_node_binding_fixed = {"fixed", check, bind, set_params};
