/*
 * The binding of the fixed-point build (adcs/fsw_node.h): what a flight program linked with
 * this number system's library runs. A file of its own, so that a program linking both
 * libraries (the harness tools) never pulls it in twice.
 */
#include "adcs/fsw_node.h"

const fsw_node_binding_t *const fsw_node_binding_build = &fsw_node_binding_fixed;
