/*
 * Shared by the bindings of adcs/fsw_node.h (node_bind_num.c, compiled per number system).
 */
#ifndef ADCS_NODE_BIND_H
#define ADCS_NODE_BIND_H

#include "adcs/fsw_node.h"

/* The integer tables of p (mode manager, knowledge, uplink, plausibility). */
void node_bind_common(const fsw_params_t *p, adcs_app_common_params_t *c);
/* The tilt hold's table (0x2210, integers in both number systems). */
void node_bind_tilt(const fsw_params_t *p, pointing_tilt_params_t *t);
/* Their validators; ADCS_E_PARAM with *refusal = the record's index << 8. */
adcs_status_t node_bind_check_common(const adcs_app_common_params_t *c, uint32_t *refusal);
/* The application's telemetry as the attitude frame carries it. */
void node_bind_att(const adcs_app_common_t *c, fsw_node_att_t *out);

#endif /* ADCS_NODE_BIND_H */
