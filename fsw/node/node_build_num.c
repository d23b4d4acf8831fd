/*
 * The binding of the build's number system (adcs/fsw_node.h): what a flight program linked with
 * this number system's library runs. A file of its own, so that a program linking both
 * libraries (the harness tools) never pulls it in twice.
 */
#include "adcs/fsw_node.h"

#ifdef ADCS_NUM_FIXED
#define node_build_num_binding fsw_node_binding_fixed /* adcs/fsw_node.h */
#else
#define node_build_num_binding fsw_node_binding_float
#endif

const fsw_node_binding_t *const fsw_node_binding_build = &node_build_num_binding;
