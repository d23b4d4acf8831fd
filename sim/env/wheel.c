/*
 * Momentum / reaction wheel, advanced in closed form between events. See
 * sim/include/sim/env_wheel.h.
 */
#include "sim/env_wheel.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "env_vec.h"

/* Most segments one step can have: leave the limit or rest, reach zero, reach the limit... Each
 * event ends in a state (rest or limit) that either holds for the rest of the step or is left
 * in a direction that cannot come back within the same constant command; 6 is ample. */
#define WHEEL_MAX_SEGMENTS 6

adcs_status_t env_wheel_validate(const env_wheel_param_t *p)
{
    if (p == NULL) {
        return ADCS_E_NULL;
    }
    if (!ev_finite(p->axis_b) || !isfinite(p->j_kg_m2) || !isfinite(p->torque_max_Nm) ||
        !isfinite(p->speed_max_rad_s) || !isfinite(p->visc_Nms) || !isfinite(p->coulomb_Nm)) {
        return ADCS_E_PARAM;
    }
    if (fabs(ev_norm(p->axis_b) - 1.0) > 1e-6 || !(p->j_kg_m2 > 0.0) ||
        !(p->torque_max_Nm > 0.0) || !(p->speed_max_rad_s > 0.0) || p->visc_Nms < 0.0 ||
        p->coulomb_Nm < 0.0 || p->coulomb_Nm >= p->torque_max_Nm) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void env_wheel_init(env_wheel_t *w, const env_wheel_param_t *p, double w0_rad_s)
{
    memset(w, 0, sizeof(*w));
    w->w_rad_s = fmax(-p->speed_max_rad_s, fmin(p->speed_max_rad_s, w0_rad_s));
}

static double sgn(double x)
{
    return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

/* Time for w' = (b - c w) / J to go from w0 to x != w0, or INFINITY if it never gets there
 * (x == w0 is where the segment starts: not an event). */
static double time_to(double w0, double x, double b, double c, double j)
{
    if (x == w0) {
        return INFINITY;
    }
    if (c > 0.0) {
        const double wss = b / c;
        const double ratio = (x - wss) / (w0 - wss);
        if (!(ratio > 0.0 && ratio < 1.0)) {
            return INFINITY;
        }
        return -(j / c) * log(ratio);
    }
    if (b == 0.0 || sgn(x - w0) != sgn(b)) {
        return INFINITY;
    }
    return (x - w0) * j / b;
}

/* Speed after t of w' = (b - c w) / J from w0. */
static double advance(double w0, double b, double c, double j, double t)
{
    if (c > 0.0) {
        const double wss = b / c;
        return wss + (w0 - wss) * exp(-t * c / j);
    }
    return w0 + b * t / j;
}

adcs_status_t env_wheel_step(env_wheel_t *w, const env_wheel_param_t *p, double cmd_Nm,
                             double dt_s)
{
    if (w == NULL || p == NULL) {
        return ADCS_E_NULL;
    }
    if (!isfinite(cmd_Nm) || !isfinite(dt_s)) {
        return ADCS_E_NAN;
    }
    if (!(dt_s > 0.0)) {
        return ADCS_E_RANGE;
    }
    const double j = p->j_kg_m2;
    const double c = p->visc_Nms;
    const double tc = p->coulomb_Nm;
    const double wmax = p->speed_max_rad_s;
    double tm = cmd_Nm;
    if (fabs(tm) > p->torque_max_Nm) {
        tm = sgn(tm) * p->torque_max_Nm;
        w->sat_torque++;
    }
    const double w_start = w->w_rad_s;
    double om = w_start;
    double left = dt_s;
    double motor_end = tm;
    for (int seg = 0; seg < WHEEL_MAX_SEGMENTS && left > 0.0; seg++) {
        /* Direction the wheel moves in during this segment (friction opposes it). */
        double dir = sgn(om);
        if (dir == 0.0) {
            if (fabs(tm) <= tc) {
                motor_end = tm; /* stiction holds the wheel */
                break;
            }
            dir = sgn(tm);
        }
        const double b = tm - tc * dir;
        /* At the limit and pushed outward: the drive holds the speed. */
        if (fabs(om) >= wmax && sgn(b - c * om) == sgn(om)) {
            om = sgn(om) * wmax;
            motor_end = c * om + tc * sgn(om);
            break;
        }
        /* Next event: reaching 0 (friction changes sign) or the limit. */
        const double t_zero = time_to(om, 0.0, b, c, j);
        const double t_lim = fmin(time_to(om, wmax, b, c, j), time_to(om, -wmax, b, c, j));
        const double t_ev = fmin(t_zero, t_lim);
        motor_end = tm;
        if (t_ev >= left) {
            om = advance(om, b, c, j, left);
            left = 0.0;
        } else {
            om = t_zero <= t_lim ? 0.0 : sgn(b - c * om) * wmax;
            left -= t_ev;
        }
    }
    if (fabs(om) > wmax) {
        om = sgn(om) * wmax; /* rounding at the limit */
    }
    if (fabs(om) >= wmax) {
        w->sat_speed++;
    }
    w->w_rad_s = om;
    w->hdot_Nm = j * (om - w_start) / dt_s;
    w->motor_Nm = motor_end;
    return ADCS_OK;
}

void env_wheel_h_b(double h_b_Nms[3], const env_wheel_t *w, const env_wheel_param_t *p)
{
    const double h = p->j_kg_m2 * w->w_rad_s;
    for (int k = 0; k < 3; k++) {
        h_b_Nms[k] = h * p->axis_b[k];
    }
}

void env_wheel_torque_b(double n_b_Nm[3], const env_wheel_t *w, const env_wheel_param_t *p)
{
    for (int k = 0; k < 3; k++) {
        n_b_Nm[k] = -w->hdot_Nm * p->axis_b[k];
    }
}
