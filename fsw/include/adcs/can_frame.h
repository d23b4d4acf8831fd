/*
 * One classic CAN data frame, as the flight software, the emulated boards and the harness pass
 * it around: adcs_can_frame_t of the port boundary (adcs/port.h), the one definition. The
 * drivers and the core include this header for the type only; they call no port function.
 */
#ifndef ADCS_CAN_FRAME_H
#define ADCS_CAN_FRAME_H

#include "adcs/port.h"

#endif /* ADCS_CAN_FRAME_H */
