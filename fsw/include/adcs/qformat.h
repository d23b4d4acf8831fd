/*
 * Fixed-point formats of the flight software, one constant per physical quantity (CONTRIBUTING.md
 * point 3), and the saturating primitives every fixed-point unit builds on.
 *
 * A value x of format Qm.f is stored as the int32 round(x * 2^f); m = 31 - f integer bits
 * (sign excluded). Products widen to int64 and are shifted back in terms of these constants,
 * so a reviewer can check each shift: (a [Qa] * b [Qb]) >> (fa + fb - fr) -> result [Qr].
 * Results that leave the int32 range saturate (never wrap) and raise the caller's flag.
 *
 * Right shifts of negative int64 values are arithmetic on every compiler this project builds
 * with (GCC documents it: implementation-defined behaviour, "sign extension"); rounding adds
 * half an LSB before the shift (round half up).
 */
#ifndef ADCS_QFORMAT_H
#define ADCS_QFORMAT_H

#include <stdbool.h>
#include <stdint.h>

/* Quaternion components: Q1.30, range [-2, 2), LSB 9.3e-10. A unit quaternion needs |q_i| <= 1;
 * one bit of headroom lets a propagation step overshoot before renormalisation. */
#define FX_QUAT_FRAC 30
/* Direction cosines, unit vectors, sin and cos: Q1.30, range [-2, 2). */
#define FX_UNIT_FRAC 30
/* Angles [rad]: Q3.28, range [-8, 8) rad (covers +-pi with headroom), LSB 3.7e-9 rad. */
#define FX_ANGLE_FRAC 28
/* Angular rates [rad/s]: Q3.28, range [-8, 8) rad/s (+-458 deg/s), LSB 3.7e-9 rad/s. */
#define FX_RATE_FRAC 28
/* Magnetic flux density [nT]: Q19.12, range [-524288, 524288) nT (the Earth's field is below
 * 70,000 nT at the surface), LSB 2.4e-4 nT. */
#define FX_FIELD_FRAC 12
/* Magnetic dipole [A m^2]: Q7.24, range [-128, 128) A m^2, LSB 6.0e-8 A m^2. */
#define FX_DIPOLE_FRAC 24
/* Rate of change of the field [nT/s]: Q19.12, range [-524288, 524288) nT/s (a 50,000 nT field
 * seen from a body tumbling at 10 rad/s), LSB 2.4e-4 nT/s. */
#define FX_FIELD_RATE_FRAC 12
/* Rate x field, (Omega x B) [rad/s nT]: Q19.12, range [-524288, 524288), LSB 2.4e-4. */
#define FX_RATE_FIELD_FRAC 12
/* Moment of inertia [kg m^2]: Q11.20, range [-2048, 2048) kg m^2, LSB 9.5e-7 kg m^2 (a 1U body's
 * 0.002 kg m^2 is 2097 LSB). */
#define FX_INERTIA_FRAC 20
/* Energy [J], int64: Q23.40, range [-8.4e6, 8.4e6) J, LSB 9.1e-13 J (a 1U body pointing to
 * 1 deg holds ~1e-12 J of gravity-gradient energy, so pointing-level energies keep ~3 digits). */
#define FX_ENERGY_FRAC 40
/* Pointing gain [A m^2 / (rad/s nT)]: Q3.28, range [-8, 8), LSB 3.7e-9 (a CubeSat's ~1e-3 is
 * 2.7e5 LSB; a boom satellite's ~0.1 fits). */
#define FX_PGAIN_FRAC 28

/* Decimal year: Q11.20, range [-2048, 2048) yr, LSB 2^-20 yr (30 s); IGRF_YEAR_FRAC. */
#define FX_YEAR_FRAC 20
/* Onboard-orbit constants and their products (J2 [1], mu [km^3/s^2], n [rad/s], the J2 factor
 * 3/2 J2 (R_e/p)^2 [1]): int64 Q23.40; mu = 398600.4418 km^3/s^2 needs 19 integer bits. */
#define FX_ORB_FRAC 40
/* Phase of a uniformly moving angle [turn]: uint64 Q0.64, exact modulo one turn by unsigned
 * wrap-around; its rate [turn/us] int64 Q64 (LSB 5.4e-20 turn/us, 3e-8 rad per day). */
#define FX_PHASE_FRAC 64
/* The upper half of a phase [turn]: int32 Q0.32, [-1/2, 1/2) turn. */
#define FX_TURN_FRAC 32
/* Mean motion of the uplink [rev/day]: uint64 Q32 (orb_uplink_t.n_rev_day_q32), < 32 rev/day. */
#define FX_REVDAY_FRAC 32
/* Rate indicator of the mode manager [urad/s or nT/s]: uint64 Q8, so that a low-pass with a
 * shift of a few bits keeps resolution. */
#define FX_MODE_IND_FRAC 8

/* 1 in an int32 format of frac fractional bits (up to 30). */
#define FX_ONE(frac) ((int32_t)1 << (frac))
/* 1 in an int64 format of up to 62 fractional bits. */
#define FX_ONE64(frac) ((int64_t)1 << (frac))
/* A real constant x in Q frac, rounded half away from zero, for initialisers of constant
 * tables, tests and benches only (folded by the compiler: no floating point at run time; the
 * no-float check of the fixed image fails if it is ever used on a run-time value). */
#define FX_CONST(x, frac) ((int32_t)((x) * (double)FX_ONE64(frac) + ((x) < 0 ? -0.5 : 0.5)))

/* Saturate an int64 to int32; sets *sat when clipped (sat may be NULL). */
static inline int32_t fx_sat32(int64_t v, bool *sat)
{
    if (v > INT32_MAX) {
        if (sat != 0) {
            *sat = true;
        }
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        if (sat != 0) {
            *sat = true;
        }
        return INT32_MIN;
    }
    return (int32_t)v;
}

/* Rounding arithmetic right shift of an int64 by 0..62 bits. */
static inline int64_t fx_rshift_round(int64_t v, unsigned shift)
{
    if (shift == 0u) {
        return v;
    }
    return (v + ((int64_t)1 << (shift - 1u))) >> shift;
}

/* (a * b) >> shift, rounded and saturated: a [Qa] * b [Qb] -> [Q(fa + fb - shift)]. */
static inline int32_t fx_mul(int32_t a, int32_t b, unsigned shift, bool *sat)
{
    return fx_sat32(fx_rshift_round((int64_t)a * (int64_t)b, shift), sat);
}

/* a + b saturated. */
static inline int32_t fx_add(int32_t a, int32_t b, bool *sat)
{
    return fx_sat32((int64_t)a + (int64_t)b, sat);
}

/* a - b saturated. */
static inline int32_t fx_sub(int32_t a, int32_t b, bool *sat)
{
    return fx_sat32((int64_t)a - (int64_t)b, sat);
}

/* Change of format: v [Q from] -> [Q to], rounded and saturated. */
static inline int32_t fx_convert(int32_t v, unsigned from, unsigned to, bool *sat)
{
    if (to >= from) {
        return fx_sat32((int64_t)v * ((int64_t)1 << (to - from)), sat);
    }
    return fx_sat32(fx_rshift_round((int64_t)v, from - to), sat);
}

#endif /* ADCS_QFORMAT_H */
