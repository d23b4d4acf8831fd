/*
 * The node binding's reading of the dictionary in fixed point (private to fsw/node; its twin is
 * node_bind_float.h): the dictionary's values are the fixed-point build's own formats, taken as
 * they are.
 */
#ifndef ADCS_NODE_BIND_FIXED_H
#define ADCS_NODE_BIND_FIXED_H

#include "adcs/fsw_node.h"

static inline void node_bind_bdot(const fsw_params_t *p, bdot_fixed_params_t *b)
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

static inline void node_bind_point(const fsw_params_t *p, pointing_fixed_params_t *q)
{
    *q = (pointing_fixed_params_t){
        .inertia_kgm2 = {p->point_inertia_x, p->point_inertia_y, p->point_inertia_z},
        .k_Am2_per_radsnT = p->point_k,
        .sat = (ctrl_sat_t)p->point_sat,
        .m_max_Am2 = {p->point_m_max_x, p->point_m_max_y, p->point_m_max_z},
    };
}

#endif /* ADCS_NODE_BIND_FIXED_H */
