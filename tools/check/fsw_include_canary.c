/* Canary of the fsw include path (Makefile, fsw-include-canary): compiled with fsw's include
 * path (fsw/include only) this must NOT compile, or a flight unit could include the plant. */
#include "sim/rng.h"

int fsw_include_canary(void);
int fsw_include_canary(void)
{
    return 0;
}
