/*
 * The node binding's reading of the dictionary in single precision (private to fsw/node; its
 * twin is node_bind_fixed.h): the dictionary's values are the fixed-point formats (one
 * dictionary for both builds), read here as floats.
 */
#ifndef ADCS_NODE_BIND_FLOAT_H
#define ADCS_NODE_BIND_FLOAT_H

#include "adcs/fsw_node.h"
#include "adcs/qformat.h"

static inline float q_to_f(int32_t v, int frac)
{
    return (float)v / (float)FX_ONE(frac);
}

static inline void node_bind_bdot(const fsw_params_t *p, bdot_float_params_t *b)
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

static inline void node_bind_point(const fsw_params_t *p, pointing_float_params_t *q)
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

#endif /* ADCS_NODE_BIND_FLOAT_H */
