/* Shared internals of the board emulators (not a public header). */
#ifndef SIM_BOARD_INTERNAL_H
#define SIM_BOARD_INTERNAL_H

#include <stdbool.h>

#include "sim/boards.h"

void sim_board_init(sim_board_t *b, uint8_t node, sim_tx_t tx);
void sim_board_add_param(sim_board_t *b, uint16_t index, int32_t min, int32_t max, int32_t *v);
void sim_board_send(sim_board_t *b, adcs_can_frame_t *f, uint64_t t_us);
void sim_board_reject(sim_board_t *b);
void sim_board_emcy(sim_board_t *b, uint64_t t_us, uint16_t code, uint32_t info);
void sim_board_tick(sim_board_t *b, uint64_t now_us);
/* A configuration request for this board: handled (reply sent), true; other frames false. */
bool sim_board_cfg_rx(sim_board_t *b, const adcs_can_frame_t *f, double processing_us);
bool sim_finite3(const double v[3]);
/* Fault injection, an axis stuck: each axis with fail[i] repeats the value it had when the
 * fault began (held in held[i], have[i]); the others pass and forget. */
void sim_board_stuck_axes(int16_t raw[3], const bool fail[3], int16_t held[3], bool have[3]);
/* A misalignment given as a rotation vector rv [rad]: c = A(q), q the rotation by |rv| about
 * rv / |rv| (Wisniewski eqs. 3.26, 3.32); identity for rv = 0. */
void sim_board_misalign_dcm(double c[3][3], const double rv_rad[3]);
/* |rv| of a misalignment within what a board takes (finite, at most pi/2). */
bool sim_board_misalign_ok(const double rv_rad[3]);

/* CANopen emergency codes of the DBC's value tables. */
#define EMCY_RESET 0x0000u
#define EMCY_CURRENT 0x2310u
#define EMCY_HARDWARE 0x5000u
#define EMCY_TIMEOUT 0x8130u
#define EMCY_LENGTH 0x8210u
#define EMCY_SATURATED 0xFF01u
#define EMCY_ST_OUTAGE 0xFF10u
#define EMCY_CMD_RANGE 0xFF20u

#endif
