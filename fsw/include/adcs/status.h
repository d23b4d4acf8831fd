/*
 * One status type for the whole flight software (CONTRIBUTING.md point 9): ADCS_OK (0) for success,
 * a negative code from this header for everything else. Every function that can fail returns
 * one of these and documents which. Codes are only ever appended, never renumbered: they
 * appear in telemetry.
 */
#ifndef ADCS_STATUS_H
#define ADCS_STATUS_H

#include <stdint.h>

/* ADCS_OK (0) or one of the negative codes below. */
typedef int32_t adcs_status_t;

enum {
    ADCS_OK = 0,
    ADCS_E_NULL = -1,       /* a required pointer argument is NULL */
    ADCS_E_NAN = -2,        /* a float input is NaN or infinite */
    ADCS_E_ZERO_NORM = -3,  /* a vector or quaternion that must be normalised has norm ~0 */
    ADCS_E_RANGE = -4,      /* an argument is outside its documented range */
    ADCS_E_SATURATED = -5,  /* fixed point: the result was clipped to its format's range; the
                               output IS written (saturated), the caller counts the event */
    ADCS_E_SINGULAR = -6,   /* an Euler sequence at gimbal lock: output follows the documented
                               convention for the singular case */
    ADCS_E_PARAM = -7,      /* a parameter table failed validation */
    ADCS_E_DLC = -8,        /* CAN frame with the wrong data length */
    ADCS_E_ID = -9,         /* CAN frame with an unknown or unexpected identifier */
    ADCS_E_COUNTER = -10,   /* stale or repeated rolling counter */
    ADCS_E_STALE = -11,     /* data older than the cycle it is meant for */
    ADCS_E_FLAG = -12,      /* a validity flag says the data must not be used */
    ADCS_E_TIMEOUT = -13,   /* a bounded wait or poll ran out */
    ADCS_E_IO = -14,        /* a port operation (send/receive) failed */
    ADCS_E_FULL = -15,      /* a bounded queue or buffer is full */
    ADCS_E_STATE = -16,     /* call not allowed in the current state */
};

/* The first of two statuses that is not ADCS_OK: for a sequence of steps that all run, the
 * caller reports the first thing that went wrong. */
static inline adcs_status_t adcs_status_keep(adcs_status_t first, adcs_status_t next)
{
    return first != ADCS_OK ? first : next;
}

#endif /* ADCS_STATUS_H */
