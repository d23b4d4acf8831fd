/*
 * The stop flag of a harness program (adcs-sil, adcs-plant, adcs-canlog): SIGINT, SIGTERM and
 * SIGHUP set it, and the program ends its run at the next cycle (or batch) with its files in a
 * known state.
 */
#ifndef HIL_STOP_H
#define HIL_STOP_H

#include <signal.h>

/* Installs the handler for SIGINT, SIGTERM and SIGHUP. */
void hil_stop_on_signals(void);

/* The flag (0 until one of them came). */
volatile const sig_atomic_t *hil_stop_flag(void);

#endif /* HIL_STOP_H */
