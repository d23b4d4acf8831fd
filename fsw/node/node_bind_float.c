/*
 * The node's laws in single precision (adcs/fsw_node.h): the dictionary's values are the
 * fixed-point formats (one dictionary for both builds), read here as floats.
 */
#include <string.h>

#include "adcs/qformat.h"
#include "node_bind.h"

static float q_to_f(int32_t v, int frac)
{
    return (float)v / (float)FX_ONE(frac);
}

static void bdot_params(const fsw_params_t *p, bdot_float_params_t *b)
{
    *b = (bdot_float_params_t){
        .law = (bdot_law_t)p->bdot_law,
        .sat = (ctrl_sat_t)p->bdot_sat,
        .k_Nms = (float)p->bdot_k_nNms * 1e-9f,
        .tau_s = (float)p->bdot_tau_us * 1e-6f,
        .m_max_Am2 = {q_to_f(p->bdot_m_max_x, FX_DIPOLE_FRAC), q_to_f(p->bdot_m_max_y, FX_DIPOLE_FRAC),
                      q_to_f(p->bdot_m_max_z, FX_DIPOLE_FRAC)},
        .b_min_nT = (float)p->bdot_b_min_nT,
        .deadband_nT_s = q_to_f(p->bdot_deadband, FX_FIELD_RATE_FRAC),
        .dt_max_us = p->bdot_dt_max_us,
    };
}

static void point_params(const fsw_params_t *p, pointing_float_params_t *q)
{
    *q = (pointing_float_params_t){
        .inertia_kgm2 = {q_to_f(p->point_inertia_x, FX_INERTIA_FRAC),
                         q_to_f(p->point_inertia_y, FX_INERTIA_FRAC),
                         q_to_f(p->point_inertia_z, FX_INERTIA_FRAC)},
        .k_Am2_per_radsnT = q_to_f(p->point_k, FX_PGAIN_FRAC),
        .sat = (ctrl_sat_t)p->point_sat,
        .m_max_Am2 = {q_to_f(p->point_m_max_x, FX_DIPOLE_FRAC), q_to_f(p->point_m_max_y, FX_DIPOLE_FRAC),
                      q_to_f(p->point_m_max_z, FX_DIPOLE_FRAC)},
    };
}

static adcs_status_t check(const fsw_params_t *p, uint32_t *refusal)
{
    bdot_float_params_t b;
    pointing_float_params_t q;
    adcs_app_common_params_t c;
    bdot_params(p, &b);
    point_params(p, &q);
    node_bind_common(p, &c);
    if (bdot_float_params_validate(&b) != ADCS_OK) {
        *refusal = 0x210000u;
        return ADCS_E_PARAM;
    }
    if (pointing_float_params_validate(&q) != ADCS_OK) {
        *refusal = 0x220000u;
        return ADCS_E_PARAM;
    }
    return node_bind_check_common(&c, refusal);
}

static void att(const void *ctx, fsw_node_att_t *out)
{
    node_bind_att(&((const adcs_app_float_t *)ctx)->c, out);
}

static adcs_status_t bind(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                          uint32_t *refusal)
{
    adcs_status_t st = check(p, refusal);
    if (st != ADCS_OK) {
        return st;
    }
    if (p->law == (uint8_t)FSW_NODE_LAW_BDOT) {
        bdot_float_params_t b;
        bdot_params(p, &b);
        st = ctrl_law_float_init(&laws->fl.bdot, &b);
        *out = (fsw_node_law_t){ctrl_law_float, &laws->fl.bdot, false, 0, &laws->fl.bdot.cnt, 0, 0};
    } else if (p->law == (uint8_t)FSW_NODE_LAW_ADCS) {
        adcs_app_float_params_t a;
        node_bind_common(p, &a.c);
        bdot_params(p, &a.bdot);
        point_params(p, &a.point);
        st = adcs_app_float_init(&laws->fl.app, &a);
        *out = (fsw_node_law_t){adcs_app_float, &laws->fl.app, true, att, &laws->fl.app.bdot.cnt,
                                &laws->fl.app.c, &laws->fl.app.know.c};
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
        adcs_app_float_params_t a;
        node_bind_common(p, &a.c);
        bdot_params(p, &a.bdot);
        point_params(p, &a.point);
        st = adcs_app_float_set_params(&laws->fl.app, &a);
        *out = (fsw_node_law_t){adcs_app_float, &laws->fl.app, true, att, &laws->fl.app.bdot.cnt,
                                &laws->fl.app.c, &laws->fl.app.know.c};
    } else if (p->law == (uint8_t)FSW_NODE_LAW_BDOT) {
        bdot_float_params_t b;
        bdot_params(p, &b);
        if (memcmp(&b, &laws->fl.bdot.p, sizeof(b)) != 0) {
            const ctrl_law_counters_t cnt = laws->fl.bdot.cnt;
            st = ctrl_law_float_init(&laws->fl.bdot, &b);
            laws->fl.bdot.cnt = cnt;
        }
        *out = (fsw_node_law_t){ctrl_law_float, &laws->fl.bdot, false, 0, &laws->fl.bdot.cnt, 0, 0};
    } else {
        return bind(laws, p, out, refusal);
    }
    if (st != ADCS_OK) {
        *refusal = 0x200000u;
    }
    return st;
}

const fsw_node_binding_t fsw_node_binding_float = {"float", check, bind, set_params};
