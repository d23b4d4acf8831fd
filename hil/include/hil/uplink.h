/*
 * The ground's uplink to the ADCS application (adcs/orb.h): mean orbital elements from a
 * scenario's initial orbit, as a ground segment's orbit determination would deliver them (a
 * TLE's role). Used by adcs-sil and by any HIL session that starts the application.
 *
 * From the scenario's initial state, the ground's own J2 propagator (sim/orbit, RK4, 10 s steps)
 * runs one orbit; the means of the osculating a, e vector, i over it are the mean elements; the
 * node and the mean argument of latitude lambda = argp + M are fitted against the onboard
 * model's own secular rates (adcs/orb.h), so that the onboard propagation starts on the mean
 * track. The Earth rotation angle at the flight clock's zero (the scenario's epoch) comes from
 * ERFA (sim/frames), the decimal year from sim/time. Nothing of the plant's state is used after
 * t = 0.
 */
#ifndef HIL_UPLINK_H
#define HIL_UPLINK_H

#include "adcs/orb.h"
#include "sim/scenario.h"

#include <stdbool.h>

/* The uplink in SI units (the ground's side of it). */
typedef struct {
    double a_m;         /* mean semi-major axis [m] */
    double n_rad_s;     /* mean motion [rad/s] */
    double e;           /* eccentricity */
    double i_rad, raan_rad, argp_rad, m_rad; /* inclination, node, perigee, mean anomaly [rad] */
    double t_epoch_s;   /* epoch of the elements on the flight clock [s] */
    double era0_rad;    /* Earth rotation angle at flight clock 0 [rad] */
    bool j2;
    double year0;       /* decimal year at flight clock 0 */
} hil_elements_t;

/* The mean elements of the scenario's initial orbit. ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (an
 * orbit the ground cannot fit: elements, more than 4096 steps per orbit). */
adcs_status_t hil_uplink_elements(hil_elements_t *el, const sim_scenario_t *sc);
/* The flight formats of el (adcs/orb.h); ADCS_OK, ADCS_E_NULL, or the uplink check's
 * ADCS_E_PARAM. */
adcs_status_t hil_uplink_to_flight(orb_uplink_t *u, const hil_elements_t *el);
/* Both. */
adcs_status_t hil_uplink_from_scenario(orb_uplink_t *u, const sim_scenario_t *sc);

#endif /* HIL_UPLINK_H */
