/*
 * Bench set: the attitude-determination units, single precision (est_cases.inc). Compare
 * est_fixed.c (the same calls in fixed point).
 */
#define EST_W {0.01f, -0.005f, 0.008f}
#define EST_MAG_B {0.599430f, 0.399620f, 0.700000f}
#define EST_MAG_I {0.6f, 0.4f, 0.699995f}
#define EST_SUN_B {-0.3f, 0.8f, 0.5f}
#define EST_SUN_I {-0.300781f, 0.799609f, 0.500426f}
#define EST_Q_IDENTITY {1.0f, 0.0f, 0.0f, 0.0f}
#define EST_NADIR {0, 0, 1.0f}
#define EST_SUN_R_M {6000000.0f, 2500000.0f, 1800000.0f}
#define EST_RDIP_B_DECL vec3_fl_t b = {21000.0f, -8000.0f, 30000.0f}
#define EST_RDIP_B_ARG &b
#define EST_W_O 0.0011f

#include "est_cases.inc"
