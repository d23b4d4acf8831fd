/*
 * The Cortex-M3 flight image: the application (image_app.h) behind the lock-step loop
 * (image_loop.h). Started by flight_rt.c.
 */
#include "image_app.h"
#include "image_loop.h"

int main(void);

static fsw_core_t g_core;
static image_loop_t g_loop;

int main(void)
{
    if (image_app_init(&g_core) != ADCS_OK || image_loop_init(&g_loop, &g_core) != ADCS_OK) {
        adcs_port_mcu_reset(); /* a configuration the image cannot run: start again */
    }
    image_loop_run(&g_loop);
}
