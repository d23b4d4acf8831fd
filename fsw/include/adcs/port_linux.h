/*
 * What the Linux port offers beyond adcs/port.h, for Linux-only code (hil/, fsw/app, tests):
 * the socket under an interface, to wait on several at once or to inspect its options.
 */
#ifndef ADCS_PORT_LINUX_H
#define ADCS_PORT_LINUX_H

#include <stdint.h>

/* The CAN_RAW socket of open interface ifc, or -1 if ifc is out of range or closed. The port
 * still owns it: do not read from it or close it. */
int adcs_port_linux_fd(uint32_t ifc);

#endif /* ADCS_PORT_LINUX_H */
