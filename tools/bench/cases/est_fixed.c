/*
 * Bench set: the attitude-determination units, fixed point (est_cases.inc); the inputs in
 * their formats. Compare est_float.c (the same calls in software floating point).
 */
#define EST_BENCH_FIXED
/* 0.01, -0.005, 0.008 rad/s [Q3.28] */
#define EST_W {2684355, -1342177, 2147484}
/* unit vectors [Q1.30] */
#define EST_MAG_B {643633153, 429088768, 751624327}
#define EST_MAG_I {644245094, 429496730, 751619277}
#define EST_SUN_B {-322122547, 858993459, 536870912}
#define EST_SUN_I {-322961244, 858573078, 537328001}
#define EST_Q_IDENTITY {1 << 30, 0, 0, 0}
#define EST_NADIR {0, 0, 1 << 30}
/* [m] */
#define EST_SUN_R_M {6000000, 2500000, 1800000}
/* the field [nT, integer], the orbit rate 0.0011 rad/s [Q3.28] */
#define EST_RDIP_B_DECL int32_t b[3] = {21000, -8000, 30000}
#define EST_RDIP_B_ARG b
#define EST_W_O 297000

#include "est_cases.inc"
