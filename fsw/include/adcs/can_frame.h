/*
 * One classic CAN data frame, as the flight software, the emulated boards and the harness pass
 * it around, and the limits of the flight ICD's frames (ARCHITECTURE.md "The CAN bus"): 11-bit
 * identifiers, 0..8 data bytes. The one definition of the type; the port boundary (adcs/port.h)
 * includes it. The drivers and the core include this header alone: they build and read frames
 * and call no port function.
 */
#ifndef ADCS_CAN_FRAME_H
#define ADCS_CAN_FRAME_H

#include <stdint.h>

#include "adcs/status.h"

#define ADCS_CAN_ID_MAX 0x7FFu /* largest 11-bit identifier */
#define ADCS_CAN_DLC_MAX 8u    /* classic CAN: at most 8 data bytes */

/* One classic CAN data frame. */
typedef struct {
    uint64_t t_us;                   /* receive time on the port's monotonic clock
                                        (adcs_port_time_us) [us]; ignored by send */
    uint16_t id;                     /* 11-bit identifier 0x000..0x7FF */
    uint8_t dlc;                     /* number of data bytes, 0..8 */
    uint8_t data[ADCS_CAN_DLC_MAX];  /* data[0..dlc-1]; a received frame has the rest zero */
} adcs_can_frame_t;

/* Is *frame one of the flight ICD's frames? Returns ADCS_OK, ADCS_E_NULL or ADCS_E_RANGE (id
 * above 0x7FF, dlc above 8). The port boundary checks every frame it is asked to send with it. */
static inline adcs_status_t adcs_can_frame_check(const adcs_can_frame_t *frame)
{
    if (frame == 0) {
        return ADCS_E_NULL;
    }
    if (frame->id > ADCS_CAN_ID_MAX || frame->dlc > ADCS_CAN_DLC_MAX) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

#endif /* ADCS_CAN_FRAME_H */
