/*
 * The stop flag (hil/stop.h).
 */
#include <string.h>

#include "hil/stop.h"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

void hil_stop_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, 0);
    (void)sigaction(SIGTERM, &sa, 0);
    (void)sigaction(SIGHUP, &sa, 0);
}

volatile const sig_atomic_t *hil_stop_flag(void)
{
    return &g_stop;
}
