/*
 * Deliberately wrong "fixed-point" unit: it scales through float and calls libm. `make cross` runs
 * tools/cross/check-no-float.sh on this object first and requires it to FAIL, so a check that had
 * stopped catching floating point would stop the build. Not part of any library.
 */
#include <math.h>
#include <stdint.h>

int32_t float_canary_scale(int32_t x, int32_t y);

int32_t float_canary_scale(int32_t x, int32_t y)
{
    return (int32_t)(sqrtf((float)x) * 0.5f) + (int32_t)((double)y / 3.0);
}
