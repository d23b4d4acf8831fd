/*
 * The Cortex-M3 flight image: the flight node (adcs/fsw_node.h: the object dictionary with its
 * SDO server, NMT, the flight core and the law the dictionary selects, of the number system of
 * the flight library the image links) behind the lock-step loop (image_loop.h), on the mcu
 * port. Started by flight_rt.c. The same program as fsw/app/fsw/main.c's lock-step loop on
 * Linux; only the port differs.
 */
#include "image_loop.h"

int main(void);

static fsw_node_t g_node;
static image_loop_t g_loop;

int main(void)
{
    if (image_node_init(&g_node) != ADCS_OK || image_loop_init(&g_loop, &g_node, 0) != ADCS_OK) {
        adcs_port_mcu_reset(); /* a configuration the image cannot run: start again */
    }
    image_loop_run(&g_loop);
}
