/*
 * Orbit: numerical two-body + J2 propagation in ECI with an optional drag hook.
 *
 * Acceleration (ECI, [m/s^2]):
 *   a = -mu r / |r|^3                                                  (two-body)
 *     + J2 term of the zonal potential U2 = -mu J2 R^2 / (2 r^3) (3 sin^2(phi) - 1), with phi
 *       the latitude above the equator whose pole is pole_i (Vallado, Fundamentals of
 *       Astrodynamics, 4th ed., eq. 8-29; here in vector form:
 *       a_J2 = -3/2 mu J2 R^2 / r^5 [ (1 - 5 s^2) r + 2 s |r| p ],  s = <r, p> / |r|)
 *     + drag hook (the environment's atmosphere model, sim/env), if set.
 * Integrator: classical fixed-step RK4 on (r, v) (the plant integrates the orbit inside its own
 * RK4 step together with the attitude, and keeps its drag hook itself, sim_plant_set_drag, so
 * that it can evaluate it once per step; sim_orbit_rk4_step and the model's drag field are the
 * stand-alone form).
 */
#ifndef SIM_ORBIT_H
#define SIM_ORBIT_H

#include <stdbool.h>

#include "adcs/consts.h"
#include "adcs/status.h"

#define SIM_MU_EARTH_M3_S2 ADCS_MU_EARTH_M3_S2 /* IERS 2010 / WGS84 GM */
#define SIM_J2_EARTH 1.0826261738522e-3   /* EGM2008, -sqrt(5) C20 */
#define SIM_R_EARTH_M ADCS_R_EARTH_M      /* equatorial radius, EGM2008 / WGS84 */

/* Extra acceleration a_i [m/s^2] at time t_s (seconds since the epoch) for position r_i [m] and
 * velocity v_i [m/s] in ECI (drag: the environment subtracts the atmosphere's co-rotation). */
typedef adcs_status_t (*sim_accel_fn_t)(void *ctx, double t_s, const double r_i_m[3],
                                        const double v_i_m_s[3], double a_i_m_s2[3]);

typedef struct {
    double mu_m3_s2;
    double j2;            /* 0 switches the J2 term off */
    double r_eq_m;        /* reference radius of J2 */
    double pole_i[3];     /* unit vector of the Earth's rotation axis in ECI */
    sim_accel_fn_t drag;  /* NULL: no drag */
    void *drag_ctx;
} sim_orbit_model_t;

/* Classical elements. nu is the true anomaly. */
typedef struct {
    double a_m, e, i_rad, raan_rad, argp_rad, nu_rad;
} sim_kepler_t;

/* Model with mu, J2 on, R_eq, pole = ECI z, no drag. */
void sim_orbit_model_default(sim_orbit_model_t *m);

/* Total acceleration. Returns ADCS_OK, ADCS_E_NULL, ADCS_E_ZERO_NORM (r = 0), or the drag
 * hook's status. */
adcs_status_t sim_orbit_accel(const sim_orbit_model_t *m, double t_s, const double r_i_m[3],
                              const double v_i_m_s[3], double a_i_m_s2[3]);

/* One RK4 step of h_s from t_s; r and v are updated in place. Returns as sim_orbit_accel. */
adcs_status_t sim_orbit_rk4_step(const sim_orbit_model_t *m, double t_s, double h_s,
                                 double r_i_m[3], double v_i_m_s[3]);

/* State from elements (mu given). Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (a <= 0,
 * e outside [0, 1), p <= 0). */
adcs_status_t sim_kepler_to_state(const sim_kepler_t *k, double mu_m3_s2, double r_i_m[3],
                                  double v_i_m_s[3]);

/* Osculating elements of a state. Angles that are undefined (node for i = 0, perigee for
 * e = 0) are returned as 0 with the remaining angle measured from the x axis / the node.
 * Returns ADCS_OK, ADCS_E_NULL, ADCS_E_RANGE (not an ellipse). */
adcs_status_t sim_kepler_from_state(sim_kepler_t *k, double mu_m3_s2, const double r_i_m[3],
                                    const double v_i_m_s[3]);

/* Specific two-body energy v^2/2 - mu/r [J/kg]. */
double sim_orbit_energy(double mu_m3_s2, const double r_i_m[3], const double v_i_m_s[3]);

/* orbits x the two-body period 2 pi sqrt(a^3 / mu) [s] of an orbit of semi-major axis a_m [m]
 * (Kepler's third law), multiplied in that order (orbits 1: the period); tools/adcs_consts.py
 * orbit_period_s is the same for Python. */
double sim_orbit_period_s(double orbits, double a_m, double mu_m3_s2);

#endif /* SIM_ORBIT_H */
