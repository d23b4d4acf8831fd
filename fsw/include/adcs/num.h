/*
 * The number system of a one-source unit (CONTRIBUTING.md "The number-system rule").
 *
 * The orchestration above the math kernels (the ADCS application, the B-dot law hook, the
 * knowledge bookkeeping, the B-dot control flow) has the same shape in the float and the fixed
 * build, so it is written once, in fsw/<unit>/<name>_num.c, and compiled twice (Makefile head):
 * with -DADCS_NUM_FIXED into libadcs_fsw_fixed.a and with -DADCS_NUM_FLOAT into
 * libadcs_fsw_float.a. That source sees the numbers only through this header:
 *
 *   - the number types: num_t (a scalar: int32 in the Q format of its quantity, or float),
 *     num_vec3_t, num_quat_t; a unit above the layer gives its own (num_orb_t in adcs/orb.h,
 *     num_pointing_params_t in adcs/pointing.h) in an ADCS_NUM_FIXED / ADCS_NUM_FLOAT block of
 *     its header, so that these headers include nothing above the layer (fsw/num/README.md);
 *   - static inline conversions between what the boards and the core deliver (integer nT,
 *     urad/s, Q1.30 quaternions, uA m^2) and the build's numbers, each with its rounding rule;
 *   - the layer's kernels as typed static inline wrappers (num_quat_comp is fx_quat_comp or
 *     fl_quat_comp): kernels stay honest twins (fsw/num/fixed, fsw/num/float), the fixed one
 *     about formats, the float one about libm;
 *   - no symbol pasting: a one-source unit names the public twins it defines in a table at its
 *     top (`#define know_num_update know_fixed_update` under ADCS_NUM_FIXED, the float name
 *     otherwise), so that grepping the name a caller uses finds its definition.
 *
 * The fixed parts (adcs/num_fixed.h) use no float at all, so the no-float check of the
 * Cortex-M3 build (fsw/fsw.mk) holds for the fixed objects of a one-source unit as for any
 * other fixed unit. A unit's format-specific arithmetic (e.g. the B-dot derivative filter's
 * Q shifts) lives in a private header pair of its directory (fsw/ctrl/ctrl_{fixed,float}.h)
 * chosen the same way.
 */
#ifndef ADCS_NUM_H
#define ADCS_NUM_H

#if defined(ADCS_NUM_FIXED) && defined(ADCS_NUM_FLOAT)
#error "adcs/num.h: define exactly one of ADCS_NUM_FIXED and ADCS_NUM_FLOAT"
#elif defined(ADCS_NUM_FIXED)
#include "adcs/num_fixed.h"
#elif defined(ADCS_NUM_FLOAT)
#include "adcs/num_float.h"
#else
#error "adcs/num.h: a one-source unit (*_num.c) is compiled with -DADCS_NUM_FIXED or -DADCS_NUM_FLOAT"
#endif

#endif /* ADCS_NUM_H */
