/*
 * What the Linux port offers beyond adcs/port.h, for Linux-only code (hil/, fsw/app, tests):
 * the socket under an interface, to wait on several at once or to inspect its options, and how
 * far the last receive timestamp may be off.
 */
#ifndef ADCS_PORT_LINUX_H
#define ADCS_PORT_LINUX_H

#include <stdint.h>

#include "adcs/status.h"

/* The CAN_RAW socket of open interface ifc, or -1 if ifc is out of range or closed. The port
 * still owns it: do not read from it or close it. */
int adcs_port_linux_fd(uint32_t ifc);

/* Bound on the error of the t_us of the last frame adcs_port_can_recv delivered on ifc [ns],
 * before t_us is truncated to whole microseconds: that t_us lies within this many ns of the
 * CLOCK_MONOTONIC instant the kernel stamped the frame. It is half the narrowest bracket of the
 * REALTIME - MONOTONIC offset sampling (fsw/port/linux/port_linux.c), about 5 us inside
 * User-Mode Linux, tens of ns on a host. 0 before any frame; UINT32_MAX if the kernel gave no
 * stamp (the read time was used), or if ifc is out of range or closed. */
uint32_t adcs_port_linux_stamp_error_ns(uint32_t ifc);

/* Receive timestamps on interface ifc (default on). Off: received frames carry t_us = 0 and
 * no clock is read per frame (inside User-Mode Linux a clock read is a traced system call): for
 * a node whose time comes from the bus (a lock-step harness or flight node). */
void adcs_port_linux_set_stamps(uint32_t ifc, int on);

/* The receive buffer of interface ifc's socket: bytes of frames and the kernel's bookkeeping
 * for them, so that a node does not lose a burst it reads late. The kernel doubles the value
 * asked for its bookkeeping, so the port asks for bytes / 2: with CAP_NET_ADMIN (SO_RCVBUFFORCE)
 * beyond the system's limit, else (SO_RCVBUF) up to net.core.rmem_max. Returns ADCS_OK; ADCS_E_RANGE
 * (ifc, or bytes 0 or above 2^30); ADCS_E_STATE (not open); ADCS_E_IO (both refused). */
adcs_status_t adcs_port_linux_set_rcvbuf(uint32_t ifc, uint32_t bytes);

/* Lock-step: this process in SCHED_BATCH, so that the frames it wakes another process with do
 * not preempt it (a woken batch task waits for the running one to block): a burst sent in one
 * batched send is received whole in one batched receive, one wake-up a hop instead of one a
 * frame. ADCS_LOCKSTEP_SCHED=normal in the environment leaves the policy as it is. Returns 1
 * when set, 0 when left, -1 when refused (errno). */
int adcs_port_linux_sched_batch(void);

#endif /* ADCS_PORT_LINUX_H */
