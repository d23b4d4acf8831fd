/*
 * One classic CAN data frame, as the flight software, the emulated boards and the harness pass
 * it around. The layout is the one of adcs/port.h (helper uml's port boundary); when both are
 * on one branch this header becomes an include of that one definition.
 */
#ifndef ADCS_CAN_FRAME_H
#define ADCS_CAN_FRAME_H

#include <stdint.h>

#ifndef ADCS_CAN_DLC_MAX
#define ADCS_CAN_DLC_MAX 8u    /* classic CAN: at most 8 data bytes */
#endif
#ifndef ADCS_CAN_ID_MAX
#define ADCS_CAN_ID_MAX 0x7FFu /* largest 11-bit identifier */
#endif

typedef struct {
    uint64_t t_us;                   /* time stamp [us] (receive time; simulated in SIL) */
    uint16_t id;                     /* 11-bit identifier 0x000..0x7FF */
    uint8_t dlc;                     /* number of data bytes, 0..8 */
    uint8_t data[ADCS_CAN_DLC_MAX];  /* data[0..dlc-1]; the rest zero */
} adcs_can_frame_t;

#endif /* ADCS_CAN_FRAME_H */
