/*
 * The plant log of a session, plant.csv: a row every out_every cycles at t_k with the field
 * (true in the sensor frame, and as the magnetometer board last measured it), the torquer's
 * mean dipole, the truth's attitude, rates, energies and altitude, the flight node's mode,
 * knowledge and estimates as telemetered, the figures of the cycle (hil/score.h) and the
 * torque of each source. The header row names every column with its unit.
 */
#ifndef HIL_PLANT_LOG_H
#define HIL_PLANT_LOG_H

#include <stdio.h>

#include "hil/harness_state.h"

/* The header row. */
void hil_plant_log_header(FILE *o);

/* The row of cycle h->k into h->cfg.csv (none without a file or off the output period);
 * m_b: the mean dipole over the cycle [A m^2]. */
void hil_plant_log_row(const hil_harness_t *h, const double m_b[3]);

#endif /* HIL_PLANT_LOG_H */
